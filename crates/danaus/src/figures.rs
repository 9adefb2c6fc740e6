//! Figures with plotters, each as PNG and SVG: the wing kinematics (paper Fig. 11), the
//! thorax position, velocity, force and angles with the downstrokes shaded (Fig. 12,
//! simulated against measured when a trial is given), and the abdomen study (Fig. 13).
//!
//! Text uses the system's sans-serif font (plotters' `ttf` feature, fontconfig). When no
//! font can be loaded the drawing fails; the callers turn that into a warning, never into a
//! failed run.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::output::atomic::{commit_temporary, write_bytes_atomic};
use crate::simulate::Trajectory;
use danaus_mocap::pipeline::ProcessedTrial;

/// One curve of a panel.
#[derive(Debug, Clone)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// Abscissae (usually time, s).
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Colour index into [`PALETTE`].
    pub color: usize,
    /// Draw as markers (measured data) instead of a line.
    pub markers: bool,
}

impl Curve {
    /// A line curve.
    pub fn line(label: &str, x: Vec<f64>, y: Vec<f64>, color: usize) -> Self {
        Self {
            label: label.to_string(),
            x,
            y,
            color,
            markers: false,
        }
    }

    /// A marker curve (measured data).
    pub fn markers(label: &str, x: Vec<f64>, y: Vec<f64>, color: usize) -> Self {
        Self {
            markers: true,
            ..Self::line(label, x, y, color)
        }
    }
}

/// One subplot.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// Abscissa label with unit.
    pub x_label: String,
    /// Ordinate label with unit.
    pub y_label: String,
    /// The curves.
    pub curves: Vec<Curve>,
    /// Shaded abscissa intervals (the downstrokes).
    pub shaded: Vec<(f64, f64)>,
}

/// A figure: panels on a grid.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title across the top.
    pub title: String,
    /// Grid (rows, columns).
    pub grid: (usize, usize),
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Size in pixels of the PNG (the SVG uses the same units).
    pub size: (u32, u32),
}

/// Blue (simulation), red (measured), green, purple, orange, grey.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 90, 200),
    RGBColor(210, 40, 40),
    RGBColor(30, 150, 60),
    RGBColor(140, 60, 170),
    RGBColor(230, 130, 20),
    RGBColor(90, 90, 90),
];

fn range(curves: &[Curve], pick: impl Fn(&Curve) -> &Vec<f64>) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for c in curves {
        for &v in pick(c).iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        let pad = 0.5 * (1e-3 + lo.abs() * 0.1);
        return (lo - pad, hi + pad);
    }
    (lo, hi)
}

fn draw_err<E: std::fmt::Debug>(path: &Path) -> impl Fn(E) -> Error + '_ {
    move |e| Error::Figure {
        path: path.to_path_buf(),
        message: format!("{e:?}").replace('\n', " "),
    }
}

fn render<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    path: &Path,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = draw_err(path);
    root.fill(&WHITE).map_err(&err)?;
    let root = root
        .titled(&fig.title, ("sans-serif", 22).into_font())
        .map_err(&err)?;
    let areas = root.split_evenly(fig.grid);
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        let (x0, x1) = range(&panel.curves, |c| &c.x);
        let (y0, y1) = range(&panel.curves, |c| &c.y);
        let pad = 0.06 * (y1 - y0);
        let (y0, y1) = (y0 - pad, y1 + pad);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 16).into_font())
            .margin(8)
            .x_label_area_size(38)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(&err)?;
        chart
            .configure_mesh()
            .x_desc(panel.x_label.as_str())
            .y_desc(panel.y_label.as_str())
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(&err)?;
        chart
            .draw_series(panel.shaded.iter().map(|&(a, b)| {
                Rectangle::new(
                    [(a.max(x0), y0), (b.min(x1), y1)],
                    RGBAColor(120, 120, 120, 0.18).filled(),
                )
            }))
            .map_err(&err)?;
        let mut any_label = false;
        for c in &panel.curves {
            let color = PALETTE[c.color % PALETTE.len()];
            let pts: Vec<(f64, f64)> =
                c.x.iter()
                    .zip(&c.y)
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .map(|(&x, &y)| (x, y))
                    .collect();
            if c.markers {
                let s = chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 2, color.filled())))
                    .map_err(&err)?;
                if !c.label.is_empty() {
                    s.label(c.label.as_str())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
                }
            } else {
                let s = chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                    .map_err(&err)?;
                if !c.label.is_empty() {
                    s.label(c.label.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                }
            }
            any_label |= !c.label.is_empty();
        }
        if any_label {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.4))
                .label_font(("sans-serif", 12))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(&err)?;
        }
    }
    root.present().map_err(&err)?;
    Ok(())
}

