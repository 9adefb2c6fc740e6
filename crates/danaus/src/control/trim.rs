//! `danaus trim` as a library: a scenario's kinematics trimmed for hover or forward flight
//! on the free model (63), (62) or (57) with the minimum change or the minimum mean
//! aerodynamic power ([`danaus_control::trim_with_cost`]), with the report of
//! `trim.json`, the trimmed kinematics and a scenario that flies the trim open loop.

pub use danaus_control::Cost;
use danaus_control::trim::wake::{
    WakeReport, WakeSpec, trim_full_in_wake, trim_prescribed_thorax_in_wake,
    trim_prescribed_wings_in_wake,
};
use danaus_control::{
    AnyTrim, Bounds, FullPlant, JointMeans, Parameter, Params, PrescribedThorax, PrescribedWings,
    TrimReport, TrimSpec, apply, trim_full, trim_prescribed_thorax, trim_prescribed_wings,
};
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{InitialCondition, ModelKind, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;

use crate::error::{Error, Result};
use crate::output::RunDir;
use crate::resolve::Resolved;
use crate::scenario::{Duration, KinematicsSource, MorphologySource, Scenario};

/// The mean velocity of the recorded flight (trial 196, as the paper reports it): 1.30 m/s
/// forward and 0.38 m/s climb, F_I NED (`z` down): `[1.30, 0, -0.38]` m/s.
pub const RECORDED_FORWARD_VELOCITY: [f64; 3] = [1.30, 0.0, -0.38];

/// What the trim is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Target {
    /// Zero mean velocity.
    Hover,
    /// A commanded mean velocity (default [`RECORDED_FORWARD_VELOCITY`]). The default.
    #[default]
    Forward,
}

/// A trim as the command line and Python ask for it. [`Default`] holds every field's
/// default, which `danaus trim` and `danaus.control.trim()` both read; [`Self::validate`]
/// holds the limits both check.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrimRequest {
    /// `PrescribedThorax` (63), `PrescribedWings` (62) or `Full` (57, computed torques
    /// tracking the kinematics: [`danaus_control::FullPlant`]). Default `None`: the
    /// scenario's `model` ([`Self::model_for`]).
    pub model: Option<ModelKind>,
    /// Hover or forward flight. Default [`Target::Forward`].
    pub target: Target,
    /// The commanded mean velocity for [`Target::Forward`] (F_I, m/s, NED), each
    /// component finite and within [`Self::MAX_SPEED_MPS`]. Default `None`: the recorded
    /// flight's [`RECORDED_FORWARD_VELOCITY`].
    pub velocity: Option<[f64; 3]>,
    /// The free parameters, each once. Default `None`: those of
    /// [`TrimRequest::free_parameters`].
    pub free: Option<Vec<Parameter>>,
    /// What the underdetermined trim minimises: the change from the scenario's
    /// kinematics or the mean aerodynamic power ([`Cost`]). Default [`Cost::Change`].
    pub cost: Cost,
}

impl TrimRequest {
    /// The largest commanded velocity component accepted (m/s): beyond it a typo, not a
    /// flight (the Monarch flies at about 1.3 m/s).
    pub const MAX_SPEED_MPS: f64 = 10.0;

    /// A forward-flight trim of `model` at the recorded velocity with the default free set.
    pub fn forward(model: ModelKind) -> Self {
        Self {
            model: Some(model),
            ..Self::default()
        }
    }

    /// The model trimmed in `resolved`: the one asked for, else the scenario's `model`.
    pub fn model_for(&self, resolved: &Resolved) -> ModelKind {
        self.model.unwrap_or(resolved.scenario.model)
    }

    /// Checks what the types do not hold: a velocity only for forward flight, each of its
    /// components finite and within [`Self::MAX_SPEED_MPS`] (danaus-control's
    /// `TrimSpec::validate`, which [`Self::spec`] calls, checks the free set).
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the field and the cause.
    pub fn validate(&self) -> Result<()> {
        self.commanded_velocity()?;
        if let Some(v) = self.velocity
            && let Some(x) = v
                .iter()
                .find(|x| !(x.is_finite() && x.abs() <= Self::MAX_SPEED_MPS))
        {
            return Err(Error::Invalid(format!(
                "trim: velocity component {x} is not a number within +-{} m/s",
                Self::MAX_SPEED_MPS
            )));
        }
        Ok(())
    }

