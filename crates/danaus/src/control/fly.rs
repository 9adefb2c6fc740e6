//! `danaus fly` as a library: the closed-loop flight of model (62) or (57) at a trim, with the
//! LQR of danaus-control (`p = sat(p* - K e)` at each wingbeat start) or without control
//! (`p = p*`), from a perturbed start, optionally in a gust. By default each wingbeat is
//! integrated with the law's parameters held (the jump) and the law reads the true state;
//! [`fly_trimmed_with`] blends the parameters in and feeds the law a Kalman filter's
//! estimates ([`crate::control::smooth`]). The loop is danaus-control's one loop
//! [`fly_loop`]; the samples inside a wingbeat go to a callback (the command line streams
//! them into `trajectory.csv` and `trajectory.mcap`), the wingbeat starts into
//! [`WingbeatRecord`]s, the summary into danaus-control's [`ClosedLoopReport`]
//! (`closed_loop.json`).

use std::ops::ControlFlow;

use danaus_control::sensitivity::retract;
use danaus_control::{
    BlendedPlantOn, ClosedLoopReport, Controller as Law, Feedback, FlightObserver, FlightSample,
    FullPlant, PlantSource, PrescribedWings, Trim, UpdateOptions, WindSensing, WingbeatLog,
    fly_loop,
};
use danaus_dynamics::ModelKind;
use danaus_dynamics::integrate::State;
use danaus_lie::Vec3;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::control::design::{Controller, design_at};
use crate::control::mismatch::Mismatch;
use crate::control::perturb::{Gust, Perturbation};
use crate::control::smooth::{
    EstimationRecord, EstimationReport, FlyControl, MA57, MA62, N57, N62, estimation_report,
};
use crate::control::trim::Trimmed;
use crate::error::{Error, Result};
use crate::resolve::Resolved;
use crate::simulate::{Sample, euler_321};
use danaus_control::AnyTrim;

/// The divergence limits of a flight (danaus-control's, shared with its learning
/// environment): a flight beyond them is stopped there.
pub use danaus_control::flight::{DIVERGED_ATTITUDE_DEG, DIVERGED_VELOCITY_MPS};

pub use crate::control::perturb::parse_wind_sensing;

/// A closed-loop flight as the command line and Python ask for it. [`Default`] holds
/// every field's default, which `danaus fly` and `danaus.fly()` read; [`Self::validate`]
/// holds the limits both check.
#[derive(Debug, Clone, PartialEq)]
pub struct FlyRequest {
    /// The feedback. Default [`Controller::Lqr`].
    pub controller: Controller,
    /// Wingbeats to fly, in `1..=`[`Self::MAX_WINGBEATS`]. Default
    /// [`Self::DEFAULT_WINGBEATS`].
    pub wingbeats: usize,
    /// The start: the trimmed wingbeat start perturbed by this. Default
    /// [`DEFAULT_PERTURBATION`](crate::control::perturb::DEFAULT_PERTURBATION).
    pub perturbation: Perturbation,
    /// A gust on top of the scenario's `[dynamics] wind`. Default none.
    pub gust: Option<Gust>,
    /// What the law measures of the air. Default [`WindSensing::Ground`].
    pub sensing: WindSensing,
    /// Success: the RMS velocity error over the last ten wingbeats below this (m/s),
    /// finite and positive. Default [`Self::DEFAULT_SUCCESS_VELOCITY_MPS`].
    pub success_velocity_mps: f64,
    /// Success also needs the RMS attitude error over the last ten wingbeats below this
    /// (deg), finite and positive. Default [`Self::DEFAULT_SUCCESS_ATTITUDE_DEG`].
    pub success_attitude_deg: f64,
    /// And the RMS body-rate error below this (rad/s), finite and positive. Default
    /// [`Self::DEFAULT_SUCCESS_RATE_RADPS`].
    pub success_rate_radps: f64,
    /// The insect flown differs from the one designed on by this. Default nominal.
    pub mismatch: Mismatch,
    /// Samples per wingbeat handed to the sample callback (0: none). Default 0 (the
    /// command line and Python take the scenario's `[output] samples_per_wingbeat`).
    pub samples_per_wingbeat: usize,
    /// The `(rtol, atol)` of the flight's integrator, each finite and above zero; `None`
    /// (default): the trim's, which the design uses either way. A Monte Carlo flies with
    /// [`crate::control::monte_carlo::MONTE_CARLO_TOLERANCES`].
    pub flight_tolerances: Option<(f64, f64)>,
}