/// Writes `fig` as `<stem>.png` and `<stem>.svg` in `dir`, each atomically. Returns the
/// two paths.
pub fn write_figure(dir: &Path, stem: &str, fig: &Figure) -> Result<Vec<PathBuf>> {
    let png = dir.join(format!("{stem}.png"));
    let tmp = dir.join(format!(".{stem}.partial.png"));
    let drawn = {
        let root = BitMapBackend::new(&tmp, fig.size).into_drawing_area();
        render(&root, fig, &png)
    };
    if let Err(e) = drawn {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    commit_temporary(&tmp, &png)?;
    let svg = dir.join(format!("{stem}.svg"));
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, fig.size).into_drawing_area();
        render(&root, fig, &svg)?;
    }
    write_bytes_atomic(&svg, text.as_bytes())?;
    Ok(vec![png, svg])
}

/// The intervals of `t` where `flag` holds (for shading the downstrokes).
pub fn intervals(t: &[f64], flag: &[bool]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for (k, (&tk, &f)) in t.iter().zip(flag).enumerate() {
        match (f, start) {
            (true, None) => start = Some(tk),
            (false, Some(s)) => {
                out.push((s, t[k - 1].max(s)));
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(s), Some(&last)) = (start, t.last()) {
        out.push((s, last));
    }
    out
}

/// A panel helper.
pub fn panel(
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: Vec<Curve>,
    shaded: &[(f64, f64)],
) -> Panel {
    Panel {
        title: title.to_string(),
        x_label: x_label.to_string(),
        y_label: y_label.to_string(),
        curves,
        shaded: shaded.to_vec(),
    }
}

fn col(tr: &Trajectory, f: impl Fn(&crate::simulate::Sample) -> f64) -> Vec<f64> {
    tr.samples.iter().map(f).collect()
}

fn times(tr: &Trajectory) -> Vec<f64> {
    col(tr, |s| s.t)
}

/// The downstroke intervals of a trajectory.
pub fn downstrokes(tr: &Trajectory) -> Vec<(f64, f64)> {
    let flags: Vec<bool> = tr.samples.iter().map(|s| s.is_downstroke()).collect();
    intervals(&times(tr), &flags)
}

/// The downstroke intervals of a measured trial (the mean flapping angle increasing).
pub fn measured_downstrokes(m: &ProcessedTrial) -> Vec<(f64, f64)> {
    let t = m.times();
    let phi = m.series(|f| f.mean.phi);
    let flags: Vec<bool> = (0..phi.len())
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(phi.len() - 1));
            phi[b] > phi[a]
        })
        .collect();
    intervals(&t, &flags)
}

/// The thorax pitch and relative abdomen pitch panels shared by the Fig. 11 and Fig. 12
/// figures: the model's angles, with the measured ones as markers when a trial is given.
fn pitch_panels(
    tr: &Trajectory,
    measured: Option<&ProcessedTrial>,
    t: &[f64],
    shade: &[(f64, f64)],
) -> [Panel; 2] {
    let deg = f64::to_degrees;
    let mut thorax = vec![Curve::line(
        "model",
        t.to_vec(),
        col(tr, |s| deg(s.euler_angles()[1])),
        0,
    )];
    let mut abdomen = vec![Curve::line(
        "model",
        t.to_vec(),
        col(tr, |s| deg(s.abdomen_pitch)),
        0,
    )];
    if let Some(m) = measured {
        thorax.push(Curve::markers(
            "measured",
            m.times(),
            m.series(|f| deg(f.theta_b)),
            1,
        ));
        abdomen.push(Curve::markers(
            "measured",
            m.times(),
            m.series(|f| deg(f.theta_a)),
            1,
        ));
    }
    [
        panel(
            "thorax pitch theta_B",
            "t (s)",
            "angle (deg)",
            thorax,
            shade,
        ),
        panel(
            "abdomen pitch theta_A (relative)",
            "t (s)",
            "angle (deg)",
            abdomen,
            shade,
        ),
    ]
}

