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

/// The vee map of section II.A, the inverse of [`hat`] (eq. 2). Only the skew-symmetric part of `m` is
/// read: `vee(m) = vee((m - m^T)/2)`, which makes it robust to round-off.
#[inline]
pub fn vee(m: &Mat3) -> Vec3 {
    Vec3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// `sin(t)/t`, `(1 - cos t)/t^2` and `(t - sin t)/t^3` for `t = |w|`, each to a few ulp
/// at every `t >= 0`, including `t -> 0`.
///
/// The first two have no cancellation in closed form (the second is written with the
/// half angle, `2 sin^2(t/2)/t^2`) and switch to their Taylor series only below 0.1, where
/// the closed forms would divide 0 by 0 at `t = 0`. The third cancels in `t - sin t` with
/// a relative error of about `6 eps / t^2`, so its series is used up to `t = 1`.
#[inline]
fn abc(theta: f64) -> (f64, f64, f64) {
    let t2 = theta * theta;
    let (a, b) = if theta < 0.1 {
        // Taylor series; the first omitted terms are below 3e-18 at t = 0.1.
        let a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0)));
        let b = 0.5 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0 * (1.0 - t2 / 90.0))));
        (a, b)
    } else {
        let h = (0.5 * theta).sin();
        (theta.sin() / theta, 2.0 * h * h / t2)
    };
    let c = if theta < 1.0 {
        // sum_n (-1)^n t^(2n) / (2n + 3)!, n = 0..8; the omitted term is below 1e-19.
        let mut c = 0.0;
        for n in (0..=8u32).rev() {
            c = 1.0 / f64::from((2 * n + 2) * (2 * n + 3)) * (1.0 - t2 * c);
        }
        c
    } else {
        (theta - theta.sin()) / (t2 * theta)
    };
    (a, b, c)
}

/// The coefficient `d(t) = 1/t^2 - (1 + cos t) / (2 t sin t) = (1 - (t/2) cot(t/2)) / t^2`
/// of the inverse Jacobians (`d(0) = 1/12`, singular at `t = 2 pi`).
///
/// The closed form is evaluated with the half angle, `1/t^2 - cot(t/2)/(2t)`: the
/// full-angle form loses up to 1e-8 absolute near `t = pi`, where `1 + cos t` cancels.
/// The closed form still cancels (relative error about `12 eps / t^2`), so below 1 the
/// series `sum_n |B_2n| t^(2n-2) / (2n)!` (Bernoulli numbers, 12 terms) is used.
#[inline]
fn d_inv(theta: f64) -> f64 {
    // |B_2n| / (2n)! for n = 1..12 (the n = 13 term is below 4e-21 at t = 1).
    const COEF: [f64; 12] = [
        8.333_333_333_333_333e-2,
        1.388_888_888_888_889e-3,
        3.306_878_306_878_307e-5,
        8.267_195_767_195_768e-7,
        2.087_675_698_786_81e-8,
        5.284_190_138_687_493e-10,
        1.338_253_653_068_467_9e-11,
        3.389_680_296_322_582_7e-13,
        8.586_062_056_277_845e-15,
        2.174_868_698_558_062e-16,
        5.509_002_828_360_229_5e-18,
        1.395_446_468_581_252_2e-19,
    ];
    let t2 = theta * theta;
    if theta < 1.0 {
        COEF.iter().rev().fold(0.0, |acc, &k| acc * t2 + k)
    } else {
        let h = 0.5 * theta;
        1.0 / t2 - h.cos() / (2.0 * theta * h.sin())
    }
}

/// The exponential map so(3) -> SO(3) (Rodrigues' formula),
/// `exp(hat(w)) = I + sin t/t hat(w) + (1 - cos t)/t^2 hat(w)^2`, `t = |w|`: the flow of
/// eq. (1), `R(t) = R(0) exp(t Omega)` for a constant body angular velocity `Omega`, and
/// the elementary factors of eqs. (3) and (6). Within a few ulp of the matrix power
/// series at every angle, tiny ones included (measured: at most 2e-15 per entry).
#[inline]
pub fn exp(w: &Vec3) -> Mat3 {
    let (a, b, _) = abc(w.norm());
    let w_hat = hat(w);
    Mat3::identity() + w_hat * a + w_hat * w_hat * b
}

