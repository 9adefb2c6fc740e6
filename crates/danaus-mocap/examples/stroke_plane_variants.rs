//! The stroke-plane study: which construction reproduces the paper's printed stroke plane
//! of the recorded Monarch trial (normal `[-0.8948, -0.1222, 0.4294]` in `F_B`, yaw offset
//! -7.77 deg, `beta` = 25.42 deg)?
//!
//! `cargo run -p danaus-mocap --example stroke_plane_variants [-- TRIAL]`
//!
//! The answer is the authors' processing (`ThoraxFrame::Authors`, last row of the second
//! table); the first table is the search that preceded it: what is fitted (span
//! directions or marker positions, the tip marker, the wing plane), how (plane through the
//! origin, through the centroid, regressions), both wings pooled or averaged, in `F_B` or
//! `F_I`, over which frames. Each is measured against all three printed numbers, the
//! normal with its `y` mirrored (docs/equations/danaus-mocap.md). Wing planes through the
//! root and planes through the origin are the library's fits (`geometry::wing_attitude`,
//! `stroke_plane::fit_stroke_plane`); the alternatives are the study's.

use std::path::PathBuf;

use Source::*;
use WingPlane::*;
use danaus_lie::WingSide;
use danaus_lie::wing::angles_from_attitude;
use danaus_mocap::fourier::{FourierSeries, SeriesSpec, fit_fixed_frequency};
use danaus_mocap::geometry::{Alignment, LabVertical, ThoraxFrame, thorax_pose, wing_attitude};
use danaus_mocap::savitzky_golay::SavitzkyGolay;
use danaus_mocap::stroke_plane::fit_stroke_plane;
use danaus_mocap::{MarkerSet, Mat3, PipelineOptions, Trial, Vec3, process_trial, read_trial};
use nalgebra::SymmetricEigen;

type Error = Box<dyn std::error::Error>;

/// The paper's printed normal, yaw offset and beta (`docs/equations/danaus-mocap.md`).
const PAPER_NORMAL: [f64; 3] = [-0.8948, -0.1222, 0.4294];
const PAPER_YAW_DEG: f64 = -7.77;
const PAPER_BETA_DEG: f64 = 25.42;
/// The authors' common frequency (`docs/equations/danaus-mocap.md`), for whole-wingbeat
/// windows.
const AUTHORS_F: f64 = 10.2247;
/// The authors' phi, theta, psi series as they published them, each at its own frequency:
/// `f a0 | an.. | bn..`.
const AUTHORS_SERIES: [&str; 3] = [
    "10.2247 -0.83724 | 59.7558745992612 -0.137466978762473 0.137978226025185 \
     0.433746159939459 -0.074830919096204 | -6.55441083419535 6.435543953825 \
     -2.05072909120033 0.221239708063663 0.0575790280561444",
    "10.1838 -5.9583 | 24.0863053541935 -4.46860932682531 8.04218451917262 \
     -0.601926108817941 -0.642171907559121 | 30.5848624271628 4.64142325712464 \
     -3.83504323967398 2.01570854870463 -1.70930433046515",
    "20.2767 -1.9753 | -2.063160749463 | -2.60158935092774",
];

/// One frame: marker positions relative to the wing root, in `F_B`, and `R`.
struct Frame {
    body: Vec<Vec3>,
    r: Mat3,
}

/// The markers of one wing.
struct Wing {
    side: WingSide,
    markers: [usize; 3],
    hind: usize,
}

/// What each wing contributes to the stroke-plane fit, per frame. `rw3`: the tip is the
/// third marker (the paper's text) instead of the farthest (the data's).
#[derive(Clone, Copy)]
enum Source {
    /// Unit span axis `Q e2` on the wing plane through the root (the pipeline's), with the
    /// tip `rw3` and `paper_left`: the left wing gives `Q_L e2`, else the left tip's direction.
    Span(bool, bool),
    /// As `Span` (farthest marker, `Q_L e2`) with another wing plane.
    SpanPlane(WingPlane),
    /// Unit root-to-tip direction, not projected on the wing plane.
    RawDirection(bool),
    /// Tip position relative to the root (not normalised).
    TipPosition(bool),
    /// Every forewing marker's position, optionally with the hindwing marker.
    AllMarkers(bool),
}

const SPAN: Source = Span(false, true);
const W3: Source = Span(true, true);

