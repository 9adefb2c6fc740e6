//! The abdomen study's figure (paper Fig. 13) and the wingbeat-mean velocity it draws.

use super::chart::{Curve, Figure, TIME, axis_label, panel};
use super::trajectory::{col, times};
use crate::trajectory::Trajectory;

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
                TIME,
                &axis_label(k, quantity, unit),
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
        TIME,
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
        "vertical velocity, first 5 wingbeats",
        TIME,
        &axis_label(2, "velocity", "m/s"),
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
