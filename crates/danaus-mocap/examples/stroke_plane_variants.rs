//! The stroke-plane study: which construction reproduces the paper's printed
//! stroke plane of the recorded Monarch trial (normal `[-0.8948, -0.1222, 0.4294]` in
//! `F_B`, yaw offset -7.77 deg, `beta` = 25.42 deg)?
//!
//! `cargo run -p danaus-mocap --example stroke_plane_variants [-- TRIAL]`
//!
//! Every variant combines what is fitted (span directions or marker positions, which
//! marker is the tip, how the wing plane is fitted), the fitting method (plane through the
//! origin, total least squares through the centroid, ordinary regression), whether both
//! wings are pooled or fitted apart and averaged, the reference frame (`F_B` or the aligned
//! inertial frame) and the frames used. Each is measured against all three printed numbers
//! at once; the normal is compared with its `y` component mirrored (the printed `y` sign
//! contradicts the paper's own text, docs/equations/danaus-mocap.md). The table is sorted
//! by the worst of the three errors. A second table gives the spread of the estimate
//! between single wingbeats, the resolution the data allow.

use std::path::PathBuf;

use danaus_lie::WingSide;
use danaus_lie::wing::angles_from_attitude;
use danaus_mocap::fourier::{FourierSeries, SeriesSpec, fit_fixed_frequency};
use danaus_mocap::geometry::{Alignment, LabVertical, ThoraxFrame, thorax_pose};
use danaus_mocap::savitzky_golay::SavitzkyGolay;
use danaus_mocap::{Mat3, Trial, Vec3, read_trial};
use nalgebra::{Matrix3, SymmetricEigen};

/// The paper's printed normal, yaw offset and beta (reference-facts.md).
const PAPER_NORMAL: [f64; 3] = [-0.8948, -0.1222, 0.4294];
const PAPER_YAW_DEG: f64 = -7.77;
const PAPER_BETA_DEG: f64 = 25.42;
/// The authors' common frequency (reference-facts.md), for whole-wingbeat windows.
const AUTHORS_F: f64 = 10.2247;

/// One frame: marker positions relative to the thorax centre, in `F_B`, and `R`.
struct Frame {
    body: Vec<Vec3>,
    r: Mat3,
}

/// What each wing contributes to the stroke-plane fit, per frame.
#[derive(Clone, Copy, Debug)]
enum Source {
    /// Unit span axis `Q e2` (farthest marker projected on the wing plane through the
    /// root): the pipeline's default. `paper_left`: the left wing gives `Q_L e2` (toward
    /// the right wing, as the paper writes), else the direction of the left tip.
    Span { rw3: bool, paper_left: bool },
    /// As `Span` (farthest marker, `Q_L e2`), with another wing plane.
    SpanPlane { plane: WingPlane },
    /// Unit root-to-tip direction, not projected on the wing plane.
    RawDirection { rw3: bool },
    /// Tip position relative to the thorax centre (not normalised).
    TipPosition { rw3: bool },
    /// Every forewing marker's position (the surface the wing sweeps).
    AllForewing,
    /// Every forewing marker and the hindwing marker.
    AllWithHindwing,
}

impl Source {
    fn label(self) -> String {
        let tip = |rw3: bool| if rw3 { "W3" } else { "far" };
        match self {
            Source::Span { rw3, paper_left } => format!(
                "unit span Q e2 ({}){}",
                tip(rw3),
                if paper_left { ", Q_L e2" } else { ", L tip" }
            ),
            Source::SpanPlane { plane } => format!("unit span, wing plane {}", plane.label()),
            Source::RawDirection { rw3 } => format!("unit root->tip ({})", tip(rw3)),
            Source::TipPosition { rw3 } => format!("tip position ({})", tip(rw3)),
            Source::AllForewing => "all forewing markers".into(),
            Source::AllWithHindwing => "fore+hindwing markers".into(),
        }
    }
}

/// The per-frame wing plane whose normal the span axis is projected along.
#[derive(Clone, Copy, Debug)]
enum WingPlane {
    /// Through the root, least squares over the three forewing markers (the paper).
    Root,
    /// Through the centroid of the root and the three markers.
    RootCentroid,
    /// Through the three forewing markers alone.
    MarkersOnly,
    /// Through the root, forewing markers and the hindwing marker.
    WithHindwing,
}

