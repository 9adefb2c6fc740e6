//! The left and right Jacobians of the exponential and their inverses, against central
//! finite differences of exp and log, at ordinary, tiny and near-half-turn angles.

use super::common::{body_velocity_fd, max_abs, rotation_vector, unit_axis};
use danaus_lie::{Mat3, Vec3, so3};
use proptest::prelude::*;
use std::f64::consts::PI;

const H: f64 = 1e-5;

/// Column k of the right Jacobian by central differences of the group:
/// `exp(w)^T exp(w + h e_k) ~ exp(J_r h e_k)`.
fn right_jacobian_fd(w: &Vec3) -> Mat3 {
    let r_t = so3::exp(w).transpose();
    let mut j = Mat3::zeros();
    for k in 0..3 {
        let e = Vec3::ith(k, H);
        let plus = so3::log(&(r_t * so3::exp(&(w + e))));
        let minus = so3::log(&(r_t * so3::exp(&(w - e))));
        j.set_column(k, &((plus - minus) / (2.0 * H)));
    }
    j
}

/// Column k of the left Jacobian: `exp(w + h e_k) exp(w)^T ~ exp(J_l h e_k)`.
fn left_jacobian_fd(w: &Vec3) -> Mat3 {
    let r_t = so3::exp(w).transpose();
    let mut j = Mat3::zeros();
    for k in 0..3 {
        let e = Vec3::ith(k, H);
        let plus = so3::log(&(so3::exp(&(w + e)) * r_t));
        let minus = so3::log(&(so3::exp(&(w - e)) * r_t));
        j.set_column(k, &((plus - minus) / (2.0 * H)));
    }
    j
}

/// Column k of the inverse right Jacobian from the logarithm:
/// `log(exp(w) exp(h e_k)) ~ w + J_r^{-1} h e_k` (valid for |w| < pi).
fn right_jacobian_inverse_fd(w: &Vec3) -> Mat3 {
    let r = so3::exp(w);
    let mut j = Mat3::zeros();
    for k in 0..3 {
        let e = Vec3::ith(k, H);
        let plus = so3::log(&(r * so3::exp(&e)));
        let minus = so3::log(&(r * so3::exp(&-e)));
        j.set_column(k, &((plus - minus) / (2.0 * H)));
    }
    j
}

/// Rotation vectors away from the cut locus |w| = pi, where log (not the Jacobians)
/// jumps, so that the log-based differences are valid; tiny angles included.
fn inner_rotation_vector() -> impl Strategy<Value = Vec3> {
    (
        unit_axis(),
        prop_oneof![
            (-12.0f64..-2.0).prop_map(|e| 10f64.powf(e)),
            0.0f64..(PI - 0.01)
        ],
    )
        .prop_map(|(n, t)| n * t)
}

