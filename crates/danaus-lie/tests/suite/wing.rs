//! The wing attitude maps of eqs. (3) and (6), their angular velocity maps (5) and (8)
//! and the angular acceleration, against finite differences along smooth angle
//! trajectories; the angle extraction round trip; left/right mirror symmetry; the sign
//! conventions of section II.B; and the errors at the psi = +-pi/2 singularity.

use super::common::{body_velocity_fd, max_abs, richardson};
use danaus_lie::so3::Axis;
use danaus_lie::wing::{self, WingAngles, WingSide};
use danaus_lie::{LieError, Mat3, Vec3, so3};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

const SIDES: [WingSide; 2] = [WingSide::Right, WingSide::Left];

/// A smooth angle trajectory: each angle `a0 + a1 sin(w t + p)`, with exact rates and
/// accelerations.
#[derive(Debug, Clone, Copy)]
struct Trajectory {
    mean: Vec3,
    amplitude: Vec3,
    phase: Vec3,
    omega: f64,
}

impl Trajectory {
    fn eval(&self, t: f64) -> [WingAngles; 3] {
        let (s, c) = (
            Vec3::from_fn(|i, _| (self.omega * t + self.phase[i]).sin()),
            Vec3::from_fn(|i, _| (self.omega * t + self.phase[i]).cos()),
        );
        let w = self.omega;
        [
            self.mean + self.amplitude.component_mul(&s),
            self.amplitude.component_mul(&c) * w,
            -self.amplitude.component_mul(&s) * (w * w),
        ]
        .map(|v| WingAngles::from_vector(&v))
    }
}

fn trajectory() -> impl Strategy<Value = Trajectory> {
    (
        (-1.0f64..1.0, -1.0f64..1.0, -0.5f64..0.5),
        (0.0f64..1.2, 0.0f64..1.2, 0.0f64..0.6),
        (0.0f64..6.3, 0.0f64..6.3, 0.0f64..6.3),
        0.5f64..3.0,
    )
        .prop_map(|(m, a, p, w)| Trajectory {
            mean: Vec3::new(m.0, m.1, m.2),
            amplitude: Vec3::new(a.0, a.1, a.2),
            phase: Vec3::new(p.0, p.1, p.2),
            omega: w,
        })
}

fn side() -> impl Strategy<Value = WingSide> {
    prop_oneof![Just(WingSide::Right), Just(WingSide::Left)]
}

/// Angles in the domain where the extraction is unique and well conditioned.
fn angles() -> impl Strategy<Value = WingAngles> {
    (
        -PI + 1e-9..PI - 1e-9,
        -PI + 1e-9..PI - 1e-9,
        -(FRAC_PI_2 - 1e-3)..(FRAC_PI_2 - 1e-3),
    )
        .prop_map(|(phi, theta, psi)| WingAngles::new(phi, theta, psi))
}

/// The smallest difference of two angles modulo 2 pi.
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