impl WingPlane {
    fn label(self) -> &'static str {
        match self {
            WingPlane::Root => "through the root",
            WingPlane::RootCentroid => "through centroid of root+markers",
            WingPlane::MarkersOnly => "through the 3 markers",
            WingPlane::WithHindwing => "with the hindwing marker",
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum Method {
    /// Smallest eigenvector of `sum p p^T`: plane through the origin (the default).
    TlsOrigin,
    /// Smallest eigenvector of `sum (p - c)(p - c)^T`.
    TlsCentroid,
    /// Regression `x = a y + b z + c`.
    OlsX,
    /// Regression `x = a y + b z` (through the origin).
    OlsXOrigin,
    /// Regression `z = a x + b y + c`.
    OlsZ,
}

impl Method {
    fn label(self) -> &'static str {
        match self {
            Method::TlsOrigin => "TLS origin",
            Method::TlsCentroid => "TLS centroid",
            Method::OlsX => "OLS x~y,z,1",
            Method::OlsXOrigin => "OLS x~y,z",
            Method::OlsZ => "OLS z~x,y,1",
        }
    }
}

/// Marker indices of one wing.
struct Wing {
    markers: [usize; 3],
    w3: usize,
    hind: usize,
    /// +1 right, -1 left.
    sign: f64,
}

fn smallest_eigenvector(m: &Matrix3<f64>) -> Vec3 {
    let eig = SymmetricEigen::new(*m);
    let k = (0..3)
        .min_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]))
        .unwrap();
    eig.eigenvectors.column(k).into_owned()
}

/// The wing plane's normal through `centre` of the forewing markers (and `root`).
fn wing_normal(frame: &Frame, wing: &Wing, plane: WingPlane) -> Vec3 {
    let mut pts: Vec<Vec3> = wing.markers.iter().map(|&m| frame.body[m]).collect();
    match plane {
        WingPlane::Root | WingPlane::MarkersOnly => {}
        WingPlane::RootCentroid => pts.push(Vec3::zeros()),
        WingPlane::WithHindwing => pts.push(frame.body[wing.hind]),
    }
    let c = match plane {
        WingPlane::RootCentroid | WingPlane::MarkersOnly => {
            pts.iter().sum::<Vec3>() / pts.len() as f64
        }
        _ => Vec3::zeros(),
    };
    let mut s = Matrix3::zeros();
    for p in &pts {
        let d = p - c;
        s += d * d.transpose();
    }
    smallest_eigenvector(&s)
}

fn tip(frame: &Frame, wing: &Wing, rw3: bool) -> Vec3 {
    if rw3 {
        frame.body[wing.w3]
    } else {
        wing.markers
            .iter()
            .map(|&m| frame.body[m])
            .max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()))
            .unwrap()
    }
}

/// The points one wing contributes in one frame, in `F_B`.
fn points(frame: &Frame, wing: &Wing, source: Source) -> Vec<Vec3> {
    let span = |plane: WingPlane, rw3: bool, paper_left: bool| {
        let n = wing_normal(frame, wing, plane);
        let t = tip(frame, wing, rw3);
        let d = (t - n * n.dot(&t)).normalize();
        if paper_left && wing.sign < 0.0 { -d } else { d }
    };
    match source {
        Source::Span { rw3, paper_left } => vec![span(WingPlane::Root, rw3, paper_left)],
        Source::SpanPlane { plane } => vec![span(plane, false, true)],
        Source::RawDirection { rw3 } => vec![tip(frame, wing, rw3).normalize()],
        Source::TipPosition { rw3 } => vec![tip(frame, wing, rw3)],
        Source::AllForewing => wing.markers.iter().map(|&m| frame.body[m]).collect(),
        Source::AllWithHindwing => wing
            .markers
            .iter()
            .chain(std::iter::once(&wing.hind))
            .map(|&m| frame.body[m])
            .collect(),
    }
}

