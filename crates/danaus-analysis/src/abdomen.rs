//! The abdomen study (paper section V.D, Fig. 13; issue 7): the flight with the measured
//! abdomen undulation, with the abdomen fixed at its mean pitch, and with the undulation in
//! opposite phase (`2 mean - theta_A`), for the prescribed-thorax model (63) and the
//! prescribed-wings model (62). Reports danaus-dynamics' `WingbeatMeans` over the last
//! wingbeats: the mean forward speed (`+x`) and climb rate (`-z`, NED), the mean power of each joint (eq. 61 torques times the
//! joint rates) and whether the paper's ordering measured > fixed > opposite holds.

use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{
    DynamicsOptions, InitialCondition, ModelKind, Multibody, Run, Sample, WingbeatAverager, run,
    wingbeat_times,
};
use danaus_kinematics::{AbdomenMode, Angle, FlightKinematics};
use danaus_morphology::Insect;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result};

/// The models the study runs by default: (63), then (62).
pub const DEFAULT_MODELS: [ModelKind; 2] =
    [ModelKind::PrescribedThorax, ModelKind::PrescribedWings];

/// The three abdomen modes in the order of the study.
pub const MODES: [AbdomenMode; 3] = [
    AbdomenMode::Measured,
    AbdomenMode::Fixed,
    AbdomenMode::Opposite,
];

/// The name of an abdomen mode (`measured`, `fixed`, `opposite`).
pub fn mode_name(mode: AbdomenMode) -> &'static str {
    match mode {
        AbdomenMode::Measured => "measured",
        AbdomenMode::Fixed => "fixed",
        AbdomenMode::Opposite => "opposite",
    }
}

/// What the study simulates.
#[derive(Debug, Clone)]
pub struct AbdomenStudyInput {
    /// The insect.
    pub insect: Insect,
    /// The kinematics with the measured abdomen law (the mode is overridden per case).
    pub kinematics: FlightKinematics,
    /// Options of the equations of motion.
    pub dynamics: DynamicsOptions,
    /// The initial condition (the paper's by default).
    pub initial: InitialCondition,
    /// The models to run (default both, (63) then (62)).
    pub models: Vec<ModelKind>,
    /// Wingbeats simulated (paper: 50).
    pub wingbeats: usize,
    /// The last wingbeats averaged over (default 10).
    pub average_wingbeats: usize,
    /// Output samples per wingbeat (default 32); the joint powers are averaged over them.
    pub samples_per_wingbeat: usize,
    /// Integrator options (default [`IntegratorOptions::default`]).
    pub integrator: IntegratorOptions,
}

impl AbdomenStudyInput {
    /// The paper's study: the embedded Monarch and kinematics, 50 wingbeats, both models.
    pub fn monarch() -> Self {
        Self::new(Insect::monarch(), FlightKinematics::monarch_paper())
    }

    /// The study of `insect` with `kinematics` and the defaults.
    pub fn new(insect: Insect, kinematics: FlightKinematics) -> Self {
        Self {
            insect,
            kinematics,
            dynamics: DynamicsOptions::default(),
            initial: InitialCondition::default(),
            models: DEFAULT_MODELS.to_vec(),
            wingbeats: 50,
            average_wingbeats: 10,
            samples_per_wingbeat: 32,
            integrator: IntegratorOptions::default(),
        }
    }

    fn validate(&self) -> Result<()> {
        if self.wingbeats == 0
            || self.average_wingbeats == 0
            || self.average_wingbeats > self.wingbeats
        {
            return Err(AnalysisError::invalid(
                "average_wingbeats",
                format!(
                    "need 0 < average_wingbeats ({}) <= wingbeats ({})",
                    self.average_wingbeats, self.wingbeats
                ),
            ));
        }
        if self.samples_per_wingbeat < 4 {
            return Err(AnalysisError::invalid(
                "samples_per_wingbeat",
                "must be at least 4",
            ));
        }
        if self.models.is_empty() {
            return Err(AnalysisError::invalid("models", "no model to run"));
        }
        if self.models.contains(&ModelKind::Full) {
            return Err(AnalysisError::invalid(
                "models",
                "the full model (57) is driven by torques recovered along one (62) orbit, \
                 which the abdomen modes change; the abdomen study runs (63) and (62)",
            ));
        }
        Ok(())
    }
}

