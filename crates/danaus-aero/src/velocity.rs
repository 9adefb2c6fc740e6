//! Chord velocity relative to the wind and the angle of attack (paper section III.B).
//!
//! In the wing frame the aerodynamic centre of the chord at span station `r` sits at
//! `s r e2` with `s = +1` (right wing) or `s = -1` (left wing, chord at `-r e2` in F_L).
//! With erratum 6 its velocity relative to a uniform wind `v_wind` (F_I) is
//!
//! `v(r) = Q^T (R^T (x_dot - v_wind) + Omega x mu) + s r (Q^T Omega + Omega_i) x e2`
//!
//! and `U(r) = P v(r)` with `P = diag(1, 0, 1)`, eqs. (18) and (21). `U` is affine in `r`:
//! `U(r) = U_0 + r U_1`. Its time derivative (of the components in F_i, the quantity whose
//! direction defines `alpha`) follows from `R_dot = R Omega^`, `Q_dot = Q Omega_i^` and
//! `mu_dot = 0`, with the wind constant:
//!
//! - `d/dt [R^T (x_dot - w)] = R^T x_ddot - Omega x R^T (x_dot - w)`
//! - `d/dt [Q^T a] = Q^T a_dot - Omega_i x Q^T a`
//! - `d/dt [Q^T Omega + Omega_i] = Q^T Omega_dot - Omega_i x Q^T Omega + Omega_i_dot`.

use danaus_lie::{Vec3, WingSide};
use nalgebra::SMatrix;

use crate::{ThoraxState, VelocityModel, WingState};

/// Below this in-plane speed (m/s) a chord is treated as at rest: `alpha = 0`, no lift,
/// drag or rotational force. Far below any physical speed, far above underflow.
pub const SPEED_FLOOR: f64 = 1e-150;

/// Relative round-off floor of the chord speed: a chord whose in-plane speed is below
/// `ROUND_OFF_FLOOR` times the magnitude of the terms that cancel in `U(r)` (thorax, wind,
/// root and rotation velocities) is treated as at rest. Without it a `U` that should vanish
/// but is left at round-off level (~1e-16 of those terms) has a random direction, and the
/// rotational force, whose `||U|| alpha_dot` stays of the order of `||U_dot||` as
/// `U -> 0`, would be random too.
pub const ROUND_OFF_FLOOR: f64 = 1e-12;

/// `+1` for the right wing, `-1` for the left (chord at `s r e2` in the wing frame).
#[inline]
pub fn side_sign(side: WingSide) -> f64 {
    match side {
        WingSide::Right => 1.0,
        WingSide::Left => -1.0,
    }
}

/// Sign with `sgn(0) = 0` (as the paper's `sgn`; `f64::signum(0.0)` is `1`).
#[inline]
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `P x = diag(1, 0, 1) x`: drop the spanwise component.
#[inline]
fn project(x: &Vec3) -> Vec3 {
    Vec3::new(x.x, 0.0, x.z)
}

/// `w x e2 = (-w_3, 0, w_1)`.
#[inline]
fn cross_e2(w: &Vec3) -> Vec3 {
    Vec3::new(-w.z, 0.0, w.x)
}

/// The chord velocity field of one wing, affine in `r`:
/// `U(r) = u0 + r u1`, `U_dot(r) = u0_dot + r u1_dot`, eqs. (18), (21) with erratum 6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChordVelocity {
    /// `U(0)`: projected wing-root velocity relative to the wind, F_i.
    pub u0: Vec3,
    /// `dU/dr`: `s (Q^T Omega + Omega_i) x e2`.
    pub u1: Vec3,
    /// `U_dot(0)`.
    pub u0_dot: Vec3,
    /// `d U_dot / dr`.
    pub u1_dot: Vec3,
    /// The wing's total pitch rate about its span, `e2 . (Q^T Omega + Omega_i)` (rad/s)
    /// (only `Omega_i` in the fast-flapping model, `e2 . (Q Omega + Omega_i)` in the
    /// as-printed one); drives the rotational drag.
    pub pitch_rate: f64,
    /// The wing frame's angular velocity `W = Q^T Omega + Omega_i` in F_i (only `Omega_i`
    /// in the fast-flapping model, whose thorax does not turn): the rate at which the
    /// chord normal `e3` turns, for the impulse form of the added mass.
    pub frame_rate: Vec3,
    /// The rate of [`Self::frame_rate`]'s components in F_i,
    /// `W_dot = Q^T Omega_dot - Omega_i x Q^T Omega + Omega_i_dot` (only `Omega_i_dot` in
    /// the fast-flapping model): its `e2` part, the wing's pitch acceleration, drives the
    /// rotational added mass of the impulse form.
    pub frame_acceleration: Vec3,
    /// The spanwise component `e2 . v_root` of the root's velocity relative to the wind
    /// (F_i), which [`Self::u0`] drops (zero in the fast-flapping model): the Munk moment
    /// of the impulse-form added mass needs the whole velocity of the chord.
    pub span_velocity: f64,
    /// Magnitudes of the velocity terms summed in `U_0` and `U_1`, for the round-off floor.
    scale: [f64; 2],
}

