//! Abdomen feedback inside the wingbeat: the abdomen pitch `theta_A` of model (62) is no
//! longer purely prescribed but steered by the thorax pitch, the hypothesis of the paper's
//! ref. \[34\] that the abdomen stabilises the body's pitch. The comparison
//! [`abdomen_feedback_comparison`] sets it against the per-wingbeat LQR of [`crate::lqr()`]:
//! multipliers of (62) open loop, with the feedback alone, with the LQR alone, and both.
//!
//! The law. The abdomen angle is the (modulated) prescribed law plus a deviation `delta`
//! that follows the command `u` through a second-order actuator (muscle) of natural
//! frequency `omega_n` and damping ratio `zeta`:
//!
//! ```text
//! u           = -k_theta (theta_B - theta_B_ref(t)) - k_omega (Omega_y - theta_B_ref_dot(t))
//! delta_ddot  = omega_n^2 (u - delta) - 2 zeta omega_n delta_dot
//! theta_A     = theta_A_law(t) + delta      (and its rates, eq. 9)
//! ```
//!
//! with `theta_B = atan2(-R_31, sqrt(R_11^2 + R_21^2))` the thorax pitch of `R = Rz Ry Rx`,
//! `Omega_y` the body pitch rate, and the reference the kinematics' (time-scaled) thorax
//! pitch law, the recorded pitch of model (63). The actuator keeps the abdomen
//! acceleration a function of the state: a direct law `theta_A(theta_B)` would make the
//! abdomen acceleration depend on the thorax acceleration, which (62) solves for. The
//! state grows by `(delta, delta_dot)`: `(R; x, x_dot, Omega, delta, delta_dot)`, `K = 1`,
//! `M = 11`.

use danaus_dynamics::integrate::{RhsError, State, Tangent};
use danaus_dynamics::{Configuration, DynamicsError, Evaluation, JointMotion, Multibody, Velocity};
use danaus_kinematics::{AngleSample, FlightKinematics};
use danaus_lie::{Mat3, Vec3};
use nalgebra::{DMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::error::{ControlError, Result};
use crate::lqr::{linearise, lqr};
use crate::params::{Modulated, NP, Parameter, Params, pitch_motion};
use crate::plant::{Plant, PrescribedWings};
use crate::trim::{TrimSpec, trim};
use danaus_dynamics::ModelKind;

/// The gains and actuator of the abdomen-on-thorax pitch feedback (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AbdomenFeedback {
    /// `k_theta`: abdomen command per thorax pitch error (rad/rad).
    pub k_theta: f64,
    /// `k_omega`: abdomen command per pitch-rate error (rad per rad/s).
    pub k_omega: f64,
    /// The actuator's natural frequency `omega_n / (2 pi)` (Hz).
    pub bandwidth_hz: f64,
    /// The actuator's damping ratio `zeta`.
    pub damping: f64,
}

impl AbdomenFeedback {
    /// Checks the fields.
    ///
    /// # Errors
    /// Names the first non-finite gain or non-positive actuator constant.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [("k_theta", self.k_theta), ("k_omega", self.k_omega)] {
            if !v.is_finite() {
                return Err(ControlError::invalid(name, format!("{v} must be finite")));
            }
        }
        for (name, v) in [
            ("bandwidth_hz", self.bandwidth_hz),
            ("damping", self.damping),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(ControlError::invalid(name, format!("{v} must be positive")));
            }
        }
        Ok(())
    }

    /// `omega_n` (rad/s).
    fn omega_n(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.bandwidth_hz
    }
}

/// The thorax pitch `theta_B` of `R = Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn thorax_pitch(r: &Mat3) -> f64 {
    danaus_lie::euler::euler_321(r)[1]
}

/// Model (62) with the abdomen feedback: state `(R; x, x_dot, Omega, delta, delta_dot)`.
#[derive(Debug, Clone, Copy)]
pub struct AbdomenFeedbackWings<'a> {
    body: &'a Multibody,
    base: &'a FlightKinematics,
    feedback: AbdomenFeedback,
}