fn s_mirror() -> Mat3 {
    Mat3::from_diagonal(&Vec3::new(1.0, -1.0, 1.0))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn attitude_is_the_product_of_eq_3_and_eq_6(a in angles(), beta in -PI..PI) {
        // Eq. (3) and eq. (6) written out with the general exponential.
        let e = |k: usize, t: f64| so3::exp(&Vec3::ith(k, t));
        let q_r = e(1, beta) * e(0, a.phi) * e(2, -a.psi) * e(1, a.theta);
        let q_l = e(1, beta) * e(0, -a.phi) * e(2, a.psi) * e(1, a.theta);
        // Two chains of four rotations, each entry a sum of products: measured at most
        // 4.5 ulp apart over 4e5 cases; the bound is twice that.
        let tol = 9.0 * f64::EPSILON;
        prop_assert!(max_abs(&(wing::attitude(WingSide::Right, beta, &a) - q_r)) < tol);
        prop_assert!(max_abs(&(wing::attitude(WingSide::Left, beta, &a) - q_l)) < tol);
        for s in SIDES {
            prop_assert!(so3::check_rotation(&wing::attitude(s, beta, &a), 1e-14).is_ok());
        }
    }

    #[test]
    fn angular_velocity_matches_finite_differences_of_the_attitude(
        side in side(), traj in trajectory(), beta in -PI..PI, t in 0.0f64..3.0,
    ) {
        // Q^T dQ/dt = hat(Omega) (eqs. 4, 7), Omega from eq. (5) or (8).
        let q = |s: f64| wing::attitude(side, beta, &traj.eval(s)[0]);
        let [ang, rate, _] = traj.eval(t);
        let omega = wing::angular_velocity(side, &ang, &rate);
        let fd = richardson(|h| body_velocity_fd(q, t, h), 1e-4);
        prop_assert!((omega - fd).norm() < 1e-8, "Omega {omega:?} vs FD {fd:?}");
        // The same through the matrix derivative itself.
        let q_dot = richardson(|h| (q(t + h) - q(t - h)) / (2.0 * h), 1e-4);
        let lhs = q(t).transpose() * q_dot;
        prop_assert!(max_abs(&(lhs - so3::hat(&omega))) < 1e-8);
    }

    #[test]
    fn angular_acceleration_matches_finite_differences_of_the_velocity(
        side in side(), traj in trajectory(), t in 0.0f64..3.0,
    ) {
        let omega = |s: f64| {
            let [a, r, _] = traj.eval(s);
            wing::angular_velocity(side, &a, &r)
        };
        let fd = richardson(|h| (omega(t + h) - omega(t - h)) / (2.0 * h), 1e-4);
        let [a, r, acc] = traj.eval(t);
        let alpha = wing::angular_acceleration(side, &a, &r, &acc);
        prop_assert!((alpha - fd).norm() < 1e-8, "{alpha:?} vs {fd:?}");
        // And the map derivative alone against differences of the map.
        let map = |s: f64| wing::angular_velocity_map(side, &traj.eval(s)[0]);
        let fd_map = richardson(|h| (map(t + h) - map(t - h)) / (2.0 * h), 1e-4);
        prop_assert!(max_abs(&(wing::angular_velocity_map_derivative(side, &a, &r) - fd_map)) < 1e-8);
    }

    #[test]
    fn angles_round_trip_through_the_attitude(side in side(), a in angles(), beta in -PI..PI) {
        let q = wing::attitude(side, beta, &a);
        let b = wing::angles_from_attitude(side, beta, &q).unwrap();
        // Conditioning: phi and theta lose a factor 1/cos(psi) (<= 1e3 here).
        let tol = 1e-15 / a.psi.cos() * 8.0;
        prop_assert!(angle_diff(a.phi, b.phi) < tol, "phi {} -> {}", a.phi, b.phi);
        prop_assert!(angle_diff(a.theta, b.theta) < tol, "theta {} -> {}", a.theta, b.theta);
        prop_assert!((a.psi - b.psi).abs() < 1e-14, "psi {} -> {}", a.psi, b.psi);
        prop_assert!(b.psi.abs() < FRAC_PI_2 && b.phi.abs() <= PI && b.theta.abs() <= PI);
    }

    #[test]
    fn left_wing_is_the_mirror_of_the_right(a in angles(), beta in -PI..PI, u in (-1.0f64..1.0, -1.0f64..1.0)) {
        let q_r = wing::attitude(WingSide::Right, beta, &a);
        let q_l = wing::attitude(WingSide::Left, beta, &a);
        let s = s_mirror();
        prop_assert!(max_abs(&(q_l - s * q_r * s)) < 1e-15);
        prop_assert!(max_abs(&(wing::mirror(&q_r) - s * q_r * s)) == 0.0);
        prop_assert!(max_abs(&(wing::mirror(&q_l) - q_r)) < 1e-15);
        // A right-wing plate element (x, y, 0) in F_R and its left twin (x, -y, 0) in F_L
        // sit at mirror-image points of the body frame.
        let p_r = q_r * Vec3::new(u.0, u.1, 0.0);
        let p_l = q_l * Vec3::new(u.0, -u.1, 0.0);
        prop_assert!((p_l - s * p_r).norm() < 1e-15);
    }

    #[test]
    fn left_angular_velocity_is_the_mirror_of_the_right(a in angles(), r in angles(), acc in angles()) {
        let flip = Mat3::from_diagonal(&Vec3::new(-1.0, 1.0, -1.0));
        let om_r = wing::angular_velocity(WingSide::Right, &a, &r);
        let om_l = wing::angular_velocity(WingSide::Left, &a, &r);
        prop_assert!((om_l - flip * om_r).norm() < 1e-15);
        let al_r = wing::angular_acceleration(WingSide::Right, &a, &r, &acc);
        let al_l = wing::angular_acceleration(WingSide::Left, &a, &r, &acc);
        prop_assert!((al_l - flip * al_r).norm() < 1e-14);
    }

    #[test]
    fn map_determinant_is_minus_cos_psi(side in side(), a in angles()) {
        let d = wing::angular_velocity_map(side, &a).determinant();
        prop_assert!((d + a.psi.cos()).abs() < 1e-15, "det {d} vs -cos psi {}", -a.psi.cos());
    }

    #[test]
    fn angle_rates_invert_the_angular_velocity_map(side in side(), a in angles(), r in angles()) {
        let omega = wing::angular_velocity(side, &a, &r);
        let back = wing::angle_rates(side, &a, &omega).unwrap();
        let tol = 1e-14 / a.psi.cos();
        prop_assert!((back.to_vector() - r.to_vector()).norm() < tol * (1.0 + r.to_vector().norm()));
    }
}

#[test]
fn eq_5_and_eq_8_matrices_entrywise() {
    let a = WingAngles::new(0.3, 0.7, -0.2);
    let (st, ct) = a.theta.sin_cos();
    let (sp, cp) = a.psi.sin_cos();
    let eq5 = Mat3::new(cp * ct, 0.0, st, sp, 1.0, 0.0, cp * st, 0.0, -ct);
    let eq8 = Mat3::new(-cp * ct, 0.0, -st, sp, 1.0, 0.0, -cp * st, 0.0, ct);
    assert_eq!(wing::angular_velocity_map(WingSide::Right, &a), eq5);
    assert_eq!(wing::angular_velocity_map(WingSide::Left, &a), eq8);
}

