//! Identification of a recorded trial: the scenario's model (63) flying the trial's own
//! fitted kinematics from the trial's first recorded state, its coefficient scales,
//! kinematic offsets, wing mass centre, added-mass and body drag scales and start state
//! fitted to the recorded thorax position and velocity
//! and/or the measured force ([`danaus_analysis::identify`]); or the free thorax (62),
//! each wingbeat flown from its own node and fitted to the recorded position, velocity and
//! thorax attitude ([`thorax`]); and the run directory of `danaus identify`
//! (`identify.json`, `identified.toml`, the figures).

pub mod thorax;

use std::path::{Path, PathBuf};
use std::time::Instant;

use danaus_aero::CoefficientModel;
use danaus_analysis::identify::{
    FitTarget, Identification, IdentifyError, IdentifyModel, IdentifyOptions, ModelVariants,
    NoiseModel, Parameter, Recording, ScaledThorax, WingbeatRange, difference_sigma, identify,
};
use danaus_dynamics::ModelKind;
use danaus_kinematics::AngleLaw;
use danaus_mocap::savitzky_golay::SavitzkyGolay;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::mocap::MocapFit;
use crate::output::RunDir;
use crate::resolve::Resolved;
use crate::scenario::{Duration, KinematicsSource, Scenario};

/// What `danaus identify` is asked.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyRequest {
    /// The trial (any format `danaus mocap` reads).
    pub trial: PathBuf,
    /// The free parameters, comma-separated names ([`Parameter::parse_list`]).
    pub free: String,
    /// The training wingbeats (`1-3`), all complete ones when `None`.
    pub train: Option<String>,
    /// What the residual compares: `trajectory`, `force` or `both` ([`FitTarget::parse`]).
    pub fit: String,
    /// The equations of motion: `position` (model (63)) or `thorax` (model (62))
    /// ([`IdentifyModel::parse`]); the scenario's model must be the same.
    pub model: String,
    /// Levenberg-Marquardt iterations at most (`None`: the library's default).
    pub max_iterations: Option<usize>,
}

impl IdentifyRequest {
    /// The request for `trial` with the default free parameters and every wingbeat.
    pub fn new(trial: &Path) -> Self {
        Self {
            trial: trial.to_path_buf(),
            free: Parameter::DEFAULT_FREE.to_string(),
            train: None,
            fit: FitTarget::Trajectory.name().to_string(),
            model: IdentifyModel::Position.name().to_string(),
            max_iterations: None,
        }
    }
}

/// An identification of a trial and where it came from.
#[derive(Debug, Clone, Serialize)]
pub struct TrialIdentification {
    /// The trial as given.
    pub trial: String,
    /// The scenario's name.
    pub scenario: String,
    /// The aerodynamic profile.
    pub aero_profile: String,
    /// Wall time of the identification (s).
    pub wall_time_s: f64,
    /// The result.
    #[serde(flatten)]
    pub result: Identification,
    /// The recording fitted (the trial's thorax position, velocity and acceleration).
    #[serde(skip)]
    pub recording: Recording,
}

/// The scenario of an identification of model (63): [`identify_scenario_for`] with
/// [`IdentifyModel::Position`], except that a `base` of model (62) is kept as it is.
///
/// # Errors
/// A scenario of the full model (57).
pub fn identify_scenario(base: Option<Scenario>, trial: &Path) -> Result<Scenario> {
    let model = match &base {
        Some(s) if s.model == ModelKind::PrescribedWings => IdentifyModel::Thorax,
        _ => IdentifyModel::Position,
    };
    identify_scenario_for(base, trial, model)
}

/// The scenario kind each identification model flies: (63) `prescribed-thorax`, (62)
/// `prescribed-wings`.
pub fn model_kind(model: IdentifyModel) -> ModelKind {
    match model {
        IdentifyModel::Position => ModelKind::PrescribedThorax,
        IdentifyModel::Thorax => ModelKind::PrescribedWings,
    }
}