/// Plane normal with `n_x < 0` (the paper's sign).
fn fit(points: &[Vec3], method: Method) -> Vec3 {
    let n = match method {
        Method::TlsOrigin | Method::TlsCentroid => {
            let c = match method {
                Method::TlsCentroid => points.iter().sum::<Vec3>() / points.len() as f64,
                _ => Vec3::zeros(),
            };
            let mut s = Matrix3::zeros();
            for p in points {
                let d = p - c;
                s += d * d.transpose();
            }
            smallest_eigenvector(&s)
        }
        Method::OlsX | Method::OlsXOrigin | Method::OlsZ => {
            // Regress coordinate `k` on the other two (and 1 with an intercept).
            let (k, others, intercept) = match method {
                Method::OlsZ => (2, [0, 1], true),
                Method::OlsX => (0, [1, 2], true),
                _ => (0, [1, 2], false),
            };
            let mut a = Matrix3::zeros();
            let mut b = Vec3::zeros();
            for p in points {
                let row = Vec3::new(
                    p[others[0]],
                    p[others[1]],
                    if intercept { 1.0 } else { 0.0 },
                );
                a += row * row.transpose();
                b += row * p[k];
            }
            if !intercept {
                a[(2, 2)] = 1.0;
            }
            let c = a.lu().solve(&b).expect("regression is well posed");
            let mut n = Vec3::zeros();
            n[k] = 1.0;
            n[others[0]] = -c[0];
            n[others[1]] = -c[1];
            n
        }
    }
    .normalize();
    if n.x > 0.0 { -n } else { n }
}

/// Yaw offset (heading of `s_x = -n` about `+b_z`) and beta of the corrected plane, deg.
fn yaw_beta(n: &Vec3) -> (f64, f64) {
    let s = -n;
    let yaw = s.y.atan2(s.x);
    let c = danaus_lie::so3::exp_axis(2, -yaw) * s;
    (yaw.to_degrees(), (-c.z).atan2(c.x).to_degrees())
}

/// Angle (deg) between `n` and the paper's normal with its `y` component mirrored.
fn normal_error(n: &Vec3) -> f64 {
    let p = Vec3::new(PAPER_NORMAL[0], -PAPER_NORMAL[1], PAPER_NORMAL[2]).normalize();
    n.dot(&p).clamp(-1.0, 1.0).acos().to_degrees()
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
        let errors = [
            normal_error(&normal),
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
        println!(
            "| {} | [{:.4}, {:.4}, {:.4}] | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
            self.label,
            self.normal.x,
            self.normal.y,
            self.normal.z,
            self.yaw,
            self.beta,
            self.errors[0],
            self.errors[1],
            self.errors[2],
            self.worst()
        );
    }
}

fn header(first: &str) {
    let columns = first.split('|').count() + 7;
    println!(
        "| {first} | normal | yaw | beta | d normal | d yaw | d beta | worst |\n|{}",
        "---|".repeat(columns)
    );
}

/// How the lab coordinates are mapped to the frame in which `R` is built.
#[derive(Clone, Copy)]
enum LabMap {
    /// NED (`y`, `z` flipped) and the flight line along `x`: the pipeline's alignment.
    Aligned,
    /// NED without the flight-line yaw.
    NoYaw,
    /// Only `z` negated: a left-handed "NED", a mirror image of the flight.
    ZOnly,
}

/// Where the wing roots (the origin of the body coordinates) are.
#[derive(Clone, Copy, PartialEq)]
enum Root {
    /// The midpoint of `T1`, `T2` (the paper).
    Centre,
    /// At `T1`.
    T1,
    /// At `T2`.
    T2,
}

/// How the thorax attitude `R` is built.
#[derive(Clone, Copy, PartialEq)]
enum Thorax {
    /// `b_x` along `T1 - T2` of the frame, no roll (the paper).
    Raw,
    /// The pitch of `T1 - T2`, the heading of the flight line.
    FlightLineHeading,
    /// `T1`, `T2` smoothed by Savitzky-Golay 11/2 first.
    Smoothed,
}