/// Paper Fig. 11: the wing angles `phi, theta, psi` of both wings, the thorax pitch and the
/// abdomen pitch against time (deg), with the measured angles as markers when given.
pub fn wing_kinematics_figure(tr: &Trajectory, measured: Option<&ProcessedTrial>) -> Figure {
    let t = times(tr);
    let shade = downstrokes(tr);
    let deg = f64::to_degrees;
    let mut panels = Vec::new();
    type Get = fn(&crate::simulate::Sample) -> f64;
    type GetM = fn(&danaus_mocap::pipeline::FrameRecord) -> f64;
    let rows: [(&str, Get, Get, GetM, GetM); 3] = [
        (
            "flapping angle phi",
            |s| s.right_wing.phi,
            |s| s.left_wing.phi,
            |f| f.right.phi,
            |f| f.left.phi,
        ),
        (
            "pitch angle theta",
            |s| s.right_wing.theta,
            |s| s.left_wing.theta,
            |f| f.right.theta,
            |f| f.left.theta,
        ),
        (
            "deviation angle psi",
            |s| s.right_wing.psi,
            |s| s.left_wing.psi,
            |f| f.right.psi,
            |f| f.left.psi,
        ),
    ];
    for (name, right, left, mr, ml) in rows {
        let mut curves = vec![
            Curve::line("right (model)", col(tr, |s| deg(right(s))), vec![], 0),
            Curve::line("left (model)", col(tr, |s| deg(left(s))), vec![], 2),
        ];
        for c in &mut curves {
            std::mem::swap(&mut c.x, &mut c.y);
            c.x = t.clone();
        }
        if let Some(m) = measured {
            curves.push(Curve::markers(
                "right (measured)",
                m.times(),
                m.series(|f| deg(mr(f))),
                1,
            ));
            curves.push(Curve::markers(
                "left (measured)",
                m.times(),
                m.series(|f| deg(ml(f))),
                4,
            ));
        }
        panels.push(panel(name, "t (s)", "angle (deg)", curves, &shade));
    }
    panels.extend(pitch_panels(tr, measured, &t, &shade));
    Figure {
        title: format!("Wing kinematics: {} (cf. paper Fig. 11)", tr.name),
        grid: (3, 2),
        panels: reorder_columns(panels),
        size: (1400, 1100),
    }
}

/// Puts five panels `[phi, theta, psi, thorax, abdomen]` into a 3x2 grid row by row:
/// `[phi, thorax; theta, abdomen; psi, -]`.
fn reorder_columns(mut p: Vec<Panel>) -> Vec<Panel> {
    if p.len() != 5 {
        return p;
    }
    let abdomen = p.pop().unwrap_or_default();
    let thorax = p.pop().unwrap_or_default();
    let psi = p.pop().unwrap_or_default();
    let theta = p.pop().unwrap_or_default();
    let phi = p.pop().unwrap_or_default();
    vec![phi, thorax, theta, abdomen, psi]
}

/// Paper Fig. 12: thorax position, velocity, resultant force (`m x_ddot - m g e3`) and
/// the thorax/abdomen pitch, simulated (blue) against measured (red) when given; the
/// downstrokes shaded.
pub fn thorax_figure(tr: &Trajectory, measured: Option<&ProcessedTrial>) -> Figure {
    let t = times(tr);
    let shade = downstrokes(tr);
    let sim = |k: usize, f: fn(&crate::simulate::Sample) -> nalgebra::Vector3<f64>| {
        Curve::line("model", t.clone(), col(tr, |s| f(s)[k]), 0)
    };
    let mut panels = Vec::new();
    let names = ["x", "y", "z"];
    let x0 = measured.and_then(|m| m.frames.first().map(|f| f.x));
    for (quantity, unit, get, getm) in [
        (
            "position",
            "m",
            (|s| s.position) as fn(&crate::simulate::Sample) -> _,
            0usize,
        ),
        ("velocity", "m/s", |s| s.velocity, 1),
        (
            "force m a - m g e3",
            "N",
            |s| s.aero_force + s.coupling_force,
            2,
        ),
    ] {
        for k in [0usize, 2] {
            let mut curves = vec![sim(k, get)];
            if let Some(m) = measured {
                let y = match getm {
                    0 => m.series(|f| f.x[k] - x0.map(|p| p[k]).unwrap_or(0.0)),
                    1 => m.series(|f| f.velocity[k]),
                    _ => m.series(|f| f.force.map(|v| v[k]).unwrap_or(f64::NAN)),
                };
                curves.push(Curve::markers("measured", m.times(), y, 1));
            }
            panels.push(panel(
                &format!("{quantity} {}", names[k]),
                "t (s)",
                &format!("{} ({unit})", names[k]),
                curves,
                &shade,
            ));
        }
    }
    panels.extend(pitch_panels(tr, measured, &t, &shade));
    Figure {
        title: format!(
            "Thorax motion: {} {} (cf. paper Fig. 12; z is NED, down; shaded: downstroke)",
            tr.name,
            tr.model.equation()
        ),
        grid: (4, 2),
        panels,
        size: (1400, 1500),
    }
}

