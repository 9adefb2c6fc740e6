//! Figures of an identification (`danaus identify`): the recorded thorax position and
//! velocity against the simulation before and after the fit, the training window
//! shaded, and the correlation matrix of the estimates as a heat map. Plain data in,
//! figures out.

use super::chart::{Curve, Figure, TIME, axis_label, panel};
use super::heat_map::HeatMap;

/// The recorded `(x, v)` (markers) against the simulated ones before (grey) and after
/// (blue) the fit, per axis of `F_I`, the training window `train` (s) shaded. `recorded`,
/// `before` and `after` hold `[x, y, z, v_x, v_y, v_z]` at each of `times`.
pub fn identify_trajectory_figure(
    title: &str,
    times: &[f64],
    recorded: &[[f64; 6]],
    before: &[[f64; 6]],
    after: &[[f64; 6]],
    train: (f64, f64),
) -> Figure {
    let series = |s: &[[f64; 6]], c: usize| s.iter().map(|r| r[c]).collect::<Vec<f64>>();
    let mut panels = Vec::new();
    for axis in 0..3 {
        for (quantity, unit, offset) in [("position", "m", 0), ("velocity", "m/s", 3)] {
            let c = offset + axis;
            panels.push(panel(
                &format!("{quantity} {}", ["x", "y", "z"][axis]),
                TIME,
                &axis_label(axis, quantity, unit),
                vec![
                    Curve::markers("recorded", times.to_vec(), series(recorded, c), 1),
                    Curve::dashed("before the fit", times.to_vec(), series(before, c), 5),
                    Curve::line("after the fit", times.to_vec(), series(after, c), 0),
                ],
                &[train],
            ));
        }
    }
    Figure {
        title: format!("{title} (NED, z down; shaded: training wingbeats)"),
        grid: (3, 2),
        panels,
        size: (1400, 1100),
    }
}

/// The correlation matrix of the estimates named `names` as a heat map: cell `(i, j)` at
/// parameter numbers `(i + 1, j + 1)` (the axis labels give the names), a parameter
/// without a correlation (not identifiable) at 0. `None` with fewer than two parameters
/// (a heat map needs a 2 x 2 grid).
pub fn correlation_heat_map(names: &[String], correlation: &[Vec<Option<f64>>]) -> Option<HeatMap> {
    let q = names.len();
    if q < 2 || correlation.len() != q || correlation.iter().any(|r| r.len() != q) {
        return None;
    }
    let key = names
        .iter()
        .enumerate()
        .map(|(k, n)| format!("{} {n}", k + 1))
        .collect::<Vec<_>>()
        .join(", ");
    Some(HeatMap {
        title: "correlation of the estimates".into(),
        x_label: format!("parameter ({key})"),
        y_label: "parameter".into(),
        x_range: (1.0, q as f64),
        y_range: (1.0, q as f64),
        nx: q,
        ny: q,
        values: (0..q)
            .flat_map(|i| (0..q).map(move |j| (i, j)))
            .map(|(i, j)| correlation[i][j].unwrap_or(0.0))
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_correlation_map_holds_the_matrix_y_fastest() {
        let names = vec!["a".to_string(), "b".to_string()];
        let c = vec![vec![Some(1.0), Some(-0.5)], vec![Some(-0.5), None]];
        let m = correlation_heat_map(&names, &c).unwrap();
        assert_eq!(m.values, vec![1.0, -0.5, -0.5, 0.0]);
        assert!(m.x_label.contains("1 a, 2 b"));
        assert!(correlation_heat_map(&names[..1], &c[..1]).is_none());
    }

    #[test]
    fn the_trajectory_figure_has_a_panel_per_axis_and_quantity() {
        let t = [0.0, 0.1];
        let s = [[0.0; 6], [1.0; 6]];
        let f = identify_trajectory_figure("x", &t, &s, &s, &s, (0.0, 0.05));
        assert_eq!(f.panels.len(), 6);
        assert!(f.panels.iter().all(|p| p.curves.len() == 3));
    }
}