/// Rotation vectors on the whole ball where the Jacobians are invertible, |w| < 2 pi.
fn wide_rotation_vector() -> impl Strategy<Value = Vec3> {
    (unit_axis(), 0.0f64..(2.0 * PI - 0.5)).prop_map(|(n, t)| n * t)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn right_jacobian_matches_finite_differences(w in inner_rotation_vector()) {
        let e = max_abs(&(so3::right_jacobian(&w) - right_jacobian_fd(&w)));
        prop_assert!(e < 1e-8, "|w| = {}, error {e:e}", w.norm());
    }

    #[test]
    fn left_jacobian_matches_finite_differences(w in inner_rotation_vector()) {
        let e = max_abs(&(so3::left_jacobian(&w) - left_jacobian_fd(&w)));
        prop_assert!(e < 1e-8, "|w| = {}, error {e:e}", w.norm());
    }

    #[test]
    fn right_jacobian_inverse_matches_finite_differences_of_log(w in inner_rotation_vector()) {
        let e = max_abs(&(so3::right_jacobian_inverse(&w) - right_jacobian_inverse_fd(&w)));
        prop_assert!(e < 1e-7, "|w| = {}, error {e:e}", w.norm());
    }

    #[test]
    fn jacobians_beyond_pi_match_finite_differences(n in unit_axis(), t in PI..(2.0 * PI - 0.5)) {
        // The curve through exp is smooth past pi even though log is not; the small
        // relative rotations stay far from pi, so the log-based difference is valid.
        let w = n * t;
        prop_assert!(max_abs(&(so3::right_jacobian(&w) - right_jacobian_fd(&w))) < 1e-8);
        prop_assert!(max_abs(&(so3::left_jacobian(&w) - left_jacobian_fd(&w))) < 1e-8);
    }

    #[test]
    fn inverse_jacobians_invert(w in rotation_vector()) {
        // |w| <= pi, including tiny angles and angles a hair below pi.
        let i = Mat3::identity();
        let er = max_abs(&(so3::right_jacobian_inverse(&w) * so3::right_jacobian(&w) - i));
        let el = max_abs(&(so3::left_jacobian_inverse(&w) * so3::left_jacobian(&w) - i));
        let er2 = max_abs(&(so3::right_jacobian(&w) * so3::right_jacobian_inverse(&w) - i));
        prop_assert!(er.max(el).max(er2) < 4e-15, "|w| = {}, errors {er:e} {el:e}", w.norm());
    }

    #[test]
    fn inverse_jacobians_invert_up_to_two_pi(w in wide_rotation_vector()) {
        // The condition number grows like 1/(2 pi - |w|); at |w| = 2 pi - 0.5 it is ~30.
        let i = Mat3::identity();
        let er = max_abs(&(so3::right_jacobian_inverse(&w) * so3::right_jacobian(&w) - i));
        let el = max_abs(&(so3::left_jacobian_inverse(&w) * so3::left_jacobian(&w) - i));
        prop_assert!(er.max(el) < 1e-13, "|w| = {}, errors {er:e} {el:e}", w.norm());
    }

    #[test]
    fn jacobian_identities(w in wide_rotation_vector()) {
        // J_l(w) = J_r(-w) = J_r(w)^T and exp(w) J_r(w) = J_l(w).
        let jr = so3::right_jacobian(&w);
        let jl = so3::left_jacobian(&w);
        prop_assert!(max_abs(&(jl - so3::right_jacobian(&-w))) < 1e-15);
        prop_assert!(max_abs(&(jl - jr.transpose())) < 1e-15);
        prop_assert!(max_abs(&(so3::exp(&w) * jr - jl)) < 1e-14);
        prop_assert!(max_abs(&(so3::left_jacobian_inverse(&w)
            - so3::right_jacobian_inverse(&w).transpose())) < 1e-15);
    }

    #[test]
    fn body_velocity_of_exp_curve_is_right_jacobian_times_rate(
        w0 in rotation_vector(),
        w1 in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
        w2 in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
    ) {
        // R(t) = exp(w(t)), w(t) = w0 + t w1 + t^2 w2: R^T R_dot = hat(J_r(w) w_dot) (eq. 1).
        let (w1, w2) = (Vec3::new(w1.0, w1.1, w1.2), Vec3::new(w2.0, w2.1, w2.2));
        let w = |t: f64| w0 + w1 * t + w2 * (t * t);
        let t = 0.0;
        let omega = so3::right_jacobian(&w(t)) * (w1 + w2 * (2.0 * t));
        let fd = body_velocity_fd(|s| so3::exp(&w(s)), t, 1e-5);
        prop_assert!((omega - fd).norm() < 1e-8, "error {:e}", (omega - fd).norm());
        // And the spatial velocity R_dot R^T = hat(J_l(w) w_dot).
        let r = so3::exp(&w(t));
        prop_assert!((r * omega - so3::left_jacobian(&w(t)) * (w1 + w2 * (2.0 * t))).norm() < 1e-14);
    }
}

#[test]
fn jacobians_at_zero_are_identity() {
    let z = Vec3::zeros();
    for j in [
        so3::right_jacobian(&z),
        so3::left_jacobian(&z),
        so3::right_jacobian_inverse(&z),
        so3::left_jacobian_inverse(&z),
    ] {
        assert_eq!(j, Mat3::identity());
    }
}

