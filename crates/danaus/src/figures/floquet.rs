//! Figures of a Floquet analysis: the multipliers in the complex plane and the
//! convergence of the forward simulation to the periodic orbit.

use super::chart::{Curve, Figure, panel};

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
    let mut curves = vec![Curve::line(
        &format!("|P^k(p0) - p*|, {}", report.system),
        k.clone(),
        d.clone(),
        0,
    )];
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
        curves.push(Curve::line(
            &format!("|mu_max|^k, |mu_max| = {:.4}", report.max_modulus),
            kp,
            dp,
            1,
        ));
    }
    // The noise floor: the fixed point p* is known only to the Newton residual, so
    // distances below it are not resolved.
    if report.residual.is_finite()
        && report.residual > 0.0
        && let (Some(&ka), Some(&kb)) = (k.first(), k.last())
    {
        let floor = report.residual.log10();
        curves.push(Curve::dashed(
            &format!("noise floor: Newton residual {:.1e}", report.residual),
            vec![ka, kb],
            vec![floor, floor],
            5,
        ));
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
