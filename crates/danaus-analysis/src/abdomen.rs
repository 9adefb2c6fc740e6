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
    /// Whether the run settled on a steady flight its means describe (see [`Steadiness`]).
    pub steadiness: Steadiness,
    /// The trajectory at the output samples.
    pub samples: Vec<StudySample>,
}

/// The thorax pitch may leave the pitch of the first wingbeat by at most this much (deg)
/// before the run counts as tumbling. The recorded thorax pitch oscillates by about 9.4 deg
/// around its mean (first harmonic 8.2 deg plus second 1.2 deg, the Fourier fit of the
/// recorded trial, `docs/equations/danaus-analysis.md`); 45 deg is about five times that,
/// so a flight that stays near the recorded one never reaches it.
pub const PITCH_BAND_DEG: f64 = 45.0;

/// The largest change of the mean velocity from one averaged wingbeat to the next,
/// relative to the mean speed over the window (floored at [`DRIFT_SPEED_FLOOR`]), that
/// still counts as steady. A periodic orbit repeats its wingbeat means exactly, up to the
/// integrator's relative tolerance (1e-9 by default) and a decaying transient; a run whose
/// means still change by 2 % per wingbeat at the end of the run has not settled, and its
/// window means depend on where the window is put.
pub const DRIFT_TOLERANCE: f64 = 0.02;

/// The speed below which [`DRIFT_TOLERANCE`] is taken relative to this floor (m/s), so
/// that a hovering flight is not judged on the noise of a near-zero mean.
pub const DRIFT_SPEED_FLOOR: f64 = 0.1;

/// Whether a free run is fit to be averaged: the wingbeat means of a tumbling or drifting
/// insect are numbers of a transient, not of the flight the paper compares (section V.D).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Steadiness {
    /// The largest `|theta_B(t) - theta_B,1|` over the run (deg), `theta_B,1` the mean
    /// thorax pitch of the first wingbeat.
    pub pitch_excursion_deg: f64,
    /// The largest `|v_(k+1) - v_k| / max(|v|, DRIFT_SPEED_FLOOR)` over consecutive
    /// averaged wingbeats, `v_k` the mean velocity (displacement over period) of wingbeat
    /// `k` and `v` the window's mean velocity.
    pub wingbeat_drift: f64,
    /// `pitch_excursion_deg > PITCH_BAND_DEG` or `wingbeat_drift > DRIFT_TOLERANCE`.
    pub diverged: bool,
}

