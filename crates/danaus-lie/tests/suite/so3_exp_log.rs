//! The exponential and logarithm of SO(3): round trips over the whole ball |w| <= pi,
//! including tiny angles and angles a hair below a half turn, against an independent
//! reference (the matrix power series) and the closed-form geometry of a rotation.

use super::common::{max_abs, rotation, rotation_vector, unit_axis};
use danaus_lie::{Mat3, Vec3, so3};
use proptest::prelude::*;
use std::f64::consts::PI;

const EPS: f64 = f64::EPSILON;

/// exp by its defining power series, sum_k hat(w)^k / k!, as an independent reference.
/// For |w| <= pi the largest term is below 5 and 40 terms leave a tail below 1e-20.
fn exp_series(w: &Vec3) -> Mat3 {
    let w_hat = so3::hat(w);
    let mut term = Mat3::identity();
    let mut sum = Mat3::identity();
    for k in 1..40 {
        term = term * w_hat / k as f64;
        sum += term;
    }
    sum
}

/// Relative (near 0) or absolute error of a logarithm, modulo the sign ambiguity of an
/// exact half turn: within 1e-13 of pi both `w` and `-w` (up to the round-off of the
/// sign test) are valid logarithms of the same rotation.
fn log_error(l: &Vec3, w: &Vec3) -> f64 {
    let e = (l - w).norm();
    if PI - w.norm() < 1e-13 {
        e.min((l + w).norm())
    } else {
        e
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn log_of_exp_is_identity(w in rotation_vector()) {
        let l = so3::log(&so3::exp(&w));
        // Relative accuracy: a few ulp of |w| at every angle (absolute 1e-300 floor for 0).
        prop_assert!(log_error(&l, &w) <= 8.0 * EPS * w.norm() + 1e-300,
            "w = {w:?}, log(exp(w)) = {l:?}, error {:e}", log_error(&l, &w));
    }

    #[test]
    fn exp_of_log_is_identity(r in rotation()) {
        let r2 = so3::exp(&so3::log(&r));
        prop_assert!(max_abs(&(r2 - r)) <= 8.0 * EPS, "error {:e}", max_abs(&(r2 - r)));
    }

    #[test]
    fn log_is_in_the_closed_ball_of_radius_pi(r in rotation()) {
        // |log R| <= pi up to the last ulp of pi.
        prop_assert!(so3::log(&r).norm() <= PI * (1.0 + 2.0 * EPS));
    }

    #[test]
    fn exp_matches_the_power_series(w in rotation_vector()) {
        let e = max_abs(&(so3::exp(&w) - exp_series(&w)));
        prop_assert!(e <= 2e-15, "error {e:e}");
    }

    #[test]
    fn exp_is_a_rotation_about_w(n in unit_axis(), t in super::common::angle(), u in unit_axis()) {
        let r = so3::exp(&(n * t));
        // Measured over 4e5 random cases (angles bunched at 0 and pi): at most 14 ulp
        // (Frobenius) from orthogonal, 2.2 ulp of axis motion and 45 ulp from the closed
        // form, all at t near pi where the (1 - cos t)/t^2 hat(w)^2 term is largest. The
        // bounds are twice that: a few ulp from orthogonal, the axis fixed, and a
        // perpendicular vector turned by exactly t, right-handed about n.
        prop_assert!(so3::orthogonality_error(&r) < 32.0 * EPS, "{:e}", so3::orthogonality_error(&r));
        prop_assert!((r.determinant() - 1.0).abs() < 16.0 * EPS);
        prop_assert!((r * n - n).norm() < 8.0 * EPS, "{:e}", (r * n - n).norm());
        let p = u - n * n.dot(&u);
        prop_assume!(p.norm() > 0.1); // else the reference direction is ill-conditioned
        let p = p.normalize();
        let expected = p * t.cos() + n.cross(&p) * t.sin();
        prop_assert!((r * p - expected).norm() < 96.0 * EPS, "{:e}", (r * p - expected).norm());
    }

    #[test]
    fn exp_is_a_one_parameter_group(w in rotation_vector(), s in -2.0f64..2.0, t in -2.0f64..2.0) {
        let lhs = so3::exp(&(w * s)) * so3::exp(&(w * t));
        prop_assert!(max_abs(&(lhs - so3::exp(&(w * (s + t))))) < 1e-14);
    }

    #[test]
    fn exp_inverse_is_transpose(w in rotation_vector()) {
        prop_assert!(max_abs(&(so3::exp(&-w) - so3::exp(&w).transpose())) <= 2.0 * EPS);
    }
}

#[test]
fn exact_zero_and_exact_half_turns() {
    assert_eq!(so3::exp(&Vec3::zeros()), Mat3::identity());
    assert_eq!(so3::log(&Mat3::identity()), Vec3::zeros());
    // Half turns built exactly (diagonal +-1), not through exp: 2 n n^T - I.
    for n in [
        Vec3::x(),
        Vec3::y(),
        Vec3::z(),
        -Vec3::z(),
        Vec3::new(1.0, 2.0, -2.0) / 3.0,
        Vec3::new(1.0, 1.0, 0.0).normalize(),
    ] {
        let r = n * n.transpose() * 2.0 - Mat3::identity();
        let w = so3::log(&r);
        assert!(
            (w.norm() - PI).abs() <= 2.0 * EPS * PI,
            "|w| = {}",
            w.norm()
        );
        assert!(
            (w / PI - n).norm().min((w / PI + n).norm()) < 4.0 * EPS,
            "axis {n:?} -> {w:?}"
        );
        assert!(max_abs(&(so3::exp(&w) - r)) < 4.0 * EPS);
    }
}

#[test]
fn log_picks_the_sign_of_the_axis_just_below_pi() {
    // Below pi by more than the round-off of the skew part, log(exp(w)) must return w,
    // not -w (both have the same symmetric part).
    for delta in [1e-12, 1e-9, 1e-6, 1e-3, 0.3, 0.46] {
        for n in [Vec3::new(0.3, -0.5, 0.81).normalize(), -Vec3::y()] {
            let w = n * (PI - delta);
            let l = so3::log(&so3::exp(&w));
            assert!(
                (l - w).norm() < 8.0 * EPS * PI,
                "delta {delta}: {l:?} vs {w:?}"
            );
        }
    }
}

/// Quantitative accuracy: max relative error |log(exp(w)) - w| / |w| and the relative
/// error of the skew part of exp(w) against w sin(t)/t, over 200 axes per angle. Printed
/// with `--nocapture`; these are the figures in docs/equations/danaus-lie.md.
#[test]
fn accuracy_table() {
    let axes: Vec<Vec3> = (0..200)
        .map(|i| {
            let f = i as f64;
            Vec3::new(
                (1.3 * f).sin(),
                (2.9 * f + 0.4).cos(),
                (0.7 * f - 1.1).sin(),
            )
            .normalize()
        })
        .collect();
    eprintln!("angle          max rel err log(exp(w))   max rel err vee(exp(w))");
    for (t, bound) in [
        (1e-12, 2.0),
        (1e-8, 2.0),
        (1e-4, 2.0),
        (0.1, 4.0),
        (1.0, 4.0),
        (2.0, 4.0),
        (2.69, 8.0),
        (3.0, 8.0),
        (PI - 1e-6, 8.0),
        (PI - 1e-9, 8.0),
    ] {
        let mut e_log = 0.0f64;
        let mut e_exp = 0.0f64;
        for n in &axes {
            let w = n * t;
            let r = so3::exp(&w);
            e_log = e_log.max((so3::log(&r) - w).norm() / t);
            let expect = w * (t.sin() / t);
            if t < 3.0 {
                e_exp = e_exp.max((so3::vee(&r) - expect).norm() / expect.norm());
            }
        }
        eprintln!("{t:<14.10} {e_log:<25.3e} {e_exp:.3e}");
        // log: 3 ulp at every angle (the axis formula switches at t = pi/2; switching at
        // cos t = -0.9 instead measured 5.5 ulp at t = 2.69).
        assert!(e_log <= 3.0 * EPS, "log at {t}: {e_log:e}");
        // exp: the skew part against w sin(t)/t, whose own round-off grows as sin t shrinks.
        assert!(e_exp <= bound * EPS, "exp at {t}: {e_exp:e}");
    }
}
