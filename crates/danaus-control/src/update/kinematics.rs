//! The kinematics along a parameter schedule: [`Blended`], the time-varying counterpart
//! of [`Modulated`].
//!
//! For an angle `A(t) = a(th(t)) + k(t) (a(th(t)) - a_m) + o(t)` on the phase `th` (the
//! wingbeat phase `tau` of [`Schedule::phase`] plus a phase lead `c phi(t)`, `c = T0 / 2 pi`):
//!
//! ```text
//! A_dot  = (1 + k) a' th_dot + k_dot (a - a_m) + o_dot
//! A_ddot = (1 + k) (a'' th_dot^2 + a' th_ddot) + 2 k_dot a' th_dot + k_ddot (a - a_m) + o_ddot
//! ```
//!
//! and for the stroke-plane angle `beta(t)` of `Q = exp(beta e2^) Q_e` (eqs. 3, 6):
//! `Omega = Omega_e + beta_dot Q_e^T e2`,
//! `Omega_dot = Omega_e_dot + beta_ddot Q_e^T e2 - beta_dot Omega_e x Q_e^T e2`.

use danaus_dynamics::{DynamicsError, JointMotion, ThoraxAttitude};
use danaus_kinematics::{Angle, AngleSample, AttitudeMotion, FlightKinematics};
use danaus_lie::{Vec3, WingAngles, WingSide, wing};

use crate::params::{Modulated, Parameter, Params, pitch_motion, wing_angle_set};
use crate::update::Schedule;

/// The kinematics of `base` along a [`Schedule`]: implements the dynamics'
/// [`JointMotion`] and [`ThoraxAttitude`] as [`Modulated`] does, with the parameters
/// changing in time (module documentation). For a jump it is [`Modulated`] at the new
/// parameters, bit for bit.
#[derive(Debug, Clone, Copy)]
pub struct Blended<'a> {
    schedule: Schedule,
    /// The kinematics at the new parameters (for a jump and after the blend).
    target: Modulated<'a>,
    /// Exact means of `phi_R, theta_R, psi_R, phi_L, theta_L, psi_L, theta_A`.
    means: [f64; 7],
}

/// A value with its first two time derivatives.
type Jet = [f64; 3];

/// `p`, `p_dot`, `p_ddot` of one combination `p_a + sign p_b` (`b` optional).
#[inline]
fn jet(p: &(Params, Params, Params), a: Parameter, b: Option<(Parameter, f64)>) -> Jet {
    let one = |v: &Params| v[a.index()] + b.map_or(0.0, |(b, s)| s * v[b.index()]);
    [one(&p.0), one(&p.1), one(&p.2)]
}

/// The modulated angle along time-varying amplitude `k` and offset `o` on a phase `th`.
#[inline]
fn modify(a: AngleSample, mean: f64, k: Jet, o: Jet, th: Jet) -> AngleSample {
    let g = 1.0 + k[0];
    let dev = a.value - mean;
    AngleSample {
        value: a.value + (k[0] * dev + o[0]),
        rate: g * a.rate * th[1] + k[1] * dev + o[1],
        acceleration: g * (a.acceleration * th[1] * th[1] + a.rate * th[2])
            + 2.0 * k[1] * a.rate * th[1]
            + k[2] * dev
            + o[2],
    }
}

impl<'a> Blended<'a> {
    /// The kinematics of `base` along `schedule`.
    pub fn new(base: &'a FlightKinematics, schedule: Schedule) -> Self {
        let target = Modulated::new(base, schedule.to);
        let means = [
            Angle::RightPhi,
            Angle::RightTheta,
            Angle::RightPsi,
            Angle::LeftPhi,
            Angle::LeftTheta,
            Angle::LeftPsi,
            Angle::AbdomenPitch,
        ]
        .map(|a| base.mean(a));
        Self {
            schedule,
            target,
            means,
        }
    }

    /// The schedule.
    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    /// Whether the update is a jump: the kinematics are then [`Modulated`] at the new
    /// parameters (after a blend the phase is shifted, so the general form applies).
    #[inline]
    fn settled(&self) -> bool {
        self.schedule.is_jump()
    }

    /// `c = T0 / 2 pi`: a phase lead (rad) as a time shift.
    #[inline]
    fn phase_to_time(&self) -> f64 {
        self.schedule.base_period / (2.0 * std::f64::consts::PI)
    }

