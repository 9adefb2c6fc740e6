//! Spanwise twist: each chord is pitched by `tau(r) = twist r / l` about `e2`. The element
//! at `r` must see exactly what an untwisted wing whose attitude is turned by `tau(r)` sees
//! (its velocity, rate and frame rotation turned with it), its force turned back.

use super::common::*;
use danaus_aero::{AddedMassForm, AeroOptions, QuasiSteadyModel, VelocityModel, WingState};
use danaus_lie::so3::{self, Axis};
use danaus_lie::{Vec3, WingSide};

fn model(twist_deg: f64, velocity: VelocityModel) -> QuasiSteadyModel {
    let options = AeroOptions {
        twist_deg,
        velocity,
        split_span: false,
        added_mass: true,
        added_mass_form: AddedMassForm::Impulse,
        rotational_drag: true,
        pitch_axis: 0.3,
        ..AeroOptions::default()
    };
    QuasiSteadyModel::new(&monarch_wing(), RHO, options).unwrap()
}

#[test]
fn a_twisted_element_is_an_untwisted_one_turned_by_its_twist() {
    let l = monarch_wing().span();
    for velocity in [VelocityModel::Full, VelocityModel::FastFlapping] {
        let twisted = model(35.0, velocity);
        let flat = model(0.0, velocity);
        for k in 0..8 {
            let (thorax, wing) = alternating(k, 0.0029);
            let wind = Vec3::new(0.2, 0.1, -0.1);
            let d = twisted.spanwise(&thorax, &wing, &wind);
            assert!(!d.elements.is_empty());
            for e in &d.elements {
                let ry = so3::exp_axis(Axis::Y, 35f64.to_radians() * e.r / l);
                // The same wing turned by tau(r): Q' = Q Ry, Omega_i' = Ry^T Omega_i.
                let turned = WingState {
                    attitude: wing.attitude * ry,
                    angular_velocity: ry.transpose() * wing.angular_velocity,
                    angular_acceleration: ry.transpose() * wing.angular_acceleration,
                    ..wing
                };
                let f = flat.spanwise(&thorax, &turned, &wind);
                let g = f.elements.iter().find(|g| g.r == e.r).unwrap();
                // Same nodes (no splitting); forces turned back into the wing frame.
                for (a, b) in [
                    (e.lift, g.lift),
                    (e.drag, g.drag),
                    (e.rotational, g.rotational),
                    (e.added_mass, g.added_mass),
                    (e.rotational_drag, g.rotational_drag),
                ] {
                    let want = ry * b;
                    assert!(close(&a, &want, 1e-13 * (want.norm() + g.force().norm())));
                }
                assert!((e.alpha - g.alpha).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn twist_changes_the_load_and_zero_twist_does_not() {
    let (thorax, wing) = trajectory(WingSide::Right, 0.004);
    let wind = Vec3::zeros();
    let plain = QuasiSteadyModel::new(&monarch_wing(), RHO, AeroOptions::default()).unwrap();
    let zero = QuasiSteadyModel::new(
        &monarch_wing(),
        RHO,
        AeroOptions {
            twist_deg: 0.0,
            ..AeroOptions::default()
        },
    )
    .unwrap();
    assert_eq!(
        plain.wing_load(&thorax, &wing, &wind),
        zero.wing_load(&thorax, &wing, &wind)
    );
    let twisted = model(20.0, VelocityModel::Full).wing_load(&thorax, &wing, &wind);
    let flat = model(0.0, VelocityModel::Full).wing_load(&thorax, &wing, &wind);
    assert!((twisted.force - flat.force).norm() > 1e-3 * flat.force.norm());
    // Bad twist is a typed error.
    let bad = AeroOptions {
        twist_deg: f64::NAN,
        ..AeroOptions::default()
    };
    assert!(QuasiSteadyModel::new(&monarch_wing(), RHO, bad).is_err());
}
