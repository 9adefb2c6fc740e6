//! The figure of `danaus fly --command` (`command.png/.svg`), drawn from the plain
//! per-wingbeat records: the path against the reference, the height, and the errors.

use danaus_control::Tracked;

use crate::figures::{Curve, Figure, panel};

/// The flown path (plan view `y` against `x`, and the height `-z` per wingbeat) against
/// the reference (the velocity legs' reference position, the waypoints), and the
/// velocity and position errors per wingbeat (log10).
pub fn command_figure(tracked: &Tracked, title: &str) -> Figure {
    let r = &tracked.records;
    let k: Vec<f64> = r.iter().map(|w| w.wingbeat as f64).collect();
    let col =
        |f: &dyn Fn(&danaus_control::TrackRecord) -> f64| r.iter().map(f).collect::<Vec<f64>>();
    // Floored at 1e-12 (the start is on the reference: a zero error).
    let log = |v: f64| v.max(1e-12).log10();
    let plan = vec![
        Curve::line("flown", col(&|w| w.position[0]), col(&|w| w.position[1]), 0),
        Curve::dashed(
            "reference",
            col(&|w| w.reference_position[0]),
            col(&|w| w.reference_position[1]),
            1,
        ),
    ];
    let height = vec![
        Curve::line("flown", k.clone(), col(&|w| -w.position[2]), 0),
        Curve::dashed(
            "reference",
            k.clone(),
            col(&|w| -w.reference_position[2]),
            1,
        ),
    ];
    let errors = vec![
        Curve::line(
            "|v_mean - v_ref| (m/s)",
            k.clone(),
            col(&|w| log(w.velocity_error)),
            0,
        ),
        Curve::line(
            "|x_ref - x| (m)",
            k.clone(),
            col(&|w| log(w.position_error)),
            1,
        ),
    ];
    Figure {
        title: title.to_string(),
        grid: (3, 1),
        size: (1000, 1200),
        panels: vec![
            panel("path, plan view (F_I NED)", "x (m)", "y (m)", plan, &[]),
            panel("height", "wingbeat", "-z (m)", height, &[]),
            panel("tracking errors", "wingbeat", "log10 error", errors, &[]),
        ],
    }
}