impl<'a> AbdomenFeedbackWings<'a> {
    /// The model of `body` flying `base` (modulated by the parameters) with `feedback`.
    ///
    /// # Errors
    /// Invalid gains ([`AbdomenFeedback::validate`]).
    pub fn new(
        body: &'a Multibody,
        base: &'a FlightKinematics,
        feedback: AbdomenFeedback,
    ) -> Result<Self> {
        feedback.validate()?;
        Ok(Self {
            body,
            base,
            feedback,
        })
    }

    /// The state `(R; x, x_dot, Omega, delta, delta_dot)`.
    pub fn state(x: &Vec3, r: &Mat3, x_dot: &Vec3, omega: &Vec3, delta: [f64; 2]) -> State<1, 11> {
        let mut v = SVector::<f64, 11>::zeros();
        v.fixed_rows_mut::<3>(0).copy_from(x);
        v.fixed_rows_mut::<3>(3).copy_from(x_dot);
        v.fixed_rows_mut::<3>(6).copy_from(omega);
        v[9] = delta[0];
        v[10] = delta[1];
        State::new([*r], v)
    }

    /// The (62) state with the abdomen deviation at rest: `delta = delta_dot = 0`.
    pub fn lift(y: &State<1, 9>) -> State<1, 11> {
        let v = &y.vector;
        Self::state(
            &Vec3::new(v[0], v[1], v[2]),
            &y.rotations[0],
            &Vec3::new(v[3], v[4], v[5]),
            &Vec3::new(v[6], v[7], v[8]),
            [0.0, 0.0],
        )
    }

    /// The actuator acceleration `delta_ddot` at `(t, y)` (module documentation).
    fn delta_ddot(&self, k: &Modulated<'_>, t: f64, y: &State<1, 11>) -> f64 {
        let reference = k.thorax(t);
        let pitch_ref = thorax_pitch(&reference.attitude);
        let f = &self.feedback;
        let u = -f.k_theta * (thorax_pitch(&y.rotations[0]) - pitch_ref)
            - f.k_omega * (y.vector[7] - reference.angular_velocity.y);
        let w = f.omega_n();
        w * w * (u - y.vector[9]) - 2.0 * f.damping * w * y.vector[10]
    }
}

impl Plant<1, 11> for AbdomenFeedbackWings<'_> {
    fn evaluate(&self, t: f64, y: &State<1, 11>, p: &Params) -> Result<Evaluation, DynamicsError> {
        let k = Modulated::new(self.base, *p);
        let mut m = k.joint_motion(t);
        let a = k.abdomen_pitch(t);
        m[2] = pitch_motion(AngleSample {
            value: a.value + y.vector[9],
            rate: a.rate + y.vector[10],
            acceleration: a.acceleration + self.delta_ddot(&k, t, y),
        });
        let v = &y.vector;
        let g = Configuration {
            x: Vec3::new(v[0], v[1], v[2]),
            r: y.rotations[0],
            q: m.map(|a| a.attitude),
        };
        let xi = Velocity {
            x_dot: Vec3::new(v[3], v[4], v[5]),
            omega: Vec3::new(v[6], v[7], v[8]),
            omega_links: m.map(|a| a.angular_velocity),
        };
        self.body
            .thorax_acceleration(t, &g, &xi, &m.map(|a| a.angular_acceleration))
    }

    fn rhs(&self, t: f64, y: &State<1, 11>, p: &Params) -> Result<Tangent<1, 11>, RhsError> {
        let e = self.evaluate(t, y, p)?;
        let mut d = SVector::<f64, 11>::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&e.velocity.x_dot);
        d.fixed_rows_mut::<6>(3)
            .copy_from(&e.acceleration.fixed_rows::<6>(0));
        d[9] = y.vector[10];
        d[10] = self.delta_ddot(&Modulated::new(self.base, *p), t, y);
        Ok(Tangent::new([e.velocity.omega], d))
    }

    fn kinematics(&self) -> &FlightKinematics {
        self.base
    }

    fn multibody(&self) -> &Multibody {
        self.body
    }

    fn model(&self) -> ModelKind {
        ModelKind::PrescribedWings
    }
}