fn frames(
    trial: &Trial,
    smooth: Option<SavitzkyGolay>,
    lab: LabMap,
    thorax: Thorax,
    root: Root,
) -> Vec<Frame> {
    let n = trial.n_frames();
    let mut pos: Vec<Vec<Vec3>> = trial
        .positions
        .iter()
        .map(|m| m.iter().map(|p| p.expect("a complete trial")).collect())
        .collect();
    if let Some(sg) = smooth {
        for m in pos.iter_mut() {
            for a in 0..3 {
                let y: Vec<f64> = m.iter().map(|p| p[a]).collect();
                let s = sg.apply(&y, 1.0 / trial.rate, 0).unwrap();
                for (p, v) in m.iter_mut().zip(s) {
                    p[a] = v;
                }
            }
        }
    }
    let idx = |name: &str| trial.marker_index(name).expect("marker present");
    let (t1, t2) = (idx("T1"), idx("T2"));
    let centre = |k: usize| (pos[t1][k] + pos[t2][k]) / 2.0;
    let align = match lab {
        LabMap::Aligned => {
            Alignment::from_flight_line(&centre(0), &centre(n - 1), LabVertical::ZUp)
        }
        LabMap::NoYaw => Alignment {
            origin: centre(0),
            rotation: Mat3::from_diagonal(&Vec3::new(1.0, -1.0, -1.0)),
            flight_heading: 0.0,
        },
        LabMap::ZOnly => Alignment {
            origin: centre(0),
            rotation: Mat3::from_diagonal(&Vec3::new(1.0, 1.0, -1.0)),
            flight_heading: 0.0,
        },
    };
    let mut thorax_pos = [pos[t1].clone(), pos[t2].clone()];
    if thorax == Thorax::Smoothed {
        let sg = SavitzkyGolay {
            window: 11,
            order: 2,
        };
        for m in thorax_pos.iter_mut() {
            for a in 0..3 {
                let y: Vec<f64> = m.iter().map(|p| p[a]).collect();
                for (p, v) in m.iter_mut().zip(sg.apply(&y, 1.0 / trial.rate, 0).unwrap()) {
                    p[a] = v;
                }
            }
        }
    }
    (0..n)
        .map(|k| {
            let p: Vec<Vec3> = pos.iter().map(|m| align.apply(&m[k])).collect();
            let (a, b) = (
                align.apply(&thorax_pos[0][k]),
                align.apply(&thorax_pos[1][k]),
            );
            let (_, mut r) = thorax_pose(ThoraxFrame::Orthonormal, &a, &b, k as i64).unwrap();
            let x = match root {
                Root::Centre => (p[t1] + p[t2]) / 2.0,
                Root::T1 => p[t1],
                Root::T2 => p[t2],
            };
            if thorax == Thorax::FlightLineHeading {
                let d = a - b;
                let pitch = (-d.z).atan2(d.xy().norm());
                r = danaus_lie::so3::exp_axis(1, pitch);
            }
            Frame {
                body: p.iter().map(|q| r.transpose() * (q - x)).collect(),
                r,
            }
        })
        .collect()
}

/// Frame index ranges: all, five whole wingbeats at the authors' f, and from the first to
/// the last upper stroke reversal (maximum of the right tip's height above the plane
/// `z = 0` of `F_B`, i.e. minimum of its `b_z` component).
fn frame_sets(frames: &[Frame], right: &Wing, rate: f64) -> Vec<(String, Vec<usize>)> {
    let n = frames.len();
    let beats = (n as f64 * AUTHORS_F / rate).floor();
    let whole = (beats * rate / AUTHORS_F).round() as usize;
    let z: Vec<f64> = frames.iter().map(|f| tip(f, right, false).z).collect();
    let reversals = upper_reversals(&z);
    let mut sets = vec![
        (format!("all {n}"), (0..n).collect()),
        (
            format!("{beats} beats ({whole})"),
            (0..whole.min(n)).collect(),
        ),
    ];
    if let (Some(&a), Some(&b)) = (reversals.first(), reversals.last()) {
        sets.push((format!("rev {a}-{b}"), (a..=b).collect()));
    }
    sets
}

/// Indices of strict local minima of `z` (dorsal stroke reversals: `b_z` points down).
fn upper_reversals(z: &[f64]) -> Vec<usize> {
    (1..z.len() - 1)
        .filter(|&k| z[k] < z[k - 1] && z[k] <= z[k + 1])
        .collect()
}

fn evaluate(
    frames: &[Frame],
    set: &[usize],
    wings: &[Wing; 2],
    source: Source,
    method: Method,
    pooled: bool,
    inertial: bool,
) -> Vec3 {
    let to_frame = |f: &Frame, p: Vec3| if inertial { f.r * p } else { p };
    let gather = |w: &Wing| -> Vec<Vec3> {
        set.iter()
            .flat_map(|&k| {
                let f = &frames[k];
                points(f, w, source)
                    .into_iter()
                    .map(move |p| to_frame(f, p))
            })
            .collect()
    };
    if pooled {
        let mut all = gather(&wings[0]);
        all.extend(gather(&wings[1]));
        fit(&all, method)
    } else {
        (fit(&gather(&wings[0]), method) + fit(&gather(&wings[1]), method)).normalize()
    }
}