/// The velocity averaged over the preceding wingbeat, `(x(t) - x(t - T)) / T` for
/// `t >= t0 + T` (component `k`): the within-stroke oscillation removed, so the approach to
/// the periodic orbit and the differences between runs show.
pub fn wingbeat_mean_velocity(tr: &Trajectory, k: usize) -> (Vec<f64>, Vec<f64>) {
    wingbeat_mean(&times(tr), &col(tr, |s| s.position[k]), 1.0 / tr.frequency)
}

/// [`wingbeat_mean_velocity`] of a sampled coordinate `p(t)` with period `period`:
/// `(p(t) - p(t - T)) / T`, `p(t - T)` interpolated linearly.
pub fn wingbeat_mean(t: &[f64], p: &[f64], period: f64) -> (Vec<f64>, Vec<f64>) {
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    let Some(&t_first) = t.first() else {
        return (xs, ys);
    };
    let mut j = 0;
    for i in 0..t.len() {
        let back = t[i] - period;
        if back < t_first - 1e-12 {
            continue;
        }
        while j + 1 < t.len() && t[j + 1] <= back {
            j += 1;
        }
        let w = if j + 1 < t.len() && t[j + 1] > t[j] {
            (back - t[j]) / (t[j + 1] - t[j])
        } else {
            0.0
        };
        let p_back = p[j] * (1.0 - w) + p[(j + 1).min(t.len() - 1)] * w;
        xs.push(t[i]);
        ys.push((p[i] - p_back) / period);
    }
    (xs, ys)
}

/// One run of an abdomen comparison, as sampled series: what [`abdomen_series_figure`]
/// draws (from a facade [`Trajectory`] or from a danaus-analysis abdomen-study case).
#[derive(Debug, Clone)]
pub struct AbdomenSeries {
    /// Legend text.
    pub label: String,
    /// Wingbeat frequency `f` (Hz).
    pub frequency: f64,
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Thorax position `x(t)` in F_I (m, NED).
    pub position: Vec<[f64; 3]>,
    /// Thorax velocity `x_dot(t)` in F_I (m/s, NED).
    pub velocity: Vec<[f64; 3]>,
    /// Abdomen pitch relative to the thorax (deg).
    pub abdomen_pitch_deg: Vec<f64>,
}

impl AbdomenSeries {
    /// The series of a simulated trajectory.
    pub fn from_trajectory(label: &str, tr: &Trajectory) -> Self {
        Self {
            label: label.to_string(),
            frequency: tr.frequency,
            t: times(tr),
            position: tr
                .samples
                .iter()
                .map(|s| [s.position.x, s.position.y, s.position.z])
                .collect(),
            velocity: tr
                .samples
                .iter()
                .map(|s| [s.velocity.x, s.velocity.y, s.velocity.z])
                .collect(),
            abdomen_pitch_deg: col(tr, |s| s.abdomen_pitch.to_degrees()),
        }
    }

    /// The series of one case of the abdomen study (labelled by its abdomen mode); the
    /// frequency is recovered from the study's samples per wingbeat.
    pub fn from_study_case(
        case: &danaus_analysis::abdomen::AbdomenCase,
        report: &danaus_analysis::abdomen::AbdomenStudyReport,
    ) -> Self {
        let t: Vec<f64> = case.samples.iter().map(|s| s.t).collect();
        let span = match (t.first(), t.last()) {
            (Some(a), Some(b)) if b > a => b - a,
            _ => 1.0,
        };
        Self {
            label: danaus_analysis::abdomen::mode_name(case.mode).to_string(),
            frequency: report.wingbeats.max(1) as f64 / span,
            t,
            position: case.samples.iter().map(|s| s.position).collect(),
            velocity: case.samples.iter().map(|s| s.velocity).collect(),
            abdomen_pitch_deg: case.samples.iter().map(|s| s.abdomen_pitch_deg).collect(),
        }
    }
}

/// Paper Fig. 13: runs with different abdomen motions (label, trajectory): position and
/// wingbeat-mean velocity in x and z over the whole run, and the abdomen pitch over the first five
/// wingbeats.
pub fn abdomen_figure(runs: &[(&str, &Trajectory)]) -> Figure {
    let series: Vec<AbdomenSeries> = runs
        .iter()
        .map(|(label, tr)| AbdomenSeries::from_trajectory(label, tr))
        .collect();
    abdomen_series_figure(&series)
}