/// The scenario of an identification: `base` (the embedded Fig. 12 scenario, its model
/// set to `model`'s, when `None`) with its kinematics fitted to `trial`.
///
/// ```
/// use danaus::identify::identify_scenario_for;
/// use danaus_analysis::identify::IdentifyModel;
/// let trial = std::path::Path::new("../../data/trials/monarch_synthetic.csv");
/// let s = identify_scenario_for(None, trial, IdentifyModel::Thorax)?;
/// assert_eq!(s.model, danaus::dynamics::ModelKind::PrescribedWings);
/// let e = identify_scenario_for(Some(s), trial, IdentifyModel::Position).unwrap_err();
/// assert!(e.to_string().contains("prescribed-wings (62)"));
/// # Ok::<(), danaus::Error>(())
/// ```
///
/// # Errors
/// A `base` whose model is not `model`'s (naming both).
pub fn identify_scenario_for(
    base: Option<Scenario>,
    trial: &Path,
    model: IdentifyModel,
) -> Result<Scenario> {
    let want = model_kind(model);
    let mut s = match base {
        Some(s) => s,
        None => {
            let mut s = Scenario::monarch_default();
            s.model = want;
            s
        }
    };
    if s.model != want {
        return Err(Error::Scenario {
            origin: s.display_name().to_string(),
            message: format!(
                "model: identify --model {} flies {want}, the scenario's model is {}",
                model.name(),
                s.model
            ),
        });
    }
    let trial = std::path::absolute(trial).map_err(|source| Error::Read {
        path: trial.to_path_buf(),
        source,
    })?;
    s.kinematics = KinematicsSource::Trial(trial);
    Ok(s)
}

/// The standard deviation of the noise the Savitzky-Golay derivative `smoothing` passes
/// from white position noise of unit standard deviation, at spacing `dt`: the 2-norm of
/// its centred first-derivative weights over `dt` (the response to a unit impulse).
///
/// # Errors
/// Invalid smoothing settings.
pub fn velocity_noise_gain(smoothing: &SavitzkyGolay, dt: f64) -> Result<f64> {
    derivative_noise_gain(smoothing, dt, 1)
}

/// As [`velocity_noise_gain`] for the derivative of order `order` (2: the acceleration,
/// its centred second-derivative weights over `dt^2`).
///
/// # Errors
/// Invalid smoothing settings.
pub fn derivative_noise_gain(smoothing: &SavitzkyGolay, dt: f64, order: usize) -> Result<f64> {
    let n = 4 * smoothing.window + 1;
    let mut impulse = vec![0.0; n];
    impulse[n / 2] = 1.0;
    let v = smoothing.apply(&impulse, dt, order)?;
    Ok(v.iter().map(|x| x * x).sum::<f64>().sqrt())
}

/// The recording of a fitted trial and its noise: the position noise per axis from the
/// sixth differences of the recorded thorax centre, the velocity and acceleration noise
/// that position noise through the pipeline's Savitzky-Golay first and second
/// derivatives ([`derivative_noise_gain`]).
///
/// # Errors
/// A trial too short to estimate its noise (naming the trial).
pub fn recording_of(fit: &MocapFit, trial: &Path) -> Result<(Recording, NoiseModel)> {
    let frames = &fit.processed.frames;
    let recording = Recording {
        times: frames.iter().map(|f| f.time).collect(),
        position: frames.iter().map(|f| f.x).collect(),
        velocity: frames.iter().map(|f| f.velocity).collect(),
        acceleration: Some(frames.iter().map(|f| f.acceleration).collect()),
    };
    let short = || {
        Error::Analysis(
            IdentifyError::Recording {
                field: "times",
                index: frames.len(),
                reason: format!(
                    "{}: too few frames to estimate the measurement noise",
                    trial.display()
                ),
            }
            .into(),
        )
    };
    let mut position = [0.0; 3];
    for (a, p) in position.iter_mut().enumerate() {
        let series: Vec<f64> = recording.position.iter().map(|x| x[a]).collect();
        *p = difference_sigma(&series).ok_or_else(short)?;
    }
    let smoothing = danaus_mocap::pipeline::PipelineOptions::default().smoothing;
    let dt = 1.0 / fit.processed.rate;
    let (gain_v, gain_a) = (
        derivative_noise_gain(&smoothing, dt, 1)?,
        derivative_noise_gain(&smoothing, dt, 2)?,
    );
    let noise = NoiseModel {
        position,
        velocity: position.map(|s| s * gain_v),
        acceleration: Some(position.map(|s| s * gain_a)),
        source: "position: sixth differences of the recorded thorax centre; velocity and \
                 acceleration: that noise through the Savitzky-Golay derivatives of the \
                 pipeline",
    };
    Ok((recording, noise))
}

