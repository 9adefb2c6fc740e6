//! What drives the joints of the full model (57): the [`JointTorques`] trait, the one gain
//! type [`JointGains`] of every joint driver (natural frequency and damping ratio, one
//! documented default), and the computed-torque driver [`ComputedTorque`], the joint
//! torques of eq. (61) that give the joints commanded accelerations (tracking of the
//! prescribed kinematics with joint-error feedback).
//!
//! The computed-torque law (robotics' "computed torque", here on `SO(3)` per joint): at
//! `(t, g, xi)` it commands the joint accelerations
//!
//! ```text
//! Omega_i_dot = E_i^T Omega_ri_dot - w_i x (E_i^T Omega_ri) - k_p log(E_i) - k_d w_i,
//! E_i = Q_ri^T Q_i,   w_i = Omega_i - E_i^T Omega_ri
//! ```
//!
//! (`Q_ri, Omega_ri, Omega_ri_dot` the reference of joint `i` at `t`, eqs. 3-9;
//! `k_p = omega_n^2`, `k_d = 2 zeta omega_n`). Since `E_i_dot = E_i hat(w_i)` and
//! `w_i_dot = -k_p log(E_i) - k_d w_i`, the joint errors obey `e'' + k_d e' + k_p e = 0`
//! (`e = log E_i`, to first order) whatever the thorax does; on the reference they stay
//! zero and the thorax moves exactly as in (62). [`FullModel`](crate::FullModel) solves
//! such a law in one pass ([`Multibody::commanded_acceleration`]): the torques of (61) that
//! realise the commanded accelerations in (57) are, by construction, solved by them, so
//! only the thorax rows (the six of eq. 62) are solved, with one evaluation of the
//! aerodynamics and of the inertia terms.

use std::borrow::Borrow;

use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Mat3, Vec3, so3};
use danaus_morphology::MassModel;
use serde::{Deserialize, Serialize};

use crate::config::{Configuration, Velocity};
use crate::error::DynamicsError;
use crate::multibody::Multibody;

/// Joint torques `[tau_R, tau_L, tau_A]`, resolved in F_B, as functions of time and state:
/// what drives the full model (57). Implement it to plug in a controller.
pub trait JointTorques {
    /// The torques at `(t, g, xi)`.
    fn torques(&self, t: f64, g: &Configuration, xi: &Velocity) -> [Vec3; 3];

    /// For a computed-torque law: the joint accelerations `[Omega_R_dot, Omega_L_dot,
    /// Omega_A_dot]` (F_i) it commands at `(t, g, xi)`, its torques being by definition
    /// those of eq. (61) that realise them on the model it drives. The full model then
    /// solves (57) with them directly ([`Multibody::commanded_acceleration`]) instead of
    /// computing the torques and solving the 15 x 15 system. `None` (the default): the
    /// law gives torques only.
    fn commanded_accelerations(
        &self,
        _t: f64,
        _g: &Configuration,
        _xi: &Velocity,
    ) -> Option<[Vec3; 3]> {
        None
    }
}

/// No joint torque: the joints are free spherical hinges.
#[derive(Debug, Clone, Copy, Default)]
pub struct ZeroTorques;

impl JointTorques for ZeroTorques {
    fn torques(&self, _t: f64, _g: &Configuration, _xi: &Velocity) -> [Vec3; 3] {
        [Vec3::zeros(); 3]
    }
}

impl<F: Fn(f64, &Configuration, &Velocity) -> [Vec3; 3]> JointTorques for F {
    fn torques(&self, t: f64, g: &Configuration, xi: &Velocity) -> [Vec3; 3] {
        self(t, g, xi)
    }
}