/// One trimmed configuration of the comparison.
#[derive(Debug, Clone, Serialize)]
pub struct FeedbackCase {
    /// `open_loop`, `abdomen_feedback`, `lqr` or `abdomen_feedback_and_lqr`.
    pub name: String,
    /// Moduli of the wingbeat-map multipliers (open loop: eigenvalues of `A`; with the
    /// LQR: of `A - B K`), decreasing.
    pub multipliers: Vec<f64>,
    /// The largest of them.
    pub max_modulus: f64,
}

/// The outcome of [`abdomen_feedback_comparison`].
#[derive(Debug, Clone, Serialize)]
pub struct AbdomenFeedbackReport {
    /// The feedback compared.
    pub feedback: AbdomenFeedback,
    /// The commanded mean velocity (m/s, F_I, NED).
    pub velocity: [f64; 3],
    /// The LQR's control parameters.
    pub controls: Vec<String>,
    /// Trim residuals without and with the feedback.
    pub trim_residuals: [f64; 2],
    /// The trimmed parameters without and with the feedback (name -> value).
    pub trim_parameters: [std::collections::BTreeMap<String, f64>; 2],
    /// The four cases, in the order open loop, feedback, LQR, both.
    pub cases: Vec<FeedbackCase>,
}

fn moduli(mu: &[danaus_analysis::floquet::Complex]) -> Vec<f64> {
    mu.iter().map(|m| m.modulus()).collect()
}

fn case(name: &str, multipliers: Vec<f64>) -> FeedbackCase {
    FeedbackCase {
        name: name.into(),
        max_modulus: multipliers.iter().copied().fold(0.0, f64::max),
        multipliers,
    }
}

fn parameters(p: &Params) -> std::collections::BTreeMap<String, f64> {
    Parameter::ALL
        .iter()
        .map(|q| (q.name().to_string(), p[q.index()]))
        .collect()
}

/// Trims (62) for `spec` from the kinematics' thorax motion at rest in the commanded
/// velocity, then the same model with the abdomen `feedback` (warm-started from the first
/// trim, the actuator at rest), and compares the multipliers of the wingbeat map: open
/// loop, the feedback alone, the per-wingbeat LQR on `controls` alone (`Q = I`, `R = I`)
/// and both (the LQR designed on the model with the feedback).
///
/// # Errors
/// Invalid gains or spec, a trim that does not converge, a failing LQR design.
pub fn abdomen_feedback_comparison(
    body: &Multibody,
    kinematics: &FlightKinematics,
    spec: &TrimSpec,
    feedback: &AbdomenFeedback,
    controls: &[Parameter],
) -> Result<AbdomenFeedbackReport> {
    let plain = PrescribedWings::new(body, kinematics);
    let with = AbdomenFeedbackWings::new(body, kinematics, *feedback)?;
    let th = kinematics.thorax(0.0);
    let y0 = PrescribedWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &spec.velocity,
        &th.angular_velocity,
    );
    let t0 = trim::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(&plain, &y0, &Params::zeros(), spec)?;
    let t1 = trim::<_, 1, 11, 14, { 11 + 196 + 14 * NP }>(
        &with,
        &AbdomenFeedbackWings::lift(&t0.start),
        &t0.params,
        spec,
    )?;
    let l0 = linearise(&t0.sensitivity, controls)?;
    let l1 = linearise(&t1.sensitivity, controls)?;
    let m = controls.len();
    let k0 = lqr(&l0, &DMatrix::identity(9, 9), &DMatrix::identity(m, m))?;
    let k1 = lqr(&l1, &DMatrix::identity(11, 11), &DMatrix::identity(m, m))?;
    Ok(AbdomenFeedbackReport {
        feedback: *feedback,
        velocity: [spec.velocity.x, spec.velocity.y, spec.velocity.z],
        controls: controls.iter().map(|c| c.name().to_string()).collect(),
        trim_residuals: [t0.residual, t1.residual],
        trim_parameters: [parameters(&t0.params), parameters(&t1.params)],
        cases: vec![
            case("open_loop", moduli(&l0.open_loop_multipliers)),
            case("abdomen_feedback", moduli(&l1.open_loop_multipliers)),
            case("lqr", moduli(&k0.closed_loop_multipliers)),
            case(
                "abdomen_feedback_and_lqr",
                moduli(&k1.closed_loop_multipliers),
            ),
        ],
    })
}
