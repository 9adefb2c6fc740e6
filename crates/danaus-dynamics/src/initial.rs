//! [`InitialCondition`]: the start of a run, and the start state of each [`ModelKind`].

use danaus_kinematics::FlightKinematics;
use danaus_lie::{Mat3, Vec3, so3};
use serde::{Deserialize, Serialize};

use crate::error::DynamicsError;
use crate::joints::ZeroTorques;
use crate::kind::ModelKind;
use crate::models::{
    FullModel, FullState, JointMotion, PrescribedThoraxModel, PrescribedThoraxState,
    PrescribedWingsModel, PrescribedWingsState, ThoraxAttitude, configuration_on_motion,
};

/// The largest `|t0|` accepted (s). Beyond it the spacing of `f64` around `t0`
/// (`|t0| * 2.2e-16`) approaches the integrator's round-off step limit `|t| * 1e-14` and
/// then the steps of a wingbeat (about 1e-5 s at f = 10 Hz): at `|t0| = 1e30` time does not
/// advance at all. 1e6 s (eleven days) keeps a resolution of 2e-10 s.
pub const MAX_INITIAL_TIME: f64 = 1e6;

/// The largest magnitude of a pair's start induced velocity accepted (m/s): a tenth of the
/// speed of sound, beyond which the incompressible momentum balance of the wake does not
/// hold (an insect's is of the order of 1 m/s).
pub const MAX_INDUCED_VELOCITY: f64 = 34.0;

/// The initial condition of a run (paper section V.C: `x(0) = 0`,
/// `x_dot(0) = [1.0, 0, -0.3]` m/s NED). The thorax attitude and angular velocity matter
/// only for the models (62) and (57); by default they follow the prescribed thorax pitch
/// law at `t0`, `R = exp(theta_B(t0) e2^)`, `Omega = theta_B_dot(t0) e2`.
///
/// In TOML every key is optional and takes its default on its own (`time = 0`,
/// `position = [0, 0, 0]`, `velocity = [1, 0, -0.3]`); the pitch is given in degrees as
/// `thorax_pitch_deg` and stored here in radians. Unknown keys are rejected.
///
/// ```
/// use danaus_dynamics::InitialCondition;
/// let ic: InitialCondition = toml::from_str("position = [0.0, 0.0, -1.0]\nthorax_pitch_deg = 30.0")?;
/// assert_eq!(ic.velocity, [1.0, 0.0, -0.3]);
/// assert!((ic.thorax_pitch.unwrap() - 30f64.to_radians()).abs() < 1e-15);
/// # Ok::<(), toml::de::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialCondition {
    /// Start time `t0` (s); the kinematics laws are evaluated from there.
    pub time: f64,
    /// Thorax mass-centre position `x(t0)` in F_I (m, NED).
    pub position: [f64; 3],
    /// Thorax velocity `x_dot(t0)` in F_I (m/s, NED).
    pub velocity: [f64; 3],
    /// Thorax pitch at `t0` (rad), overriding `theta_B(t0)` (models 62, 57); TOML key
    /// `thorax_pitch_deg` in degrees.
    #[serde(
        rename = "thorax_pitch_deg",
        with = "degrees",
        skip_serializing_if = "Option::is_none"
    )]
    pub thorax_pitch: Option<f64>,
    /// Thorax angular velocity `Omega(t0)` in F_B (rad/s), overriding
    /// `theta_B_dot(t0) e2` (models 62, 57).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angular_velocity: Option<[f64; 3]>,
    /// Each wing pair's own induced velocity at `t0` in F_B (m/s), fore pair first: the
    /// start of the free flight's wake, overriding the momentum fixed point of the insect
    /// held at the start (`crate::wake::Wake::start`, [`crate::wake::Wake::with_own`]).
    /// Only with the induced flow on; `danaus trim` writes its wake's fixed point here, so
    /// that its `trimmed.toml` flies the trim's own orbit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub induced_velocity: Option<Vec<[f64; 3]>>,
}

impl Default for InitialCondition {
    fn default() -> Self {
        Self {
            time: 0.0,
            position: [0.0; 3],
            velocity: [1.0, 0.0, -0.3],
            thorax_pitch: None,
            angular_velocity: None,
            induced_velocity: None,
        }
    }
}

/// `Option<f64>` radians in memory, degrees in files.
mod degrees {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(rad) => s.serialize_some(&rad.to_degrees()),
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.map(f64::to_radians))
    }
}