/// `Q` of one wing in `F_B` as `geometry::wing_attitude` builds it, but with the span
/// marker chosen: the farthest marker, or the third (`W3`, the paper's text).
fn wing_q(frame: &Frame, wing: &Wing, rw3: bool) -> Mat3 {
    let mut n = wing_normal(frame, wing, WingPlane::Root);
    let m: Vec<Vec3> = wing.markers.iter().map(|&i| frame.body[i]).collect();
    let winding = m[0].cross(&m[1]) + m[1].cross(&m[2]);
    if wing.sign * n.dot(&winding) < 0.0 {
        n = -n;
    }
    let t = tip(frame, wing, rw3);
    let y = wing.sign * (t - n * n.dot(&t)).normalize();
    Mat3::from_columns(&[y.cross(&n), y, n])
}

/// Rms differences (deg) between the authors' phi, theta, psi curves and ours refitted
/// at the authors' frequencies, for a span marker choice and a plane (yaw, beta in deg).
fn authors_curve_differences(
    frames: &[Frame],
    wings: &[Wing; 2],
    rw3: bool,
    yaw_deg: f64,
    beta_deg: f64,
    t: &[f64],
) -> Result<[f64; 3], Box<dyn std::error::Error>> {
    let correction = danaus_lie::so3::exp_axis(2, -yaw_deg.to_radians());
    let beta = beta_deg.to_radians();
    let mut mean = [Vec::new(), Vec::new(), Vec::new()];
    for f in frames {
        let r = angles_from_attitude(
            WingSide::Right,
            beta,
            &(correction * wing_q(f, &wings[0], rw3)),
        )?;
        let l = angles_from_attitude(
            WingSide::Left,
            beta,
            &(correction * wing_q(f, &wings[1], rw3)),
        )?;
        mean[0].push(((r.phi + l.phi) / 2.0).to_degrees());
        mean[1].push(((r.theta + l.theta) / 2.0).to_degrees());
        mean[2].push(((r.psi + l.psi) / 2.0).to_degrees());
    }
    let authors = authors_series();
    let mut out = [0.0; 3];
    for (k, (name, values)) in ["phi", "theta", "psi"].into_iter().zip(&mean).enumerate() {
        let a = &authors[k];
        let spec = SeriesSpec {
            name,
            values,
            order: a.an.len(),
            multiple: 1.0,
        };
        let ours = fit_fixed_frequency(t, &spec, a.frequency)?.series;
        out[k] = (t
            .iter()
            .map(|&x| (ours.eval(x, 0) - a.eval(x, 0)).powi(2))
            .sum::<f64>()
            / t.len() as f64)
            .sqrt();
    }
    Ok(out)
}