    /// The wing Euler angles of one wing with their rates and accelerations at `t`, and the
    /// stroke-plane angle `beta` with its rate and acceleration.
    pub fn wing_angles(&self, side: WingSide, t: f64) -> ([WingAngles; 3], Jet) {
        if self.settled() {
            return (
                self.target.wing_angles(side, t),
                [self.target.stroke_plane_angle(), 0.0, 0.0],
            );
        }
        let p = self.schedule.params(t);
        let tau = self.schedule.phase(t);
        let base = self.target.base();
        let (sign, angles, range) = wing_angle_set(side);
        let m = &self.means[range];
        let k_phi = jet(
            &p,
            Parameter::StrokeAmplitude,
            Some((Parameter::StrokeAmplitudeDifference, sign)),
        );
        let o_phi = jet(
            &p,
            Parameter::MeanStroke,
            Some((Parameter::MeanStrokeDifference, sign)),
        );
        let k_th = jet(&p, Parameter::PitchAmplitude, None);
        let o_th = jet(
            &p,
            Parameter::PitchOffset,
            Some((Parameter::PitchOffsetDifference, sign)),
        );
        let o_psi = jet(&p, Parameter::DeviationOffset, None);
        let c = self.phase_to_time();
        let lead = jet(&p, Parameter::PitchPhase, None);
        let tau_th = [
            tau[0] + c * lead[0],
            tau[1] + c * lead[1],
            tau[2] + c * lead[2],
        ];
        let phi = modify(base.angle(angles[0], tau[0]), m[0], k_phi, o_phi, tau);
        let th = modify(base.angle(angles[1], tau_th[0]), m[1], k_th, o_th, tau_th);
        let psi = modify(base.angle(angles[2], tau[0]), m[2], [0.0; 3], o_psi, tau);
        let beta = jet(&p, Parameter::StrokePlane, None);
        (
            [
                WingAngles::new(phi.value, th.value, psi.value),
                WingAngles::new(phi.rate, th.rate, psi.rate),
                WingAngles::new(phi.acceleration, th.acceleration, psi.acceleration),
            ],
            [base.stroke_plane_angle() + beta[0], beta[1], beta[2]],
        )
    }

    /// One wing's `Q_i`, `Omega_i`, `Omega_i_dot` at `t` (eqs. 3-8 with a moving stroke
    /// plane, module documentation).
    pub fn wing(&self, side: WingSide, t: f64) -> AttitudeMotion {
        if self.settled() {
            return self.target.wing(side, t);
        }
        let ([a, r, acc], beta) = self.wing_angles(side, t);
        let q_e = wing::attitude(side, 0.0, &a);
        let w_e = wing::angular_velocity(side, &a, &r);
        let dw_e = wing::angular_acceleration(side, &a, &r, &acc);
        let axis = q_e.transpose() * Vec3::y();
        AttitudeMotion {
            attitude: wing::attitude(side, beta[0], &a),
            angular_velocity: w_e + axis * beta[1],
            angular_acceleration: dw_e + axis * beta[2] - w_e.cross(&axis) * beta[1],
        }
    }

    /// The abdomen pitch `theta_A` with rate and acceleration at `t` (eq. 9).
    pub fn abdomen_pitch(&self, t: f64) -> AngleSample {
        if self.settled() {
            return self.target.abdomen_pitch(t);
        }
        let p = self.schedule.params(t);
        let tau = self.schedule.phase(t);
        let c = self.phase_to_time();
        let lead = jet(&p, Parameter::AbdomenPhase, None);
        let th = [
            tau[0] + c * lead[0],
            tau[1] + c * lead[1],
            tau[2] + c * lead[2],
        ];
        modify(
            self.target.base().angle(Angle::AbdomenPitch, th[0]),
            self.means[6],
            jet(&p, Parameter::AbdomenAmplitude, None),
            jet(&p, Parameter::AbdomenMean, None),
            th,
        )
    }

    /// The thorax pitch motion of model (63) on the phase `tau(t)`.
    pub fn thorax(&self, t: f64) -> AttitudeMotion {
        if self.settled() {
            return self.target.thorax(t);
        }
        let tau = self.schedule.phase(t);
        let a = self.target.base().angle(Angle::ThoraxPitch, tau[0]);
        pitch_motion(AngleSample {
            value: a.value,
            rate: a.rate * tau[1],
            acceleration: a.acceleration * tau[1] * tau[1] + a.rate * tau[2],
        })
    }
}

impl JointMotion for Blended<'_> {
    #[inline]
    fn joint_motion(&self, t: f64) -> [AttitudeMotion; 3] {
        if self.settled() {
            return self.target.joint_motion(t);
        }
        [
            self.wing(WingSide::Right, t),
            self.wing(WingSide::Left, t),
            pitch_motion(self.abdomen_pitch(t)),
        ]
    }
}

impl ThoraxAttitude for Blended<'_> {
    #[inline]
    fn thorax_attitude(&self, t: f64) -> std::result::Result<AttitudeMotion, DynamicsError> {
        Ok(self.thorax(t))
    }
}
