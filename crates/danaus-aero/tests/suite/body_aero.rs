//! Slender-body loads of the thorax and abdomen: no load at rest, mirror symmetry, the
//! `sin^2` cross-flow, the drag polar against the model's closed form, no power gained from
//! the air, and the rotating body's moment against its exact integral.

use danaus_aero::body::{
    AIR_KINEMATIC_VISCOSITY, BodyAeroOptions, SlenderBody, body_load, cylinder_cross_flow_drag,
    finite_length_factor,
};
use danaus_aero::{AeroError, Vec3};
use danaus_morphology::Insect;
use danaus_test_support::Rng;

const RHO: f64 = 1.225;
const NU: f64 = AIR_KINEMATIC_VISCOSITY;

fn bodies() -> [SlenderBody; 2] {
    let m = Insect::monarch();
    [
        SlenderBody::thorax(&m).unwrap(),
        SlenderBody::abdomen(&m).unwrap(),
    ]
}

#[test]
fn no_load_at_rest_in_still_air_and_in_vacuum() {
    for b in bodies() {
        let l = body_load(&b, &Vec3::zeros(), RHO, NU);
        assert_eq!((l.force, l.moment), (Vec3::zeros(), Vec3::zeros()));
        let l = b.load_rotating(
            &Vec3::new(1.0, 0.5, 0.2),
            &Vec3::new(3.0, 2.0, 1.0),
            0.0,
            NU,
        );
        assert_eq!((l.force, l.moment), (Vec3::zeros(), Vec3::zeros()));
    }
}

#[test]
fn sideslip_mirrors() {
    // Mirror in the body's x-z plane: y components of velocities flip; the angular velocity
    // (a pseudovector) maps to (-wx, wy, -wz); the force mirrors, the moment maps like w.
    let mut rng = Rng::new(3);
    for b in bodies() {
        for _ in 0..20 {
            let (v, w) = (rng.vec3(2.0), rng.vec3(40.0));
            let a = b.load_rotating(&v, &w, RHO, NU);
            let m = b.load_rotating(
                &Vec3::new(v.x, -v.y, v.z),
                &Vec3::new(-w.x, w.y, -w.z),
                RHO,
                NU,
            );
            let scale = a.force.norm();
            assert!(
                (m.force - Vec3::new(a.force.x, -a.force.y, a.force.z)).norm() <= 1e-14 * scale
            );
            let ms = a.moment.norm() + 1e-30;
            assert!(
                (m.moment - Vec3::new(-a.moment.x, a.moment.y, -a.moment.z)).norm() <= 1e-13 * ms
            );
        }
    }
}

#[test]
fn cross_flow_scales_with_sin_squared_of_the_incidence() {
    for b in bodies() {
        let area = b.diameter * b.length;
        for speed in [0.3, 1.0, 3.0] {
            for k in 1..=18 {
                let alpha = (5.0 * k as f64).to_radians();
                let v = speed * Vec3::new(-alpha.cos(), 0.0, -alpha.sin());
                let l = body_load(&b, &v, RHO, NU);
                let re_c = speed * alpha.sin() * b.diameter / NU;
                let q = 0.5 * RHO * speed * speed;
                let n = l.cross_flow.norm()
                    / (q * b.finite_length_factor * cylinder_cross_flow_drag(re_c) * area);
                assert!((n - alpha.sin().powi(2)).abs() <= 1e-14, "{alpha}: {n}");
                // Normal to the axis, along the cross-flow.
                assert_eq!(l.cross_flow.x, 0.0);
                assert!(l.cross_flow.z < 0.0);
            }
        }
    }
    // The coefficients: White's correlation tends to 1; eta grows with L / d to about 1.
    assert!((cylinder_cross_flow_drag(1e5) - 1.0).abs() < 10.0 * 1e5f64.powf(-2.0 / 3.0) + 1e-15);
    assert_eq!(cylinder_cross_flow_drag(1000.0), 1.1);
    assert_eq!(finite_length_factor(5.0), 0.74);
    assert_eq!(finite_length_factor(0.5), 0.63);
    let mut last = 0.0;
    for k in 0..100 {
        let eta = finite_length_factor(1.0 + 0.5 * k as f64);
        assert!(eta >= last && eta <= 1.0);
        last = eta;
    }
}

