//! The wing attitude parameterisation of paper section II.B.
//!
//! The right wing's attitude relative to the thorax is, eq. (3),
//! `Q_R = exp(beta e2^) exp(phi e1^) exp(-psi e3^) exp(theta e2^)`, and the left wing's,
//! eq. (6), `Q_L = exp(beta e2^) exp(-phi e1^) exp(psi e3^) exp(theta e2^)`, with the
//! stroke-plane angle `beta`, flapping angle `phi`, pitch `theta` and deviation `psi`.
//! The two are mirror images in the `b_x`-`b_z` plane: with `S = diag(1, -1, 1)`,
//! `Q_L(angles) = S Q_R(angles) S` (see [`mirror`]).

use crate::so3::{Axis, exp_axis};
use crate::{LieError, Mat3, Vec3};

/// Which wing an attitude or angle set belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WingSide {
    /// The right wing, eq. (3).
    Right,
    /// The left wing, eq. (6).
    Left,
}

/// The wing Euler angles `(phi, theta, psi)` of eqs. (3) and (6), in radians. The same
/// triple is used for their first and second time derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WingAngles {
    /// Flapping (stroke) angle `phi`: positive toward the ventral side.
    pub phi: f64,
    /// Pitch (feathering) angle `theta` about the span: positive leading edge up (dorsal).
    pub theta: f64,
    /// Deviation angle `psi`: positive with the wing tip toward the head.
    pub psi: f64,
}

impl WingAngles {
    /// New angle triple `(phi, theta, psi)` of eqs. (3) and (6) (or their rates).
    pub const fn new(phi: f64, theta: f64, psi: f64) -> Self {
        Self { phi, theta, psi }
    }

    /// The triple as the column vector `[phi, theta, psi]` that eqs. (5) and (8) act on.
    pub fn to_vector(&self) -> Vec3 {
        Vec3::new(self.phi, self.theta, self.psi)
    }

    /// The triple from the column vector `[phi, theta, psi]` of eqs. (5) and (8).
    pub fn from_vector(v: &Vec3) -> Self {
        Self::new(v[0], v[1], v[2])
    }
}

/// The wing attitude `Q_R` of eq. (3) or `Q_L` of eq. (6) for stroke-plane angle `beta`.
///
/// ```
/// use danaus_lie::wing::{angles_from_attitude, attitude, mirror};
/// use danaus_lie::{WingAngles, WingSide};
/// let (beta, angles) = (0.3, WingAngles::new(0.8, -0.2, 0.1)); // phi, theta, psi (rad)
/// let q_r = attitude(WingSide::Right, beta, &angles);
/// let q_l = attitude(WingSide::Left, beta, &angles);
/// // The wings are mirror images in the b_x-b_z plane, and the inverse map round-trips.
/// assert!((mirror(&q_r) - q_l).norm() < 1e-15);
/// let back = angles_from_attitude(WingSide::Right, beta, &q_r)?;
/// assert!((back.to_vector() - angles.to_vector()).norm() < 1e-14);
/// # Ok::<(), danaus_lie::LieError>(())
/// ```
#[inline]
pub fn attitude(side: WingSide, beta: f64, angles: &WingAngles) -> Mat3 {
    let sign = side_sign(side);
    exp_axis(Axis::Y, beta)
        * exp_axis(Axis::X, sign * angles.phi)
        * exp_axis(Axis::Z, -sign * angles.psi)
        * exp_axis(Axis::Y, angles.theta)
}

/// Below this `|cos psi|` the Euler angles of eqs. (3)/(6) are treated as singular
/// (`psi = +-pi/2`, where the map of eqs. (5)/(8) has determinant `-cos psi = 0`).
pub const SINGULAR_COS_PSI: f64 = 1e-9;

/// The orthogonality tolerance [`angles_from_attitude`] accepts in its input (see
/// [`crate::so3::check_rotation`]); measured frames should be orthonormalised first.
pub const ATTITUDE_TOLERANCE: f64 = 1e-6;