/// Identifies the trial of a resolved scenario (its kinematics a trial, [`identify_scenario`]).
///
/// ```
/// use danaus::identify::{IdentifyRequest, identify_resolved, identify_scenario};
/// let trial = std::path::Path::new("../../data/trials/monarch_synthetic.csv");
/// let resolved = identify_scenario(None, trial)?.resolve()?;
/// let request = IdentifyRequest { free: "v0,lift".into(), ..IdentifyRequest::new(trial) };
/// let id = identify_resolved(&resolved, &request)?;
/// assert!(id.result.converged);
/// let fit = &id.result.training;
/// assert!(fit.after.weighted_rms <= fit.before.weighted_rms);
/// # Ok::<(), danaus::Error>(())
/// ```
///
/// # Errors
/// A scenario without a measured trial; unknown parameter names; a training window
/// beyond the trial; the identification's errors.
pub fn identify_resolved(
    resolved: &Resolved,
    request: &IdentifyRequest,
) -> Result<TrialIdentification> {
    let model = IdentifyModel::parse(&request.model).map_err(analysis)?;
    if resolved.scenario.model != model_kind(model) {
        return Err(analysis(IdentifyError::Model {
            name: model.name().into(),
            reason: format!(
                "flies {}, but the scenario's model is {} (`model = \"{}\"` in the \
                 scenario, or identify_scenario_for)",
                model_kind(model),
                resolved.scenario.model,
                model_kind(model).name()
            ),
        }));
    }
    let fit = resolved.measured.as_ref().ok_or_else(|| Error::Scenario {
        origin: resolved.scenario.display_name().to_string(),
        message: "kinematics: identify needs a trial (`kinematics = { trial = .. }`)".into(),
    })?;
    let free = Parameter::parse_list(&request.free).map_err(analysis)?;
    let train = request
        .train
        .as_deref()
        .map(WingbeatRange::parse)
        .transpose()
        .map_err(analysis)?;
    let fit_target = FitTarget::parse(&request.fit).map_err(analysis)?;
    let (recording, noise) = recording_of(fit, &request.trial)?;
    let defaults = IdentifyOptions::default();
    let options = IdentifyOptions {
        free,
        train,
        fit: fit_target,
        noise: Some(noise),
        max_iterations: request.max_iterations.unwrap_or(defaults.max_iterations),
        ..defaults
    };
    let body = resolved.multibody()?;
    let k = &resolved.kinematics;
    let variants = ModelVariants::new(&body).with_source(&resolved.insect, k);
    let clock = Instant::now();
    let result = match model {
        IdentifyModel::Position => {
            let flight = ScaledThorax {
                body: &body,
                joints: k,
                attitude: k,
                variants: Some(&variants),
            };
            identify(&flight, k.period(), &recording, &options).map_err(analysis)?
        }
        IdentifyModel::Thorax => {
            thorax::fit_thorax(&body, &variants, k, fit, &recording, &options)?
        }
    };
    Ok(TrialIdentification {
        trial: request.trial.display().to_string(),
        scenario: resolved.scenario.display_name().to_string(),
        aero_profile: resolved.scenario.dynamics.aero.profile.name().to_string(),
        wall_time_s: clock.elapsed().as_secs_f64(),
        result,
        recording,
    })
}

pub(crate) fn analysis(e: IdentifyError) -> Error {
    Error::Analysis(e.into())
}