/// A coordinate axis `e1`, `e2`, `e3` of a frame (the `b_x`, `b_y`, `b_z` of section II):
/// the axes of the elementary rotations of eqs. (3) and (6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// `e1`, the first axis (`b_x`, forward on the thorax).
    X,
    /// `e2`, the second axis (`b_y`, to the right wing; the pitch axis).
    Y,
    /// `e3`, the third axis (`b_z`, ventral).
    Z,
}

impl Axis {
    /// The unit vector `e_k` of this axis.
    #[inline]
    pub fn unit(self) -> Vec3 {
        match self {
            Axis::X => Vec3::x(),
            Axis::Y => Vec3::y(),
            Axis::Z => Vec3::z(),
        }
    }
}

/// Rotation by `angle` about a coordinate axis `e_k`: `exp(angle hat(e_k))`, the
/// elementary factors of eqs. (3) and (6), in closed form (equal to
/// `exp(&(angle * axis.unit()))` to an ulp).
///
/// ```
/// use danaus_lie::so3::{self, Axis};
/// let r = so3::exp_axis(Axis::Y, 0.3); // a pitch-up by 0.3 rad
/// assert!((r - so3::exp(&(0.3 * Axis::Y.unit()))).norm() < 1e-15);
/// assert!((so3::log(&r) - 0.3 * Axis::Y.unit()).norm() < 1e-15);
/// ```
#[inline]
pub fn exp_axis(axis: Axis, angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    match axis {
        Axis::X => Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        Axis::Y => Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        Axis::Z => Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
    }
}

/// The logarithm SO(3) -> so(3), the inverse of [`exp`] (and so of eq. (1)'s
/// `R = exp(hat(w))` parameterisation): returns `w` with `|w| <= pi` (to the last ulp of
/// pi) and `exp(w) = r`.
///
/// The angle comes from `atan2(|vee(r)|, (tr r - 1)/2)`, accurate at every angle. The axis
/// is read from the skew part `vee(r) = sin(t) n` while `cos t > 0` (`t < pi/2`) and from
/// the symmetric part `(r + r^T)/2 - cos t I = (1 - cos t) n n^T` beyond, with its sign
/// from the skew part; each formula is used where it is best conditioned, so that
/// `|log(exp(w)) - w| <= 2 eps |w|` over the whole ball (measured, see the crate docs).
/// At an exact half turn both `+-pi n` are valid; the sign is then that of the round-off
/// in the skew part. The input is assumed to be a rotation (see [`check_rotation`]);
/// non-finite entries give a NaN result.
pub fn log(r: &Mat3) -> Vec3 {
    let v = vee(r); // sin(t) n
    let s = v.norm();
    let c = 0.5 * (r.trace() - 1.0);
    let theta = s.atan2(c);
    if c > 0.0 {
        // theta / sin(theta), with its series near 0 (next term 7 t^4/360 < 2e-18).
        let k = if theta < 1e-4 {
            1.0 + theta * theta / 6.0
        } else {
            theta / theta.sin()
        };
        v * k
    } else {
        // sym(r) - cos t I = (1 - cos t) n n^T: the column with the largest diagonal
        // entry (at least (1 - cos t)/3) gives n to round-off.
        let sym = (r + r.transpose()) * 0.5;
        let nn = (sym - Mat3::identity() * c) / (1.0 - c);
        let k = (0..3)
            .max_by(|&i, &j| nn[(i, i)].total_cmp(&nn[(j, j)]))
            .unwrap_or(0);
        let mut n: Vec3 = nn.column(k).into_owned();
        n /= n.norm();
        if n.dot(&v) < 0.0 {
            n = -n;
        }
        n * theta
    }
}