    /// The commanded mean velocity (F_I, m/s, NED).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a `velocity` with [`Target::Hover`].
    pub fn commanded_velocity(&self) -> Result<Vec3> {
        match (self.target, self.velocity) {
            (Target::Hover, None) => Ok(Vec3::zeros()),
            (Target::Hover, Some(_)) => Err(Error::Invalid(
                "--velocity is for --target forward (hover is zero mean velocity)".into(),
            )),
            (Target::Forward, v) => Ok(Vec3::from(v.unwrap_or(RECORDED_FORWARD_VELOCITY))),
        }
    }

    /// The free parameters: those given, else for forward flight `stroke_amplitude`,
    /// `mean_stroke`, `pitch_offset` and for hover also `stroke_plane` and `pitch_phase`
    /// (the sets `docs/control.md` trims the Monarch with).
    pub fn free_parameters(&self) -> Vec<Parameter> {
        if let Some(f) = &self.free {
            return f.clone();
        }
        let mut f = vec![
            Parameter::StrokeAmplitude,
            Parameter::MeanStroke,
            Parameter::PitchOffset,
        ];
        if self.target == Target::Hover {
            f.extend([Parameter::StrokePlane, Parameter::PitchPhase]);
        }
        f
    }

    /// The danaus-control spec of a trim of `model` ([`Self::model_for`]): the free set,
    /// the velocity, and per model the integrator
    /// and tolerance of `docs/control.md` ((63): rtol 1e-10, residual 1e-8; (62) and (57):
    /// rtol 1e-9, residual 1e-7); for hover the bounds widened as there (mean stroke, pitch
    /// offset and stroke plane +-45 deg, stroke amplitude down to -0.6).
    ///
    /// With [`Cost::Power`] the spec's cost is the mean aerodynamic power (a free set with
    /// more parameters than the forward default, e.g. with the frequency, leaves the
    /// power something to choose; with exactly as many unknowns as conditions both costs
    /// give the one trim).
    ///
    /// # Errors
    /// As [`Self::validate`], and danaus-control's check of the spec.
    pub fn spec(&self, model: ModelKind) -> Result<TrimSpec> {
        self.validate()?;
        let mut spec = TrimSpec::new(self.free_parameters(), self.commanded_velocity()?);
        spec.cost = self.cost;
        if matches!(model, ModelKind::PrescribedWings | ModelKind::Full) {
            spec.integrator = IntegratorOptions::adaptive(1e-9, 1e-11);
            spec.tolerance = 1e-7;
        }
        if self.target == Target::Hover {
            spec.bounds = hover_bounds();
        }
        spec.validate()?;
        Ok(spec)
    }
}

/// The default bounds widened for hover (`docs/control.md`, "Hover").
fn hover_bounds() -> Bounds {
    let mut b = Bounds::default();
    let wide = 45f64.to_radians();
    for p in [
        Parameter::MeanStroke,
        Parameter::PitchOffset,
        Parameter::StrokePlane,
    ] {
        b.lower[p.index()] = -wide;
        b.upper[p.index()] = wide;
    }
    b.lower[Parameter::StrokeAmplitude.index()] = -0.6;
    b
}

/// `trim.json`: danaus-control's [`TrimReport`] and, for (57), the means of the joint
/// torques and powers over the trimmed wingbeat. Dereferences to the [`TrimReport`].
#[derive(Debug, Clone, serde::Serialize)]
pub struct TrimmedReport {
    /// danaus-control's report.
    #[serde(flatten)]
    pub trim: TrimReport,
    /// The aerodynamic profile the trim ran (`paper`, `as-run`, `extended`).
    pub aero_profile: String,
    /// The integrator tolerances the trim (and a flight about it) ran with, and whose
    /// they are.
    pub integrator: TrimIntegrator,
    /// (57) only: the joint torques and powers of eq. (61) over the trimmed wingbeat.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joints: Option<JointMeans>,
    /// With `[dynamics.aero.induced] enabled`: the wake's fixed point the trim flies in
    /// (its induced velocity in `F_B`, `|G(v) - v|`, the outer iterations;
    /// [`danaus_control::trim::wake`]); absent with the induced flow off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wake: Option<WakeReport>,
}