/// The authors' phi, theta and psi series (reference-facts.md), each at its own frequency.
fn authors_series() -> [FourierSeries; 3] {
    let s = |frequency: f64, a0: f64, an: &[f64], bn: &[f64]| FourierSeries {
        frequency,
        multiple: 1.0,
        a0,
        an: an.to_vec(),
        bn: bn.to_vec(),
    };
    [
        s(
            10.2247,
            -0.83724,
            &[
                59.7558745992612,
                -0.137466978762473,
                0.137978226025185,
                0.433746159939459,
                -0.074830919096204,
            ],
            &[
                -6.55441083419535,
                6.435543953825,
                -2.05072909120033,
                0.221239708063663,
                0.0575790280561444,
            ],
        ),
        s(
            10.1838,
            -5.9583,
            &[
                24.0863053541935,
                -4.46860932682531,
                8.04218451917262,
                -0.601926108817941,
                -0.642171907559121,
            ],
            &[
                30.5848624271628,
                4.64142325712464,
                -3.83504323967398,
                2.01570854870463,
                -1.70930433046515,
            ],
        ),
        s(20.2767, -1.9753, &[-2.063160749463], &[-2.60158935092774]),
    ]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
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
            .ok_or_else(|| format!("marker {name} missing"))
    };
    let wings = [
        Wing {
            markers: [idx("RW1")?, idx("RW2")?, idx("RW3")?],
            w3: idx("RW3")?,
            hind: idx("RHW1")?,
            sign: 1.0,
        },
        Wing {
            markers: [idx("LW1")?, idx("LW2")?, idx("LW3")?],
            w3: idx("LW3")?,
            hind: idx("LHW1")?,
            sign: -1.0,
        },
    ];
    let raw = frames(&trial, None, LabMap::Aligned, Thorax::Raw, Root::Centre);
    let sets = frame_sets(&raw, &wings[0], trial.rate);
    let sources = [
        Source::Span {
            rw3: false,
            paper_left: true,
        },
        Source::Span {
            rw3: false,
            paper_left: false,
        },
        Source::Span {
            rw3: true,
            paper_left: true,
        },
        Source::SpanPlane {
            plane: WingPlane::RootCentroid,
        },
        Source::SpanPlane {
            plane: WingPlane::MarkersOnly,
        },
        Source::SpanPlane {
            plane: WingPlane::WithHindwing,
        },
        Source::RawDirection { rw3: false },
        Source::RawDirection { rw3: true },
        Source::TipPosition { rw3: false },
        Source::TipPosition { rw3: true },
        Source::AllForewing,
        Source::AllWithHindwing,
    ];
    let methods = [
        Method::TlsOrigin,
        Method::TlsCentroid,
        Method::OlsX,
        Method::OlsXOrigin,
        Method::OlsZ,
    ];
    let mut rows = Vec::new();
    for (set_label, set) in &sets {
        for &source in &sources {
            for &method in &methods {
                for pooled in [true, false] {
                    for inertial in [false, true] {
                        let n = evaluate(&raw, set, &wings, source, method, pooled, inertial);
                        rows.push(Row::new(
                            format!(
                                "{} | {} | {} | {} | {set_label}",
                                source.label(),
                                method.label(),
                                if pooled { "pooled" } else { "R,L averaged" },
                                if inertial { "F_I" } else { "F_B" }
                            ),
                            n,
                        ));
                    }
                }
            }
        }
    }
    rows.sort_by(|a, b| a.worst().total_cmp(&b.worst()));
    println!(
        "Paper: normal {PAPER_NORMAL:?} (y compared mirrored), yaw {PAPER_YAW_DEG} deg, beta {PAPER_BETA_DEG} deg; errors in deg.\n"
    );
    println!(
        "{} combinations, {} within 0.2 deg on all three.\n",
        rows.len(),
        rows.iter().filter(|r| r.worst() <= 0.2).count()
    );
    header("source | method | wings | frame | frames");
    for r in &rows {
        r.print();
    }

    // The same plane on smoothed markers and in other lab maps.
    println!(
        "\nDefault construction (unit span, TLS origin, pooled, F_B, all frames) on smoothed markers, other lab maps, thorax frames and roots:\n"
    );
    header("variant");
    let sg = |window, order| Some(SavitzkyGolay { window, order });
    for (label, sg, lab, thorax, root) in [
        (
            "raw, NED + flight-line yaw",
            None,
            LabMap::Aligned,
            Thorax::Raw,
            Root::Centre,
        ),
        (
            "raw, NED, no yaw",
            None,
            LabMap::NoYaw,
            Thorax::Raw,
            Root::Centre,
        ),
        (
            "raw, z negated only (mirror image)",
            None,
            LabMap::ZOnly,
            Thorax::Raw,
            Root::Centre,
        ),
        (
            "raw, R with the flight line's heading",
            None,
            LabMap::Aligned,
            Thorax::FlightLineHeading,
            Root::Centre,
        ),
        (
            "raw, R from T1, T2 smoothed (SG 11/2)",
            None,
            LabMap::Aligned,
            Thorax::Smoothed,
            Root::Centre,
        ),
        (
            "all markers SG 7/2",
            sg(7, 2),
            LabMap::Aligned,
            Thorax::Raw,
            Root::Centre,
        ),
        (
            "all markers SG 11/4",
            sg(11, 4),
            LabMap::Aligned,
            Thorax::Raw,
            Root::Centre,
        ),
        (
            "all markers SG 11/2",
            sg(11, 2),
            LabMap::Aligned,
            Thorax::Raw,
            Root::Centre,
        ),
        (
            "raw, wing roots at T1",
            None,
            LabMap::Aligned,
            Thorax::Raw,
            Root::T1,
        ),
        (
            "raw, wing roots at T2",
            None,
            LabMap::Aligned,
            Thorax::Raw,
            Root::T2,
        ),
    ] {
        let f = frames(&trial, sg, lab, thorax, root);
        let all: Vec<usize> = (0..f.len()).collect();
        let n = evaluate(
            &f,
            &all,
            &wings,
            Source::Span {
                rw3: false,
                paper_left: true,
            },
            Method::TlsOrigin,
            true,
            false,
        );
        Row::new(label.into(), n).print();
    }

    // Look-elsewhere: the same constructions on every window of at least three wingbeats.
    let min_len = (3.0 * trial.rate / AUTHORS_F).ceil() as usize;
    println!(
        "\nEvery contiguous window of at least {min_len} frames (three wingbeats), pooled, F_B:\n"
    );
    println!(
        "| construction | windows | within 0.2 deg on all three | yaw range | beta range | best window (worst error) |\n|---|---|---|---|---|---|"
    );
    let best_tip_w3 = rows.iter().find(|r| {
        r.label
            .starts_with("tip position (W3) | TLS origin | pooled | F_B")
    });
    for (source, method) in [
        (
            Source::Span {
                rw3: false,
                paper_left: true,
            },
            Method::TlsOrigin,
        ),
        (
            Source::Span {
                rw3: true,
                paper_left: true,
            },
            Method::TlsOrigin,
        ),
        (Source::TipPosition { rw3: true }, Method::TlsOrigin),
        (Source::TipPosition { rw3: true }, Method::TlsCentroid),
    ] {
        let n = raw.len();
        let mut hits = 0;
        let mut total = 0;
        let (mut ylo, mut yhi, mut blo, mut bhi) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        let mut best = (f64::MAX, 0, 0);
        for a in 0..n {
            for b in a + min_len..=n {
                let set: Vec<usize> = (a..b).collect();
                let row = Row::new(
                    String::new(),
                    evaluate(&raw, &set, &wings, source, method, true, false),
                );
                total += 1;
                if row.worst() <= 0.2 {
                    hits += 1;
                }
                ylo = ylo.min(row.yaw);
                yhi = yhi.max(row.yaw);
                blo = blo.min(row.beta);
                bhi = bhi.max(row.beta);
                if row.worst() < best.0 {
                    best = (row.worst(), a, b - 1);
                }
            }
        }
        println!(
            "| {} {} | {total} | {hits} ({:.1} %) | {ylo:.2} .. {yhi:.2} | {blo:.2} .. {bhi:.2} | {}-{} ({:.2}) |",
            source.label(),
            method.label(),
            100.0 * hits as f64 / total as f64,
            best.1,
            best.2,
            best.0
        );
    }
    if let Some(r) = best_tip_w3 {
        println!(
            "\nThe best row's window moved by up to 3 frames at each end ({}):\n",
            r.label
        );
        let z: Vec<f64> = raw.iter().map(|f| tip(f, &wings[0], false).z).collect();
        let rev = upper_reversals(&z);
        let (a0, b0) = (rev[0] as i64, *rev.last().unwrap() as i64);
        print!("| start \\ end |");
        for db in -3..=3 {
            print!(" {} |", b0 + db);
        }
        println!("\n|---|{}", "---|".repeat(7));
        for da in -3..=3i64 {
            print!("| {} |", a0 + da);
            for db in -3..=3i64 {
                let (a, b) = (
                    (a0 + da).max(0) as usize,
                    ((b0 + db) as usize).min(raw.len() - 1),
                );
                let set: Vec<usize> = (a..=b).collect();
                let row = Row::new(
                    String::new(),
                    evaluate(
                        &raw,
                        &set,
                        &wings,
                        Source::TipPosition { rw3: true },
                        Method::TlsOrigin,
                        true,
                        false,
                    ),
                );
                print!(" {:.2} |", row.worst());
            }
            println!();
        }
    }

    // The authors' angle fits depend on the span marker and on the plane: which
    // construction reproduces them?
    println!(
        "\nThe authors' Fourier curves (reference-facts.md, each at its own f) against ours, rms over the trial (deg):\n"
    );
    println!(
        "| span marker | stroke plane (yaw, beta) | phi | theta | psi |\n|---|---|---|---|---|"
    );
    let t: Vec<f64> = (0..raw.len()).map(|k| trial.time(k)).collect();
    let all: Vec<usize> = (0..raw.len()).collect();
    for rw3 in [false, true] {
        let own = evaluate(
            &raw,
            &all,
            &wings,
            Source::Span {
                rw3,
                paper_left: true,
            },
            Method::TlsOrigin,
            true,
            false,
        );
        let (own_yaw, own_beta) = yaw_beta(&own);
        for (label, yaw, beta) in [
            ("own fit", own_yaw, own_beta),
            ("paper's", PAPER_YAW_DEG, PAPER_BETA_DEG),
        ] {
            let d = authors_curve_differences(&raw, &wings, rw3, yaw, beta, &t)?;
            println!(
                "| {} | {label} ({yaw:.2}, {beta:.2}) | {:.3} | {:.3} | {:.3} |",
                if rw3 { "W3" } else { "farthest" },
                d[0],
                d[1],
                d[2]
            );
        }
    }

    // Which plane do the authors' curves point to? Grid over (yaw, beta), farthest marker.
    println!(
        "\nThe plane (yaw, beta) on a 0.1 deg grid whose angles best reproduce each of the authors' curves (farthest marker):\n"
    );
    println!(
        "| curve | best yaw | best beta | rms there | rms at ours | rms at paper's |\n|---|---|---|---|---|---|"
    );
    let mut grid = Vec::new();
    for i in 0..=50 {
        for j in 0..=40 {
            let (yaw, beta) = (-10.0 + 0.1 * i as f64, 24.0 + 0.1 * j as f64);
            grid.push((
                yaw,
                beta,
                authors_curve_differences(&raw, &wings, false, yaw, beta, &t)?,
            ));
        }
    }
    let own = yaw_beta(&evaluate(
        &raw,
        &all,
        &wings,
        Source::Span {
            rw3: false,
            paper_left: true,
        },
        Method::TlsOrigin,
        true,
        false,
    ));
    let at_own = authors_curve_differences(&raw, &wings, false, own.0, own.1, &t)?;
    let at_paper =
        authors_curve_differences(&raw, &wings, false, PAPER_YAW_DEG, PAPER_BETA_DEG, &t)?;
    let combined = |d: &[f64; 3]| (d.iter().map(|x| x * x).sum::<f64>() / 3.0).sqrt();
    for (k, name) in ["phi", "theta", "psi", "all three"].into_iter().enumerate() {
        let score = |d: &[f64; 3]| if k < 3 { d[k] } else { combined(d) };
        let best = grid
            .iter()
            .min_by(|a, b| score(&a.2).total_cmp(&score(&b.2)))
            .unwrap();
        println!(
            "| {name} | {:.1} | {:.1} | {:.3} | {:.3} | {:.3} |",
            best.0,
            best.1,
            score(&best.2),
            score(&at_own),
            score(&at_paper)
        );
    }

    println!("\nAlong yaw: the beta that best reproduces each curve, and the rms there:\n");
    println!("| yaw | phi: beta, rms | theta: beta, rms | psi: beta, rms |\n|---|---|---|---|");
    for i in (0..=50).step_by(5) {
        let yaw = -10.0 + 0.1 * i as f64;
        let row: Vec<&(f64, f64, [f64; 3])> =
            grid.iter().filter(|g| (g.0 - yaw).abs() < 1e-9).collect();
        print!("| {yaw:.1} |");
        for k in 0..3 {
            let b = row.iter().min_by(|a, b| a.2[k].total_cmp(&b.2[k])).unwrap();
            print!(" {:.1}, {:.3} |", b.1, b.2[k]);
        }
        println!();
    }

    // Resolution: the default construction on single wingbeats (reversal to reversal).
    println!("\nDefault construction on single wingbeats (upper reversal to the next):\n");
    header("frames");
    let z: Vec<f64> = raw.iter().map(|f| tip(f, &wings[0], false).z).collect();
    let rev = upper_reversals(&z);
    let mut yaws = Vec::new();
    let mut betas = Vec::new();
    for pair in rev.windows(2) {
        let set: Vec<usize> = (pair[0]..pair[1]).collect();
        let n = evaluate(
            &raw,
            &set,
            &wings,
            Source::Span {
                rw3: false,
                paper_left: true,
            },
            Method::TlsOrigin,
            true,
            false,
        );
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
    let (ym, ysd, yse) = stats(&yaws);
    let (bm, bsd, bse) = stats(&betas);
    println!(
        "\n{} wingbeats: yaw {ym:.2} +- {ysd:.2} deg (sd; standard error of the mean {yse:.2}), beta {bm:.2} +- {bsd:.2} deg (se {bse:.2})",
        yaws.len()
    );
    Ok(())
}