impl FlyRequest {
    /// The default flight length: 200 wingbeats, long enough for the slowest closed-loop
    /// mode of the Monarch's LQR to decay below the success threshold.
    pub const DEFAULT_WINGBEATS: usize = 200;
    /// The longest flight accepted (beyond it a typo: 100 000 wingbeats are over two
    /// hours of the Monarch's flight).
    pub const MAX_WINGBEATS: usize = 100_000;
    /// The default success threshold on the RMS velocity error (m/s).
    pub const DEFAULT_SUCCESS_VELOCITY_MPS: f64 = 1e-4;
    /// The default success threshold on the RMS attitude error (deg). A default flight
    /// decays with about 29 deg and 14 rad/s per m/s of velocity error, so at the velocity
    /// threshold its attitude and rate errors are about 3e-3 deg and 1.4e-3 rad/s: these
    /// two thresholds bind when the attitude or the rates lag the velocity.
    pub const DEFAULT_SUCCESS_ATTITUDE_DEG: f64 = 1e-2;
    /// The default success threshold on the RMS body-rate error (rad/s); see
    /// [`Self::DEFAULT_SUCCESS_ATTITUDE_DEG`].
    pub const DEFAULT_SUCCESS_RATE_RADPS: f64 = 1e-2;

    /// Checks the limits of the fields the types do not hold.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the field: `wingbeats` outside `1..=MAX_WINGBEATS`, a
    /// `success_velocity_mps`, `success_attitude_deg` or `success_rate_radps` that is not
    /// a finite number above zero, `flight_tolerances` that are not, a mismatch out of its
    /// range.
    pub fn validate(&self) -> Result<()> {
        if !(1..=Self::MAX_WINGBEATS).contains(&self.wingbeats) {
            return Err(Error::Invalid(format!(
                "fly: wingbeats {} is not in [1, {}]",
                self.wingbeats,
                Self::MAX_WINGBEATS
            )));
        }
        let t = self.tolerances();
        for (key, v) in [
            ("success_velocity", t.velocity_mps),
            ("success_attitude", t.attitude_deg),
            ("success_rate", t.rate_radps),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::Invalid(format!(
                    "fly: {key} {v} is not a finite number > 0"
                )));
            }
        }
        if let Some((rtol, atol)) = self.flight_tolerances
            && !(rtol.is_finite() && rtol > 0.0 && atol.is_finite() && atol > 0.0)
        {
            return Err(Error::Invalid(format!(
                "fly: flight_tolerances ({rtol}, {atol}) are not finite numbers > 0"
            )));
        }
        self.mismatch
            .validate()
            .map_err(|m| Error::Invalid(format!("fly: mismatch: {m}")))
    }

    /// What a successful flight reaches over its last ten wingbeats besides a stable loop
    /// and no divergence (danaus-control's [`danaus_control::SuccessTolerances`]).
    pub fn tolerances(&self) -> danaus_control::SuccessTolerances {
        danaus_control::SuccessTolerances {
            velocity_mps: self.success_velocity_mps,
            attitude_deg: self.success_attitude_deg,
            rate_radps: self.success_rate_radps,
        }
    }
}

impl Default for FlyRequest {
    fn default() -> Self {
        Self {
            controller: Controller::Lqr,
            wingbeats: Self::DEFAULT_WINGBEATS,
            perturbation: crate::control::perturb::DEFAULT_PERTURBATION
                .parse()
                .expect("the default perturbation parses"),
            gust: None,
            sensing: WindSensing::Ground,
            success_velocity_mps: Self::DEFAULT_SUCCESS_VELOCITY_MPS,
            success_attitude_deg: Self::DEFAULT_SUCCESS_ATTITUDE_DEG,
            success_rate_radps: Self::DEFAULT_SUCCESS_RATE_RADPS,
            mismatch: Mismatch::default(),
            samples_per_wingbeat: 0,
            flight_tolerances: None,
        }
    }
}