/// The scenario that flies the calibrated model over the whole trial: the resolved
/// scenario from the fitted start state at the first frame, the lift and drag scales
/// folded into the Sane-Dickinson coefficients (`lift_mean`, `lift_amplitude`,
/// `drag_mean`, `drag_amplitude` multiplied: `C_L`, `C_D` scale exactly) or, for any other
/// coefficient model, into `[dynamics.aero.scales]`, the rotational scale into the scalar
/// pitch axis (`C_rot = pi (0.75 - x0)`, so `x0' = 0.75 - s (0.75 - x0)`) or, with the
/// planform's own axis, into the scales, kinematic offsets other than 0 into the fitted
/// kinematics written inline ([`offset_kinematics`]), and the wing mass-centre offset
/// added to `wing_mass_centre_offset_m`. What no scenario key carries is named in the
/// description as not carried: an added-mass or body drag scale other than 1, and the
/// mass-centre offset of a scenario that `simulate` flies on the linked body (bodies'
/// loads or induced flow on), which does not carry it. For the free thorax (62) the
/// scenario starts instead at the first training wingbeat's fitted node (its time,
/// position, velocity, body rate and thorax pitch) and flies one wingbeat.
///
/// # Errors
/// None at present: the signature keeps the outputs' writers ready for a scenario key
/// that can fail to carry a value.
pub fn identified_scenario(resolved: &Resolved, id: &Identification) -> Result<Scenario> {
    let v = &id.final_values;
    let mut s = resolved.scenario.clone();
    let equation = id.model.equation();
    s.initial.time = resolved
        .measured
        .as_ref()
        .and_then(|m| m.processed.frames.first())
        .map_or(0.0, |f| f.time);
    s.initial.position = [v[0], v[1], v[2]];
    s.initial.velocity = [v[3], v[4], v[5]];
    let aero = &mut s.dynamics.aero;
    let (lift, drag, rotational) = (v[6], v[7], v[8]);
    // The Sane-Dickinson constants carry the lift and drag scales exactly (each
    // coefficient is linear in its mean and amplitude); any other model takes them as
    // `[dynamics.aero.scales]`. The scalar pitch axis carries the rotational scale
    // (`C_rot = pi (0.75 - x0)`); the planform's own axis takes it as a scale.
    match &mut aero.coefficients {
        CoefficientModel::SaneDickinson(c) => {
            c.lift_mean *= lift;
            c.lift_amplitude *= lift;
            c.drag_mean *= drag;
            c.drag_amplitude *= drag;
        }
        _ => {
            aero.scales.lift *= lift;
            aero.scales.drag *= drag;
        }
    }
    if aero.pitch_axis_source == danaus_aero::PitchAxisSource::Planform {
        aero.scales.rotational *= rotational;
    } else {
        aero.pitch_axis = 0.75 - rotational * (0.75 - aero.pitch_axis);
    }
    let offsets = [v[9], v[10], v[11]];
    if offsets != [0.0; 3] {
        let spec = offset_kinematics(resolved.kinematics.spec(), offsets);
        s.kinematics = KinematicsSource::Inline(Box::new(spec));
    }
    let span = id.wingbeats_available as f64 * id.period;
    s.duration = Duration::Seconds(span);
    s.name = Some(format!("{}_identified", s.display_name()));
    let mut description = format!(
        "Model {equation} calibrated by danaus identify (lift x{lift:.6}, drag x{drag:.6}, \
         rotational x{rotational:.6}; offsets stroke {:+.4}, pitch {:+.4}, stroke plane \
         {:+.4} deg",
        offsets[0].to_degrees(),
        offsets[1].to_degrees(),
        offsets[2].to_degrees(),
    );
    let mut not_carried = Vec::new();
    if v[12] != 0.0 {
        description += &format!("; wing mass centre {:+.6} m", v[12]);
        if resolved.linked_only_terms().is_some() {
            not_carried.push(format!(
                "the wing mass-centre offset {:+.6} m (simulate flies this scenario on the \
                 linked body, which does not carry wing_mass_centre_offset_m)",
                v[12]
            ));
        } else {
            s.wing_mass_centre_offset_m =
                Some(resolved.scenario.wing_mass_centre_offset_m.unwrap_or(0.0) + v[12]);
        }
    }
    if v[13] != 1.0 {
        not_carried.push(format!("the added-mass scale x{:.6}", v[13]));
    }
    if v[14] != 1.0 {
        not_carried.push(format!("the body drag scale x{:.6}", v[14]));
    }
    description.push(')');
    if let Some(start) = thorax::start_at_node(&mut s, id) {
        description += &format!("; {start}");
    }
    if !not_carried.is_empty() {
        description += &format!(
            "; NOT carried (no scenario key holds it, so this scenario flies the model \
             without it): {}",
            not_carried.join(", ")
        );
    }
    s.description = Some(description);
    Ok(s)
}