/// The tolerances of a trim's integrator (`trim.json`'s `integrator`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TrimIntegrator {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// `"trim"`: the per-model tolerances of [`TrimRequest::spec`], which Newton needs;
    /// `"scenario"`: the scenario's `[integrator]`, tighter in `rtol` or `atol` (each
    /// tolerance is the smaller of the two).
    pub source: &'static str,
}

/// The trim's integrator `spec_integrator` with the scenario's tolerances where they are
/// tighter: a scenario that asks for more accuracy than the trim needs gets it, in the
/// trim and in a flight about it (which integrates with the trim's integrator); a looser
/// one does not loosen the trim.
pub fn honour_scenario_tolerances(
    spec_integrator: &IntegratorOptions,
    scenario: &IntegratorOptions,
) -> (IntegratorOptions, TrimIntegrator) {
    let mut o = *spec_integrator;
    let tighter = scenario.rtol < o.rtol || scenario.atol < o.atol;
    o.rtol = o.rtol.min(scenario.rtol);
    o.atol = o.atol.min(scenario.atol);
    let source = if tighter { "scenario" } else { "trim" };
    (
        o,
        TrimIntegrator {
            rtol: o.rtol,
            atol: o.atol,
            source,
        },
    )
}

impl std::ops::Deref for TrimmedReport {
    type Target = TrimReport;
    fn deref(&self) -> &TrimReport {
        &self.trim
    }
}

/// Samples of the trapezoid rule of the (57) joint means in `trim.json` (the wingbeat
/// is periodic, so the rule converges fast; 400 as `danaus_control::wingbeat_mean` uses).
pub const JOINT_MEAN_SAMPLES: usize = 400;

/// A trimmed scenario.
#[derive(Debug, Clone)]
pub struct Trimmed {
    /// The model trimmed.
    pub model: ModelKind,
    /// The trim (start state, parameters, sensitivities).
    pub state: AnyTrim,
    /// The spec it was trimmed for.
    pub spec: TrimSpec,
    /// `trim.json`.
    pub report: TrimmedReport,
    /// The scenario's kinematics with the trimmed parameters written into the laws
    /// ([`danaus_control::apply`]): `kinematics.toml`.
    pub kinematics: FlightKinematics,
}

impl Trimmed {
    /// The trimmed parameters `p*`.
    pub fn params(&self) -> &Params {
        self.state.params()
    }

    /// The wing pair's induced velocity the trim flies in (`F_B`, m/s): the wake's fixed
    /// point with `[dynamics.aero.induced] enabled` ([`TrimmedReport::wake`]), `None`
    /// without the induced flow. A plant about the trim holds it
    /// ([`Resolved::multibody_in_wake`]).
    pub fn induced_flow(&self) -> Option<Vec3> {
        self.report
            .wake
            .map(|w| Vec3::from(w.induced_velocity_body_mps))
    }