/// One wingbeat start of the flight.
#[derive(Debug, Clone)]
pub struct WingbeatRecord {
    /// The wingbeat index.
    pub wingbeat: usize,
    /// Its start time (s).
    pub t: f64,
    /// Thorax velocity `x_dot` at the start (m/s, F_I).
    pub velocity: Vec3,
    /// Thorax 3-2-1 Euler angles `(roll, pitch, yaw)` at the start (rad).
    pub euler: [f64; 3],
    /// Thorax angular velocity at the start (rad/s, F_B).
    pub angular_velocity: Vec3,
    /// danaus-control's log of the wingbeat (errors, parameters flown, wind).
    pub log: WingbeatLog,
}

/// A flown closed loop.
#[derive(Debug, Clone)]
pub struct Flight {
    /// Every wingbeat start flown.
    pub records: Vec<WingbeatRecord>,
    /// `closed_loop.json`.
    pub report: FlightReport,
    /// The trimmed wingbeat start's velocity (m/s, F_I) and Euler angles (rad).
    pub target_velocity: Vec3,
    /// See [`Self::target_velocity`].
    pub target_euler: [f64; 3],
    /// The trimmed parameters `p*` ([`danaus_control::Parameter::ALL`] order).
    pub trim_params: Vec<f64>,
    /// Per wingbeat start flown, the true state error, the estimate and its covariance's
    /// trace (`estimation.csv`); empty when the law is fed the true state.
    pub estimation: Vec<EstimationRecord>,
}

/// `closed_loop.json`: danaus-control's [`ClosedLoopReport`] and the flight's settings.
#[derive(Debug, Clone, Serialize)]
pub struct FlightReport {
    /// danaus-control's summary (`success` is also false for a diverged flight).
    #[serde(flatten)]
    pub closed_loop: ClosedLoopReport,
    /// The feedback flown.
    pub controller: Controller,
    /// What the law measured of the air; with `airspeed` the velocity errors of this
    /// report are the airspeed's `|x_dot - w - x_dot*|`.
    pub wind_sensing: WindSensing,
    /// Wingbeats asked for.
    pub wingbeats: usize,
    /// Wingbeats flown (fewer when the flight diverged).
    pub wingbeats_flown: usize,
    /// Why the flight stopped early, if it did.
    pub diverged: Option<String>,
    /// `|x_dot - x_dot*|` (airspeed sensing: `|x_dot - w - x_dot*|`) after the last
    /// wingbeat flown (m/s).
    pub final_velocity_error_mps: f64,
    /// The success threshold (m/s).
    pub success_velocity_mps: f64,
    /// The success thresholds on the attitude (deg) and the rates (rad/s).
    pub success_attitude_deg: f64,
    /// See [`Self::success_attitude_deg`] (rad/s).
    pub success_rate_radps: f64,
    /// The mismatch flown (nominal: the insect designed on).
    pub mismatch: Mismatch,
    /// The target: the trimmed wingbeat start's velocity (m/s, F_I NED).
    pub target_velocity_mps: [f64; 3],
    /// The target's 3-2-1 Euler angles `(roll, pitch, yaw)` (deg).
    pub target_attitude_deg: [f64; 3],
    /// How the parameters changed at the wingbeat starts (`mode` jump or blend, the
    /// blend `fraction` of the wingbeat).
    pub update: UpdateOptions,
    /// The sensors, delay and filter the law was fed through, with the filter's summary;
    /// `null` when it was fed the true state.
    pub estimation: Option<EstimationReport>,
    /// Wall time of the flight (s).
    pub wall_time_s: f64,
}

/// The error of a trim of (63), which has no attitude to stabilise.
fn position_trim_error() -> Error {
    Error::Invalid(
        "fly: danaus-control flies the closed loop of the models (62) and (57) only; use \
         --model thorax or --model full (the scenario's model (63) has no attitude to \
         stabilise)"
            .into(),
    )
}