/// The start state of a run, one variant per [`ModelKind`]. Built once per run, so the
/// size difference of the variants (432 vs 48 bytes) costs nothing worth a box.
#[derive(Debug, Clone, Copy)]
#[allow(clippy::large_enum_variant)]
pub enum StartState {
    /// `(x, x_dot)` of model (63).
    PrescribedThorax(PrescribedThoraxState),
    /// `(R; x, x_dot, Omega)` of model (62).
    PrescribedWings(PrescribedWingsState),
    /// The whole vehicle of model (57), the joints on their prescribed motion.
    Full(FullState),
}

impl InitialCondition {
    /// Checks that every number is finite and `|time| <=` [`MAX_INITIAL_TIME`], naming the
    /// first bad key (`initial.velocity`, ...).
    ///
    /// # Errors
    /// [`DynamicsError::InvalidInitial`] with the key and the limit.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let bad = |field: &str, reason: String| {
            Err(DynamicsError::InvalidInitial {
                field: format!("initial.{field}"),
                reason,
            })
        };
        if !(self.time.is_finite() && self.time.abs() <= MAX_INITIAL_TIME) {
            return bad(
                "time",
                format!(
                    "{} is outside [-{MAX_INITIAL_TIME:e}, {MAX_INITIAL_TIME:e}] s",
                    self.time
                ),
            );
        }
        let vectors = [
            ("position", Some(self.position)),
            ("velocity", Some(self.velocity)),
            ("angular_velocity", self.angular_velocity),
        ];
        for (field, v) in vectors {
            if let Some(v) = v
                && v.iter().any(|x| !x.is_finite())
            {
                return bad(field, format!("{v:?} is not finite"));
            }
        }
        if let Some(p) = self.thorax_pitch
            && !p.is_finite()
        {
            return bad(
                "thorax_pitch_deg",
                format!("{} is not finite", p.to_degrees()),
            );
        }
        for (k, v) in self.induced_velocity.iter().flatten().enumerate() {
            let norm = Vec3::from(*v).norm();
            if !norm.is_finite() || norm > MAX_INDUCED_VELOCITY {
                return bad(
                    "induced_velocity",
                    format!(
                        "pair {}: {v:?} is not finite or over {MAX_INDUCED_VELOCITY} m/s",
                        k + 1
                    ),
                );
            }
        }
        Ok(())
    }

    /// The thorax attitude and angular velocity at `t0`: the overrides, else the
    /// prescribed thorax motion `thorax` at `t0`.
    ///
    /// # Errors
    /// A thorax source that cannot answer at `t0`.
    pub fn thorax_start<A: ThoraxAttitude + ?Sized>(
        &self,
        thorax: &A,
    ) -> Result<(Mat3, Vec3), DynamicsError> {
        let th = thorax.thorax_attitude(self.time)?;
        let r = self
            .thorax_pitch
            .map(|p| so3::exp_axis(danaus_lie::Axis::Y, p))
            .unwrap_or(th.attitude);
        let omega = self
            .angular_velocity
            .map(Vec3::from)
            .unwrap_or(th.angular_velocity);
        Ok((r, omega))
    }

    /// The start state `(x, x_dot)` of model (63).
    pub fn prescribed_thorax_state(&self) -> PrescribedThoraxState {
        PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(
            &Vec3::from(self.position),
            &Vec3::from(self.velocity),
        )
    }

    /// The start state `(R; x, x_dot, Omega)` of model (62), the attitude and rate from
    /// [`Self::thorax_start`].
    ///
    /// # Errors
    /// As [`Self::thorax_start`].
    pub fn prescribed_wings_state<A: ThoraxAttitude + ?Sized>(
        &self,
        thorax: &A,
    ) -> Result<PrescribedWingsState, DynamicsError> {
        let (r, omega) = self.thorax_start(thorax)?;
        Ok(PrescribedWingsModel::<FlightKinematics>::state(
            &Vec3::from(self.position),
            &r,
            &Vec3::from(self.velocity),
            &omega,
        ))
    }

    /// The start state of model (57): the thorax as in [`Self::prescribed_wings_state`],
    /// the joints on their prescribed motion `joints` at `t0`.
    ///
    /// # Errors
    /// As [`Self::thorax_start`].
    pub fn full_state<P: JointMotion + ?Sized, A: ThoraxAttitude + ?Sized>(
        &self,
        joints: &P,
        thorax: &A,
    ) -> Result<FullState, DynamicsError> {
        let (r, omega) = self.thorax_start(thorax)?;
        let (g, xi) = configuration_on_motion(
            joints,
            self.time,
            &Vec3::from(self.position),
            &r,
            &Vec3::from(self.velocity),
            &omega,
        );
        Ok(FullModel::<ZeroTorques>::state(&g, &xi))
    }

    /// The start state of `kind` for the kinematics `k` (joints and thorax law).
    ///
    /// # Errors
    /// As [`Self::thorax_start`].
    pub fn start_state(
        &self,
        kind: ModelKind,
        k: &FlightKinematics,
    ) -> Result<StartState, DynamicsError> {
        Ok(match kind {
            ModelKind::PrescribedThorax => {
                StartState::PrescribedThorax(self.prescribed_thorax_state())
            }
            ModelKind::PrescribedWings => {
                StartState::PrescribedWings(self.prescribed_wings_state(k)?)
            }
            ModelKind::Full => StartState::Full(self.full_state(k, k)?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Missing keys take their defaults one by one; the pitch is read in degrees.
    #[test]
    fn keys_default_one_by_one_and_pitch_is_in_degrees() {
        let ic: InitialCondition = toml::from_str("time = 0.25").unwrap();
        assert_eq!(ic.time, 0.25);
        assert_eq!(ic.position, [0.0; 3]);
        assert_eq!(ic.velocity, [1.0, 0.0, -0.3]);
        assert_eq!(ic.thorax_pitch, None);
        let ic: InitialCondition = toml::from_str("thorax_pitch_deg = 90.0").unwrap();
        assert!((ic.thorax_pitch.unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        let back: InitialCondition = toml::from_str(&toml::to_string(&ic).unwrap()).unwrap();
        assert!((back.thorax_pitch.unwrap() - ic.thorax_pitch.unwrap()).abs() < 1e-15);
        assert!(toml::from_str::<InitialCondition>("velocty = [1.0, 0.0, 0.0]").is_err());
    }

    /// The start states agree with each other: (62) and (57) put the thorax where the
    /// thorax law says at `t0` unless overridden, and (57)'s joints on the kinematics.
    #[test]
    fn start_states_of_the_three_kinds_agree() {
        let k = FlightKinematics::monarch_paper();
        let ic = InitialCondition {
            time: 0.013,
            ..InitialCondition::default()
        };
        let th = k.thorax(ic.time);
        let y63 = ic.prescribed_thorax_state();
        let y62 = ic.prescribed_wings_state(&k).unwrap();
        let y57 = ic.full_state(&k, &k).unwrap();
        assert_eq!(y63.vector.as_slice(), &y62.vector.as_slice()[..6]);
        assert_eq!(y62.rotations[0], th.attitude);
        assert_eq!(y57.rotations[0], th.attitude);
        assert_eq!(y57.vector.as_slice()[..9], y62.vector.as_slice()[..]);
        let joints = k.joint_motion(ic.time);
        for (i, j) in joints.iter().enumerate() {
            assert_eq!(y57.rotations[i + 1], j.attitude);
        }
        let pitched = InitialCondition {
            thorax_pitch: Some(0.3),
            angular_velocity: Some([0.0, 0.0, 0.0]),
            ..ic
        };
        let y = pitched.prescribed_wings_state(&k).unwrap();
        assert_eq!(y.rotations[0], so3::exp_axis(danaus_lie::Axis::Y, 0.3));
        assert_eq!(y.vector.as_slice()[6..], [0.0; 3]);
    }

    /// Non-finite values and a start time beyond the limit are named with their key.
    #[test]
    fn bad_values_name_their_key() {
        let bad = |ic: InitialCondition| ic.validate().unwrap_err().to_string();
        let e = bad(InitialCondition {
            time: -1e30,
            ..InitialCondition::default()
        });
        assert!(e.contains("initial.time") && e.contains("1e6"), "{e}");
        let e = bad(InitialCondition {
            velocity: [f64::NAN, 0.0, 0.0],
            ..InitialCondition::default()
        });
        assert!(e.contains("initial.velocity"), "{e}");
        for v in [[f64::INFINITY, 0.0, 0.0], [0.0, 0.0, 40.0]] {
            let e = bad(InitialCondition {
                induced_velocity: Some(vec![[0.0, 0.0, 1.0], v]),
                ..InitialCondition::default()
            });
            assert!(
                e.contains("initial.induced_velocity") && e.contains("pair 2"),
                "{e}"
            );
        }
        assert!(InitialCondition::default().validate().is_ok());
    }
}
