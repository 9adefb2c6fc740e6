//! The rotation group SO(3) and its Lie algebra so(3), identified with R^3 by the hat map.
//!
//! Conventions (paper section II.A): a rotation `R` maps a vector's representation from a
//! moving frame to a fixed one; kinematics are left-trivialised, `R_dot = R hat(Omega)`
//! (eq. 1). The Jacobians follow the same convention:
//!
//! - right Jacobian: `exp(w + d) ~ exp(w) exp(J_r(w) d)`,
//! - left Jacobian:  `exp(w + d) ~ exp(J_l(w) d) exp(w)`,
//!
//! so that a curve `R(t) = exp(w(t))` has body angular velocity `Omega = J_r(w) w_dot`.
//!
//! All functions are branch-stable: small-angle series are used where the closed forms
//! lose precision, and [`log`] is accurate both near the identity and near a half turn.

use crate::{LieError, Mat3, Vec3};

/// The hat map of eq. (2): `hat(x) y = x cross y`.
#[inline]
pub fn hat(x: &Vec3) -> Mat3 {
    Mat3::new(0.0, -x[2], x[1], x[2], 0.0, -x[0], -x[1], x[0], 0.0)
}

/// The vee map, the inverse of [`hat`] (eq. 2). Only the skew-symmetric part of `m` is
/// read: `vee(m) = vee((m - m^T)/2)`, which makes it robust to round-off.
#[inline]
pub fn vee(m: &Mat3) -> Vec3 {
    Vec3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// `sin(t)/t`, `(1 - cos t)/t^2` and `(t - sin t)/t^3` for `t = |w|`, each accurate to
/// round-off for every `t`, including `t -> 0`.
#[inline]
fn abc(theta: f64) -> (f64, f64, f64) {
    let t2 = theta * theta;
    if theta < 0.1 {
        // Taylor series; the first omitted term is below 1e-17 at t = 0.1.
        let a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0)));
        let b = 0.5 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0 * (1.0 - t2 / 90.0))));
        let c =
            (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0 * (1.0 - t2 / 110.0)))) / 6.0;
        (a, b, c)
    } else {
        let s = theta.sin();
        let h = (0.5 * theta).sin();
        let a = s / theta;
        let b = 2.0 * h * h / t2;
        let c = (theta - s) / (t2 * theta);
        (a, b, c)
    }
}

/// The coefficient `d(t) = 1/t^2 - (1 + cos t) / (2 t sin t)` of the inverse Jacobians.
#[inline]
fn d_inv(theta: f64) -> f64 {
    let t2 = theta * theta;
    if theta < 0.1 {
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1_209_600.0
    } else {
        1.0 / t2 - (1.0 + theta.cos()) / (2.0 * theta * theta.sin())
    }
}

/// The exponential map so(3) -> SO(3) (Rodrigues' formula),
/// `exp(hat(w)) = I + sin t/t hat(w) + (1 - cos t)/t^2 hat(w)^2`, `t = |w|`.
/// Accurate to round-off for tiny angles.
#[inline]
pub fn exp(w: &Vec3) -> Mat3 {
    let (a, b, _) = abc(w.norm());
    let w_hat = hat(w);
    Mat3::identity() + w_hat * a + w_hat * w_hat * b
}

/// Rotation by `angle` about the unit axis `e_k` (`k` = 0, 1, 2): `exp(angle hat(e_k))`,
/// the elementary factors of eqs. (3) and (6).
#[inline]
pub fn exp_axis(k: usize, angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    match k {
        0 => Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        1 => Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        2 => Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
        _ => panic!("exp_axis: axis index {k} is not 0, 1 or 2"),
    }
}

/// The logarithm SO(3) -> so(3), returning `w` with `|w| <= pi` and `exp(w) = r`.
///
/// The angle comes from `atan2(|vee(r - r^T)|/2, (tr r - 1)/2)`, accurate at every angle;
/// near a half turn the axis is read from the symmetric part of `r`, where the skew part
/// vanishes. The input is assumed to be a rotation (see [`check_rotation`]).
pub fn log(r: &Mat3) -> Vec3 {
    let v = vee(r); // sin(t) n
    let s = v.norm();
    let c = 0.5 * (r.trace() - 1.0);
    let theta = s.atan2(c);
    if c > -0.9 {
        // theta / sin(theta), with its series near 0.
        let k = if theta < 1e-4 {
            1.0 + theta * theta / 6.0
        } else {
            theta / theta.sin()
        };
        v * k
    } else {
        // Near pi: sym(r) = cos t I + (1 - cos t) n n^T.
        let sym = (r + r.transpose()) * 0.5;
        let nn = (sym - Mat3::identity() * c) / (1.0 - c);
        let k = (0..3)
            .max_by(|&i, &j| nn[(i, i)].total_cmp(&nn[(j, j)]))
            .unwrap_or(0);
        let mut n: Vec3 = nn.column(k).into_owned() / nn[(k, k)].max(0.0).sqrt();
        n /= n.norm();
        if n.dot(&v) < 0.0 {
            n = -n;
        }
        n * theta
    }
}

