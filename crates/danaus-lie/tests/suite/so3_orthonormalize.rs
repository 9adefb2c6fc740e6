//! Re-orthonormalisation (nearest rotation) and the rotation checks.

use super::common::{max_abs, rotation, rotation_vector};
use danaus_lie::{LieError, Mat3, Vec3, so3};
use proptest::prelude::*;

fn noise(scale: f64) -> impl Strategy<Value = Mat3> {
    proptest::collection::vec(-1.0f64..1.0, 9).prop_map(move |v| Mat3::from_iterator(v) * scale)
}

/// `|m - r|_F` for a candidate rotation `r`.
fn dist(m: &Mat3, r: &Mat3) -> f64 {
    (m - r).norm()
}

/// First-order optimality of `r` as the rotation nearest to `m` in the Frobenius norm:
/// `d/de |m - r exp(e hat(k))|^2 = 0` for all k, i.e. `r^T m` is symmetric; and second
/// order: no small rotation of `r` gets closer.
fn assert_nearest(m: &Mat3, r: &Mat3) {
    let a = r.transpose() * m;
    let skew = max_abs(&(a - a.transpose()));
    assert!(
        skew < 1e-12 * (1.0 + max_abs(m)),
        "r^T m not symmetric: {skew:e}"
    );
    let d0 = dist(m, r);
    for k in 0..3 {
        for s in [-1e-3, 1e-3] {
            let rk = r * so3::exp(&Vec3::ith(k, s));
            assert!(dist(m, &rk) >= d0 - 1e-14, "a rotated candidate is closer");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn orthonormalize_repairs_a_perturbed_rotation(r in rotation(), e in noise(1e-6)) {
        let m = r + e;
        let q = so3::orthonormalize(&m);
        prop_assert!(so3::orthogonality_error(&q) < 1e-14);
        prop_assert!((q.determinant() - 1.0).abs() < 1e-14);
        prop_assert!(so3::check_rotation(&q, 1e-13).is_ok());
        // Within the perturbation of the original, and the nearest rotation to m.
        prop_assert!(max_abs(&(q - r)) < 3e-6);
        assert_nearest(&m, &q);
    }

    #[test]
    fn orthonormalize_keeps_a_rotation(r in rotation()) {
        // A rotation from exp is up to ~14 ulp from orthogonal, so the nearest rotation
        // may move it by half that: measured at most 8.0 ulp per entry over 4e5 cases.
        let e = max_abs(&(so3::orthonormalize(&r) - r));
        prop_assert!(e < 16.0 * f64::EPSILON, "{e:e}");
    }

    #[test]
    fn orthonormalize_finds_the_nearest_rotation_of_a_rough_matrix(
        r in rotation(),
        e in noise(0.3),
        s in (0.5f64..2.0, 0.5f64..2.0, 0.5f64..2.0),
    ) {
        // A rotation times a stretch plus noise: a matrix far from orthogonal.
        let m = r * Mat3::from_diagonal(&Vec3::new(s.0, s.1, s.2)) + e;
        let q = so3::orthonormalize(&m);
        prop_assert!(so3::check_rotation(&q, 1e-13).is_ok());
        assert_nearest(&m, &q);
    }

    #[test]
    fn orthonormalize_of_a_reflection_gives_the_nearest_rotation(
        r in rotation(),
        s in (0.5f64..2.0, 0.5f64..2.0, 0.5f64..2.0),
    ) {
        // m = r diag(s0, s1, s2) diag(1, 1, -1) has det < 0. Its SVD is U = r,
        // Sigma = diag(s), V^T = diag(1, 1, -1), and the nearest rotation is
        // U diag(f) V^T with f = -1 at the smallest singular value and +1 elsewhere.
        let m = r * Mat3::from_diagonal(&Vec3::new(s.0, s.1, -s.2));
        prop_assert!(m.determinant() < 0.0);
        let q = so3::orthonormalize(&m);
        prop_assert!(so3::check_rotation(&q, 1e-13).is_ok());
        assert_nearest(&m, &q);
        let sv = Vec3::new(s.0, s.1, s.2);
        let i_min = sv.imin();
        let mut sorted = [s.0, s.1, s.2];
        sorted.sort_by(f64::total_cmp);
        if sorted[1] - sorted[0] > 1e-3 {
            let mut f = Vec3::new(1.0, 1.0, 1.0);
            f[i_min] = -1.0;
            let expected = r * Mat3::from_diagonal(&f) * Mat3::from_diagonal(&Vec3::new(1.0, 1.0, -1.0));
            prop_assert!(max_abs(&(q - expected)) < 1e-10, "{q} vs {expected}");
        }
    }

    #[test]
    fn check_rotation_rejects_a_reflection(w in rotation_vector()) {
        let m = -so3::exp(&w);
        let res = so3::check_rotation(&m, 1e-9);
        prop_assert!(matches!(res, Err(LieError::NotARotation { .. })), "{:?}", res);
    }
}

#[test]
fn orthonormalize_of_minus_identity_is_a_half_turn() {
    let q = so3::orthonormalize(&-Mat3::identity());
    assert!(so3::check_rotation(&q, 1e-14).is_ok());
    // Every half turn is at the same (minimal) distance 2 from -I.
    assert!((dist(&-Mat3::identity(), &q) - 2.0).abs() < 1e-14);
}

#[test]
fn orthonormalize_of_non_finite_input_is_reported() {
    let mut m = Mat3::identity();
    m[(1, 2)] = f64::NAN;
    assert!(so3::try_orthonormalize(&m).is_err());
    assert!(so3::orthonormalize(&m).iter().all(|x| x.is_nan()));
    m[(1, 2)] = f64::INFINITY;
    assert!(so3::try_orthonormalize(&m).is_err());
    assert!(so3::try_orthonormalize(&Mat3::identity()).is_ok());
}

#[test]
fn check_rotation_errors_name_the_cause() {
    let r = so3::exp(&Vec3::new(0.3, -0.2, 0.9));
    assert!(so3::check_rotation(&r, 1e-14).is_ok());

    let mut nan = r;
    nan[(0, 1)] = f64::NAN;
    let e = so3::check_rotation(&nan, 1e-9).unwrap_err();
    assert!(e.to_string().contains("NaN"), "{e}");

    let stretched = r * 1.001;
    let e = so3::check_rotation(&stretched, 1e-6).unwrap_err();
    assert!(e.to_string().contains("R^T R - I"), "{e}");
    // ... but it passes a tolerance looser than its defect.
    assert!(so3::check_rotation(&stretched, 1e-2).is_ok());

    let e = so3::check_rotation(&-r, 1e-6).unwrap_err();
    assert!(e.to_string().contains("det"), "{e}");

    // A tolerance that is NaN or negative cannot be met.
    assert!(so3::check_rotation(&r, f64::NAN).is_err());
    assert!(so3::check_rotation(&r, -1.0).is_err());
}

#[test]
fn orthogonality_error_measures_the_defect() {
    let r = so3::exp(&Vec3::new(0.1, 0.2, 0.3));
    assert!(so3::orthogonality_error(&r) < 1e-15);
    // (1 + e)^2 - 1 on each diagonal entry of R^T R: Frobenius norm sqrt(3) (2e + e^2).
    let e = 1e-3;
    let expected = 3f64.sqrt() * (2.0 * e + e * e);
    assert!((so3::orthogonality_error(&(r * (1.0 + e))) - expected).abs() < 1e-12);
}