/// The constructions of the search, with their labels.
const SOURCES: [(Source, &str); 12] = [
    (SPAN, "unit span Q e2 (far), Q_L e2"),
    (Span(false, false), "unit span Q e2 (far), L tip"),
    (W3, "unit span Q e2 (W3), Q_L e2"),
    (
        SpanPlane(RootCentroid),
        "unit span, wing plane through centroid of root+markers",
    ),
    (
        SpanPlane(MarkersOnly),
        "unit span, wing plane through the 3 markers",
    ),
    (
        SpanPlane(WithHindwing),
        "unit span, wing plane with the hindwing marker",
    ),
    (RawDirection(false), "unit root->tip (far)"),
    (TipPosition(false), "tip position (far)"),
    (RawDirection(true), "unit root->tip (W3)"),
    (TipPosition(true), "tip position (W3)"),
    (AllMarkers(false), "all forewing markers"),
    (AllMarkers(true), "fore+hindwing markers"),
];

/// The per-frame wing plane along whose normal the span is projected.
#[derive(Clone, Copy)]
enum WingPlane {
    /// Through the root, the three forewing markers (the paper; the library's).
    Root,
    /// Through the root, with the hindwing marker (the library's, four markers).
    WithHindwing,
    /// Through the centroid of the root and the three markers.
    RootCentroid,
    /// Through the three forewing markers alone.
    MarkersOnly,
}

#[derive(Clone, Copy, PartialEq)]
enum Method {
    /// Plane through the origin: `stroke_plane::fit_stroke_plane` (the pipeline's).
    TlsOrigin,
    /// Total least squares through the centroid.
    TlsCentroid,
    /// Regression `x = a y + b z + c`, `x = a y + b z`, `z = a x + b y + c`.
    OlsX,
    OlsXOrigin,
    OlsZ,
}

const METHODS: [(Method, &str); 5] = [
    (Method::TlsOrigin, "TLS origin"),
    (Method::TlsCentroid, "TLS centroid"),
    (Method::OlsX, "OLS x~y,z,1"),
    (Method::OlsXOrigin, "OLS x~y,z"),
    (Method::OlsZ, "OLS z~x,y,1"),
];

/// Unit normal of the total-least-squares plane through the centroid of `points`.
fn centroid_normal(points: &[Vec3]) -> Vec3 {
    let c = points.iter().sum::<Vec3>() / points.len() as f64;
    let s = points
        .iter()
        .map(|p| (p - c) * (p - c).transpose())
        .sum::<Mat3>();
    let eig = SymmetricEigen::new(s);
    let k = eig.eigenvalues.imin();
    eig.eigenvectors.column(k).into_owned()
}

/// The library's wing frame through the root (origin of `F_B` body coordinates): the
/// farthest marker as the span (orthonormal rules), or with `rw3` the third marker (the
/// authors' rules take the second marker of the list as the tip).
fn wing_q(frame: &Frame, wing: &Wing, rw3: bool, hindwing: bool) -> Mat3 {
    let [a, b, c] = wing.markers.map(|m| frame.body[m]);
    let mut markers = if rw3 { vec![a, c, b] } else { vec![a, b, c] };
    if hindwing {
        markers.push(frame.body[wing.hind]);
    }
    let kind = if rw3 {
        ThoraxFrame::Authors
    } else {
        ThoraxFrame::Orthonormal
    };
    wing_attitude(kind, wing.side, &Vec3::zeros(), &markers, 0).expect("a wing plane")
}

fn tip(frame: &Frame, wing: &Wing, rw3: bool) -> Vec3 {
    let m = wing.markers.map(|m| frame.body[m]);
    if rw3 {
        m[2]
    } else {
        m.into_iter()
            .max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()))
            .expect("three markers")
    }
}

