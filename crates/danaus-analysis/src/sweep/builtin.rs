//! The built-in evaluator: the insect and kinematics modified by the point's parameters,
//! simulated with danaus-dynamics' run loop and averaged by `WingbeatMeans`.

use super::*;

/// The built-in evaluator: the insect and kinematics modified by the point's parameters,
/// simulated with the base case's model; outputs [`OUTPUT_NAMES`].
#[derive(Debug, Clone)]
pub struct BuiltinEvaluator {
    /// The insect.
    pub insect: Insect,
    /// The kinematics.
    pub kinematics: FlightKinematics,
    /// Options of the equations of motion.
    pub dynamics: DynamicsOptions,
    /// The integrator when the base case names none.
    pub integrator: IntegratorOptions,
    /// The base case.
    pub base: BaseCase,
}

impl BuiltinEvaluator {
    /// The embedded Monarch and the paper's kinematics with `base`.
    pub fn monarch(base: BaseCase) -> Self {
        Self {
            insect: Insect::monarch(),
            kinematics: FlightKinematics::monarch_paper(),
            dynamics: DynamicsOptions::default(),
            integrator: IntegratorOptions::default(),
            base,
        }
    }

    /// The insect and kinematics of one point.
    ///
    /// # Errors
    /// An unknown parameter name or a value the kinematics or morphology reject.
    pub fn configure(&self, params: &[(String, f64)]) -> Result<(Insect, FlightKinematics)> {
        let mut insect = self.insect.clone();
        let mut k = self.kinematics.clone();
        for (name, v) in params {
            let kin = |source: danaus_kinematics::KinematicsError| AnalysisError::Kinematics {
                context: format!("{name} = {v}"),
                source,
            };
            k = match name.as_str() {
                "abdomen_amplitude_scale" => {
                    k.scale_amplitude(Angle::AbdomenPitch, *v).map_err(kin)?
                }
                "abdomen_phase_deg" => k
                    .shift_phase(Angle::AbdomenPitch, v.to_radians())
                    .map_err(kin)?,
                "stroke_plane_deg" => k.with_stroke_plane_angle(v.to_radians()).map_err(kin)?,
                "frequency_hz" => k.with_frequency(*v).map_err(kin)?,
                "wing_mass_scale" => {
                    let mut spec = insect.to_spec();
                    spec.wing.mass *= v;
                    insect =
                        Insect::from_spec(&spec).map_err(|source| AnalysisError::Morphology {
                            context: format!("{name} = {v}"),
                            source,
                        })?;
                    k
                }
                other => {
                    let (angle, what) = other.rsplit_once('.').ok_or_else(|| unknown(other))?;
                    let angle: Angle = angle.parse().map_err(|_| unknown(other))?;
                    match what {
                        "amplitude_scale" => k.scale_amplitude(angle, *v).map_err(kin)?,
                        "phase_deg" => k.shift_phase(angle, v.to_radians()).map_err(kin)?,
                        _ => return Err(unknown(other)),
                    }
                }
            };
        }
        Ok((insect, k))
    }
}

fn unknown(name: &str) -> AnalysisError {
    AnalysisError::invalid(
        "parameter",
        format!(
            "unknown parameter `{name}` (expected one of {}, or <angle>.amplitude_scale / \
             <angle>.phase_deg)",
            PARAMETER_NAMES.join(", ")
        ),
    )
}

impl SweepEvaluator for BuiltinEvaluator {
    fn evaluate(&self, params: &[(String, f64)]) -> Result<Vec<(String, f64)>> {
        let (insect, k) = self.configure(params)?;
        let b = &self.base;
        b.validate()?;
        if b.model == ModelKind::Full {
            return Err(AnalysisError::invalid(
                "base.model",
                "sweeps run (63) or (62), not the full model (57) (its torques come from one \
                 (62) orbit)",
            ));
        }
        let body = Multibody::for_flight(&insect, &k, self.dynamics.clone())
            .map_err(|e| AnalysisError::dynamics("building the model", e))?;
        let t0 = b.initial.time;
        let period = k.period();
        let times = wingbeat_times(t0, period, b.wingbeats, b.samples_per_wingbeat);
        let integrator = b.integrator.unwrap_or(self.integrator);
        let spec = Run {
            kind: b.model,
            body: &body,
            kinematics: &k,
            initial: &b.initial,
            integrator: &integrator,
        };
        let mut averager =
            WingbeatAverager::last_wingbeats(t0, period, b.wingbeats, b.average_wingbeats);
        run(&spec, &times, &mut |s| averager.observe(s))
            .map_err(|e| AnalysisError::dynamics("the simulation", e))?;
        let m = averager.finish().ok_or_else(|| AnalysisError::NonFinite {
            what: "the wingbeat means".into(),
        })?;
        let p = m.joint_power;
        Ok(vec![
            ("forward_speed".into(), m.forward_speed),
            ("climb_rate".into(), m.climb_rate),
            ("power_right".into(), p[0]),
            ("power_left".into(), p[1]),
            ("power_abdomen".into(), p[2]),
            ("power_total".into(), m.total_joint_power()),
        ])
    }
}