/// [`abdomen_figure`] of sampled series (up to five runs are told apart by colour).
pub fn abdomen_series_figure(runs: &[AbdomenSeries]) -> Figure {
    let colors = [0usize, 2, 3, 4, 5];
    let mut panels = Vec::new();
    let names = ["x", "y", "z"];
    for (quantity, unit, vel) in [
        ("position", "m", false),
        ("wingbeat-mean velocity", "m/s", true),
    ] {
        for k in [0usize, 2] {
            let curves = runs
                .iter()
                .zip(colors)
                .map(|(r, c)| {
                    let p: Vec<f64> = r.position.iter().map(|x| x[k]).collect();
                    if vel {
                        let (x, y) = wingbeat_mean(&r.t, &p, 1.0 / r.frequency);
                        Curve::line(&r.label, x, y, c)
                    } else {
                        Curve::line(&r.label, r.t.clone(), p, c)
                    }
                })
                .collect();
            panels.push(panel(
                &format!("{quantity} {}", names[k]),
                "t (s)",
                &format!("{} ({unit})", names[k]),
                curves,
                &[],
            ));
        }
    }
    let five = runs.first().map(|r| 5.0 / r.frequency).unwrap_or(0.5);
    let t0 = runs
        .first()
        .and_then(|r| r.t.first().copied())
        .unwrap_or(0.0);
    let first5 = |r: &AbdomenSeries, y: &dyn Fn(usize) -> f64| {
        let idx: Vec<usize> = (0..r.t.len())
            .filter(|&i| r.t[i] <= t0 + five + 1e-12)
            .collect();
        (
            idx.iter().map(|&i| r.t[i]).collect::<Vec<_>>(),
            idx.iter().map(|&i| y(i)).collect::<Vec<_>>(),
        )
    };
    let ab = runs
        .iter()
        .zip(colors)
        .map(|(r, c)| {
            let (x, y) = first5(r, &|i| r.abdomen_pitch_deg[i]);
            Curve::line(&r.label, x, y, c)
        })
        .collect();
    panels.push(panel(
        "abdomen pitch theta_A, first 5 wingbeats",
        "t (s)",
        "angle (deg)",
        ab,
        &[],
    ));
    let vz = runs
        .iter()
        .zip(colors)
        .map(|(r, c)| {
            let (x, y) = first5(r, &|i| r.velocity[i][2]);
            Curve::line(&r.label, x, y, c)
        })
        .collect();
    panels.push(panel(
        "velocity z, first 5 wingbeats",
        "t (s)",
        "z (m/s)",
        vz,
        &[],
    ));
    Figure {
        title: "Abdomen study (cf. paper Fig. 13): measured / fixed / opposite undulation"
            .to_string(),
        grid: (3, 2),
        panels,
        size: (1400, 1150),
    }
}

/// The Floquet multipliers in the complex plane with the unit circle (markers: the
/// multipliers that decide stability; grey: symmetry multipliers left out of the verdict).
pub fn multipliers_figure(report: &danaus_analysis::FloquetReport) -> Figure {
    let n = 256;
    let (cx, cy): (Vec<f64>, Vec<f64>) = (0..=n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            (a.cos(), a.sin())
        })
        .unzip();
    let is_symmetry = |m: &danaus_analysis::floquet::Complex| {
        report
            .symmetry_multipliers
            .iter()
            .any(|s| (s.re - m.re).abs() < 1e-12 && (s.im - m.im).abs() < 1e-12)
    };
    let (deciding, symmetry): (Vec<&danaus_analysis::floquet::Complex>, Vec<_>) =
        report.multipliers.iter().partition(|m| !is_symmetry(m));
    let mut curves = vec![Curve::line("unit circle", cx.clone(), cy.clone(), 5)];
    // Outside the unit circle, the circle through the largest multiplier too: it shows how
    // far out it lies, and its square bounds keep the figure's aspect ratio one (the unit
    // circle stays a circle).
    let r = report.max_modulus;
    if r.is_finite() && r > 1.0 + 1e-9 {
        curves.push(Curve::line(
            &format!("|mu| = {r:.4}"),
            cx.iter().map(|x| x * r).collect(),
            cy.iter().map(|y| y * r).collect(),
            6,
        ));
    }
    curves.extend([Curve::markers(
        &format!("multipliers (max |mu| = {:.4})", report.max_modulus),
        deciding.iter().map(|m| m.re).collect(),
        deciding.iter().map(|m| m.im).collect(),
        1,
    )]);
    if !symmetry.is_empty() {
        curves.push(Curve::markers(
            "symmetry multipliers",
            symmetry.iter().map(|m| m.re).collect(),
            symmetry.iter().map(|m| m.im).collect(),
            3,
        ));
    }
    Figure {
        title: format!(
            "Floquet multipliers: {} ({})",
            report.system, report.verdict
        ),
        grid: (1, 1),
        panels: vec![panel(
            "multipliers mu in the complex plane",
            "Re mu",
            "Im mu",
            curves,
            &[],
        )],
        size: (800, 800),
    }
}