/// One sample of a case's trajectory (for the Fig. 13 figure).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StudySample {
    /// Time (s).
    pub t: f64,
    /// Thorax position in F_I (m, NED).
    pub position: [f64; 3],
    /// Thorax velocity in F_I (m/s, NED).
    pub velocity: [f64; 3],
    /// Thorax pitch (deg, nose up), `asin(-R_31)`.
    pub thorax_pitch_deg: f64,
    /// Abdomen pitch relative to the thorax (deg).
    pub abdomen_pitch_deg: f64,
    /// Joint powers `[right wing, left wing, abdomen]` (W).
    pub joint_power: [f64; 3],
}

/// One case: a model and an abdomen mode.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AbdomenCase {
    /// The model.
    pub model: ModelKind,
    /// The abdomen mode.
    pub mode: AbdomenMode,
    /// Mean forward speed `+x_dot` over the last wingbeats (m/s).
    pub forward_speed: f64,
    /// Mean climb rate `-z_dot` over the last wingbeats (m/s).
    pub climb_rate: f64,
    /// Mean power of each joint `[right wing, left wing, abdomen]` over the last
    /// wingbeats (W).
    pub joint_power: [f64; 3],
    /// Their sum (W).
    pub total_power: f64,
    /// The trajectory at the output samples.
    pub samples: Vec<StudySample>,
}

/// Whether measured > fixed > opposite holds for one model and one quantity, and by how
/// much.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ordering {
    /// The model.
    pub model: ModelKind,
    /// `"forward speed"` or `"climb rate"`.
    pub quantity: String,
    /// `[measured, fixed, opposite]` values (m/s).
    pub values: [f64; 3],
    /// `measured > fixed > opposite`.
    pub holds: bool,
    /// `100 (measured - fixed) / |fixed|` (%).
    pub measured_over_fixed_percent: f64,
    /// `100 (fixed - opposite) / |fixed|` (%).
    pub fixed_over_opposite_percent: f64,
}

/// The study's result.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AbdomenStudyReport {
    /// Wingbeats simulated.
    pub wingbeats: usize,
    /// Wingbeats averaged over.
    pub average_wingbeats: usize,
    /// The cases, model by model in the input order, modes in [`MODES`] order.
    pub cases: Vec<AbdomenCase>,
    /// The orderings, per model: forward speed, then climb rate.
    pub orderings: Vec<Ordering>,
    /// Wall time (s).
    pub seconds: f64,
}

impl AbdomenStudyReport {
    /// The case of one model and mode.
    pub fn case(&self, model: ModelKind, mode: AbdomenMode) -> Option<&AbdomenCase> {
        self.cases
            .iter()
            .find(|c| c.model == model && c.mode == mode)
    }

    /// A plain-text table of the cases and the orderings.
    pub fn render_table(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "Abdomen study: {} wingbeats, means over the last {}",
            self.wingbeats, self.average_wingbeats
        );
        let _ = writeln!(
            s,
            "{:<14} {:<9} {:>11} {:>11} {:>12} {:>12} {:>12} {:>12}",
            "model",
            "abdomen",
            "fwd (m/s)",
            "climb (m/s)",
            "P_R (W)",
            "P_L (W)",
            "P_A (W)",
            "P total (W)"
        );
        for c in &self.cases {
            let _ = writeln!(
                s,
                "{:<14} {:<9} {:>11.5} {:>11.5} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}",
                c.model.to_string(),
                mode_name(c.mode),
                c.forward_speed,
                c.climb_rate,
                c.joint_power[0],
                c.joint_power[1],
                c.joint_power[2],
                c.total_power
            );
        }
        let _ = writeln!(s, "\nmeasured > fixed > opposite (paper, Fig. 13):");
        for o in &self.orderings {
            let _ = writeln!(
                s,
                "  {:<14} {:<13} {:<5} measured vs fixed {:+.3} %, fixed vs opposite {:+.3} %",
                o.model.to_string(),
                o.quantity,
                if o.holds { "holds" } else { "FAILS" },
                o.measured_over_fixed_percent,
                o.fixed_over_opposite_percent
            );
        }
        let _ = writeln!(s, "\nwall time {:.2} s", self.seconds);
        s
    }
}

