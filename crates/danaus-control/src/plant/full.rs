//! The full model (57) as a plant: thorax, wings and abdomen all free on
//! `R^3 x SO(3)^4` (`K = 4`, `M = 18`), the joints driven by computed torques that track
//! the parameterised joint motion [`Modulated`]. The torques of eq. (61) are part of the
//! right-hand side: the joint states are integrated, not prescribed.
//!
//! The torque law ([`TrackingTorque`]) is the computed-torque controller of robotics: at
//! `(t, g, xi)` it commands the joint accelerations
//!
//! ```text
//! Omega_i_dot = E_i^T Omega_ri_dot - hat(w_i) E_i^T Omega_ri - k_p log(E_i) - k_d w_i,
//! E_i = Q_ri^T Q_i,   w_i = Omega_i - E_i^T Omega_ri
//! ```
//!
//! (`Q_ri, Omega_ri, Omega_ri_dot` the reference of joint `i` at `t`), solves (62) for the
//! thorax acceleration with them and returns the torques (61) that realise them in (57).
//! Since `E_i_dot = E_i hat(w_i)` and `w_i_dot = -k_p log(E_i) - k_d w_i`, the joint
//! errors obey `e'' + k_d e' + k_p e = 0` (`e = log E_i`, to first order), independent of
//! the thorax: on the reference (`E = I`, `w = 0`) they stay zero, the torques are those
//! of (61) and the thorax moves as in (62). With `k_p = k_d = 0` this is the dynamics'
//! [`danaus_dynamics::ComputedTorque`] (up to the frame of the rate error), and the joint
//! rows of `dP/dx` are neutral (multipliers 1, a Jordan pair per axis); with the gains
//! they are `exp(A_e T)` of the error dynamics, contracting, so the periodic joint start
//! of a wingbeat is unique and the trim over the whole state is well posed
//! (`docs/control.md`, "The full model (57)").

use danaus_dynamics::integrate::{IntegratorOptions, LieOde, RhsError, State, Tangent, integrate};
use danaus_dynamics::{
    Configuration, DynamicsError, Evaluation, FullModel, JointMotion, JointTorques, Model,
    Multibody, PrescribedWingsModel, Velocity, configuration_on_motion,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Mat3, Vec3, so3};

use serde::Serialize;

use crate::error::ControlError;
use crate::params::{Modulated, Params};
use crate::plant::{AtParams, FreeModel, Plant};

/// The gains of the joint-error feedback of [`TrackingTorque`]: `k_p = omega_n^2`,
/// `k_d = 2 zeta omega_n` (per joint and axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointGains {
    /// Natural frequency `omega_n` of the joint-error dynamics (rad/s).
    pub omega_n: f64,
    /// Damping ratio `zeta`.
    pub zeta: f64,
}

impl JointGains {
    /// No feedback: the pure computed torque (neutral joint errors).
    pub const NONE: JointGains = JointGains {
        omega_n: 0.0,
        zeta: 0.0,
    };

    /// The default for a wingbeat of period `period`: `omega_n = 4 pi / T` (twice the
    /// wingbeat frequency) and `zeta = 0.7`, so a joint error contracts by
    /// `exp(-zeta omega_n T) = exp(-2.8 pi) = 1.5e-4` per wingbeat, while the
    /// Dormand-Prince steps (about `T / 170` on the Monarch's wingbeat) stay far inside
    /// the stability region (`omega_n h` about 0.07): no stiffness. Chosen here, not
    /// measured.
    pub fn for_period(period: f64) -> Self {
        Self {
            omega_n: 4.0 * std::f64::consts::PI / period,
            zeta: 0.7,
        }
    }

    /// `k_p = omega_n^2` (1/s^2).
    pub fn kp(&self) -> f64 {
        self.omega_n * self.omega_n
    }

    /// `k_d = 2 zeta omega_n` (1/s).
    pub fn kd(&self) -> f64 {
        2.0 * self.zeta * self.omega_n
    }
}

/// The computed-torque law with joint-error feedback (module documentation): the joint
/// torques of eq. (61) that give the joints the commanded accelerations.
#[derive(Debug, Clone, Copy)]
pub struct TrackingTorque<'a, P: JointMotion> {
    body: &'a Multibody,
    joints: P,
    gains: JointGains,
}