/// The convergence to the periodic orbit: `log10` of the distance of the Poincare samples
/// of the forward simulation to the fixed point, per wingbeat, beside the slope
/// `|mu_max|^k` the multipliers predict.
pub fn convergence_figure(report: &danaus_analysis::FloquetReport) -> Figure {
    let samples: Vec<_> = report
        .convergence
        .iter()
        .filter(|s| s.distance.is_finite() && s.distance > 0.0)
        .collect();
    let k: Vec<f64> = samples.iter().map(|s| s.wingbeat as f64).collect();
    let d: Vec<f64> = samples.iter().map(|s| s.distance.log10()).collect();
    let mut curves = vec![Curve::line("|P^k(p0) - p*|", k.clone(), d.clone(), 0)];
    if let (Some(&k0), Some(&d0), true) = (k.first(), d.first(), report.max_modulus > 0.0) {
        let slope = report.max_modulus.log10();
        // For an unstable orbit the prediction grows without bound while the samples leave
        // the linear regime; drawn only up to a decade above the largest sample so that it
        // does not flatten them.
        let top = d.iter().cloned().fold(f64::NEG_INFINITY, f64::max) + 1.0;
        let (kp, dp): (Vec<f64>, Vec<f64>) = k
            .iter()
            .map(|&kk| (kk, d0 + slope * (kk - k0)))
            .take_while(|&(_, v)| v <= top)
            .unzip();
        curves.push(Curve::line("|mu_max|^k", kp, dp, 1));
    }
    Figure {
        title: format!("Convergence to the periodic orbit: {}", report.system),
        grid: (1, 1),
        panels: vec![panel(
            "distance to the orbit per wingbeat (log scale)",
            "wingbeat k",
            "log10 distance (mixed units: m/s, rad, rad/s)",
            curves,
            &[],
        )],
        size: (1000, 700),
    }
}

/// A 2-D grid of values for [`write_heat_map`]: `values[i * ny + j]` at
/// `(x_i, y_j)`, `x` the first sweep parameter (slowest), `y` the second.
#[derive(Debug, Clone)]
pub struct HeatMap {
    /// Title.
    pub title: String,
    /// Abscissa (first parameter) label.
    pub x_label: String,
    /// Ordinate (second parameter) label.
    pub y_label: String,
    /// `(min, max)` of the abscissa grid.
    pub x_range: (f64, f64),
    /// `(min, max)` of the ordinate grid.
    pub y_range: (f64, f64),
    /// Grid values along x.
    pub nx: usize,
    /// Grid values along y.
    pub ny: usize,
    /// `nx * ny` values, y fastest.
    pub values: Vec<f64>,
}

fn heat_color(u: f64) -> RGBColor {
    // Blue -> white -> red.
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.5
    };
    let lerp = |a: f64, b: f64, w: f64| (a + (b - a) * w).round() as u8;
    if u < 0.5 {
        let w = u / 0.5;
        RGBColor(
            lerp(40.0, 255.0, w),
            lerp(70.0, 255.0, w),
            lerp(200.0, 255.0, w),
        )
    } else {
        let w = (u - 0.5) / 0.5;
        RGBColor(
            lerp(255.0, 210.0, w),
            lerp(255.0, 40.0, w),
            lerp(255.0, 40.0, w),
        )
    }
}

fn render_heat_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &HeatMap,
    path: &Path,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = draw_err(path);
    if map.nx < 2 || map.ny < 2 || map.values.len() != map.nx * map.ny {
        return Err(Error::Figure {
            path: path.to_path_buf(),
            message: format!(
                "a heat map needs nx, ny >= 2 and nx * ny values, got {} x {} and {}",
                map.nx,
                map.ny,
                map.values.len()
            ),
        });
    }
    let finite = map.values.iter().filter(|v| v.is_finite());
    let lo = finite.clone().fold(f64::INFINITY, |a, &b| a.min(b));
    let hi = finite.fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    let span = if hi > lo { hi - lo } else { 1.0 };
    let dx = (map.x_range.1 - map.x_range.0) / (map.nx - 1) as f64;
    let dy = (map.y_range.1 - map.y_range.0) / (map.ny - 1) as f64;
    let (dx, dy) = (
        if dx > 0.0 { dx } else { 1.0 },
        if dy > 0.0 { dy } else { 1.0 },
    );
    let x0 = map.x_range.0 - dx / 2.0;
    let x1 = map.x_range.0 + dx * (map.nx as f64 - 0.5);
    let y0 = map.y_range.0 - dy / 2.0;
    let y1 = map.y_range.0 + dy * (map.ny as f64 - 0.5);
    root.fill(&WHITE).map_err(&err)?;
    let title = format!("{} (blue {lo:.4e} .. red {hi:.4e})", map.title);
    let mut chart = ChartBuilder::on(root)
        .caption(&title, ("sans-serif", 18).into_font())
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(&err)?;
    chart
        .configure_mesh()
        .x_desc(map.x_label.as_str())
        .y_desc(map.y_label.as_str())
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 14))
        .disable_mesh()
        .draw()
        .map_err(&err)?;
    chart
        .draw_series((0..map.nx).flat_map(|i| {
            (0..map.ny).map(move |j| {
                let v = map.values[i * map.ny + j];
                let cx = map.x_range.0 + dx * i as f64;
                let cy = map.y_range.0 + dy * j as f64;
                Rectangle::new(
                    [
                        (cx - dx / 2.0, cy - dy / 2.0),
                        (cx + dx / 2.0, cy + dy / 2.0),
                    ],
                    heat_color((v - lo) / span).filled(),
                )
            })
        }))
        .map_err(&err)?;
    root.present().map_err(&err)?;
    Ok(())
}