impl ChordVelocity {
    /// Build the velocity field from the thorax and wing states and a uniform wind (F_I).
    pub fn new(thorax: &ThoraxState, wing: &WingState, wind: &Vec3, model: VelocityModel) -> Self {
        let s = side_sign(wing.side);
        let omega_i = wing.angular_velocity;
        let omega_i_dot = wing.angular_acceleration;
        match model {
            VelocityModel::FastFlapping => Self {
                u0: Vec3::zeros(),
                u1: s * cross_e2(&omega_i),
                u0_dot: Vec3::zeros(),
                u1_dot: s * cross_e2(&omega_i_dot),
                pitch_rate: omega_i.y,
                frame_rate: omega_i,
                frame_acceleration: omega_i_dot,
                span_velocity: 0.0,
                scale: [0.0, omega_i.norm()],
            },
            VelocityModel::Full | VelocityModel::FullAsPrinted => {
                let r_t = thorax.attitude.transpose();
                let q_t = wing.attitude.transpose();
                let omega = thorax.angular_velocity;
                let omega_dot = thorax.angular_acceleration;
                let mu = wing.root;
                // Root velocity relative to the wind, F_B then F_i.
                let v_air_b = r_t * (thorax.velocity - wind);
                let v_root_b = v_air_b + omega.cross(&mu);
                let v_root = q_t * v_root_b;
                // Its rate.
                let a_root_b =
                    r_t * thorax.acceleration - omega.cross(&v_air_b) + omega_dot.cross(&mu);
                let a_root = q_t * a_root_b - omega_i.cross(&v_root);
                // Total wing angular velocity in F_i and its rate.
                let q_omega = q_t * omega;
                let frame_rate = q_omega + omega_i;
                let frame_acceleration = q_t * omega_dot - omega_i.cross(&q_omega) + omega_i_dot;
                let (w, w_dot) = if model == VelocityModel::FullAsPrinted {
                    // Eq. (18) as printed: Q Omega, d/dt (Q Omega) = Q (Omega_i x Omega
                    // + Omega_dot) from Q_dot = Q hat(Omega_i).
                    let q = wing.attitude;
                    (
                        q * omega + omega_i,
                        q * (omega_i.cross(&omega) + omega_dot) + omega_i_dot,
                    )
                } else {
                    (frame_rate, frame_acceleration)
                };
                Self {
                    u0: project(&v_root),
                    u1: s * cross_e2(&w),
                    u0_dot: project(&a_root),
                    u1_dot: s * cross_e2(&w_dot),
                    pitch_rate: w.y,
                    frame_rate,
                    frame_acceleration,
                    span_velocity: v_root.y,
                    scale: [
                        v_air_b.norm() + omega.norm() * mu.norm(),
                        omega.norm() + omega_i.norm(),
                    ],
                }
            }
        }
    }

    /// The linear map from the accelerations `(x_ddot [F_I], Omega_dot [F_B],
    /// Omega_i_dot [F_i])` to `(e1.U_0_dot, e3.U_0_dot, e1.U_1_dot, e3.U_1_dot)`: the part
    /// of [`Self::new`]'s rates that the accelerations contribute (the rest depends on the
    /// velocities only). From the derivatives in the module documentation,
    /// `U_0_dot = P Q^T (R^T x_ddot - hat(mu) Omega_dot) + ...` and
    /// `U_1_dot = s (Q^T Omega_dot + Omega_i_dot) x e2 + ...`; the fast-flapping model
    /// sees `Omega_i_dot` only.
    pub fn rate_sensitivity(
        thorax: &ThoraxState,
        wing: &WingState,
        model: VelocityModel,
    ) -> SMatrix<f64, 4, 9> {
        let s = side_sign(wing.side);
        let mut d = SMatrix::<f64, 4, 9>::zeros();
        // U_1_dot = s (-w_dot_3, 0, w_dot_1), w_dot = Q^T Omega_dot + Omega_i_dot + ...
        d[(2, 8)] = -s;
        d[(3, 6)] = s;
        if model != VelocityModel::FastFlapping {
            let q_t = wing.attitude.transpose();
            // The Omega_dot columns of U_1_dot: Q^T (erratum 6) or Q (as printed).
            let q_span = if model == VelocityModel::FullAsPrinted {
                wing.attitude
            } else {
                q_t
            };
            let qr_t = q_t * thorax.attitude.transpose();
            let q_mu = -(q_t * danaus_lie::so3::hat(&wing.root));
            for c in 0..3 {
                d[(0, c)] = qr_t[(0, c)];
                d[(1, c)] = qr_t[(2, c)];
                d[(0, 3 + c)] = q_mu[(0, c)];
                d[(1, 3 + c)] = q_mu[(2, c)];
                d[(2, 3 + c)] = -s * q_span[(2, c)];
                d[(3, 3 + c)] = s * q_span[(0, c)];
            }
        }
        d
    }