impl<'a, P: JointMotion> TrackingTorque<'a, P> {
    /// The law for `body` tracking `joints` with `gains`.
    pub fn new(body: &'a Multibody, joints: P, gains: JointGains) -> Self {
        Self {
            body,
            joints,
            gains,
        }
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

impl<P: JointMotion> JointTorques for TrackingTorque<'_, P> {
    fn torques(&self, t: f64, g: &Configuration, xi: &Velocity) -> [Vec3; 3] {
        let acc = self.accelerations(t, g, xi);
        match self.body.thorax_acceleration(t, g, xi, &acc) {
            Ok(e) => self.body.joint_torques(&e),
            // An invalid state: NaN torques make the full model report it.
            Err(_) => [Vec3::repeat(f64::NAN); 3],
        }
    }
}

/// Model (57) on a borrowed body with the joints under [`TrackingTorque`] of the
/// kinematics at `p`: state `(R, Q_R, Q_L, Q_A; x, x_dot, Omega, Omega_R, Omega_L,
/// Omega_A)`, `K = 4`, `M = 18`. At each `p` it is the dynamics' [`FullModel`] of the
/// borrowed body (nothing cloned).
#[derive(Debug, Clone, Copy)]
pub struct FullPlant<'a> {
    body: &'a Multibody,
    base: &'a FlightKinematics,
    gains: JointGains,
}

/// The (57) model at fixed `p` that a [`FullPlant`] evaluates.
pub type FullModelAt<'a> = FullModel<TrackingTorque<'a, Modulated<'a>>, &'a Multibody>;

impl<'a> FullPlant<'a> {
    /// The model of `body` flying `base` modulated by the parameters, with the default
    /// joint gains [`JointGains::for_period`] of the base wingbeat.
    pub fn new(body: &'a Multibody, base: &'a FlightKinematics) -> Self {
        Self::with_gains(body, base, JointGains::for_period(base.period()))
    }

    /// As [`FullPlant::new`] with the joint-error gains `gains`.
    pub fn with_gains(body: &'a Multibody, base: &'a FlightKinematics, gains: JointGains) -> Self {
        Self { body, base, gains }
    }

    /// The joint-error gains.
    pub fn gains(&self) -> JointGains {
        self.gains
    }

    /// The dynamics' model (57) at `p`.
    pub fn at(&self, p: &Params) -> FullModelAt<'a> {
        let joints = Modulated::new(self.base, *p);
        FullModel::new(
            self.body,
            TrackingTorque::new(self.body, joints, self.gains),
        )
    }

    /// The full state at phase 0 with the thorax at `(x, R)` moving with `(x_dot, Omega)`
    /// and the joints on the reference of the kinematics at `p`.
    pub fn state(
        &self,
        p: &Params,
        x: &Vec3,
        r: &Mat3,
        x_dot: &Vec3,
        omega: &Vec3,
    ) -> State<4, 18> {
        let joints = Modulated::new(self.base, *p);
        let (g, xi) = configuration_on_motion(&joints, 0.0, x, r, x_dot, omega);
        FullModel::<danaus_dynamics::ZeroTorques>::state(&g, &xi)
    }

    /// The full state at phase 0 of a (62) state `y` (`(R; x, x_dot, Omega)`), the joints
    /// on the reference at `p`.
    pub fn from_thorax(&self, p: &Params, y: &State<1, 9>) -> State<4, 18> {
        let v = &y.vector;
        self.state(
            p,
            &Vec3::new(v[0], v[1], v[2]),
            &y.rotations[0],
            &Vec3::new(v[3], v[4], v[5]),
            &Vec3::new(v[6], v[7], v[8]),
        )
    }

    /// The thorax part `(R; x, x_dot, Omega)` of a full state: the (62) state.
    pub fn thorax(y: &State<4, 18>) -> State<1, 9> {
        let v = &y.vector;
        PrescribedWingsModel::<FlightKinematics>::state(
            &Vec3::new(v[0], v[1], v[2]),
            &y.rotations[0],
            &Vec3::new(v[3], v[4], v[5]),
            &Vec3::new(v[6], v[7], v[8]),
        )
    }
}

/// Means over one wingbeat of the joint torques and powers of (57) (`trim.json` of
/// `danaus trim --model full`); trapezoid rule on `samples` equally spaced samples of the
/// (periodic) wingbeat.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointMeans {
    /// Mean joint torques `[tau_R, tau_L, tau_A]` of eq. (61) (N m, F_B).
    pub mean_torque_nm: [[f64; 3]; 3],
    /// RMS of `|tau_i|` per joint (N m).
    pub rms_torque_nm: [f64; 3],
    /// Mean power per joint, `tau_i . (Q_i Omega_i)` (W).
    pub mean_joint_power_w: [f64; 3],
    /// Their sum (W).
    pub total_joint_power_w: f64,
    /// Mean power the wings give the air, `-xi . f_a` (W).
    pub aerodynamic_power_w: f64,
    /// Samples of the trapezoid rule.
    pub samples: usize,
}