/// Runs the study: every (model, mode) case in parallel (rayon).
///
/// # Errors
/// Invalid input, a model that cannot be built, or a failing simulation (named by case).
pub fn study(input: &AbdomenStudyInput) -> Result<AbdomenStudyReport> {
    input.validate()?;
    let start = std::time::Instant::now();
    let jobs: Vec<(ModelKind, AbdomenMode)> = input
        .models
        .iter()
        .flat_map(|m| MODES.iter().map(move |a| (*m, *a)))
        .collect();
    let cases: Vec<AbdomenCase> = jobs
        .par_iter()
        .map(|&(model, mode)| run_case(input, model, mode))
        .collect::<Result<_>>()?;
    let mut orderings = Vec::new();
    for model in &input.models {
        let get = |mode| cases.iter().find(|c| c.model == *model && c.mode == mode);
        let (Some(m), Some(f), Some(o)) = (
            get(AbdomenMode::Measured),
            get(AbdomenMode::Fixed),
            get(AbdomenMode::Opposite),
        ) else {
            continue;
        };
        for (quantity, pick) in [
            (
                "forward speed",
                (|c: &AbdomenCase| c.forward_speed) as fn(&AbdomenCase) -> f64,
            ),
            ("climb rate", |c: &AbdomenCase| c.climb_rate),
        ] {
            let v = [pick(m), pick(f), pick(o)];
            orderings.push(Ordering {
                model: *model,
                quantity: quantity.to_string(),
                values: v,
                holds: v[0] > v[1] && v[1] > v[2],
                measured_over_fixed_percent: 100.0 * (v[0] - v[1]) / v[1].abs(),
                fixed_over_opposite_percent: 100.0 * (v[1] - v[2]) / v[1].abs(),
            });
        }
    }
    Ok(AbdomenStudyReport {
        wingbeats: input.wingbeats,
        average_wingbeats: input.average_wingbeats,
        cases,
        orderings,
        seconds: start.elapsed().as_secs_f64(),
    })
}

fn study_sample(s: &Sample, k: &FlightKinematics) -> StudySample {
    let r = s.configuration.r;
    StudySample {
        t: s.t,
        position: s.configuration.x.into(),
        velocity: s.velocity.x_dot.into(),
        thorax_pitch_deg: (-r[(2, 0)]).clamp(-1.0, 1.0).asin().to_degrees(),
        abdomen_pitch_deg: k.angle(Angle::AbdomenPitch, s.t).value.to_degrees(),
        joint_power: s.outputs.joint_power,
    }
}

fn run_case(input: &AbdomenStudyInput, model: ModelKind, mode: AbdomenMode) -> Result<AbdomenCase> {
    let ctx = || format!("abdomen study, {model}, abdomen {}", mode_name(mode));
    if model == ModelKind::Full {
        return Err(AnalysisError::invalid(
            "models",
            "the abdomen study runs (63) and (62), not the full model (57)",
        ));
    }
    let body = Multibody::new(&input.insect, input.dynamics.clone())
        .map_err(|e| AnalysisError::dynamics(ctx(), e))?;
    let k = input.kinematics.with_abdomen(mode);
    let t0 = input.initial.time;
    let period = k.period();
    let times = wingbeat_times(t0, period, input.wingbeats, input.samples_per_wingbeat);
    let spec = Run {
        kind: model,
        body: &body,
        kinematics: &k,
        initial: &input.initial,
        integrator: &input.integrator,
    };
    let mut averager =
        WingbeatAverager::last_wingbeats(t0, period, input.wingbeats, input.average_wingbeats);
    let mut samples = Vec::with_capacity(times.len());
    run(&spec, &times, &mut |s| {
        averager.observe(s);
        samples.push(study_sample(s, &k));
    })
    .map_err(|e| AnalysisError::dynamics(ctx(), e))?;
    let means = averager
        .finish()
        .ok_or_else(|| AnalysisError::NonFinite { what: ctx() })?;
    if !(means.forward_speed.is_finite()
        && means.climb_rate.is_finite()
        && means.joint_power.iter().all(|p| p.is_finite()))
    {
        return Err(AnalysisError::NonFinite { what: ctx() });
    }
    Ok(AbdomenCase {
        model,
        mode,
        forward_speed: means.forward_speed,
        climb_rate: means.climb_rate,
        joint_power: means.joint_power,
        total_power: means.total_joint_power(),
        samples,
    })
}