    /// The scenario that flies the trim open loop for one wingbeat from the trimmed start
    /// (`x(0) = 0`, the trimmed velocity and, for (62), the trimmed thorax pitch and
    /// angular velocity; the trim of (62) starts level, roll and yaw zero), with the
    /// kinematics in `kinematics_file` (relative to the scenario file) and the trim's
    /// integrator. With the wake, its fixed point is the start (`[initial]
    /// induced_velocity`); coefficients that depend on the wing's Reynolds number are
    /// pinned at the one the trim flew (of the kinematics before the trimmed `p*`). A morphology file of `resolved` is named by its absolute path.
    ///
    /// # Errors
    /// [`Error::Write`] when the current directory is needed for an absolute path and
    /// cannot be read.
    pub fn scenario(&self, resolved: &Resolved, kinematics_file: &str) -> Result<Scenario> {
        let base = &resolved.scenario;
        let mut s = base.clone();
        s.name = Some(format!("{}_trimmed", base.display_name()));
        let v = self.report.mean_velocity;
        s.description = Some(format!(
            "danaus trim of {} on model {}: mean velocity [{:.4}, {:.4}, {:.4}] m/s (NED), \
             residual {:.2e}; one wingbeat of the trim, open loop",
            base.display_name(),
            self.model,
            v[0],
            v[1],
            v[2],
            self.report.residual
        ));
        if let MorphologySource::File(p) = &base.morphology {
            let path = base.resolve_path(p);
            let absolute = std::path::absolute(&path).map_err(|source| Error::Read {
                path: path.clone(),
                source,
            })?;
            s.morphology = MorphologySource::File(absolute);
        }
        s.kinematics = KinematicsSource::File(kinematics_file.into());
        s.abdomen = None;
        s.model = self.model;
        s.initial = match &self.state {
            AnyTrim::Position(t) => InitialCondition {
                time: 0.0,
                position: [0.0; 3],
                velocity: [t.start.vector[3], t.start.vector[4], t.start.vector[5]],
                thorax_pitch: None,
                angular_velocity: None,
                induced_velocity: None,
            },
            AnyTrim::Full(t) => thorax_initial(&FullPlant::thorax(&t.start)),
            AnyTrim::Thorax(t) => thorax_initial(&t.start),
        };
        // What the trim's model took from the scenario's own kinematics and the flight,
        // pinned, so that the scenario flies the trim's own orbit: the wake's fixed point
        // (the tethered start's wake is another one), and the wing's coefficients resolved
        // at the Reynolds number of the kinematics before `p*` (a lifting-line model's
        // `reynolds` and `aspect_ratio`; the trimmed stroke would resolve another).
        s.initial.induced_velocity = self.induced_flow().map(|v| vec![[v.x, v.y, v.z]]);
        let insect = &resolved.insect;
        let nu = base.dynamics.aero.body.kinematic_viscosity_for(insect);
        let reynolds = danaus_dynamics::pair_reynolds_numbers(
            insect,
            std::slice::from_ref(&resolved.kinematics),
            nu,
        );
        s.dynamics.aero = base
            .dynamics
            .aero
            .resolved_for_wing(insect.wing(), reynolds[0]);
        s.duration = Duration::Wingbeats(1.0);
        s.integrator = self.spec.integrator;
        s.base_dir = None;
        Ok(s)
    }
}

/// The scenario start of a (62) (or (57): its thorax part) trimmed start: `x(0) = 0`, the
/// velocity, the thorax pitch and angular velocity (the trim starts level, roll and yaw
/// zero; the joints of (57) start on the kinematics).
fn thorax_initial(start: &danaus_dynamics::integrate::State<1, 9>) -> InitialCondition {
    let r = start.rotations[0];
    InitialCondition {
        time: 0.0,
        position: [0.0; 3],
        velocity: [start.vector[3], start.vector[4], start.vector[5]],
        thorax_pitch: Some(danaus_lie::euler::pitch_about_e2(&r)),
        angular_velocity: Some([start.vector[6], start.vector[7], start.vector[8]]),
        induced_velocity: None,
    }
}

/// Trims the resolved scenario as `request` asks, from its initial velocity (and, for
/// (62), its thorax attitude and rate at phase 0) and `p = 0` (its own kinematics).
///
/// ```
/// use danaus::Scenario;
/// use danaus::control::{TrimRequest, trim_scenario};
/// use danaus::dynamics::ModelKind;
/// let resolved = Scenario::monarch_default().resolve()?;
/// // (63) for the recorded 1.30 m/s forward and 0.38 m/s climb.
/// let t = trim_scenario(&resolved, &TrimRequest::forward(ModelKind::PrescribedThorax))?;
/// assert!(t.report.residual < t.spec.tolerance);
/// assert!((t.report.mean_velocity[0] - 1.30).abs() < t.spec.tolerance);
/// // The scenario that flies the trim open loop for one wingbeat.
/// let open_loop = t.scenario(&resolved, "kinematics.toml")?;
/// assert_eq!(open_loop.duration, danaus::Duration::Wingbeats(1.0));
/// # Ok::<(), danaus::Error>(())
/// ```
///
/// With `[dynamics.aero.induced] enabled` (the `extended` profile) the trim carries the
/// wake: an outer fixed point of the wing pair's induced velocity, held in `F_B` during
/// each trim and set to the momentum solution of the trimmed wingbeat's mean pair force
/// until the two agree ([`danaus_control::trim::wake`]); `trim.json`'s `wake` reports it.
///
/// # Errors
/// As [`TrimRequest::spec`]; a body that cannot be built; danaus-control's errors (no
/// convergence names the iterations and the last residual; a wake fixed point that does
/// not converge names `[dynamics.aero.induced] max_iterations`).
pub fn trim_scenario(resolved: &Resolved, request: &TrimRequest) -> Result<Trimmed> {
    let model = request.model_for(resolved);
    let mut spec = request.spec(model)?;
    let (integrator, used) = honour_scenario_tolerances(&spec.integrator, resolved.integrator());
    spec.integrator = integrator;
    crate::resolve::require_one_pair(resolved, "the trim")?;
    let body = resolved.multibody_in_start_wake()?;
    let k = &resolved.kinematics;
    let initial = InitialCondition {
        time: 0.0,
        ..resolved.scenario.initial.clone()
    };
    let d = resolved.dynamics();
    let (state, body, wake) = if d.aerodynamics && d.aero.induced.enabled {
        trim_in_wake(resolved, &body, model, &initial, &spec)?
    } else {
        (plain_trim(&body, k, model, &initial, &spec)?, body, None)
    };
    let report = state.report()?;
    let joints = match &state {
        AnyTrim::Full(t) => Some(FullPlant::new(&body, k).joint_means(
            &t.start,
            &t.params,
            &spec.integrator,
            JOINT_MEAN_SAMPLES,
        )?),
        _ => None,
    };
    let params = *state.params();
    Ok(Trimmed {
        model,
        kinematics: apply(k, &params)?,
        state,
        spec,
        report: TrimmedReport {
            trim: report,
            aero_profile: resolved.scenario.dynamics.aero.profile.name().to_string(),
            integrator: used,
            joints,
            wake,
        },
    })
}