/// The feedback law at a (62) trim and the moduli of its closed-loop multipliers (for
/// [`Controller::None`], the open-loop ones): [`design_at`].
///
/// # Errors
/// A trim of (63) or (57); danaus-control's linearisation and Riccati errors.
pub fn design(trimmed: &Trimmed, controller: Controller) -> Result<(Law<1, 9>, Vec<f64>)> {
    match &trimmed.state {
        AnyTrim::Thorax(t) => design_at(t, &trimmed.spec.bounds, controller),
        AnyTrim::Full(_) => Err(Error::Invalid(
            "fly: design of a (62) law asked of a (57) trim (use design_at)".into(),
        )),
        AnyTrim::Position(_) => Err(position_trim_error()),
    }
}

/// Flies `request` at the trim `trimmed` of the resolved scenario ((62) or (57)): the law
/// of [`design_at`], `request.samples_per_wingbeat` samples per wingbeat to `on_sample`
/// (the last wingbeat also its end), `progress` with the fraction of wingbeats done; the
/// loop is danaus-control's [`fly_loop`] with the jump on the true state
/// ([`fly_trimmed_with`] and [`FlyControl::default`]). A flight that diverges
/// ([`DIVERGED_VELOCITY_MPS`], [`DIVERGED_ATTITUDE_DEG`], a failing integration) stops
/// there and is reported, not an error.
///
/// ```
/// use danaus::control::{FlyRequest, TrimRequest, fly_trimmed, trim_scenario};
/// use danaus::{ModelKind, Scenario};
///
/// let resolved = Scenario::monarch_default().resolve()?;
/// let trimmed = trim_scenario(&resolved, &TrimRequest::forward(ModelKind::PrescribedWings))?;
/// let request = FlyRequest {
///     wingbeats: 3,
///     perturbation: "vx=0.05".parse()?,
///     ..FlyRequest::default()
/// };
/// let flight = fly_trimmed(&resolved, &trimmed, &request, &mut |_| {}, &mut |_| {})?;
/// // The law shrinks the 0.05 m/s start error wingbeat by wingbeat.
/// let e: Vec<f64> = flight.records.iter().map(|r| r.log.velocity_error).collect();
/// assert!(e[2] < e[1] && e[1] < e[0], "{e:?}");
/// # Ok::<(), danaus::Error>(())
/// ```
///
/// # Errors
/// A request that fails [`FlyRequest::validate`], a trim of (63), the design's errors, a
/// body that cannot be built in the wind, a sample that cannot be evaluated.
pub fn fly_trimmed(
    resolved: &Resolved,
    trimmed: &Trimmed,
    request: &FlyRequest,
    on_sample: &mut dyn FnMut(&Sample),
    progress: &mut dyn FnMut(f64),
) -> Result<Flight> {
    fly_trimmed_with(
        resolved,
        trimmed,
        request,
        &FlyControl::default(),
        on_sample,
        progress,
    )
}

/// [`fly_trimmed`] with the update and the feedback of `control`: the parameters jump or
/// are blended in at each wingbeat start, and the law is fed the true state or the
/// estimates of a Kalman filter from the sensors and delay of `control.estimation` (the
/// design chain of [`crate::control::smooth`]); a flight on estimates records
/// [`Flight::estimation`].
///
/// # Errors
/// As [`fly_trimmed`]; the smooth design's errors.
pub fn fly_trimmed_with(
    resolved: &Resolved,
    trimmed: &Trimmed,
    request: &FlyRequest,
    control: &FlyControl,
    on_sample: &mut dyn FnMut(&Sample),
    progress: &mut dyn FnMut(f64),
) -> Result<Flight> {
    request.validate()?;
    match &trimmed.state {
        AnyTrim::Thorax(t) => fly_at::<1, 9, N62, MA62>(
            resolved,
            t,
            trimmed,
            &|b, k| Box::new(PrescribedWings::new(b, k)),
            request,
            control,
            on_sample,
            progress,
        ),
        AnyTrim::Full(t) => fly_at::<4, 18, N57, MA57>(
            resolved,
            t,
            trimmed,
            &|b, k| Box::new(FullPlant::new(b, k)),
            request,
            control,
            on_sample,
            progress,
        ),
        AnyTrim::Position(_) => Err(position_trim_error()),
    }
}