/// The right Jacobian of the exponential: `exp(w + d) ~ exp(w) exp(J_r(w) d)`,
/// `J_r = I - (1 - cos t)/t^2 hat(w) + (t - sin t)/t^3 hat(w)^2`.
#[inline]
pub fn right_jacobian(w: &Vec3) -> Mat3 {
    let (_, b, c) = abc(w.norm());
    let w_hat = hat(w);
    Mat3::identity() - w_hat * b + w_hat * w_hat * c
}

/// The left Jacobian of the exponential: `exp(w + d) ~ exp(J_l(w) d) exp(w)`,
/// `J_l = I + (1 - cos t)/t^2 hat(w) + (t - sin t)/t^3 hat(w)^2 = J_r(-w)`.
#[inline]
pub fn left_jacobian(w: &Vec3) -> Mat3 {
    let (_, b, c) = abc(w.norm());
    let w_hat = hat(w);
    Mat3::identity() + w_hat * b + w_hat * w_hat * c
}

/// The inverse of [`right_jacobian`], `I + 1/2 hat(w) + d(t) hat(w)^2` with
/// `d = 1/t^2 - (1 + cos t)/(2 t sin t)`; singular at `|w| = 2 pi`.
#[inline]
pub fn right_jacobian_inverse(w: &Vec3) -> Mat3 {
    let d = d_inv(w.norm());
    let w_hat = hat(w);
    Mat3::identity() + w_hat * 0.5 + w_hat * w_hat * d
}

/// The inverse of [`left_jacobian`], `I - 1/2 hat(w) + d(t) hat(w)^2`.
#[inline]
pub fn left_jacobian_inverse(w: &Vec3) -> Mat3 {
    let d = d_inv(w.norm());
    let w_hat = hat(w);
    Mat3::identity() - w_hat * 0.5 + w_hat * w_hat * d
}

/// The nearest rotation to `m` in the Frobenius norm (polar factor, by SVD), with the
/// determinant forced to +1. Used to repair round-off, not to hide integration error.
pub fn orthonormalize(m: &Mat3) -> Mat3 {
    let svd = m.svd(true, true);
    // Both factors are requested above, so they are present.
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return *m;
    };
    let mut r = u * v_t;
    if r.determinant() < 0.0 {
        let mut u = u;
        u.column_mut(2).neg_mut();
        r = u * v_t;
    }
    r
}

/// The orthogonality defect `|r^T r - I|` (Frobenius norm).
#[inline]
pub fn orthogonality_error(r: &Mat3) -> f64 {
    (r.transpose() * r - Mat3::identity()).norm()
}

/// Checks that `r` is a finite rotation matrix to within `tol` in orthogonality and
/// determinant.
pub fn check_rotation(r: &Mat3, tol: f64) -> Result<(), LieError> {
    if r.iter().any(|x| !x.is_finite()) {
        return Err(LieError::NotARotation {
            reason: "an entry is NaN or infinite".into(),
        });
    }
    let e = orthogonality_error(r);
    if e > tol {
        return Err(LieError::NotARotation {
            reason: format!("|R^T R - I| = {e:.3e} exceeds {tol:.1e}"),
        });
    }
    let d = r.determinant();
    if (d - 1.0).abs() > tol.max(1e-12) * 3.0 {
        return Err(LieError::NotARotation {
            reason: format!("det R = {d} is not +1"),
        });
    }
    Ok(())
}

/// The adjoint of SO(3) on so(3) ~ R^3: `Ad_R w = R w`, i.e. `R hat(w) R^T = hat(R w)`.
#[inline]
pub fn adjoint(r: &Mat3) -> Mat3 {
    *r
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn hat_is_cross_product() {
        let x = Vec3::new(0.3, -1.2, 2.0);
        let y = Vec3::new(-0.7, 0.4, 0.9);
        assert_relative_eq!(hat(&x) * y, x.cross(&y), epsilon = 1e-15);
        assert_relative_eq!(vee(&hat(&x)), x, epsilon = 0.0);
    }

    #[test]
    fn exp_axis_matches_exp() {
        for k in 0..3 {
            let mut w = Vec3::zeros();
            w[k] = 0.83;
            assert_relative_eq!(exp_axis(k, 0.83), exp(&w), epsilon = 1e-15);
        }
    }

    #[test]
    fn log_at_exactly_pi() {
        for axis in [
            Vec3::x(),
            Vec3::y(),
            Vec3::z(),
            Vec3::new(1.0, 2.0, -2.0) / 3.0,
        ] {
            let w = axis * std::f64::consts::PI;
            let r = exp(&w);
            let w2 = log(&r);
            assert_relative_eq!(exp(&w2), r, epsilon = 1e-14);
            assert_relative_eq!(w2.norm(), std::f64::consts::PI, epsilon = 1e-14);
        }
    }

    #[test]
    fn orthonormalize_repairs() {
        let r = exp(&Vec3::new(0.4, 0.5, -0.1));
        let noisy = r + Mat3::from_element(1e-6);
        let fixed = orthonormalize(&noisy);
        assert!(orthogonality_error(&fixed) < 1e-14);
        assert!((fixed - r).norm() < 1e-5);
        assert!(check_rotation(&fixed, 1e-12).is_ok());
        assert!(check_rotation(&noisy, 1e-12).is_err());
    }
}