/// Writes a heat map as `<stem>.png` and `<stem>.svg` in `dir`, each atomically.
pub fn write_heat_map(dir: &Path, stem: &str, map: &HeatMap) -> Result<Vec<PathBuf>> {
    let size = (900, 760);
    let png = dir.join(format!("{stem}.png"));
    let tmp = dir.join(format!(".{stem}.partial.png"));
    let drawn = {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        render_heat_map(&root, map, &png)
    };
    if let Err(e) = drawn {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    commit_temporary(&tmp, &png)?;
    let svg = dir.join(format!("{stem}.svg"));
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        render_heat_map(&root, map, &svg)?;
    }
    write_bytes_atomic(&svg, text.as_bytes())?;
    Ok(vec![png, svg])
}

/// The fitted kinematics against the measured angles of a trial (markers: measured mean
/// of the two wings; lines: the Fourier fits), cf. paper Fig. 11(b).
pub fn fitted_kinematics_figure(fit: &crate::mocap::MocapFit) -> Figure {
    use danaus_kinematics::Angle;
    let m = &fit.processed;
    let t = m.times();
    let t_end = t.last().copied().unwrap_or(0.0);
    let n = 400;
    let tf: Vec<f64> = (0..=n).map(|k| t_end * k as f64 / n as f64).collect();
    let k = &fit.kinematics;
    let shade = measured_downstrokes(m);
    type GetM = fn(&danaus_mocap::pipeline::FrameRecord) -> f64;
    let rows: [(&str, Angle, GetM); 5] = [
        ("flapping angle phi", Angle::Phi, |f| f.mean.phi),
        ("pitch angle theta", Angle::Theta, |f| f.mean.theta),
        ("deviation angle psi", Angle::Psi, |f| f.mean.psi),
        ("thorax pitch theta_B", Angle::ThoraxPitch, |f| f.theta_b),
        (
            "abdomen pitch theta_A (relative)",
            Angle::AbdomenPitch,
            |f| f.theta_a,
        ),
    ];
    let panels = rows
        .iter()
        .map(|(name, angle, get)| {
            let fitted: Vec<f64> = tf
                .iter()
                .map(|&s| k.angle(*angle, s).value.to_degrees())
                .collect();
            panel(
                name,
                "t (s)",
                "angle (deg)",
                vec![
                    Curve::markers("measured", t.clone(), m.series(|f| get(f).to_degrees()), 1),
                    Curve::line("Fourier fit", tf.clone(), fitted, 0),
                ],
                &shade,
            )
        })
        .collect();
    Figure {
        title: format!(
            "Fitted kinematics of {} (f = {:.4} Hz, beta = {:.2} deg)",
            m.source, fit.fit.frequency, fit.fit.beta_deg
        ),
        grid: (3, 2),
        panels: reorder_columns(panels),
        size: (1400, 1100),
    }
}

/// The measured thorax motion of a trial: position, velocity and resultant force
/// (`m x_ddot - m g e3`) in x and z, downstrokes shaded.
pub fn measured_thorax_figure(m: &ProcessedTrial) -> Figure {
    let t = m.times();
    let shade = measured_downstrokes(m);
    let names = ["x", "y", "z"];
    let mut panels = Vec::new();
    for (quantity, unit, which) in [
        ("position", "m", 0),
        ("velocity", "m/s", 1),
        ("force m a - m g e3", "N", 2),
    ] {
        for k in [0usize, 2] {
            let y = match which {
                0 => m.series(|f| f.x[k]),
                1 => m.series(|f| f.velocity[k]),
                _ => m.series(|f| f.force.map(|v| v[k]).unwrap_or(f64::NAN)),
            };
            panels.push(panel(
                &format!("{quantity} {}", names[k]),
                "t (s)",
                &format!("{} ({unit})", names[k]),
                vec![Curve::markers("measured", t.clone(), y, 1)],
                &shade,
            ));
        }
    }
    Figure {
        title: format!(
            "Measured thorax motion of {} (NED, z down; shaded: downstroke)",
            m.source
        ),
        grid: (3, 2),
        panels,
        size: (1400, 1100),
    }
}