/// The inverse of [`attitude`] (eqs. 3 and 6): the Euler angles of a wing attitude `q` for
/// a known stroke-plane angle `beta` (used by motion capture, paper section V.B).
///
/// With `M = exp(beta e2^)^T q`, the right wing has `M e2 = (sin psi, cos phi cos psi,
/// sin phi cos psi)` and `e1^T M = (cos psi cos theta, sin psi, cos psi sin theta)`;
/// the left wing the same with `phi, psi` negated. The result has `|psi| < pi/2` and
/// `phi, theta` in `(-pi, pi]`; `phi` and `theta` lose accuracy like `eps / cos psi`.
///
/// # Errors
/// [`LieError::SingularDeviation`] where `|cos psi| <` [`SINGULAR_COS_PSI`] (the map is
/// singular there); [`LieError::NotARotation`] for a non-finite `beta` or `q`, or a `q`
/// that is not a rotation to [`ATTITUDE_TOLERANCE`].
pub fn angles_from_attitude(side: WingSide, beta: f64, q: &Mat3) -> Result<WingAngles, LieError> {
    if !beta.is_finite() {
        return Err(LieError::NotARotation {
            reason: format!("the stroke-plane angle beta = {beta} is not finite"),
        });
    }
    crate::so3::check_rotation(q, ATTITUDE_TOLERANCE).map_err(|e| match e {
        LieError::NotARotation { reason } => LieError::NotARotation {
            reason: format!("wing attitude: {reason}"),
        },
        other => other,
    })?;
    let m = exp_axis(Axis::Y, beta).transpose() * q;
    let sign = side_sign(side);
    let s_psi = sign * m[(0, 1)];
    let c_psi_abs = (m[(1, 1)].powi(2) + m[(2, 1)].powi(2)).sqrt();
    let psi = s_psi.atan2(c_psi_abs);
    if c_psi_abs < SINGULAR_COS_PSI {
        return Err(LieError::SingularDeviation { psi });
    }
    let phi = (sign * m[(2, 1)]).atan2(m[(1, 1)]);
    let theta = m[(0, 2)].atan2(m[(0, 0)]);
    Ok(WingAngles::new(phi, theta, psi))
}

/// `+1` for the right wing, `-1` for the left: the sign of `phi` and `psi` in eq. (6)
/// relative to eq. (3).
#[inline]
fn side_sign(side: WingSide) -> f64 {
    match side {
        WingSide::Right => 1.0,
        WingSide::Left => -1.0,
    }
}

/// The inverse of eq. (5) (right) or eq. (8) (left): the Euler-angle rates
/// `(phi_dot, theta_dot, psi_dot)` that give the wing angular velocity `omega` (relative
/// to the thorax, resolved in the wing frame) at `angles`. In closed form, for the right
/// wing, `phi_dot = (cos theta W1 + sin theta W3) / cos psi`, `psi_dot = sin theta W1 -
/// cos theta W3`, `theta_dot = W2 - sin psi phi_dot`; the left wing first flips `omega`
/// by `diag(-1, 1, -1)`.
///
/// # Errors
/// [`LieError::SingularDeviation`] where `|cos psi| <` [`SINGULAR_COS_PSI`];
/// [`LieError::NonFinite`] for a NaN or infinite angle or angular velocity.
pub fn angle_rates(
    side: WingSide,
    angles: &WingAngles,
    omega: &Vec3,
) -> Result<WingAngles, LieError> {
    let a = angles.to_vector();
    if a.iter().any(|x| !x.is_finite()) {
        return Err(LieError::NonFinite {
            quantity: "wing angles (phi, theta, psi)",
            value: [a[0], a[1], a[2]],
        });
    }
    if omega.iter().any(|x| !x.is_finite()) {
        return Err(LieError::NonFinite {
            quantity: "wing angular velocity",
            value: [omega[0], omega[1], omega[2]],
        });
    }
    let (s_th, c_th) = angles.theta.sin_cos();
    let (s_ps, c_ps) = angles.psi.sin_cos();
    if c_ps.abs() < SINGULAR_COS_PSI {
        return Err(LieError::SingularDeviation { psi: angles.psi });
    }
    let sign = side_sign(side);
    let (w1, w2, w3) = (sign * omega[0], omega[1], sign * omega[2]);
    let phi_dot = (c_th * w1 + s_th * w3) / c_ps;
    let psi_dot = s_th * w1 - c_th * w3;
    let theta_dot = w2 - s_ps * phi_dot;
    Ok(WingAngles::new(phi_dot, theta_dot, psi_dot))
}

/// The matrix of eq. (5) (right wing) or eq. (8) (left wing) that maps the Euler-angle
/// rates `[phi_dot, theta_dot, psi_dot]` to the wing angular velocity relative to the
/// thorax, resolved in the wing frame. Its determinant is `-cos psi` for both wings
/// (singular at `psi = +-pi/2`); the left map is `diag(-1, 1, -1)` times the right one.
#[inline]
pub fn angular_velocity_map(side: WingSide, angles: &WingAngles) -> Mat3 {
    let (s_th, c_th) = angles.theta.sin_cos();
    let (s_ps, c_ps) = angles.psi.sin_cos();
    let a = Mat3::new(
        c_ps * c_th,
        0.0,
        s_th, //
        s_ps,
        1.0,
        0.0, //
        c_ps * s_th,
        0.0,
        -c_th,
    );
    match side {
        WingSide::Right => a,
        WingSide::Left => flip_xz(&a),
    }
}