/// The points one wing contributes in one frame, in `F_B`.
fn points(frame: &Frame, wing: &Wing, source: Source) -> Vec<Vec3> {
    let left = matches!(wing.side, WingSide::Left);
    let span = |plane: WingPlane, rw3: bool, paper_left: bool| {
        let y = match plane {
            Root | WithHindwing => {
                let q = wing_q(frame, wing, rw3, matches!(plane, WithHindwing));
                // Q_L e2 points toward the right wing; the left tip is -Q_L e2.
                let y: Vec3 = q.column(1).into_owned();
                if left { -y } else { y }
            }
            RootCentroid | MarkersOnly => {
                let mut pts: Vec<Vec3> = wing.markers.iter().map(|&m| frame.body[m]).collect();
                if matches!(plane, RootCentroid) {
                    pts.push(Vec3::zeros());
                }
                let n = centroid_normal(&pts);
                let t = tip(frame, wing, rw3);
                (t - n * n.dot(&t)).normalize()
            }
        };
        if paper_left && left { -y } else { y }
    };
    let markers = wing.markers.iter().map(|&m| frame.body[m]);
    match source {
        Span(rw3, paper_left) => vec![span(Root, rw3, paper_left)],
        SpanPlane(plane) => vec![span(plane, false, true)],
        RawDirection(rw3) => vec![tip(frame, wing, rw3).normalize()],
        TipPosition(rw3) => vec![tip(frame, wing, rw3)],
        AllMarkers(hindwing) => markers
            .chain(hindwing.then(|| frame.body[wing.hind]))
            .collect(),
    }
}

/// Plane normal with `n_x < 0` (the paper's sign).
fn fit(points: &[Vec3], method: Method) -> Vec3 {
    let n = match method {
        Method::TlsOrigin => return fit_stroke_plane(points).expect("a plane").normal,
        Method::TlsCentroid => centroid_normal(points),
        Method::OlsX | Method::OlsXOrigin | Method::OlsZ => {
            // Regress coordinate `k` on the other two (and 1 with an intercept).
            let (k, o, intercept) = match method {
                Method::OlsZ => (2, [0, 1], true),
                Method::OlsX => (0, [1, 2], true),
                _ => (0, [1, 2], false),
            };
            let (mut a, mut b) = (Mat3::zeros(), Vec3::zeros());
            for p in points {
                let row = Vec3::new(p[o[0]], p[o[1]], if intercept { 1.0 } else { 0.0 });
                a += row * row.transpose();
                b += row * p[k];
            }
            if !intercept {
                a[(2, 2)] = 1.0;
            }
            let c = a.lu().solve(&b).expect("regression is well posed");
            let mut n = Vec3::zeros();
            (n[k], n[o[0]], n[o[1]]) = (1.0, -c[0], -c[1]);
            n.normalize()
        }
    };
    if n.x > 0.0 { -n } else { n }
}

/// Yaw offset (heading of `s_x = -n` about `+b_z`) and beta of the corrected plane, deg.
fn yaw_beta(n: &Vec3) -> (f64, f64) {
    let s = -n;
    let yaw = s.y.atan2(s.x);
    let c = danaus_lie::so3::exp_axis(danaus_lie::Axis::Z, -yaw) * s;
    (yaw.to_degrees(), (-c.z).atan2(c.x).to_degrees())
}

struct Row {
    label: String,
    normal: Vec3,
    yaw: f64,
    beta: f64,
    errors: [f64; 3],
}

impl Row {
    fn new(label: String, normal: Vec3) -> Self {
        let (yaw, beta) = yaw_beta(&normal);
        let [x, y, z] = PAPER_NORMAL;
        let paper = Vec3::new(x, -y, z).normalize();
        let errors = [
            normal.dot(&paper).clamp(-1.0, 1.0).acos().to_degrees(),
            (yaw - PAPER_YAW_DEG).abs(),
            (beta - PAPER_BETA_DEG).abs(),
        ];
        Self {
            label,
            normal,
            yaw,
            beta,
            errors,
        }
    }

    fn worst(&self) -> f64 {
        self.errors.iter().copied().fold(0.0, f64::max)
    }

    fn print(&self) {
        let (n, e) = (self.normal, self.errors);
        let numbers =
            [self.yaw, self.beta, e[0], e[1], e[2], self.worst()].map(|v| format!("{v:.2}"));
        let normal = format!("[{:.4}, {:.4}, {:.4}]", n.x, n.y, n.z);
        println!("| {} | {normal} | {} |", self.label, numbers.join(" | "));
    }
}

fn header(first: &str) {
    let columns = first.split('|').count() + 7;
    println!(
        "| {first} | normal | yaw | beta | d normal | d yaw | d beta | worst |\n|{}",
        "---|".repeat(columns)
    );
}