/// The right Jacobian of the exponential: `exp(w + d) ~ exp(w) exp(J_r(w) d)`,
/// `J_r = I - (1 - cos t)/t^2 hat(w) + (t - sin t)/t^3 hat(w)^2`. In the kinematics of
/// eq. (1) (and eqs. 4, 7, 9), a curve `R = R0 exp(w(t))` has body angular velocity
/// `Omega = J_r(w) w_dot`. Invertible for `|w| < 2 pi`.
///
/// ```
/// use danaus_lie::{so3, Vec3};
/// let (w, d) = (Vec3::new(0.4, -1.1, 0.7), Vec3::new(1.0, 2.0, -0.5) * 1e-6);
/// // exp(w + d) = exp(w) exp(J_r(w) d) + O(|d|^2)
/// let lhs = so3::exp(&(w + d));
/// let rhs = so3::exp(&w) * so3::exp(&(so3::right_jacobian(&w) * d));
/// assert!((lhs - rhs).norm() < 1e-11);
/// // and its inverse undoes it
/// let j = so3::right_jacobian(&w) * so3::right_jacobian_inverse(&w);
/// assert!((j - danaus_lie::Mat3::identity()).norm() < 1e-14);
/// ```
#[inline]
pub fn right_jacobian(w: &Vec3) -> Mat3 {
    let (_, b, c) = abc(w.norm());
    let w_hat = hat(w);
    Mat3::identity() - w_hat * b + w_hat * w_hat * c
}

/// The left Jacobian of the exponential: `exp(w + d) ~ exp(J_l(w) d) exp(w)`,
/// `J_l = I + (1 - cos t)/t^2 hat(w) + (t - sin t)/t^3 hat(w)^2 = J_r(-w) = J_r(w)^T`.
/// For `R = exp(w(t))` the spatial angular velocity (`R Omega` of eq. 1) is `J_l w_dot`.
#[inline]
pub fn left_jacobian(w: &Vec3) -> Mat3 {
    let (_, b, c) = abc(w.norm());
    let w_hat = hat(w);
    Mat3::identity() + w_hat * b + w_hat * w_hat * c
}

/// The inverse of [`right_jacobian`], `I + 1/2 hat(w) + d(t) hat(w)^2` with
/// `d = 1/t^2 - (1 + cos t)/(2 t sin t)`; singular at `|w| = 2 pi`. It turns the body
/// angular velocity of eq. (1) into the rate of the exponential coordinates,
/// `w_dot = J_r(w)^-1 Omega` (used by the Lie-group integrators).
#[inline]
pub fn right_jacobian_inverse(w: &Vec3) -> Mat3 {
    let d = d_inv(w.norm());
    let w_hat = hat(w);
    Mat3::identity() + w_hat * 0.5 + w_hat * w_hat * d
}

/// The inverse of [`left_jacobian`], `I - 1/2 hat(w) + d(t) hat(w)^2`, the rate of the
/// exponential coordinates from the spatial angular velocity `R Omega` of eq. (1).
#[inline]
pub fn left_jacobian_inverse(w: &Vec3) -> Mat3 {
    let d = d_inv(w.norm());
    let w_hat = hat(w);
    Mat3::identity() - w_hat * 0.5 + w_hat * w_hat * d
}

/// The rotation nearest to `m` in the Frobenius norm, the orthogonal polar factor with
/// its determinant forced to +1 (`U diag(1, 1, det(U V^T)) V^T` from the SVD
/// `m = U S V^T`, the smallest singular direction flipped when `det m < 0`). Used to
/// repair round-off in the attitudes of eqs. (1), (4), (7), (9) and to project measured
/// frames onto SO(3); not to hide integration error.
///
/// A non-finite input gives a matrix of NaN (use [`try_orthonormalize`] for a typed
/// error). Computed as the dominant eigenvector of Horn's 4x4 quaternion matrix, which
/// is well conditioned for any `m` near a rotation; allocation-free.
pub fn orthonormalize(m: &Mat3) -> Mat3 {
    try_orthonormalize(m).unwrap_or_else(|_| Mat3::from_element(f64::NAN))
}