/// The time derivative of the matrix of eq. (5) or (8) ([`angular_velocity_map`]) along
/// the angle rates `rates` (only `theta_dot` and `psi_dot` enter).
#[inline]
pub fn angular_velocity_map_derivative(
    side: WingSide,
    angles: &WingAngles,
    rates: &WingAngles,
) -> Mat3 {
    let (s_th, c_th) = angles.theta.sin_cos();
    let (s_ps, c_ps) = angles.psi.sin_cos();
    let (dth, dps) = (rates.theta, rates.psi);
    let a = Mat3::new(
        -s_ps * c_th * dps - c_ps * s_th * dth,
        0.0,
        c_th * dth, //
        c_ps * dps,
        0.0,
        0.0, //
        -s_ps * s_th * dps + c_ps * c_th * dth,
        0.0,
        s_th * dth,
    );
    match side {
        WingSide::Right => a,
        WingSide::Left => flip_xz(&a),
    }
}

/// Rows 0 and 2 negated: `diag(-1, 1, -1) a`.
#[inline]
fn flip_xz(a: &Mat3) -> Mat3 {
    let mut b = *a;
    b.row_mut(0).neg_mut();
    b.row_mut(2).neg_mut();
    b
}

/// The wing angular velocity `Omega_R` (eq. 5) or `Omega_L` (eq. 8), relative to the
/// thorax and resolved in the wing frame, from the Euler angles and their rates.
///
/// ```
/// use danaus_lie::wing::{angular_velocity, attitude};
/// use danaus_lie::{WingAngles, WingSide, so3};
/// // Angles moving at constant rates: Q(t)^T Q(t + h) = exp(h Omega^) + O(h^2), so the
/// // central difference vee(Q(t-h)^T Q(t+h)) / 2h = Omega + O(h^2).
/// let (a, w) = (WingAngles::new(0.8, -0.2, 0.1), WingAngles::new(30.0, -12.0, 5.0));
/// let q = |t: f64| {
///     let angles = WingAngles::from_vector(&(a.to_vector() + w.to_vector() * t));
///     attitude(WingSide::Left, 0.3, &angles)
/// };
/// let h = 1e-5;
/// let fd = so3::log(&(q(-h).transpose() * q(h))) / (2.0 * h);
/// let omega = angular_velocity(WingSide::Left, &a, &w);
/// assert!((fd - omega).norm() < 1e-6 * omega.norm());
/// ```
#[inline]
pub fn angular_velocity(side: WingSide, angles: &WingAngles, rates: &WingAngles) -> Vec3 {
    angular_velocity_map(side, angles) * rates.to_vector()
}

/// The wing angular acceleration `d/dt Omega_i`, the time derivative of eq. (5) or (8):
/// `A(angles) accels + A_dot(angles, rates) rates`.
#[inline]
pub fn angular_acceleration(
    side: WingSide,
    angles: &WingAngles,
    rates: &WingAngles,
    accels: &WingAngles,
) -> Vec3 {
    angular_velocity_map(side, angles) * accels.to_vector()
        + angular_velocity_map_derivative(side, angles, rates) * rates.to_vector()
}

/// The mirror image of an attitude in the body's `b_x`-`b_z` plane, `S q S` with
/// `S = diag(1, -1, 1)`: it takes `Q_R(angles)` of eq. (3) to `Q_L(angles)` of eq. (6)
/// and back.
#[inline]
pub fn mirror(q: &Mat3) -> Mat3 {
    let mut m = *q;
    m.row_mut(1).neg_mut();
    m.column_mut(1).neg_mut();
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn left_is_mirror_of_right() {
        let a = WingAngles::new(0.7, -0.3, 0.1);
        let beta = 0.44;
        assert_relative_eq!(
            attitude(WingSide::Left, beta, &a),
            mirror(&attitude(WingSide::Right, beta, &a)),
            epsilon = 1e-15
        );
    }

    #[test]
    fn determinant_is_minus_cos_psi() {
        let a = WingAngles::new(0.7, -0.3, 0.25);
        for side in [WingSide::Right, WingSide::Left] {
            let d = angular_velocity_map(side, &a).determinant();
            assert_relative_eq!(d.abs(), a.psi.cos(), epsilon = 1e-14);
        }
    }

    #[test]
    fn singular_deviation_is_an_error() {
        let a = WingAngles::new(0.2, 0.1, std::f64::consts::FRAC_PI_2);
        let q = attitude(WingSide::Right, 0.3, &a);
        assert!(matches!(
            angles_from_attitude(WingSide::Right, 0.3, &q),
            Err(LieError::SingularDeviation { .. })
        ));
    }
}
