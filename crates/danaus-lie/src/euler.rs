//! Angles read off a thorax or abdomen attitude: the aerospace 3-2-1 Euler angles of
//! `R = Rz(yaw) Ry(pitch) Rx(roll)` (the thorax attitude `R` of eq. (1) in NED, nose
//! up positive) and the angle of a rotation about `e2` (the relative abdomen pitch
//! `Q_A = exp(theta_A e2^)` of section IV, the thorax pitch of a level start).
//!
//! These are the one place such angles are extracted: the outputs, the trim's level
//! conditions, the abdomen feedback and the motion-capture pipeline call them.
//!
//! ```
//! use danaus_lie::{euler, so3::{self, Axis}};
//!
//! let r = euler::from_euler_321(0.1, 0.4, -0.2);
//! let [roll, pitch, yaw] = euler::euler_321(&r);
//! assert!((roll - 0.1).abs() < 2e-15 && (pitch - 0.4).abs() < 2e-15);
//! assert!((yaw + 0.2).abs() < 2e-15);
//! assert!((euler::pitch_about_e2(&so3::exp_axis(Axis::Y, -0.7)) + 0.7).abs() < 1e-15);
//! ```

use crate::Mat3;
use crate::so3::{Axis, exp_axis};

/// The 3-2-1 (yaw, pitch, roll) Euler angles `[roll, pitch, yaw]` (rad) of
/// `R = Rz(yaw) Ry(pitch) Rx(roll)`: `roll = atan2(R_32, R_33)`,
/// `pitch = atan2(-R_31, |(R_11, R_21)|)` in `[-pi/2, pi/2]`,
/// `yaw = atan2(R_21, R_11)` (1-based indices).
///
/// The pitch is taken from the arctangent of `-R_31 = sin(pitch)` over
/// `|(R_11, R_21)| = cos(pitch)` rather than from `asin(-R_31)`: both are exact for an
/// exact rotation, but the arctangent stays accurate at `|pitch| -> pi/2`, where the
/// arcsine's slope diverges and a non-orthogonality of size `e` costs `sqrt(2 e)`, and
/// it needs no clamp of `|R_31| <= 1`. At `|pitch| = pi/2` (gimbal lock) roll and yaw
/// are not separately defined; the formulas then return `atan2` of round-off.
#[inline]
pub fn euler_321(r: &Mat3) -> [f64; 3] {
    let roll = r[(2, 1)].atan2(r[(2, 2)]);
    let pitch = (-r[(2, 0)]).atan2(r[(0, 0)].hypot(r[(1, 0)]));
    let yaw = r[(1, 0)].atan2(r[(0, 0)]);
    [roll, pitch, yaw]
}

/// The rotation `Rz(yaw) Ry(pitch) Rx(roll)` of 3-2-1 Euler angles (rad), the inverse of
/// [`euler_321`] for `|pitch| < pi/2` and `roll, yaw` in `(-pi, pi]`.
#[inline]
pub fn from_euler_321(roll: f64, pitch: f64, yaw: f64) -> Mat3 {
    exp_axis(Axis::Z, yaw) * exp_axis(Axis::Y, pitch) * exp_axis(Axis::X, roll)
}

/// The angle `theta` of a rotation `exp(theta e2^)` about the second axis (the pitch
/// axis `b_y`), `atan2(Q_13, Q_11)` in `(-pi, pi]` (1-based indices): the relative
/// abdomen pitch `theta_A` of `Q_A`, or the pitch of a thorax attitude with no roll and
/// no yaw. For a rotation with roll or yaw it is the angle of the image of `e3`'s
/// projection, not a 3-2-1 pitch (use [`euler_321`] there).
#[inline]
pub fn pitch_about_e2(q: &Mat3) -> f64 {
    q[(0, 2)].atan2(q[(0, 0)])
}