impl Steadiness {
    /// Judges the samples of a run of `wingbeats` wingbeats at `samples_per_wingbeat`
    /// uniform samples each (plus the end point), averaged over the last
    /// `average_wingbeats`.
    pub fn assess(
        samples: &[StudySample],
        wingbeats: usize,
        average_wingbeats: usize,
        samples_per_wingbeat: usize,
    ) -> Self {
        let spw = samples_per_wingbeat.max(1);
        let first = &samples[..samples.len().min(spw)];
        let pitch_1 = first.iter().map(|s| s.thorax_pitch_deg).sum::<f64>() / first.len() as f64;
        let pitch_excursion_deg = samples
            .iter()
            .map(|s| (s.thorax_pitch_deg - pitch_1).abs())
            .fold(0.0, f64::max);
        // Mean velocity of wingbeat k: its displacement over its duration.
        let wingbeat_velocity = |k: usize| -> Option<[f64; 3]> {
            let (a, b) = (samples.get(k * spw)?, samples.get((k + 1) * spw)?);
            let dt = b.t - a.t;
            Some(std::array::from_fn(|i| {
                (b.position[i] - a.position[i]) / dt
            }))
        };
        let from = wingbeats.saturating_sub(average_wingbeats);
        let means: Vec<[f64; 3]> = (from..wingbeats).filter_map(wingbeat_velocity).collect();
        let norm = |v: [f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut window = [0.0; 3];
        for v in &means {
            for i in 0..3 {
                window[i] += v[i] / means.len() as f64;
            }
        }
        let scale = norm(window).max(DRIFT_SPEED_FLOOR);
        let wingbeat_drift = means
            .windows(2)
            .map(|w| norm(std::array::from_fn(|i| w[1][i] - w[0][i])) / scale)
            .fold(0.0, f64::max);
        let diverged =
            !(pitch_excursion_deg <= PITCH_BAND_DEG && wingbeat_drift <= DRIFT_TOLERANCE);
        Self {
            pitch_excursion_deg,
            wingbeat_drift,
            diverged,
        }
    }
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
    /// One of the three runs diverged ([`Steadiness::diverged`]): `holds` compares
    /// transients and says nothing about the paper's claim.
    pub diverged: bool,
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
    /// One warning per case whose run diverged ([`Steadiness::diverged`]): its means are
    /// not those of a steady flight, and an ordering that uses them says nothing about the
    /// paper's claim.
    pub fn warnings(&self) -> Vec<String> {
        self.cases
            .iter()
            .filter(|c| c.steadiness.diverged)
            .map(|c| {
                format!(
                    "abdomen study, {}, abdomen {}: the run diverges (thorax pitch leaves \
                     its first wingbeat by {:.1} deg, band {PITCH_BAND_DEG} deg; wingbeat \
                     means change by {:.1} % per wingbeat, tolerance {:.0} %); its means \
                     are those of a transient, not of a steady flight",
                    c.model,
                    mode_name(c.mode),
                    c.steadiness.pitch_excursion_deg,
                    100.0 * c.steadiness.wingbeat_drift,
                    100.0 * DRIFT_TOLERANCE
                )
            })
            .collect()
    }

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
                "{:<14} {:<9} {:>11.5} {:>11.5} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}{}",
                c.model.to_string(),
                mode_name(c.mode),
                c.forward_speed,
                c.climb_rate,
                c.joint_power[0],
                c.joint_power[1],
                c.joint_power[2],
                c.total_power,
                if c.steadiness.diverged {
                    "  DIVERGED"
                } else {
                    ""
                }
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
            if o.diverged {
                let _ = writeln!(
                    s,
                    "  {:<14} {:<13} (a run diverged: its means are a transient's, not evidence)",
                    "", ""
                );
            }
        }
        if self.cases.iter().any(|c| c.steadiness.diverged) {
            let _ = writeln!(
                s,
                "\nDIVERGED: the free run left the thorax pitch band (+-{PITCH_BAND_DEG} deg \
                 about its first wingbeat) or its wingbeat means drift by more than {:.0} % \
                 per wingbeat; the model is open-loop unstable there and its means describe \
                 no steady flight.",
                100.0 * DRIFT_TOLERANCE
            );
        }
        let _ = writeln!(s, "\nwall time {:.2} s", self.seconds);
        s
    }
}

/// Runs the study: every (model, mode) case in parallel (rayon).
///
/// ```
/// use danaus_analysis::abdomen::{AbdomenStudyInput, study};
/// use danaus_dynamics::ModelKind;
/// use danaus_kinematics::AbdomenMode;
/// let mut input = AbdomenStudyInput::monarch();
/// input.models = vec![ModelKind::PrescribedThorax]; // (63) only, 4 wingbeats: a quick look
/// (input.wingbeats, input.average_wingbeats, input.samples_per_wingbeat) = (4, 2, 16);
/// let report = study(&input)?;
/// assert_eq!(report.cases.len(), 3); // measured, fixed, opposite abdomen
/// // A fixed abdomen joint does no work (the joint does not move).
/// let fixed = report.case(ModelKind::PrescribedThorax, AbdomenMode::Fixed).unwrap();
/// assert!(fixed.joint_power[2].abs() < 1e-12);
/// # Ok::<(), danaus_analysis::AnalysisError>(())
/// ```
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
                diverged: [m, f, o].iter().any(|c| c.steadiness.diverged),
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
    let body = Multibody::for_flight(&input.insect, &input.kinematics, input.dynamics.clone())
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
    let steadiness = Steadiness::assess(
        &samples,
        input.wingbeats,
        input.average_wingbeats,
        input.samples_per_wingbeat,
    );
    Ok(AbdomenCase {
        model,
        mode,
        steadiness,
        forward_speed: means.forward_speed,
        climb_rate: means.climb_rate,
        joint_power: means.joint_power,
        total_power: means.total_joint_power(),
        samples,
    })
}