/// The gains of every joint driver of the full model (57): the natural frequency `f_n`
/// (Hz, `omega_n = 2 pi f_n`) and the damping ratio `zeta` of the joint-error dynamics,
/// the same for the three joints and every axis.
///
/// - In [`ComputedTorque`] (the facade's `simulate`, `trim` and `fly` of (57), the
///   control crate's plant): `k_p = omega_n^2`, `k_d = 2 zeta omega_n` on the
///   commanded accelerations (module documentation), so the joint errors obey
///   `e'' + 2 zeta omega_n e' + omega_n^2 e = 0` exactly to first order.
/// - In the analysis crate's PD feedback about open-loop periodic torques (the Floquet
///   analysis of (57)): stiffness `K_i = omega_n^2 J_i` and damping
///   `C_i = 2 zeta omega_n J_i` from the link's inertia about its joint `J_i` (eq. 44),
///   so that an isolated link on a fixed thorax has the same error dynamics
///   ([`JointGains::torque_gains`]).
///
/// The default is `f_n` = [`JointGains::DEFAULT_FREQUENCY_HZ`] and `zeta` =
/// [`JointGains::DEFAULT_DAMPING_RATIO`] (chosen, not measured; see the constants).
/// [`JointGains::NONE`] is no feedback (pure computed torque, or open-loop torques).
///
/// ```
/// use danaus_dynamics::JointGains;
/// let g = JointGains::default();
/// assert_eq!(g.frequency_hz, JointGains::DEFAULT_FREQUENCY_HZ);
/// assert!((g.kp() - g.omega_n().powi(2)).abs() <= 1e-12 * g.kp());
/// assert!(JointGains::NONE.is_open_loop());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointGains {
    /// Natural frequency `f_n` of the joint-error dynamics (Hz); 0: no feedback.
    pub frequency_hz: f64,
    /// Damping ratio `zeta`.
    pub damping_ratio: f64,
}

impl Default for JointGains {
    fn default() -> Self {
        Self {
            frequency_hz: Self::DEFAULT_FREQUENCY_HZ,
            damping_ratio: Self::DEFAULT_DAMPING_RATIO,
        }
    }
}

impl JointGains {
    /// The default natural frequency, 120 Hz (about twelve Monarch wingbeat frequencies).
    /// Chosen for the open-loop-torque analysis, where it is needed: the (61) torques of a
    /// (62) orbit replayed with PD joint feedback leave the full model's orbit violently
    /// unstable below about 30 Hz (|mu| ~ 2e5 open loop, 11 at 15 Hz) and its multipliers
    /// approach those of (62) from 30 Hz on (`docs/equations/danaus-analysis.md`). For the
    /// computed-torque law any positive gain gives the same orbits; 120 Hz contracts a
    /// joint error by `exp(-zeta omega_n T)` ~ 1e-22 per Monarch wingbeat with
    /// `omega_n h` ~ 0.4 for the Dormand-Prince steps (inside the stability region: not
    /// stiff).
    pub const DEFAULT_FREQUENCY_HZ: f64 = 120.0;

    /// The default damping ratio, 0.7 (the classical compromise between overshoot and
    /// settling time of a second-order loop).
    pub const DEFAULT_DAMPING_RATIO: f64 = 0.7;

    /// No feedback: the pure computed torque (neutral joint errors), or open-loop torques.
    pub const NONE: JointGains = JointGains {
        frequency_hz: 0.0,
        damping_ratio: Self::DEFAULT_DAMPING_RATIO,
    };

    /// The gains of natural frequency `frequency_hz` (Hz) with the default damping ratio.
    pub fn with_frequency(frequency_hz: f64) -> Self {
        Self {
            frequency_hz,
            ..Self::default()
        }
    }

    /// `omega_n = 2 pi f_n` (rad/s).
    pub fn omega_n(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.frequency_hz
    }

    /// `k_p = omega_n^2` (1/s^2).
    pub fn kp(&self) -> f64 {
        let w = self.omega_n();
        w * w
    }

    /// `k_d = 2 zeta omega_n` (1/s).
    pub fn kd(&self) -> f64 {
        2.0 * self.damping_ratio * self.omega_n()
    }

    /// Whether there is no feedback (`frequency_hz = 0`).
    pub fn is_open_loop(&self) -> bool {
        self.frequency_hz == 0.0
    }

    /// Checks the gains (non-negative and finite).
    ///
    /// # Errors
    /// [`DynamicsError::InvalidOption`] naming `joint_feedback.frequency_hz` or
    /// `joint_feedback.damping_ratio` and the value.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        for (name, v) in [
            ("joint_feedback.frequency_hz", self.frequency_hz),
            ("joint_feedback.damping_ratio", self.damping_ratio),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(DynamicsError::InvalidOption {
                    field: name.into(),
                    reason: format!("{v} must be non-negative and finite"),
                });
            }
        }
        Ok(())
    }

    /// The PD torque gains `(K_i, C_i) = (omega_n^2 J_i, 2 zeta omega_n J_i)` (F_i;
    /// N m/rad, N m s/rad) of the right wing, left wing and abdomen of `mass` (`J_i` the
    /// inertia about the joint, eq. 44).
    pub fn torque_gains(&self, mass: &MassModel) -> [(Mat3, Mat3); 3] {
        let w = self.omega_n();
        [&mass.right_wing, &mass.left_wing, &mass.abdomen].map(|l| {
            (
                l.inertia * (w * w),
                l.inertia * (2.0 * self.damping_ratio * w),
            )
        })
    }
}