/// The inverse Jacobian's coefficient `1/t^2 - (1 + cos t)/(2 t sin t)` cancels
/// catastrophically in `1 + cos t` near pi; this pins the accuracy there.
#[test]
fn inverse_jacobian_is_accurate_just_below_pi() {
    let n = Vec3::new(0.48, -0.6, 0.64);
    let mut worst = 0.0f64;
    for k in 0..=40 {
        let delta = 10f64.powf(-3.0 - 0.3 * k as f64);
        let w = n * (PI - delta);
        let e = max_abs(
            &(so3::right_jacobian_inverse(&w) * so3::right_jacobian(&w) - Mat3::identity()),
        );
        worst = worst.max(e);
    }
    eprintln!("max |J_r^-1 J_r - I| for pi - |w| in [1e-15, 1e-3]: {worst:.3e}");
    assert!(worst < 4e-15, "{worst:e}");
}

/// The series/closed-form switch points of the coefficients must be seamless: J_r and
/// J_r^-1 are compared with a reference from their power series (which converge on the
/// whole range used) across the switch region.
#[test]
fn jacobians_are_seamless_across_series_thresholds() {
    // (1 - cos t)/t^2, (t - sin t)/t^3 and 1/t^2 - cot(t/2)/(2t) by their power series.
    fn b_ref(t: f64) -> f64 {
        let (mut term, mut sum) = (0.5, 0.0);
        for n in 0..30 {
            sum += term;
            term *= -t * t / (((2 * n + 3) * (2 * n + 4)) as f64);
        }
        sum
    }
    fn c_ref(t: f64) -> f64 {
        let (mut term, mut sum) = (1.0 / 6.0, 0.0);
        for n in 0..30 {
            sum += term;
            term *= -t * t / (((2 * n + 4) * (2 * n + 5)) as f64);
        }
        sum
    }
    fn d_ref(t: f64) -> f64 {
        // sum_n |B_2n| t^(2n-2) / (2n)!, Bernoulli numbers B_2 .. B_24 (tail < 1e-18 at 1.2).
        let b = [
            1.0 / 6.0,
            1.0 / 30.0,
            1.0 / 42.0,
            1.0 / 30.0,
            5.0 / 66.0,
            691.0 / 2730.0,
            7.0 / 6.0,
            3617.0 / 510.0,
            43867.0 / 798.0,
            174611.0 / 330.0,
            854513.0 / 138.0,
            236364091.0 / 2730.0,
        ];
        let mut fact = 1.0;
        let mut sum = 0.0;
        for (i, bn) in b.iter().enumerate() {
            let n = i + 1;
            fact *= ((2 * n - 1) * (2 * n)) as f64;
            sum += bn / fact * t.powi(2 * n as i32 - 2);
        }
        sum
    }
    let n = Vec3::new(2.0, -1.0, 2.0) / 3.0;
    let mut worst = (0.0f64, 0.0f64);
    for k in 0..=200 {
        let t = 1e-3 + k as f64 * (1.2 - 1e-3) / 200.0;
        let w = n * t;
        let w_hat = so3::hat(&w);
        // Entrywise relative error of the matrices (the axis is chosen so that no entry
        // cancels to near zero).
        let jr_ref = Mat3::identity() - w_hat * b_ref(t) + w_hat * w_hat * c_ref(t);
        let ji_ref = Mat3::identity() + w_hat * 0.5 + w_hat * w_hat * d_ref(t);
        let rel = |m: &Mat3, r: &Mat3| (m - r).zip_map(r, |d, x| d.abs() / x.abs()).max();
        let e_jr = rel(&so3::right_jacobian(&w), &jr_ref);
        let e_ji = rel(&so3::right_jacobian_inverse(&w), &ji_ref);
        worst = (worst.0.max(e_jr), worst.1.max(e_ji));
    }
    eprintln!(
        "max entrywise rel err of J_r: {:.3e}, of J_r^-1: {:.3e}",
        worst.0, worst.1
    );
    assert!(
        worst.0 < 4.0 * f64::EPSILON && worst.1 < 4.0 * f64::EPSILON,
        "{worst:?}"
    );
}