#[test]
fn drag_polar_is_the_closed_form_of_the_model() {
    // D = q [A_f C_f(Re_L) |cos a|^3 + eta C_dc(Re_c) d L sin^3 a], L = q [eta C_dc d L sin^2 a
    // cos a - A_f C_f cos^2 a sin a] with A_f = pi d L (1 + 1.5 (d/L)^1.5 + 7 (d/L)^3),
    // Re_L = V cos a L / nu, Re_c = V sin a d / nu.
    for b in bodies() {
        let (d, len) = (b.diameter, b.length);
        let form = std::f64::consts::PI
            * d
            * len
            * (1.0 + 1.5 * (d / len).powf(1.5) + 7.0 * (d / len).powi(3));
        let speed = 1.2;
        let q = 0.5 * RHO * speed * speed;
        for k in 0..=18 {
            let a = (5.0 * k as f64).to_radians();
            let dir = Vec3::new(-a.cos(), 0.0, -a.sin());
            let f = body_load(&b, &(speed * dir), RHO, NU).force;
            let (s, c) = a.sin_cos();
            let cf = if c > 1e-12 {
                1.328 / (speed * c * len / NU).sqrt()
            } else {
                0.0
            };
            let cn = if s > 0.0 {
                b.finite_length_factor * cylinder_cross_flow_drag(speed * s * d / NU) * d * len
            } else {
                0.0
            };
            let drag = q * (form * cf * c.powi(3) + cn * s.powi(3));
            let lift = q * (cn * s * s * c - form * cf * c * c * s);
            // Drag along the air's velocity; lift normal to it, in the x-z plane.
            let lift_dir = Vec3::new(a.sin(), 0.0, -a.cos());
            let scale = drag.abs() + lift.abs();
            assert!((f.dot(&dir) - drag).abs() <= 1e-13 * scale, "{k}");
            assert!((f.dot(&lift_dir) - lift).abs() <= 1e-13 * scale, "{k}");
        }
    }
}

#[test]
fn the_air_takes_energy_and_never_gives_it() {
    // Power of the air's forces on the body points, sum dF . (omega x s e1 - V)
    // = -F . V + omega . M, is never positive; the axial force points along the air's
    // axial velocity.
    let mut rng = Rng::new(21);
    for b in bodies() {
        for _ in 0..200 {
            let (v, w) = (rng.vec3(2.0), rng.vec3(60.0));
            let l = b.load_rotating(&v, &w, RHO, NU);
            let power = -l.force.dot(&v) + w.dot(&l.moment);
            assert!(power <= 1e-15 * l.force.norm() * v.norm(), "{power}");
            assert!(l.axial.x * v.x >= 0.0);
            // Moving the moment: about the far end of the axis.
            let end = Vec3::new(-0.5 * b.length, 0.0, 0.0);
            let m = l.moment_about(&Vec3::zeros(), &end);
            assert!(
                (m - (l.moment + (-end).cross(&l.force))).norm() <= 1e-15 * m.norm().max(1e-30)
            );
        }
    }
}

#[test]
fn a_pitching_body_in_still_air_has_the_exact_damping_moment() {
    // V = 0, omega = w e2: the slice at s sees w s e3, so the force cancels and
    // M_y = -int s f(s) ds = -2 q' w|w| [h^4 / 4 + (3 / 10) k h^(10/3)], q' = rho eta d / 2,
    // k = 10 (|w| d / nu)^(-2/3), h = L / 2 (White's C_dc = 1 + 10 Re^(-2/3)). The rule is
    // cut at s = 0; the |s|^(7/3) piece leaves Gauss-Legendre an end-point error of order
    // n^(-2 (7/3 + 1)) ~ 1e-6 at n = 8.
    for b in bodies() {
        for w in [5.0, -40.0] {
            let l = b.load_rotating(&Vec3::zeros(), &Vec3::new(0.0, w, 0.0), RHO, NU);
            let h = 0.5 * b.length;
            let qp = 0.5 * RHO * b.finite_length_factor * b.diameter;
            let k = 10.0 * (f64::abs(w) * b.diameter / NU).powf(-2.0 / 3.0);
            let exact = -2.0 * qp * w * w.abs() * (h.powi(4) / 4.0 + 0.3 * k * h.powf(10.0 / 3.0));
            assert!(
                (l.moment.y - exact).abs() <= 1e-5 * exact.abs(),
                "{} vs {exact}",
                l.moment.y
            );
            assert!(l.force.norm() <= 1e-13 * (exact / h).abs());
            // It damps the pitch rate.
            assert!(l.moment.y * w < 0.0);
        }
    }
}

#[test]
fn bad_bodies_and_inputs_are_typed_errors() {
    assert!(matches!(
        SlenderBody::new(0.0, 1e-3),
        Err(AeroError::InvalidBody {
            field: "body.length",
            ..
        })
    ));
    assert!(matches!(
        SlenderBody::new(1e-2, f64::NAN),
        Err(AeroError::InvalidBody {
            field: "body.diameter",
            ..
        })
    ));
    let b = bodies()[0];
    let z = Vec3::zeros();
    assert!(matches!(
        b.checked_load(&Vec3::new(f64::INFINITY, 0.0, 0.0), &z, RHO, NU),
        Err(AeroError::InvalidBody {
            field: "air_velocity",
            ..
        })
    ));
    assert!(matches!(
        b.checked_load(&z, &z, RHO, 0.0),
        Err(AeroError::InvalidBody { field: "nu", .. })
    ));
    let o = BodyAeroOptions {
        kinematic_viscosity: Some(-1.0),
        ..Default::default()
    };
    assert!(matches!(
        o.validate(),
        Err(AeroError::InvalidOption {
            field: "body.kinematic_viscosity",
            ..
        })
    ));
    // The viscosity: the option, else the insect's, else standard air.
    let monarch = Insect::monarch();
    assert_eq!(
        BodyAeroOptions::default().kinematic_viscosity_for(&monarch),
        NU
    );
    let fly = Insect::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/species/fruit_fly.toml"
    )))
    .unwrap();
    assert_eq!(
        BodyAeroOptions::default().kinematic_viscosity_for(&fly),
        1.789e-5 / 1.225
    );
}
