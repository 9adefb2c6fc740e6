//! The full model (57) as a plant: thorax, wings and abdomen all free on
//! `R^3 x SO(3)^4` (`K = 4`, `M = 18`), the joints driven by computed torques that track
//! the parameterised joint motion [`Modulated`]. The torques of eq. (61) are part of the
//! right-hand side: the joint states are integrated, not prescribed.
//!
//! The torque law is the dynamics' computed-torque driver [`ComputedTorque`] (its module
//! documentation derives it): it commands the joint accelerations that track the
//! reference with joint-error feedback of [`JointGains`] (the one gain type and default of
//! every (57) joint driver), and the full model solves (57) with them in one pass
//! ([`Multibody::commanded_acceleration`]). The joint errors obey
//! `e'' + k_d e' + k_p e = 0` (`e = log E_i`, to first order), independent of the thorax:
//! on the reference (`E = I`, `w = 0`) they stay zero, the torques are those of (61) and
//! the thorax moves as in (62). With [`JointGains::NONE`] the joint rows of `dP/dx` are
//! neutral (multipliers 1, a Jordan pair per axis); with the gains they are `exp(A_e T)`
//! of the error dynamics, contracting, so the periodic joint start of a wingbeat is
//! unique and the trim over the whole state is well posed (`docs/control.md`, "The full
//! model (57)").

use danaus_dynamics::integrate::{IntegratorOptions, LieOde, RhsError, State, Tangent, integrate};
use danaus_dynamics::{
    ComputedTorque, DynamicsError, Evaluation, FullModel, JointGains, Model, Multibody,
    PrescribedWingsModel, configuration_on_motion,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Mat3, Vec3};

use serde::Serialize;

use crate::error::ControlError;
use crate::params::{Modulated, Params};
use crate::plant::{AtParams, Plant};
use danaus_dynamics::ModelKind;

/// Model (57) on a borrowed body with the joints under [`ComputedTorque`] of the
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
pub type FullModelAt<'a> = FullModel<ComputedTorque<Modulated<'a>, &'a Multibody>, &'a Multibody>;

impl<'a> FullPlant<'a> {
    /// The model of `body` flying `base` modulated by the parameters, with the default
    /// joint gains [`JointGains::default`].
    pub fn new(body: &'a Multibody, base: &'a FlightKinematics) -> Self {
        Self::with_gains(body, base, JointGains::default())
    }

    /// As [`FullPlant::new`] with the joint-error gains `gains`.
    pub fn with_gains(body: &'a Multibody, base: &'a FlightKinematics, gains: JointGains) -> Self {
        Self { body, base, gains }
    }

    /// The joint-error gains.
    pub fn gains(&self) -> JointGains {
        self.gains
    }

    /// The (62) plant of the same body and kinematics: the joints prescribed on the
    /// kinematics at `p`, which the computed torque makes (57) follow exactly from a
    /// start on them ([`crate::trim::trim_full`] trims it first).
    pub fn prescribed_wings(&self) -> crate::plant::PrescribedWings<'a> {
        crate::plant::PrescribedWings::new(self.body, self.base)
    }

    /// The dynamics' model (57) at `p`.
    pub fn at(&self, p: &Params) -> FullModelAt<'a> {
        let joints = Modulated::new(self.base, *p);
        FullModel::new(
            self.body,
            ComputedTorque::with_gains(self.body, joints, self.gains),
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

    fn model(&self) -> ModelKind {
        ModelKind::Full
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::PrescribedWings;
    use danaus_dynamics::{DynamicsOptions, JointMotion, JointTorques};
    use danaus_lie::so3;
    use danaus_morphology::Insect;

    /// Two implementations of (57) under the computed torque agree: the one-pass solve
    /// of the plant (the thorax rows with the commanded joint accelerations) and the
    /// 15 x 15 solve of (57) with the torques of (61) that the law returns, on the
    /// reference and off it (joints turned by 0.1 rad and spun by 5 rad/s off the
    /// reference, where the feedback acts); on the reference the thorax rows are the
    /// right-hand side of (62) and the joint accelerations the reference's. Bound: 1e-9
    /// relative, two linear solves of condition ~1e4 each in double precision.
    #[test]
    fn the_one_pass_solve_is_the_full_solve_with_the_computed_torques() {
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
        let law = ComputedTorque::with_gains(&body, m, full.gains());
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
            // The joint accelerations are the reference's.
            for (i, r) in m.joint_motion(t).iter().enumerate() {
                let a = f.vector.fixed_rows::<3>(9 + 3 * i);
                assert!((a - r.angular_acceleration).norm() < 1e-8 * (1.0 + a.norm()));
            }
            // Off the reference: the 15 x 15 solve with the law's torques.
            let (mut g2, mut xi2) = (g, xi);
            for i in 0..3 {
                g2.q[i] *= so3::exp(&Vec3::new(0.1, -0.05 * i as f64, 0.07));
                xi2.omega_links[i] += Vec3::new(5.0, -3.0, 2.0 * i as f64);
            }
            let one_pass = full
                .at(&p)
                .evaluate(
                    t,
                    &FullModel::<danaus_dynamics::ZeroTorques>::state(&g2, &xi2),
                )
                .unwrap();
            let tau = law.torques(t, &g2, &xi2);
            let solved = body.full_acceleration(t, &g2, &xi2, &tau).unwrap();
            let d = (one_pass.acceleration - solved.acceleration).norm();
            assert!(d < 1e-9 * (1.0 + solved.acceleration.norm()), "{d:.3e}");
            let commanded = law.accelerations(t, &g2, &xi2);
            for (i, c) in commanded.iter().enumerate() {
                let a = solved.acceleration.fixed_rows::<3>(6 + 3 * i);
                assert!((a - c).norm() < 1e-9 * (1.0 + a.norm()));
            }
        }
    }
}
