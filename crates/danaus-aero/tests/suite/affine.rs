//! `wing_load_affine`: its load is `wing_load`'s, and its sensitivity to the accelerations
//! predicts the load at other accelerations exactly (the load is affine in them), checked
//! against independent evaluations of `wing_load` with every acceleration component moved.

use super::common::*;
use danaus_aero::{
    AddedMassForm, AeroOptions, BermanWang, CoefficientModel, QuasiSteadyModel, Tabulated,
    ThoraxState, VelocityModel, WingState,
};
use danaus_lie::{Vec3, WingSide};

/// The state with the accelerations `a = (x_ddot, Omega_dot, Omega_i_dot)` replaced.
fn with_accel(thorax: &ThoraxState, wing: &WingState, a: &[f64; 9]) -> (ThoraxState, WingState) {
    let mut t = *thorax;
    let mut w = *wing;
    t.acceleration = Vec3::new(a[0], a[1], a[2]);
    t.angular_acceleration = Vec3::new(a[3], a[4], a[5]);
    w.angular_acceleration = Vec3::new(a[6], a[7], a[8]);
    (t, w)
}

fn accel(thorax: &ThoraxState, wing: &WingState) -> [f64; 9] {
    let mut a = [0.0; 9];
    for k in 0..3 {
        a[k] = thorax.acceleration[k];
        a[3 + k] = thorax.angular_acceleration[k];
        a[6 + k] = wing.angular_acceleration[k];
    }
    a
}

#[test]
fn affine_load_predicts_the_load_at_other_accelerations() {
    let mut rng = Rng::new(7);
    let mut moved = 0;
    for velocity in [
        VelocityModel::Full,
        VelocityModel::FastFlapping,
        VelocityModel::FullAsPrinted,
    ] {
        for (added_mass, split_span, added_mass_form, twist_deg) in [
            (false, true, AddedMassForm::SaneDickinson, 0.0),
            (true, true, AddedMassForm::SaneDickinson, 0.0),
            (true, false, AddedMassForm::SaneDickinson, 0.0),
            (true, true, AddedMassForm::Impulse, 0.0),
            (true, true, AddedMassForm::Impulse, -30.0),
        ] {
            let options = AeroOptions {
                velocity,
                added_mass,
                added_mass_form,
                split_span,
                twist_deg,
                rotational_drag: true,
                ..AeroOptions::default()
            };
            let model = QuasiSteadyModel::new(&monarch_wing(), RHO, options).unwrap();
            for k in 0..24 {
                let (thorax, wing) = alternating(k, 0.0021);
                let wind = Vec3::new(0.3, -0.1, 0.05);
                let affine = model.wing_load_affine(&thorax, &wing, &wind);
                let plain = model.wing_load(&thorax, &wing, &wind);
                assert_eq!(affine.load, plain, "the affine pass changes the load");
                let a0 = accel(&thorax, &wing);
                // Each component alone (scaled to its physical size), then all at once.
                let scales = [5.0, 5.0, 5.0, 300.0, 300.0, 300.0, 3e4, 3e4, 3e4];
                for c in 0..10 {
                    let mut a = a0;
                    let mut da = [0.0; 9];
                    for (j, d) in da.iter_mut().enumerate() {
                        if c == 9 || c == j {
                            *d = scales[j] * rng.next_f64();
                            a[j] += *d;
                        }
                    }
                    let (t1, w1) = with_accel(&thorax, &wing, &a);
                    let want = model.wing_load(&t1, &w1, &wind);
                    let da = nalgebra::SVector::<f64, 9>::from_column_slice(&da);
                    let force = affine.load.force + affine.d_force_d_accel * da;
                    let moment = affine.load.moment + affine.d_moment_d_accel * da;
                    let df = (want.force - plain.force).norm();
                    let tol = 1e-10 * (want.force.norm() + df);
                    assert!(
                        close(&force, &want.force, tol),
                        "{velocity:?} am={added_mass} {added_mass_form:?} k={k} c={c}: {force} vs {}",
                        want.force
                    );
                    let tolm = 1e-10 * (want.moment.norm() + (want.moment - plain.moment).norm());
                    assert!(close(&moment, &want.moment, tolm), "moment k={k} c={c}");
                    if df > 1e-6 * plain.force.norm() {
                        moved += 1;
                    }
                }
                // The fast-flapping chord sees only the wing's own angular acceleration.
                if velocity == VelocityModel::FastFlapping && twist_deg == 0.0 {
                    assert!(affine.d_force_d_accel.columns(0, 6).norm() == 0.0);
                }
            }
        }
    }
    assert!(
        moved > 500,
        "the accelerations move the load ({moved} cases)"
    );
}