/// Loads and power along a run: the total aerodynamic force (F_I), the right wing's
/// aerodynamic moment about its root (F_R), the joint torques of eq. (61) (F_B), and the
/// aerodynamic and joint powers; downstrokes shaded.
pub fn loads_figure(tr: &Trajectory) -> Figure {
    let t = times(tr);
    let shade = downstrokes(tr);
    let xyz = |label: &str, f: &dyn Fn(&crate::simulate::Sample) -> nalgebra::Vector3<f64>| {
        (0..3)
            .map(|k| {
                Curve::line(
                    &format!("{label}{}", ["x", "y", "z"][k]),
                    t.clone(),
                    col(tr, |s| f(s)[k]),
                    [0, 2, 3][k],
                )
            })
            .collect::<Vec<_>>()
    };
    let panels = vec![
        panel(
            "aerodynamic force R sum Q_i F_i (F_I)",
            "t (s)",
            "force (N)",
            xyz("F_", &|s| s.aero_force),
            &shade,
        ),
        panel(
            "inertial coupling force (F_I)",
            "t (s)",
            "force (N)",
            xyz("F_", &|s| s.coupling_force),
            &shade,
        ),
        panel(
            "right-wing aerodynamic moment about the root (F_R)",
            "t (s)",
            "moment (N m)",
            xyz("M_", &|s| s.right_load.moment),
            &shade,
        ),
        panel(
            "right-wing joint torque tau_R, eq. (61) (F_B)",
            "t (s)",
            "torque (N m)",
            xyz("tau_", &|s| s.joint_torques[0]),
            &shade,
        ),
        panel(
            "abdomen joint torque tau_A (F_B)",
            "t (s)",
            "torque (N m)",
            xyz("tau_", &|s| s.joint_torques[2]),
            &shade,
        ),
        panel(
            "power",
            "t (s)",
            "power (W)",
            vec![
                Curve::line(
                    "aerodynamic, both wings",
                    t.clone(),
                    col(tr, |s| s.right_aero_power + s.left_aero_power),
                    0,
                ),
                Curve::line(
                    "joints, total",
                    t.clone(),
                    col(tr, |s| s.joint_power.iter().sum()),
                    1,
                ),
            ],
            &shade,
        ),
    ];
    Figure {
        title: format!(
            "Loads, torques and power: {} {} (shaded: downstroke)",
            tr.name,
            tr.model.equation()
        ),
        grid: (3, 2),
        panels,
        size: (1400, 1100),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_of_flags() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let f = [true, true, false, false, true, true];
        assert_eq!(intervals(&t, &f), vec![(0.0, 1.0), (4.0, 5.0)]);
        assert!(intervals(&t, &[false; 6]).is_empty());
    }

    #[test]
    fn wingbeat_mean_velocity_of_a_steady_climb_is_exact() {
        let mut s = crate::Scenario::monarch_default();
        s.duration = crate::Duration::Wingbeats(2.0);
        let mut tr = crate::simulate(&s).unwrap();
        // Replace the motion by x = (2 t, 0, -0.5 t + A sin(2 pi f t)): the mean over any
        // wingbeat is (2, 0, -0.5) exactly.
        let f = tr.frequency;
        for smp in &mut tr.samples {
            let t = smp.t;
            smp.position = nalgebra::Vector3::new(
                2.0 * t,
                0.0,
                -0.5 * t + 0.01 * (2.0 * std::f64::consts::PI * f * t).sin(),
            );
        }
        let (x, vx) = wingbeat_mean_velocity(&tr, 0);
        let (_, vz) = wingbeat_mean_velocity(&tr, 2);
        assert!(!x.is_empty() && x[0] >= 1.0 / f - 1e-9);
        assert!(vx.iter().all(|v| (v - 2.0).abs() < 1e-9));
        // Linear interpolation of the sine between samples costs O((2 pi f dt)^2).
        assert!(vz.iter().all(|v| (v + 0.5).abs() < 2e-4), "{vz:?}");
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        let c = Curve::line("", vec![0.0, 1.0], vec![2.0, 2.0], 0);
        let (lo, hi) = range(&[c], |c| &c.y);
        assert!(lo < 2.0 && hi > 2.0);
    }
}
