//! Figures of a motion-capture trial: the fitted kinematics against the measured angles
//! (cf. paper Fig. 11(b)) and the measured thorax motion.

use danaus_mocap::pipeline::ProcessedTrial;

use super::chart::{Curve, Figure, TIME, axis_label, intervals, panel, reorder_columns};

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
                TIME,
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
                TIME,
                &axis_label(k, quantity, unit),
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