/// The facade's observer of [`fly_loop`]: the wingbeat records, the divergence test,
/// the samples converted for `trajectory.csv`, the estimates (when the law is fed them)
/// and the progress.
struct Recorder<'a> {
    model: ModelKind,
    wingbeats: usize,
    samples_per_wingbeat: usize,
    mass: danaus_morphology::MassModel,
    records: Vec<WingbeatRecord>,
    estimating: bool,
    pending_estimate: Option<(DVector<f64>, DVector<f64>, DMatrix<f64>)>,
    estimation: Vec<EstimationRecord>,
    diverged: Option<String>,
    sample_error: Option<Error>,
    on_sample: &'a mut dyn FnMut(&Sample),
    progress: &'a mut dyn FnMut(f64),
}

impl<const K: usize, const M: usize> FlightObserver<K, M> for Recorder<'_> {
    fn samples_per_wingbeat(&self) -> usize {
        self.samples_per_wingbeat
    }

    fn feedback(
        &mut self,
        _k: usize,
        truth: &DVector<f64>,
        estimate: &DVector<f64>,
        covariance: &DMatrix<f64>,
    ) {
        if self.estimating {
            self.pending_estimate = Some((truth.clone(), estimate.clone(), covariance.clone()));
        }
    }

    fn wingbeat(
        &mut self,
        k: usize,
        t0: f64,
        y: &State<K, M>,
        log: &WingbeatLog,
    ) -> ControlFlow<()> {
        if k > 0 {
            (self.progress)(k as f64 / self.wingbeats as f64);
        }
        if !(log.velocity_error <= DIVERGED_VELOCITY_MPS
            && log.attitude_error_deg <= DIVERGED_ATTITUDE_DEG)
        {
            self.diverged = Some(format!(
                "wingbeat {k}: velocity error {:.3e} m/s, attitude error {:.1} deg",
                log.velocity_error, log.attitude_error_deg
            ));
            return ControlFlow::Break(());
        }
        if let Some((truth, estimate, cov)) = self.pending_estimate.take() {
            self.estimation
                .push(EstimationRecord::new(k, t0, &truth, &estimate, &cov));
        }
        let v = &y.vector;
        self.records.push(WingbeatRecord {
            wingbeat: k,
            t: t0,
            velocity: Vec3::new(v[3], v[4], v[5]),
            euler: euler_321(&y.rotations[0]),
            angular_velocity: Vec3::new(v[6], v[7], v[8]),
            log: log.clone(),
        });
        ControlFlow::Continue(())
    }

    fn sample(&mut self, s: &FlightSample<'_, K, M>) -> ControlFlow<()> {
        match crate::simulate::closed_loop_sample(self.model, &self.mass, s) {
            Ok(sample) => {
                (self.on_sample)(&sample);
                ControlFlow::Continue(())
            }
            Err(e) => {
                self.sample_error = Some(e);
                ControlFlow::Break(())
            }
        }
    }
}