/// The kinematics `spec` with the offsets `(d_phi, d_theta, d_beta)` (rad) of an
/// identification folded in: the mean of the flapping and pitch laws of both wings and
/// the stroke-plane angle moved by them (every law's mean is a key of its own: `a0_deg`,
/// `value_deg` or `offset_deg`), which is what
/// [`danaus_analysis::identify::offset_joint_motion`] flies.
pub fn offset_kinematics(
    spec: &danaus_kinematics::KinematicsSpec,
    offsets: [f64; 3],
) -> danaus_kinematics::KinematicsSpec {
    fn shift(law: &mut AngleLaw, by_deg: f64) {
        match law {
            AngleLaw::Constant { value_deg } => *value_deg += by_deg,
            AngleLaw::Fourier { a0_deg, .. } => *a0_deg += by_deg,
            AngleLaw::Sinusoid { offset_deg, .. }
            | AngleLaw::BermanWangFlapping { offset_deg, .. }
            | AngleLaw::BermanWangPitch { offset_deg, .. }
            | AngleLaw::BermanWangDeviation { offset_deg, .. } => *offset_deg += by_deg,
        }
    }
    let mut spec = spec.clone();
    let (phi, theta) = (offsets[0].to_degrees(), offsets[1].to_degrees());
    for wing in std::iter::once(&mut spec.right_wing).chain(spec.left_wing.as_mut()) {
        shift(&mut wing.phi, phi);
        shift(&mut wing.theta, theta);
    }
    spec.stroke_plane_angle_deg += offsets[2].to_degrees();
    spec
}

/// Writes `identify.json` and `identified.toml` into `run`.
///
/// # Errors
/// The run directory's write errors; the errors of [`identified_scenario`].
pub fn add_identify_files(
    run: &mut RunDir,
    resolved: &Resolved,
    id: &TrialIdentification,
) -> Result<()> {
    let json = serde_json::to_string_pretty(id)
        .map_err(|e| Error::Invalid(format!("identify.json: {e}")))?;
    run.write_bytes("identify.json", (json + "\n").as_bytes())?;
    let scenario = identified_scenario(resolved, &id.result)?;
    run.write_bytes("identified.toml", scenario.to_toml_string()?.as_bytes())
}

#[cfg(feature = "figures")]
/// Draws the figures of an identification into `run`: `identify_trajectory` (the
/// recorded thorax position and velocity against the simulation before and after the
/// fit, the training wingbeats shaded) and `identify_correlation` (the correlation
/// matrix of the estimates, with at least two free parameters). A figure that cannot be
/// drawn is a warning.
///
/// # Errors
/// The run directory's write errors.
pub fn add_identify_figures(
    run: &mut RunDir,
    id: &TrialIdentification,
    warn: &mut dyn FnMut(String),
) -> Result<()> {
    let (r, recording) = (&id.result, &id.recording);
    let rows = |s: &[nalgebra::SVector<f64, 6>]| -> Vec<[f64; 6]> {
        s.iter()
            .map(|v| [v[0], v[1], v[2], v[3], v[4], v[5]])
            .collect()
    };
    let recorded: Vec<[f64; 6]> = recording
        .position
        .iter()
        .zip(&recording.velocity)
        .map(|(x, v)| [x[0], x[1], x[2], v[0], v[1], v[2]])
        .collect();
    let t0 = recording.times[0];
    let train = (
        t0 + (r.train.first - 1) as f64 * r.period,
        t0 + r.train.last as f64 * r.period,
    );
    let figure = crate::figures::identify_trajectory_figure(
        &format!("Identification of {}", id.trial),
        &recording.times,
        &recorded,
        &rows(&r.simulated[0]),
        &rows(&r.simulated[1]),
        train,
    );
    crate::output::add_figures(run, &[("identify_trajectory", figure)], warn)?;
    let names: Vec<String> = r.parameters.iter().map(|e| e.name.clone()).collect();
    if let Some(map) = crate::figures::correlation_heat_map(&names, &r.correlation) {
        crate::output::add_heat_map(run, "identify_correlation", &map, warn)?;
    }
    Ok(())
}