#[test]
fn sign_conventions_of_section_2b() {
    // F_B: b_x to the head, b_y to the right wing, b_z ventral. Tips: +r_y and -l_y.
    let beta = 0.0;
    let small = 0.3;
    let tip = |side: WingSide, a: WingAngles| {
        let q = wing::attitude(side, beta, &a);
        match side {
            WingSide::Right => q * Vec3::y(),
            WingSide::Left => -(q * Vec3::y()),
        }
    };
    for side in SIDES {
        let y_sign = if side == WingSide::Right { 1.0 } else { -1.0 };
        // At rest the tip points sideways to its own side.
        assert!((tip(side, WingAngles::default()) - Vec3::y() * y_sign).norm() < 1e-15);
        // phi > 0: the tip moves ventral (+b_z).
        assert!(tip(side, WingAngles::new(small, 0.0, 0.0)).z > 0.1);
        // psi > 0: the tip moves toward the head (+b_x).
        assert!(tip(side, WingAngles::new(0.0, 0.0, small)).x > 0.1);
        // theta > 0: the leading edge (+r_x / +l_x) turns dorsal (-b_z).
        let le = wing::attitude(side, beta, &WingAngles::new(0.0, small, 0.0)) * Vec3::x();
        assert!(le.z < -0.1);
        // The wing normal points ventral at rest.
        assert_eq!(
            wing::attitude(side, beta, &WingAngles::default()) * Vec3::z(),
            Vec3::z()
        );
    }
    // beta > 0 when s_x . b_z < 0: the stroke-plane normal s_x = exp(beta e2^) e1.
    let s_x = so3::exp_axis(Axis::Y, 0.4) * Vec3::x();
    assert!(s_x.z < 0.0);
    // With psi = 0 the right tip stays in the stroke plane (the y-z plane of F_S).
    let q = wing::attitude(WingSide::Right, 0.4, &WingAngles::new(0.9, -0.5, 0.0));
    assert!((q * Vec3::y()).dot(&s_x).abs() < 1e-15);
}

#[test]
fn extraction_fails_clearly_at_the_singularity() {
    for side in SIDES {
        for psi in [FRAC_PI_2, -FRAC_PI_2] {
            let q = wing::attitude(side, 0.3, &WingAngles::new(0.2, 0.1, psi));
            match wing::angles_from_attitude(side, 0.3, &q) {
                Err(LieError::SingularDeviation { psi: p }) => {
                    assert!((p.abs() - FRAC_PI_2).abs() < 1e-8, "{p}");
                    let msg = LieError::SingularDeviation { psi: p }.to_string();
                    assert!(msg.contains("pi/2"), "{msg}");
                }
                other => panic!("expected SingularDeviation, got {other:?}"),
            }
            let a = WingAngles::new(0.2, 0.1, psi);
            assert!(matches!(
                wing::angle_rates(side, &a, &Vec3::new(1.0, 2.0, 3.0)),
                Err(LieError::SingularDeviation { .. })
            ));
        }
        // Just inside the domain it still works.
        let a = WingAngles::new(0.2, 0.1, FRAC_PI_2 - 1e-3);
        let q = wing::attitude(side, 0.3, &a);
        let b = wing::angles_from_attitude(side, 0.3, &q).unwrap();
        assert!((b.psi - a.psi).abs() < 1e-12);
    }
}

#[test]
fn extraction_rejects_non_finite_and_non_rotation_input() {
    let q = wing::attitude(WingSide::Right, 0.3, &WingAngles::new(0.2, 0.1, 0.05));
    let mut bad = q;
    bad[(2, 0)] = f64::NAN;
    for side in SIDES {
        let e = wing::angles_from_attitude(side, 0.3, &bad).unwrap_err();
        assert!(matches!(e, LieError::NotARotation { .. }) && e.to_string().contains("NaN"));
        let e = wing::angles_from_attitude(side, f64::INFINITY, &q).unwrap_err();
        assert!(matches!(e, LieError::NotARotation { .. }));
        // A stretched or reflected matrix is not an attitude.
        assert!(wing::angles_from_attitude(side, 0.3, &(q * 1.01)).is_err());
        assert!(wing::angles_from_attitude(side, 0.3, &-q).is_err());
    }
    // Non-finite angles to the inverse rate map.
    let a = WingAngles::new(f64::NAN, 0.0, 0.0);
    assert!(wing::angle_rates(WingSide::Right, &a, &Vec3::zeros()).is_err());
    let a = WingAngles::new(0.1, 0.0, 0.0);
    assert!(wing::angle_rates(WingSide::Right, &a, &Vec3::new(f64::NAN, 0.0, 0.0)).is_err());
}

#[test]
fn wing_angles_vector_round_trip() {
    let a = WingAngles::new(0.1, -0.2, 0.3);
    assert_eq!(a.to_vector(), Vec3::new(0.1, -0.2, 0.3));
    assert_eq!(WingAngles::from_vector(&a.to_vector()), a);
    assert_eq!(WingAngles::default(), WingAngles::new(0.0, 0.0, 0.0));
}