#[test]
fn rate_sensitivity_matches_the_chord_velocity_rates() {
    // The map from accelerations to (U0_dot, U1_dot) against ChordVelocity::new itself.
    let mut rng = Rng::new(11);
    for velocity in [
        VelocityModel::Full,
        VelocityModel::FastFlapping,
        VelocityModel::FullAsPrinted,
    ] {
        for k in 0..10 {
            let (thorax, wing) = alternating(k, 0.003);
            let wind = Vec3::new(0.2, 0.0, 0.1);
            let map = danaus_aero::ChordVelocity::rate_sensitivity(&thorax, &wing, velocity);
            let base = danaus_aero::ChordVelocity::new(&thorax, &wing, &wind, velocity);
            let mut a = accel(&thorax, &wing);
            let mut da = [0.0; 9];
            for (j, d) in da.iter_mut().enumerate() {
                *d = 100.0 * rng.next_f64();
                a[j] += *d;
            }
            let (t1, w1) = with_accel(&thorax, &wing, &a);
            let moved = danaus_aero::ChordVelocity::new(&t1, &w1, &wind, velocity);
            let d = map * nalgebra::SVector::<f64, 9>::from_column_slice(&da);
            let got = [
                moved.u0_dot.x - base.u0_dot.x,
                moved.u0_dot.z - base.u0_dot.z,
                moved.u1_dot.x - base.u1_dot.x,
                moved.u1_dot.z - base.u1_dot.z,
            ];
            for i in 0..4 {
                assert!((got[i] - d[i]).abs() <= 1e-9 * (1.0 + d[i].abs()), "{i}");
            }
        }
    }
}

#[test]
fn wing_load_equals_the_sum_of_the_spanwise_elements_part_by_part() {
    // wing_load's scalar hot path against the per-element terms of `spanwise` (exact
    // coefficients): through the coefficient table of the analytic models, and through the
    // exact fallback of a tabulated curve.
    let tabulated = CoefficientModel::Tabulated(Tabulated {
        alpha_deg: vec![0.0, 20.0, 45.0, 90.0],
        lift: vec![0.1, 1.2, 1.6, 0.0],
        drag: vec![0.3, 0.8, 2.0, 3.2],
    });
    let cases = [
        (VelocityModel::Full, CoefficientModel::default()),
        (VelocityModel::FastFlapping, CoefficientModel::default()),
        (
            VelocityModel::Full,
            CoefficientModel::BermanWang(BermanWang::default()),
        ),
        (VelocityModel::Full, tabulated),
        (VelocityModel::FullAsPrinted, CoefficientModel::default()),
    ];
    for (velocity, coefficients) in cases {
        let options = AeroOptions {
            velocity,
            // The impulse form's in-plane and spanwise parts, and a twisted span, with the
            // as-printed velocity.
            added_mass_form: if velocity == VelocityModel::FullAsPrinted {
                AddedMassForm::Impulse
            } else {
                AddedMassForm::SaneDickinson
            },
            twist_deg: if velocity == VelocityModel::FullAsPrinted {
                40.0
            } else {
                0.0
            },
            coefficients,
            added_mass: true,
            rotational_drag: true,
            pitch_axis: 0.3,
            ..AeroOptions::default()
        };
        let model = QuasiSteadyModel::new(&monarch_wing(), RHO, options).unwrap();
        for k in 0..40 {
            let side = if k % 2 == 0 {
                WingSide::Right
            } else {
                WingSide::Left
            };
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            let (thorax, wing) = trajectory(side, 0.0017 * k as f64);
            let wind = Vec3::new(0.1 * k as f64 / 40.0, 0.0, -0.2);
            let load = model.wing_load(&thorax, &wing, &wind);
            let d = model.spanwise(&thorax, &wing, &wind);
            let sum = |f: &dyn Fn(&danaus_aero::ElementLoad) -> Vec3| -> (Vec3, Vec3) {
                d.elements
                    .iter()
                    .fold((Vec3::zeros(), Vec3::zeros()), |acc, e| {
                        let v = f(e);
                        (
                            acc.0 + e.weight * v,
                            acc.1 + s * e.r * e.weight * Vec3::y().cross(&v),
                        )
                    })
            };
            // The impulse form's moment beyond its force's at s r e2 (zero otherwise).
            let am_own: Vec3 = d
                .elements
                .iter()
                .map(|e| e.weight * e.added_mass_moment)
                .sum();
            // Round-off relative to the parts' own sizes (the total can cancel between them:
            // lift against drag against the rotational force).
            let scale = load.lift.norm()
                + load.drag.norm()
                + load.rotational.norm()
                + load.added_mass.norm()
                + load.rotational_drag.norm()
                + 1e-30;
            let mscale = load.lift_moment.norm()
                + load.drag_moment.norm()
                + load.rotational_moment.norm()
                + load.added_mass_moment.norm()
                + load.rotational_drag_moment.norm()
                + 1e-30;
            for (name, part, moment, f) in [
                ("lift", load.lift, load.lift_moment, sum(&|e| e.lift)),
                ("drag", load.drag, load.drag_moment, sum(&|e| e.drag)),
                (
                    "rot",
                    load.rotational,
                    load.rotational_moment,
                    sum(&|e| e.rotational),
                ),
                (
                    "am",
                    load.added_mass,
                    load.added_mass_moment - am_own,
                    sum(&|e| e.added_mass),
                ),
                (
                    "rd",
                    load.rotational_drag,
                    load.rotational_drag_moment,
                    sum(&|e| e.rotational_drag),
                ),
            ] {
                assert!(
                    close(&part, &f.0, 1e-14 * scale),
                    "{name} k={k}: {part} vs {}",
                    f.0
                );
                assert!(
                    close(&moment, &f.1, 1e-14 * mscale),
                    "{name} moment k={k}: {} of {mscale}",
                    (moment - f.1).norm()
                );
            }
            assert!(load.rotational.norm() > 0.0 && load.added_mass.norm() > 0.0);
            assert!(load.rotational_drag.norm() > 0.0);
        }
    }
}