/// [`orthonormalize`] with a typed error for an input with NaN or infinite entries.
///
/// # Errors
/// [`LieError::NotARotation`] if an entry of `m` is NaN or infinite.
pub fn try_orthonormalize(m: &Mat3) -> Result<Mat3, LieError> {
    if m.iter().any(|x| !x.is_finite()) {
        return Err(LieError::NotARotation {
            reason: "cannot orthonormalize: an entry is NaN or infinite".into(),
        });
    }
    // tr(R(q)^T m) = q^T K q for the unit quaternion q = (w, x, y, z) of R, so the
    // nearest rotation (maximiser of tr(R^T m)) is the eigenvector of K's largest
    // eigenvalue. Scale first so the eigen-solver sees entries of order one.
    let scale = m.amax();
    if scale == 0.0 {
        return Ok(Mat3::identity());
    }
    let a = m / scale;
    let k = nalgebra::Matrix4::new(
        a[(0, 0)] + a[(1, 1)] + a[(2, 2)],
        a[(2, 1)] - a[(1, 2)],
        a[(0, 2)] - a[(2, 0)],
        a[(1, 0)] - a[(0, 1)],
        a[(2, 1)] - a[(1, 2)],
        a[(0, 0)] - a[(1, 1)] - a[(2, 2)],
        a[(0, 1)] + a[(1, 0)],
        a[(0, 2)] + a[(2, 0)],
        a[(0, 2)] - a[(2, 0)],
        a[(0, 1)] + a[(1, 0)],
        -a[(0, 0)] + a[(1, 1)] - a[(2, 2)],
        a[(1, 2)] + a[(2, 1)],
        a[(1, 0)] - a[(0, 1)],
        a[(0, 2)] + a[(2, 0)],
        a[(1, 2)] + a[(2, 1)],
        -a[(0, 0)] - a[(1, 1)] + a[(2, 2)],
    );
    let eig = k.symmetric_eigen();
    let i = eig.eigenvalues.imax();
    let q = eig.eigenvectors.column(i).normalize();
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    Ok(Mat3::new(
        w * w + x * x - y * y - z * z,
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        w * w - x * x + y * y - z * z,
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        w * w - x * x - y * y + z * z,
    ))
}

/// The orthogonality defect `|r^T r - I|` (Frobenius norm) of a would-be attitude
/// (eqs. 1, 3, 6: `R^T R = I`).
#[inline]
pub fn orthogonality_error(r: &Mat3) -> f64 {
    (r.transpose() * r - Mat3::identity()).norm()
}

/// Checks that `r` is a finite rotation matrix (SO(3) of section II.A: `R^T R = I`,
/// `det R = 1`) to within `tol` in [`orthogonality_error`] and in `|det r - 1|` (the
/// latter at least 3e-12). A NaN or negative `tol` cannot be met and gives an error.
///
/// # Errors
/// [`LieError::NotARotation`] naming the defect (non-finite entries, orthogonality or
/// determinant error above `tol`, a reflection).
pub fn check_rotation(r: &Mat3, tol: f64) -> Result<(), LieError> {
    if r.iter().any(|x| !x.is_finite()) {
        return Err(LieError::NotARotation {
            reason: "an entry is NaN or infinite".into(),
        });
    }
    if tol.is_nan() || tol < 0.0 {
        return Err(LieError::NotARotation {
            reason: format!("the tolerance {tol} is not a non-negative number"),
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

/// The adjoint of SO(3) on so(3) ~ R^3: `Ad_R w = R w`, i.e. `R hat(w) R^T = hat(R w)`
/// (with eq. 2), the identity behind `Q_R^T hat(Omega) Q_R = hat(Q_R^T Omega)` above
/// eq. (18).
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
        for axis in [Axis::X, Axis::Y, Axis::Z] {
            assert_relative_eq!(
                exp_axis(axis, 0.83),
                exp(&(0.83 * axis.unit())),
                epsilon = 1e-15
            );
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
