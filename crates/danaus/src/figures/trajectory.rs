//! Figures of a simulated [`Trajectory`]: the wing kinematics (paper Fig. 11), the thorax
//! motion (Fig. 12, against the recorded flight when a trial is given) and the loads.

use danaus_mocap::pipeline::ProcessedTrial;

use super::chart::{Curve, Figure, Panel, TIME, axis_label, intervals, panel, reorder_columns};
use crate::trajectory::Trajectory;

pub(super) fn col(tr: &Trajectory, f: impl Fn(&crate::trajectory::Sample) -> f64) -> Vec<f64> {
    tr.samples.iter().map(f).collect()
}

pub(super) fn times(tr: &Trajectory) -> Vec<f64> {
    col(tr, |s| s.t)
}

/// The downstroke intervals of a trajectory.
pub fn downstrokes(tr: &Trajectory) -> Vec<(f64, f64)> {
    let flags: Vec<bool> = tr.samples.iter().map(|s| s.is_downstroke()).collect();
    intervals(&times(tr), &flags)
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
        panel("thorax pitch theta_B", TIME, "angle (deg)", thorax, shade),
        panel(
            "abdomen pitch theta_A (relative)",
            TIME,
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
    type Get = fn(&crate::trajectory::Sample) -> f64;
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
            Curve::dashed("left (model, dashed)", col(tr, |s| deg(left(s))), vec![], 2),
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
        panels.push(panel(name, TIME, "angle (deg)", curves, &shade));
    }
    panels.extend(pitch_panels(tr, measured, &t, &shade));
    Figure {
        title: format!("Wing kinematics: {} (cf. paper Fig. 11)", tr.name),
        grid: (3, 2),
        panels: reorder_columns(panels),
        size: (1400, 1100),
    }
}

/// Paper Fig. 12: thorax position, velocity, resultant force (`m x_ddot - m g e3`) and
/// the thorax/abdomen pitch, simulated (blue) against measured (red) when given; the
/// downstrokes shaded.
pub fn thorax_figure(tr: &Trajectory, measured: Option<&ProcessedTrial>) -> Figure {
    let t = times(tr);
    let shade = downstrokes(tr);
    let sim = |k: usize, f: fn(&crate::trajectory::Sample) -> nalgebra::Vector3<f64>| {
        Curve::line("model", t.clone(), col(tr, |s| f(s)[k]), 0)
    };
    let mut panels = Vec::new();
    let names = ["x", "y", "z"];
    let x0 = measured.and_then(|m| m.frames.first().map(|f| f.x));
    for (quantity, unit, get, getm) in [
        (
            "position",
            "m",
            (|s| s.position) as fn(&crate::trajectory::Sample) -> _,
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
                TIME,
                &axis_label(k, quantity, unit),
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

/// Loads and power along a run: the total aerodynamic force (F_I), the right wing's
/// aerodynamic moment about its root (F_R), the joint torques of eq. (61) (F_B), and the
/// aerodynamic and joint powers; downstrokes shaded.
pub fn loads_figure(tr: &Trajectory) -> Figure {
    let t = times(tr);
    let shade = downstrokes(tr);
    let xyz = |label: &str, f: &dyn Fn(&crate::trajectory::Sample) -> nalgebra::Vector3<f64>| {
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
            TIME,
            "force (N)",
            xyz("F_", &|s| s.aero_force),
            &shade,
        ),
        panel(
            "inertial coupling force (F_I)",
            TIME,
            "force (N)",
            xyz("F_", &|s| s.coupling_force),
            &shade,
        ),
        panel(
            "right-wing aerodynamic moment about the root (F_R)",
            TIME,
            "moment (N m)",
            xyz("M_", &|s| s.right_load.moment),
            &shade,
        ),
        panel(
            "right-wing joint torque tau_R, eq. (61) (F_B)",
            TIME,
            "torque (N m)",
            xyz("tau_", &|s| s.joint_torques[0]),
            &shade,
        ),
        panel(
            "abdomen joint torque tau_A (F_B)",
            TIME,
            "torque (N m)",
            xyz("tau_", &|s| s.joint_torques[2]),
            &shade,
        ),
        panel(
            "power",
            TIME,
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

    fn run_and_trial() -> (Trajectory, ProcessedTrial) {
        let mut s = crate::Scenario::monarch_default();
        s.duration = crate::Duration::Wingbeats(1.0);
        let t = crate::simulate(&s).unwrap();
        let trial = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../data/trials/monarch_synthetic.csv");
        let fit = crate::mocap::fit_trial(&trial).unwrap();
        (t, fit.processed)
    }

    #[test]
    fn a_given_trial_is_overlaid_on_every_thorax_panel_and_none_is_drawn_without() {
        let (t, m) = run_and_trial();
        let with = thorax_figure(&t, Some(&m));
        assert_eq!(with.panels.len(), 8);
        for p in &with.panels {
            assert!(
                p.curves.iter().any(|c| c.markers && c.label == "measured"),
                "{}",
                p.title
            );
        }
        let without = thorax_figure(&t, None);
        assert!(
            without
                .panels
                .iter()
                .all(|p| p.curves.iter().all(|c| !c.markers))
        );
    }

    #[test]
    fn the_left_wing_is_dashed_over_the_solid_right_wing() {
        let (t, _) = run_and_trial();
        let fig = wing_kinematics_figure(&t, None);
        let phi = &fig.panels[0];
        let right = phi.curves.iter().position(|c| c.label.starts_with("right"));
        let left = phi.curves.iter().position(|c| c.label.starts_with("left"));
        let (right, left) = (right.unwrap(), left.unwrap());
        assert!(left > right, "drawn after, so on top");
        assert!(phi.curves[left].dashed && !phi.curves[right].dashed);
        // Symmetric flight: the two coincide, which is why one is dashed.
        assert_eq!(phi.curves[left].y, phi.curves[right].y);
    }
}
