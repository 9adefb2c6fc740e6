//! The hat and vee maps of eq. (2) and the adjoint identity.

use super::common::{max_abs, rotation};
use danaus_lie::{Mat3, Vec3, so3};
use proptest::prelude::*;

fn vec3() -> impl Strategy<Value = Vec3> {
    (-10.0f64..10.0, -10.0f64..10.0, -10.0f64..10.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn hat_is_the_cross_product(x in vec3(), y in vec3()) {
        prop_assert!((so3::hat(&x) * y - x.cross(&y)).norm() <= 1e-13);
    }

    #[test]
    fn hat_is_skew_and_vee_inverts_it(x in vec3()) {
        let h = so3::hat(&x);
        prop_assert_eq!(h.transpose(), -h);
        prop_assert_eq!(so3::vee(&h), x);
    }

    #[test]
    fn vee_reads_only_the_skew_part(x in vec3(), s in vec3()) {
        // A symmetric perturbation must not change vee, and hat(vee(m)) is the skew part.
        let sym = s * s.transpose() + Mat3::from_diagonal(&s);
        let m = so3::hat(&x) + sym;
        prop_assert!((so3::vee(&m) - x).norm() <= 1e-13);
        prop_assert!(max_abs(&(so3::hat(&so3::vee(&m)) - (m - m.transpose()) * 0.5)) <= 1e-13);
    }

    #[test]
    fn hat_conjugation_is_rotation_of_the_vector(r in rotation(), w in vec3()) {
        // R hat(w) R^T = hat(R w), i.e. the adjoint of SO(3) is R itself.
        let lhs = r * so3::hat(&w) * r.transpose();
        prop_assert!(max_abs(&(lhs - so3::hat(&(r * w)))) <= 1e-13);
        prop_assert_eq!(so3::adjoint(&r) * w, r * w);
    }

    #[test]
    fn hat_is_a_lie_algebra_morphism(x in vec3(), y in vec3()) {
        // [hat x, hat y] = hat(x cross y).
        let (hx, hy) = (so3::hat(&x), so3::hat(&y));
        prop_assert!(max_abs(&(hx * hy - hy * hx - so3::hat(&x.cross(&y)))) <= 1e-12);
    }
}

#[test]
fn hat_matches_eq_2_entrywise() {
    let h = so3::hat(&Vec3::new(1.0, 2.0, 3.0));
    let expected = Mat3::new(0.0, -3.0, 2.0, 3.0, 0.0, -1.0, -2.0, 1.0, 0.0);
    assert_eq!(h, expected);
}

#[test]
fn exp_axis_matches_exp_of_the_unit_vector() {
    for axis in [so3::Axis::X, so3::Axis::Y, so3::Axis::Z] {
        for t in [-3.0, -0.4, 0.0, 1e-9, 0.83, std::f64::consts::PI] {
            // 4e-16: two ulp of 1, the closed form against Rodrigues' sum of three terms.
            assert!(max_abs(&(so3::exp_axis(axis, t) - so3::exp(&(t * axis.unit())))) <= 4e-16);
        }
    }
}