/// The trim of `model` on `body` (no wake loop) from `initial` and `p = 0`.
fn plain_trim(
    body: &Multibody,
    k: &FlightKinematics,
    model: ModelKind,
    initial: &InitialCondition,
    spec: &TrimSpec,
) -> Result<AnyTrim> {
    let p0 = Params::zeros();
    Ok(match model {
        ModelKind::PrescribedThorax => {
            let plant = PrescribedThorax::new(body, k);
            let y0 = initial.prescribed_thorax_state();
            AnyTrim::Position(Box::new(trim_prescribed_thorax(&plant, &y0, &p0, spec)?))
        }
        ModelKind::Full => {
            // (62) first, then (57) from its lift, the joints on the kinematics at the
            // trimmed p (danaus_control::trim_full).
            let plant = FullPlant::new(body, k);
            let y0 = initial.prescribed_wings_state(k)?;
            AnyTrim::Full(Box::new(trim_full(&plant, &y0, &p0, spec)?))
        }
        _ => {
            let plant = PrescribedWings::new(body, k);
            let y0 = initial.prescribed_wings_state(k)?;
            AnyTrim::Thorax(Box::new(trim_prescribed_wings(&plant, &y0, &p0, spec)?))
        }
    })
}

/// The trim of `model` with the wake at its fixed point (`docs/control.md`, "Trim with
/// the wake"; [`danaus_control::trim::wake`]): from the start wake `body` holds
/// ([`Resolved::multibody_in_start_wake`]), the outer iterations and tolerance of
/// `[dynamics.aero.induced]` ([`WakeSpec::new`]). Returns the trim, the body at the fixed
/// point and the wake's report.
fn trim_in_wake(
    resolved: &Resolved,
    body: &Multibody,
    model: ModelKind,
    initial: &InitialCondition,
    spec: &TrimSpec,
) -> Result<(AnyTrim, Multibody, Option<WakeReport>)> {
    let k = &resolved.kinematics;
    let insect = &resolved.insect;
    let wake = WakeSpec::new(
        &resolved.dynamics().aero.induced,
        insect.wing().span(),
        insect.air_density,
    );
    let v0 = body.induced_flow().unwrap_or_default();
    let p0 = Params::zeros();
    let (state, v, report) = match model {
        ModelKind::PrescribedThorax => {
            let y0 = initial.prescribed_thorax_state();
            let w = trim_prescribed_thorax_in_wake(body, k, &y0, &p0, spec, &wake, v0)?;
            let r = w.report();
            (AnyTrim::Position(Box::new(w.trim)), w.induced, r)
        }
        ModelKind::Full => {
            let y0 = initial.prescribed_wings_state(k)?;
            let w = trim_full_in_wake(body, k, &y0, &p0, spec, &wake, v0)?;
            let r = w.report();
            (AnyTrim::Full(Box::new(w.trim)), w.induced, r)
        }
        _ => {
            let y0 = initial.prescribed_wings_state(k)?;
            let w = trim_prescribed_wings_in_wake(body, k, &y0, &p0, spec, &wake, v0)?;
            let r = w.report();
            (AnyTrim::Thorax(Box::new(w.trim)), w.induced, r)
        }
    };
    let at = resolved.multibody_in_wake(v)?;
    Ok((state, at, Some(report)))
}