impl FullPlant<'_> {
    /// The [`JointMeans`] of the wingbeat from `start` at `p` on `samples` samples.
    ///
    /// # Errors
    /// Fewer than 8 samples; the integration's or an evaluation's error.
    pub fn joint_means(
        &self,
        start: &State<4, 18>,
        p: &Params,
        integrator: &IntegratorOptions,
        samples: usize,
    ) -> crate::Result<JointMeans> {
        if samples < 8 {
            return Err(ControlError::invalid(
                "samples",
                format!("{samples} must be at least 8"),
            ));
        }
        let period = self.period(p);
        let times: Vec<f64> = (1..samples)
            .map(|i| period * i as f64 / samples as f64)
            .collect();
        let ode = AtParams { plant: self, p: *p };
        let sol = integrate(&ode, 0.0, start, &times, integrator)
            .map_err(|e| ControlError::dynamics("joint means", e.into()))?;
        let mut out = JointMeans {
            mean_torque_nm: [[0.0; 3]; 3],
            rms_torque_nm: [0.0; 3],
            mean_joint_power_w: [0.0; 3],
            total_joint_power_w: 0.0,
            aerodynamic_power_w: 0.0,
            samples,
        };
        let w = 1.0 / samples as f64;
        for (t, y) in std::iter::once((0.0, start)).chain(times.iter().copied().zip(&sol.states)) {
            let e = self
                .evaluate(t, y, p)
                .map_err(|e| ControlError::dynamics(format!("joint means at t = {t}"), e))?;
            let o = self.body.outputs(&e);
            for i in 0..3 {
                for a in 0..3 {
                    out.mean_torque_nm[i][a] += w * o.joint_torques[i][a];
                }
                out.rms_torque_nm[i] += w * o.joint_torques[i].norm_squared();
                out.mean_joint_power_w[i] += w * o.joint_power[i];
            }
            out.aerodynamic_power_w -= w * o.aerodynamic_power;
        }
        out.rms_torque_nm = out.rms_torque_nm.map(f64::sqrt);
        out.total_joint_power_w = out.mean_joint_power_w.iter().sum();
        Ok(out)
    }
}

impl Plant<4, 18> for FullPlant<'_> {
    fn evaluate(&self, t: f64, y: &State<4, 18>, p: &Params) -> Result<Evaluation, DynamicsError> {
        self.at(p).evaluate(t, y)
    }

    #[inline]
    fn rhs(&self, t: f64, y: &State<4, 18>, p: &Params) -> Result<Tangent<4, 18>, RhsError> {
        self.at(p).eval(t, y)
    }

    fn kinematics(&self) -> &FlightKinematics {
        self.base
    }

    fn multibody(&self) -> &Multibody {
        self.body
    }

    fn model(&self) -> FreeModel {
        FreeModel::Full
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::PrescribedWings;
    use danaus_dynamics::{ComputedTorque, DynamicsOptions};
    use danaus_morphology::Insect;

    /// On the reference the tracking torques are the dynamics' computed torques and the
    /// thorax rows of (57) are the right-hand side of (62): two implementations (the
    /// 15 x 15 solve of (57) with the torques of (61), and the solve of (62)) agree to
    /// rounding (1e-9 relative: two linear solves of condition ~1e4 each).
    #[test]
    fn on_the_reference_the_full_plant_is_the_prescribed_wings_plant() {
        let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
        let k = FlightKinematics::monarch_paper();
        let mut p = Params::zeros();
        p[0] = 0.1;
        p[2] = 0.05;
        let full = FullPlant::new(&body, &k);
        let wings = PrescribedWings::new(&body, &k);
        let y = PrescribedWings::state(
            &Vec3::new(0.1, 0.0, 0.2),
            &so3::exp(&Vec3::new(0.1, 0.3, -0.2)),
            &Vec3::new(1.0, 0.1, -0.3),
            &Vec3::new(0.5, -2.0, 1.0),
        );
        let m = Modulated::new(&k, p);
        for t in [0.0, 0.013, 0.05] {
            let w = wings.rhs(t, &y, &p).unwrap();
            // The full state on the reference at time t.
            let (g, xi) = configuration_on_motion(
                &m,
                t,
                &Vec3::new(0.1, 0.0, 0.2),
                &y.rotations[0],
                &Vec3::new(1.0, 0.1, -0.3),
                &Vec3::new(0.5, -2.0, 1.0),
            );
            let yf = FullModel::<danaus_dynamics::ZeroTorques>::state(&g, &xi);
            let f = full.rhs(t, &yf, &p).unwrap();
            let scale = 1.0 + w.vector.norm();
            assert!((f.vector.fixed_rows::<9>(0) - w.vector).norm() < 1e-9 * scale);
            assert!((f.rotations[0] - w.rotations[0]).norm() < 1e-12);
            let computed = ComputedTorque::new(&body, m).torques(t, &g, &xi);
            let tracking = TrackingTorque::new(&body, m, full.gains()).torques(t, &g, &xi);
            for i in 0..3 {
                assert!((computed[i] - tracking[i]).norm() <= 1e-10 * computed[i].norm());
            }
            // The joint accelerations are the reference's.
            for (i, r) in m.joint_motion(t).iter().enumerate() {
                let a = f.vector.fixed_rows::<3>(9 + 3 * i);
                assert!((a - r.angular_acceleration).norm() < 1e-8 * (1.0 + a.norm()));
            }
        }
    }
}
