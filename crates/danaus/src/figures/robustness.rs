//! The region of attraction's figure: the success rate against the perturbation scale,
//! with its 95 % Wilson interval.

use super::chart::{Curve, Figure, panel};
use crate::control::robustness::RegionOfAttraction;

/// The success rate per perturbation scale (markers and line) between the lower and
/// upper ends of its 95 % Wilson interval (dashed).
pub fn region_figure(roa: &RegionOfAttraction) -> Figure {
    let x: Vec<f64> = roa.rows.iter().map(|r| r.scale).collect();
    let col = |f: fn(&crate::control::robustness::RegionRow) -> f64| {
        roa.rows.iter().map(f).collect::<Vec<f64>>()
    };
    let curves = vec![
        Curve::line("success rate", x.clone(), col(|r| r.success_rate), 0),
        Curve::markers("", x.clone(), col(|r| r.success_rate), 0),
        Curve::dashed("95 % Wilson lower", x.clone(), col(|r| r.wilson_lower), 1),
        Curve::dashed("95 % Wilson upper", x, col(|r| r.wilson_upper), 1),
    ];
    let s = &roa.settings;
    Figure {
        title: format!(
            "region of attraction: {} runs of {} wingbeats per scale, controller {}",
            s.runs, s.wingbeats, s.controller
        ),
        grid: (1, 1),
        panels: vec![panel(
            "success (velocity, attitude and rates) against the start perturbation",
            "scale on the --perturb amplitudes",
            "success rate",
            curves,
            &[],
        )],
        size: (900, 600),
    }
}
