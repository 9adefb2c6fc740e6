//! The figure of a tethered run ([`crate::loads`]): the body-frame force components and the
//! power over the last wingbeat, one curve per wing and the total.

use super::chart::{Curve, Figure, panel};
use crate::loads::TetheredRun;

/// Force along `b_x`, `b_y`, `b_z` and power to the air over the averaging window, per
/// wing (left wings dashed, so they stay visible over a mirror-image right wing) and in
/// total.
pub fn tethered_loads_figure(run: &TetheredRun) -> Figure {
    let s = &run.summary;
    let n = s.samples_per_wingbeat;
    let last = &run.series[run.series.len() - n - 1..];
    let nd = s.units != "SI";
    let (t_label, f_label, p_label) = if nd {
        (
            "time (wingbeats)",
            "force (nondimensional)",
            "power (nondimensional)",
        )
    } else {
        ("time (s)", "force (N)", "power (W)")
    };
    let t: Vec<f64> = last.iter().map(|i| i.t).collect();
    let curves = |pick: &dyn Fn(&crate::loads::WingInstant) -> f64| {
        let mut c: Vec<Curve> = s
            .per_wing
            .iter()
            .enumerate()
            .map(|(k, w)| {
                let y = last.iter().map(|i| pick(&i.wings[k])).collect();
                if w.name.ends_with("left") {
                    Curve::dashed(&w.name, t.clone(), y, 1 + k % 5)
                } else {
                    Curve::line(&w.name, t.clone(), y, 1 + k % 5)
                }
            })
            .collect();
        let total = last
            .iter()
            .map(|i| i.wings.iter().map(pick).sum())
            .collect();
        c.push(Curve::line("total", t.clone(), total, 0));
        c
    };
    let mut panels = Vec::new();
    for (k, axis) in ["b_x (forward)", "b_y (right)", "b_z (ventral)"]
        .iter()
        .enumerate()
    {
        panels.push(panel(
            &format!("force along {axis}"),
            t_label,
            f_label,
            curves(&|w| w.force_body[k]),
            &[],
        ));
    }
    panels.push(panel(
        "power to the air",
        t_label,
        p_label,
        curves(&|w| w.power),
        &[],
    ));
    Figure {
        title: format!(
            "{}: tethered loads over the last wingbeat (weight ratio {:.3})",
            s.scenario, s.weight_ratio
        ),
        grid: (2, 2),
        panels,
        size: (1400, 1000),
    }
}