/// The computed-torque driver of the full model (57) (module documentation): the joint
/// torques of eq. (61) that give the joints the commanded accelerations, tracking the
/// prescribed motion `P` with joint-error feedback of [`JointGains`]. Driving
/// [`FullModel`](crate::FullModel) with it from a state on the prescribed motion
/// reproduces the [`PrescribedWingsModel`](crate::PrescribedWingsModel) solution. The
/// body is owned (`B = Multibody`) or borrowed (`B = &Multibody`, no clone); it serves
/// [`JointTorques::torques`], while a full model driven by this law solves with its own
/// body.
#[derive(Debug, Clone, Copy)]
pub struct ComputedTorque<P: JointMotion = FlightKinematics, B: Borrow<Multibody> = Multibody> {
    body: B,
    joints: P,
    gains: JointGains,
}

impl<P: JointMotion, B: Borrow<Multibody>> ComputedTorque<P, B> {
    /// The law for `body` tracking `joints` with the default [`JointGains`].
    pub fn new(body: B, joints: P) -> Self {
        Self::with_gains(body, joints, JointGains::default())
    }

    /// The law for `body` tracking `joints` with `gains`.
    pub fn with_gains(body: B, joints: P, gains: JointGains) -> Self {
        Self {
            body,
            joints,
            gains,
        }
    }

    /// The joint-error gains.
    pub fn gains(&self) -> JointGains {
        self.gains
    }

    /// The commanded joint accelerations `Omega_i_dot` (link frames) at `(t, g, xi)`.
    pub fn accelerations(&self, t: f64, g: &Configuration, xi: &Velocity) -> [Vec3; 3] {
        let reference = self.joints.joint_motion(t);
        let (kp, kd) = (self.gains.kp(), self.gains.kd());
        std::array::from_fn(|i| {
            let r = &reference[i];
            let e = r.attitude.transpose() * g.q[i];
            let et = e.transpose();
            let w = xi.omega_links[i] - et * r.angular_velocity;
            let mut a = et * r.angular_acceleration - w.cross(&(et * r.angular_velocity));
            if kp != 0.0 || kd != 0.0 {
                a -= so3::log(&e) * kp + w * kd;
            }
            a
        })
    }
}

impl<P: JointMotion, B: Borrow<Multibody>> JointTorques for ComputedTorque<P, B> {
    fn torques(&self, t: f64, g: &Configuration, xi: &Velocity) -> [Vec3; 3] {
        let acc = self.accelerations(t, g, xi);
        match self.body.borrow().computed_torque(t, g, xi, &acc) {
            Ok((_, tau)) => tau,
            // An invalid state: NaN torques make the full model report it.
            Err(_) => [Vec3::repeat(f64::NAN); 3],
        }
    }

    fn commanded_accelerations(
        &self,
        t: f64,
        g: &Configuration,
        xi: &Velocity,
    ) -> Option<[Vec3; 3]> {
        Some(self.accelerations(t, g, xi))
    }
}

/// Prescribed motion of the joints: `[Q_R, Q_L, Q_A]` with rates and accelerations
/// (eqs. 3-9), for models (62) and (63).
pub trait JointMotion {
    /// The right wing, left wing and abdomen motions relative to the thorax at `t`.
    fn joint_motion(&self, t: f64) -> [AttitudeMotion; 3];
}

impl JointMotion for FlightKinematics {
    fn joint_motion(&self, t: f64) -> [AttitudeMotion; 3] {
        [self.right_wing(t), self.left_wing(t), self.abdomen(t)]
    }
}

impl<T: JointMotion + ?Sized> JointMotion for &T {
    fn joint_motion(&self, t: f64) -> [AttitudeMotion; 3] {
        (**self).joint_motion(t)
    }
}