/// A variant of the per-frame geometry; `Paper`: NED with the flight line along `x`, `R`
/// from `T1 - T2`, wing roots at their midpoint (the pipeline's).
#[derive(Clone, Copy, PartialEq)]
enum Variant {
    Paper,
    /// NED without the flight-line yaw.
    NoYaw,
    /// Only `z` negated: a left-handed "NED", a mirror image of the flight.
    ZOnly,
    /// `R` with the flight line's heading (only the pitch from `T1 - T2`).
    FlightHeading,
    /// `R` from `T1`, `T2` smoothed by Savitzky-Golay 11/2.
    SmoothThorax,
    /// Every marker smoothed by Savitzky-Golay (window, order) first.
    Smooth(usize, usize),
    /// Wing roots at this marker.
    Root(&'static str),
}

fn smoothed(track: &mut [Vec3], window: usize, order: usize, dt: f64) {
    let sg = SavitzkyGolay { window, order };
    for a in 0..3 {
        let y: Vec<f64> = track.iter().map(|p| p[a]).collect();
        for (p, v) in track
            .iter_mut()
            .zip(sg.apply(&y, dt, 0).expect("long enough"))
        {
            p[a] = v;
        }
    }
}

fn frames(trial: &Trial, v: Variant) -> Vec<Frame> {
    let n = trial.n_frames();
    let dt = 1.0 / trial.rate;
    let mut pos: Vec<Vec<Vec3>> = trial
        .positions
        .iter()
        .map(|m| m.iter().map(|p| p.expect("a complete trial")).collect())
        .collect();
    if let Variant::Smooth(window, order) = v {
        pos.iter_mut().for_each(|m| smoothed(m, window, order, dt));
    }
    let idx = |name: &str| trial.marker_index(name).expect("marker present");
    let (t1, t2) = (idx("T1"), idx("T2"));
    let centre = |k: usize| (pos[t1][k] + pos[t2][k]) / 2.0;
    let fixed = |diagonal: [f64; 3]| Alignment {
        origin: centre(0),
        rotation: Mat3::from_diagonal(&Vec3::from(diagonal)),
        flight_heading: 0.0,
    };
    let align = match v {
        Variant::NoYaw => fixed([1.0, -1.0, -1.0]),
        Variant::ZOnly => fixed([1.0, 1.0, -1.0]),
        _ => Alignment::from_flight_line(&centre(0), &centre(n - 1), LabVertical::ZUp),
    };
    let mut thorax = [pos[t1].clone(), pos[t2].clone()];
    if v == Variant::SmoothThorax {
        thorax.iter_mut().for_each(|m| smoothed(m, 11, 2, dt));
    }
    (0..n)
        .map(|k| {
            let p: Vec<Vec3> = pos.iter().map(|m| align.apply(&m[k])).collect();
            let (a, b) = (align.apply(&thorax[0][k]), align.apply(&thorax[1][k]));
            let (_, mut r) = thorax_pose(ThoraxFrame::Orthonormal, &a, &b, k as i64).unwrap();
            if v == Variant::FlightHeading {
                let d = a - b;
                r = danaus_lie::so3::exp_axis(danaus_lie::Axis::Y, (-d.z).atan2(d.xy().norm()));
            }
            let x = match v {
                Variant::Root(m) => p[idx(m)],
                _ => (p[t1] + p[t2]) / 2.0,
            };
            let body = p.iter().map(|q| r.transpose() * (q - x)).collect();
            Frame { body, r }
        })
        .collect()
}

/// Indices of strict local minima of the right tip's `b_z` (upper stroke reversals).
fn upper_reversals(frames: &[Frame], right: &Wing) -> Vec<usize> {
    let z: Vec<f64> = frames.iter().map(|f| tip(f, right, false).z).collect();
    (1..z.len() - 1)
        .filter(|&k| z[k] < z[k - 1] && z[k] <= z[k + 1])
        .collect()
}

/// The stroke-plane normal of one construction over the frames `set`.
fn evaluate(
    frames: &[Frame],
    set: &[usize],
    wings: &[Wing; 2],
    (source, method): (Source, Method),
    pooled: bool,
    inertial: bool,
) -> Vec3 {
    let gather = |w: &Wing| -> Vec<Vec3> {
        set.iter()
            .flat_map(|&k| {
                let f = &frames[k];
                points(f, w, source)
                    .into_iter()
                    .map(move |p| if inertial { f.r * p } else { p })
            })
            .collect()
    };
    let (r, l) = (gather(&wings[0]), gather(&wings[1]));
    if pooled {
        fit(&[r, l].concat(), method)
    } else {
        (fit(&r, method) + fit(&l, method)).normalize()
    }
}

/// Rms differences (deg) between the authors' phi, theta, psi curves and ours refitted at
/// the authors' frequencies, for a span marker choice and a plane (yaw, beta in deg).
fn authors_curve_differences(
    frames: &[Frame],
    wings: &[Wing; 2],
    rw3: bool,
    (yaw, beta): (f64, f64),
    t: &[f64],
) -> Result<[f64; 3], Error> {
    let correction = danaus_lie::so3::exp_axis(danaus_lie::Axis::Z, -yaw.to_radians());
    let mut mean = [Vec::new(), Vec::new(), Vec::new()];
    for f in frames {
        let angles = |w: &Wing| {
            let q = correction * wing_q(f, w, rw3, false);
            angles_from_attitude(w.side, beta.to_radians(), &q)
        };
        let (r, l) = (angles(&wings[0])?, angles(&wings[1])?);
        let m = (r.to_vector() + l.to_vector()) / 2.0;
        for (series, v) in mean.iter_mut().zip(m.iter()) {
            series.push(v.to_degrees());
        }
    }
    let mut out = [0.0; 3];
    for (k, (name, values)) in ["phi", "theta", "psi"].into_iter().zip(&mean).enumerate() {
        let a = authors_series(AUTHORS_SERIES[k]);
        let spec = SeriesSpec {
            name,
            values,
            order: a.an.len(),
            multiple: 1.0,
        };
        let ours = fit_fixed_frequency(t, &spec, a.frequency)?.series;
        let ss: f64 = t
            .iter()
            .map(|&x| (ours.eval(x, 0) - a.eval(x, 0)).powi(2))
            .sum();
        out[k] = (ss / t.len() as f64).sqrt();
    }
    Ok(out)
}

fn authors_series(text: &str) -> FourierSeries {
    let parts: Vec<Vec<f64>> = text
        .split('|')
        .map(|p| {
            p.split_whitespace()
                .map(|x| x.parse().expect("a number"))
                .collect()
        })
        .collect();
    FourierSeries {
        frequency: parts[0][0],
        multiple: 1.0,
        a0: parts[0][1],
        an: parts[1].clone(),
        bn: parts[2].clone(),
    }
}

fn main() -> Result<(), Error> {
    let path = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("../../../shared/data/vicon/monarch_trial_196.csv")
        });
    let trial = read_trial(&path)?;
    if trial.gap_count() > 0 {
        return Err("the study needs a trial without gaps".into());
    }
    let idx = |name: &str| {
        trial
            .marker_index(name)
            .ok_or(format!("marker {name} missing"))
    };
    let wing = |side, [a, b, c, h]: [&str; 4]| -> Result<Wing, String> {
        Ok(Wing {
            side,
            markers: [idx(a)?, idx(b)?, idx(c)?],
            hind: idx(h)?,
        })
    };
    let wings = [
        wing(WingSide::Right, ["RW1", "RW2", "RW3", "RHW1"])?,
        wing(WingSide::Left, ["LW1", "LW2", "LW3", "LHW1"])?,
    ];
    let raw = frames(&trial, Variant::Paper);
    let n = raw.len();
    let all: Vec<usize> = (0..n).collect();
    let rev = upper_reversals(&raw, &wings[0]);
    let beats = (n as f64 * AUTHORS_F / trial.rate).floor();
    let whole = ((beats * trial.rate / AUTHORS_F).round() as usize).min(n);
    let mut sets = vec![(format!("all {n}"), all.clone())];
    sets.push((format!("{beats} beats ({whole})"), (0..whole).collect()));
    if let (Some(&a), Some(&b)) = (rev.first(), rev.last()) {
        sets.push((format!("rev {a}-{b}"), (a..=b).collect()));
    }
    // 1. The search: every construction on every frame set.
    let mut rows = Vec::new();
    for (set_label, set) in &sets {
        for (source, source_label) in SOURCES {
            for (method, method_label) in METHODS {
                for pooled in [true, false] {
                    for inertial in [false, true] {
                        let n = evaluate(&raw, set, &wings, (source, method), pooled, inertial);
                        let label = format!(
                            "{source_label} | {method_label} | {} | {} | {set_label}",
                            if pooled { "pooled" } else { "R,L averaged" },
                            if inertial { "F_I" } else { "F_B" }
                        );
                        rows.push(Row::new(label, n));
                    }
                }
            }
        }
    }
    rows.sort_by(|a, b| a.worst().total_cmp(&b.worst()));
    println!(
        "Paper: normal {PAPER_NORMAL:?} (y compared mirrored), yaw {PAPER_YAW_DEG} deg, beta {PAPER_BETA_DEG} deg; errors in deg.\n"
    );
    let hits = rows.iter().filter(|r| r.worst() <= 0.2).count();
    println!(
        "{} combinations, {hits} within 0.2 deg on all three.\n",
        rows.len()
    );
    header("source | method | wings | frame | frames");
    rows.iter().for_each(Row::print);

    // 2. The pipeline's construction on other geometry, and the authors' processing.
    println!("\nThe default construction (unit span, TLS origin, pooled, F_B, all frames):\n");
    header("variant");
    for (label, variant) in [
        ("raw, NED + flight-line yaw", Variant::Paper),
        ("raw, NED, no yaw", Variant::NoYaw),
        ("raw, z negated only (mirror image)", Variant::ZOnly),
        (
            "raw, R with the flight line's heading",
            Variant::FlightHeading,
        ),
        (
            "raw, R from T1, T2 smoothed (SG 11/2)",
            Variant::SmoothThorax,
        ),
        ("all markers SG 7/2", Variant::Smooth(7, 2)),
        ("all markers SG 11/4", Variant::Smooth(11, 4)),
        ("all markers SG 11/2", Variant::Smooth(11, 2)),
        ("raw, wing roots at T1", Variant::Root("T1")),
        ("raw, wing roots at T2", Variant::Root("T2")),
    ] {
        let f = frames(&trial, variant);
        let n = evaluate(&f, &all, &wings, (SPAN, Method::TlsOrigin), true, false);
        Row::new(label.into(), n).print();
    }
    let options = PipelineOptions {
        thorax_frame: ThoraxFrame::Authors,
        ..PipelineOptions::default()
    };
    let authors = process_trial(&trial, &MarkerSet::monarch(), &options)?.stroke_plane;
    Row::new(
        "the authors' processing (ThoraxFrame::Authors)".into(),
        authors.normal,
    )
    .print();
    println!(
        "\n(its first fit's beta, with which the authors extract the wing angles: {:.3} deg)",
        authors.first_fit_beta().to_degrees()
    );

    // 3. The authors' angle curves decide the span marker.
    println!(
        "\nThe authors' Fourier curves (the authors' published series, each at its own f) against ours, rms over the trial (deg):\n"
    );
    println!(
        "| span marker | stroke plane (yaw, beta) | phi | theta | psi |\n|---|---|---|---|---|"
    );
    let t: Vec<f64> = (0..n).map(|k| trial.time(k)).collect();
    for (rw3, source) in [(false, SPAN), (true, W3)] {
        let own = yaw_beta(&evaluate(
            &raw,
            &all,
            &wings,
            (source, Method::TlsOrigin),
            true,
            false,
        ));
        for (label, plane) in [
            ("own fit", own),
            ("paper's", (PAPER_YAW_DEG, PAPER_BETA_DEG)),
        ] {
            let d =
                authors_curve_differences(&raw, &wings, rw3, plane, &t)?.map(|x| format!("{x:.3}"));
            let marker = if rw3 { "W3" } else { "farthest" };
            let (yaw, beta) = plane;
            println!(
                "| {marker} | {label} ({yaw:.2}, {beta:.2}) | {} |",
                d.join(" | ")
            );
        }
    }

    // 4. Resolution: the default construction on single wingbeats.
    println!("\nThe default construction on single wingbeats (upper reversal to the next):\n");
    header("frames");
    let (mut yaws, mut betas) = (Vec::new(), Vec::new());
    for pair in rev.windows(2) {
        let set: Vec<usize> = (pair[0]..pair[1]).collect();
        let n = evaluate(&raw, &set, &wings, (SPAN, Method::TlsOrigin), true, false);
        let row = Row::new(format!("{}-{}", pair[0], pair[1] - 1), n);
        yaws.push(row.yaw);
        betas.push(row.beta);
        row.print();
    }
    let stats = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        let sd = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0)).sqrt();
        (m, sd, sd / (v.len() as f64).sqrt())
    };
    let ((ym, ysd, yse), (bm, bsd, bse)) = (stats(&yaws), stats(&betas));
    println!(
        "\n{} wingbeats: yaw {ym:.2} +- {ysd:.2} deg (sd; standard error of the mean {yse:.2}), beta {bm:.2} +- {bsd:.2} deg (se {bse:.2})",
        yaws.len()
    );
    Ok(())
}