    /// The linear map from the accelerations `(x_ddot, Omega_dot, Omega_i_dot)` (columns as
    /// [`Self::rate_sensitivity`]) to the pitch acceleration `e2 . W_dot` of
    /// [`Self::frame_acceleration`]: `e2 . (Q^T Omega_dot + Omega_i_dot)` (only
    /// `Omega_i_dot` in the fast-flapping model).
    pub fn pitch_acceleration_sensitivity(
        wing: &WingState,
        model: VelocityModel,
    ) -> SMatrix<f64, 1, 9> {
        let mut d = SMatrix::<f64, 1, 9>::zeros();
        d[(0, 7)] = 1.0;
        if model != VelocityModel::FastFlapping {
            for c in 0..3 {
                // e2 . Q^T Omega_dot = (Q^T)_{1c} Omega_dot_c = Q_{c1} Omega_dot_c.
                d[(0, 3 + c)] = wing.attitude[(c, 1)];
            }
        }
        d
    }

    /// `U(r)`.
    #[inline]
    pub fn velocity(&self, r: f64) -> Vec3 {
        self.u0 + r * self.u1
    }

    /// `U_dot(r)`.
    #[inline]
    pub fn velocity_rate(&self, r: f64) -> Vec3 {
        self.u0_dot + r * self.u1_dot
    }

    /// The speed below which the chord at `r` is treated as at rest: [`SPEED_FLOOR`] or
    /// [`ROUND_OFF_FLOOR`] times the magnitude of the terms that cancel in `U(r)`.
    #[inline]
    pub fn speed_floor(&self, r: f64) -> f64 {
        (ROUND_OFF_FLOOR * (self.scale[0] + r.abs() * self.scale[1])).max(SPEED_FLOOR)
    }
}

/// The angle of attack `alpha = atan2(|e3.U|, |e1.U|) in [0, pi/2]`, eqs. (19)-(22); the
/// two-argument arctangent is well-conditioned everywhere and gives `0` at `U = 0`.
#[inline]
pub fn angle_of_attack(u: &Vec3) -> f64 {
    u.z.abs().atan2(u.x.abs())
}

/// `||U|| alpha_dot`, eq. (34), from `U` and `U_dot` (wing-frame components).
///
/// Uses `{-sin a (U.U_dot)/||U|| + sgn(U3) U3_dot} / cos a` for `alpha < pi/4` and
/// `{cos a (U.U_dot)/||U|| - sgn(U1) U1_dot} / sin a` for `alpha >= pi/4`. (The paper
/// prints the second with `e3`; differentiating `cos alpha = |U1| / ||U||` gives `e1`,
/// and the finite-difference tests confirm it.) At the kinks of the folded angle,
/// `U3 = 0` (`alpha = 0`) and `U1 = 0` (`alpha = pi/2`), the forward one-sided derivative
/// is returned (`|U3_dot|`, resp. `-|U1_dot|`), which makes the rotational force continuous
/// in time across `alpha = 0`. Zero below [`SPEED_FLOOR`].
#[inline]
pub fn norm_u_alpha_dot(u: &Vec3, u_dot: &Vec3) -> f64 {
    let speed = (u.x * u.x + u.z * u.z).sqrt();
    if speed.is_nan() || speed <= SPEED_FLOOR {
        return 0.0;
    }
    if u.z == 0.0 {
        return u_dot.z.abs();
    }
    if u.x == 0.0 {
        return -u_dot.x.abs();
    }
    // sin(alpha) = |U3| / ||U||, cos(alpha) = |U1| / ||U|| (eqs. 19-20): no trigonometry.
    let (sin_a, cos_a) = (u.z.abs() / speed, u.x.abs() / speed);
    let along = (u.x * u_dot.x + u.z * u_dot.z) / speed;
    // alpha < pi/4  <=>  |U3| < |U1|
    if u.z.abs() < u.x.abs() {
        (-sin_a * along + sgn(u.z) * u_dot.z) / cos_a
    } else {
        (cos_a * along - sgn(u.x) * u_dot.x) / sin_a
    }
}

/// The sign `sig_rot` of the rotational force along `e3`, eq. (36):
/// `-sgn(e3.U) sgn(alpha_dot)` for `alpha > 0`, `-sgn(e3.U_dot)` for `alpha = 0`.
#[inline]
pub fn rotational_sign(u: &Vec3, u_dot: &Vec3, alpha: f64, norm_u_alpha_dot: f64) -> f64 {
    if alpha > 0.0 {
        -sgn(u.z) * sgn(norm_u_alpha_dot)
    } else {
        -sgn(u_dot.z)
    }
}