/// `hover` or `forward` as a [`Target`] (`danaus trim --target`, the Python `target=`).
///
/// # Errors
/// [`Error::Invalid`] naming the value.
pub fn parse_target(s: &str) -> Result<Target> {
    match s {
        "hover" => Ok(Target::Hover),
        "forward" => Ok(Target::Forward),
        other => Err(Error::Invalid(format!("`{other}` is not hover or forward"))),
    }
}

/// `change` or `power` as a [`Cost`] (`danaus trim --cost`, the Python `cost=`).
///
/// # Errors
/// [`Error::Invalid`] naming the value.
pub fn parse_cost(s: &str) -> Result<Cost> {
    match s {
        "change" => Ok(Cost::Change),
        "power" => Ok(Cost::Power),
        other => Err(Error::Invalid(format!("`{other}` is not change or power"))),
    }
}

/// The warning of a scenario start time, which the trim ignores (a trimmed wingbeat
/// starts at phase 0); `danaus trim` meets it before the trim runs.
pub fn start_time_warning(resolved: &Resolved) -> Option<String> {
    let t = resolved.scenario.initial.time;
    (t != 0.0).then(|| {
        format!("trim: [initial] time = {t} s is ignored, a trimmed wingbeat starts at phase 0")
    })
}

/// The trim's warnings: free parameters that end on their bounds (within 1e-9 of the
/// bound interval).
pub fn bound_warnings(trimmed: &Trimmed) -> Vec<String> {
    let mut w = Vec::new();
    let p = trimmed.params();
    for f in &trimmed.spec.free {
        let i = f.index();
        let (lo, hi) = (trimmed.spec.bounds.lower[i], trimmed.spec.bounds.upper[i]);
        if p[i] <= lo + 1e-9 * (hi - lo) || p[i] >= hi - 1e-9 * (hi - lo) {
            w.push(format!(
                "trim: {f} = {:.6} is on its bound [{lo:.4}, {hi:.4}]",
                p[i]
            ));
        }
    }
    w
}

/// Writes `trim.json` and `kinematics.toml` of `trimmed` into `run` (`danaus trim`,
/// `danaus fly` and the Python package write them through this one function).
///
/// # Errors
/// The run directory's write errors; a report with no JSON form.
pub fn add_trim_files(run: &mut RunDir, trimmed: &Trimmed) -> Result<()> {
    let json = serde_json::to_string_pretty(&trimmed.report)
        .map_err(|e| Error::Invalid(format!("trim.json: {e}")))?;
    run.write_bytes("trim.json", (json + "\n").as_bytes())?;
    run.write_bytes(
        "kinematics.toml",
        trimmed.kinematics.to_toml_string().as_bytes(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unsupported requests are typed errors naming the option, before any work; the
    /// power cost reaches the spec.
    #[test]
    fn power_cost_and_hover_velocity_are_rejected() {
        let mut r = TrimRequest::forward(ModelKind::Full);
        assert_eq!(r.spec(ModelKind::Full).unwrap().integrator.rtol, 1e-9);
        let m = ModelKind::PrescribedThorax;
        r.model = Some(m);
        r.cost = Cost::Power;
        assert_eq!(r.spec(m).unwrap().cost, Cost::Power);
        r.cost = Cost::Change;
        r.target = Target::Hover;
        r.velocity = Some([1.0, 0.0, 0.0]);
        assert!(r.spec(m).unwrap_err().to_string().contains("--velocity"));
        r.velocity = None;
        let spec = r.spec(m).unwrap();
        assert_eq!(spec.velocity, Vec3::zeros());
        assert_eq!(spec.free.len(), 5);
        r.free = Some(vec![Parameter::MeanStroke, Parameter::MeanStroke]);
        assert!(r.spec(m).unwrap_err().to_string().contains("twice"));
    }
}