/// [`fly_trimmed_with`] at the trim `t` of a model with state `State<K, M>` (`K >= 1`:
/// the thorax attitude first, then `x, x_dot, Omega` in the vector part; `N = M + 3K`,
/// `MA = M + N^2 + N NP2` for the blended design).
#[allow(clippy::too_many_arguments)]
fn fly_at<const K: usize, const M: usize, const N: usize, const MA: usize>(
    resolved: &Resolved,
    t: &Trim<K, M>,
    trimmed: &Trimmed,
    plant: &BlendedPlantOn<K, M>,
    request: &FlyRequest,
    control: &FlyControl,
    on_sample: &mut dyn FnMut(&Sample),
    progress: &mut dyn FnMut(f64),
) -> Result<Flight> {
    let clock = std::time::Instant::now();
    let design = crate::control::smooth::design::<K, M, N, MA>(
        resolved,
        t,
        trimmed,
        plant,
        request.controller,
        control,
    )?;
    let (mut smooth, moduli) = (design.law, design.moduli);
    smooth.law.sensing = request.sensing;
    let feedback = match &design.filter {
        Some(f) => Feedback::Estimate(f),
        None => Feedback::State,
    };
    let mut integrator = trimmed.spec.integrator;
    if let Some((rtol, atol)) = request.flight_tolerances {
        integrator.rtol = rtol;
        integrator.atol = atol;
    }
    let insect = request.mismatch.flown_insect(&resolved.insect)?;
    let base_wind = Vec3::from(resolved.dynamics().wind) + Vec3::from(request.mismatch.wind);
    let y0 = retract(&t.start, &request.perturbation.tangent_of::<K, M>());
    let mut recorder = Recorder {
        model: trimmed.model,
        wingbeats: request.wingbeats,
        samples_per_wingbeat: request.samples_per_wingbeat,
        mass: insect.mass_model(),
        records: Vec::with_capacity(request.wingbeats),
        estimating: design.filter.is_some(),
        pending_estimate: None,
        estimation: Vec::new(),
        diverged: None,
        sample_error: None,
        on_sample,
        progress,
    };
    let gust = request.gust;
    let flown = fly_loop(
        &insect,
        resolved.dynamics(),
        &resolved.kinematics,
        PlantSource::Blended(plant),
        &smooth,
        feedback,
        &y0,
        request.wingbeats,
        &|_, t0| base_wind + gust.map_or(Vec3::zeros(), |g| g.wind(t0)),
        &integrator,
        &mut recorder,
    );
    if let Some(e) = recorder.sample_error.take() {
        return Err(e);
    }
    let end = match flown {
        Ok(f) => {
            if recorder.diverged.is_none() {
                (recorder.progress)(1.0);
            }
            Some(f.end)
        }
        // A failing integration (or a non-finite state on estimates) is a diverged
        // flight; anything else is an error.
        Err(danaus_control::ControlError::Dynamics {
            context,
            source: source @ danaus_dynamics::DynamicsError::Integration(_),
        }) => {
            recorder.diverged = Some(format!("{context}: {source}"));
            None
        }
        Err(e @ danaus_control::ControlError::NonFinite { .. }) if design.filter.is_some() => {
            recorder.diverged = Some(e.to_string());
            None
        }
        Err(e) => return Err(e.into()),
    };
    let Recorder {
        records,
        diverged,
        estimation,
        ..
    } = recorder;
    let law = &smooth.law;
    // The velocity error the law regulates: the ground velocity's, or with airspeed
    // sensing the airspeed's (the ground velocity then drifts with the wind).
    let airspeed = request.sensing == WindSensing::Airspeed;
    let regulated = |l: &WingbeatLog| {
        if airspeed {
            l.airspeed_error
        } else {
            l.velocity_error
        }
    };
    let final_velocity_error = match (&diverged, end, records.last()) {
        (None, Some(y), last) => {
            let e = law.error(&y).fixed_rows::<3>(0).into_owned();
            let w = last.map_or(Vec3::zeros(), |r| Vec3::from(r.log.wind));
            if airspeed { (e - w).norm() } else { e.norm() }
        }
        (_, _, last) => last.map_or(f64::NAN, |r| regulated(&r.log)),
    };
    let logs: Vec<WingbeatLog> = records
        .iter()
        .map(|r| WingbeatLog {
            velocity_error: regulated(&r.log),
            ..r.log.clone()
        })
        .collect();
    let mut closed_loop = ClosedLoopReport::with_tolerances(moduli, &logs, &request.tolerances());
    closed_loop.success &= diverged.is_none() && final_velocity_error.is_finite();
    let target_velocity = Vec3::new(t.start.vector[3], t.start.vector[4], t.start.vector[5]);
    let target_euler = euler_321(&t.start.rotations[0]);
    Ok(Flight {
        report: FlightReport {
            closed_loop,
            controller: request.controller,
            wind_sensing: request.sensing,
            wingbeats: request.wingbeats,
            wingbeats_flown: records.len(),
            diverged,
            final_velocity_error_mps: final_velocity_error,
            success_velocity_mps: request.success_velocity_mps,
            success_attitude_deg: request.success_attitude_deg,
            success_rate_radps: request.success_rate_radps,
            mismatch: request.mismatch,
            target_velocity_mps: [target_velocity.x, target_velocity.y, target_velocity.z],
            target_attitude_deg: target_euler.map(f64::to_degrees),
            update: smooth.update,
            estimation: control
                .estimation
                .as_ref()
                .map(|o| estimation_report(o, &estimation)),
            wall_time_s: clock.elapsed().as_secs_f64(),
        },
        records,
        estimation,
        target_velocity,
        target_euler,
        trim_params: t.params.as_slice().to_vec(),
    })
}
