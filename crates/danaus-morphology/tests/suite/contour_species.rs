//! `data/species/monarch_contour.toml`: the Monarch with its wing as a contour sampled from
//! the fitted planform of `monarch.toml`; the file says so, and this checks it.

use std::path::PathBuf;

use danaus_morphology::{Insect, PlanformSpec};

use super::contour::max_chord_curvature;

#[test]
fn monarch_contour_file_is_the_fitted_wing() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/species/monarch_contour.toml");
    let insect = Insect::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let monarch = Insect::monarch();
    let fitted = monarch.wing();
    let PlanformSpec::Contour(c) = insect.wing().spec() else {
        panic!("{}: not a contour", path.display());
    };
    // 61 leading-edge points root to tip, then 61 trailing-edge points back.
    let stations = 60;
    assert_eq!(c.points.len(), 2 * (stations + 1));
    // Printed to 0.1 um: each coordinate within 5e-8 m of the fitted edge at the exact
    // station r_i = i l / 60, plus |slope| <= 1 times the rounding of r.
    let l = fitted.span();
    for (i, p) in c.points.iter().enumerate() {
        let (j, edge) = if i <= stations {
            (i, fitted.leading_edge(l * i as f64 / stations as f64))
        } else {
            let j = 2 * stations + 1 - i;
            (j, fitted.trailing_edge(l * j as f64 / stations as f64))
        };
        assert!(
            (p[0] - l * j as f64 / stations as f64).abs() <= 5.1e-8,
            "points[{i}]"
        );
        assert!(
            (p[1] - edge).abs() <= 1.1e-7,
            "points[{i}]: {} vs {edge}",
            p[1]
        );
    }
    // Moments within the linear-interpolation bound h^2/8 max|c''| int r^k dr, plus the
    // rounding: moving each point by <= 1.2e-7 m changes S_k by at most that times the
    // perimeter (< 0.2 m) times l^k.
    let h = l / stations as f64;
    let c2_max = max_chord_curvature(fitted);
    for k in 0..4u32 {
        let bound = h * h / 8.0 * c2_max * l.powi(k as i32 + 1) / f64::from(k + 1)
            + 1.2e-7 * 0.2 * l.powi(k as i32);
        let error = (insect.wing().area_moment(k) - fitted.area_moment(k)).abs();
        assert!(error <= bound, "S_{k}: {error} > {bound}");
    }
    // Everything but the planform is the Monarch's.
    assert_eq!(
        insect.mass_model().total_mass(),
        monarch.mass_model().total_mass()
    );
}
