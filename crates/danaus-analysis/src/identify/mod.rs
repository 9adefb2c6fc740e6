//! Identification: the model parameters that make a simulation of model (63), or of the
//! free thorax (62), match a recorded flight, with their uncertainties.
//!
//! The free thorax (62) ([`identify_thorax`], [`ScaledFree`]) is fitted by multiple
//! shooting: each training wingbeat is flown from its own node (position, velocity, body
//! rate, attitude offset; nuisance parameters fitted with the rest), its residual adding
//! the attitude error `log(R_rec^T R_sim)` on SO(3), its Jacobian from the variational
//! equations of (62) per segment (`shooting`, `run_free`). What follows describes (63).
//!
//! The simulation starts from the recording's first sample and flies the prescribed
//! kinematics (a fit of the trial's own) under [`ScaledThorax`]: model (63) with the
//! translational lift and drag coefficients and the rotational coefficient multiplied
//! by free scales ([`danaus_aero::model::CoefficientScales`]), the wing kinematics
//! offset ([`offset_joint_motion`]), and the wings' mass centre, the added mass and the
//! bodies' drag varied through bodies of their own ([`ModelVariants`]). The free parameters are named ([`Parameter`]); the
//! start position and velocity and the kinematic offsets are nuisance parameters.
//!
//! - The residual stacks, at every recorded sample of the training wingbeats, the six
//!   components of `(x_rec - x_sim, v_rec - v_sim)` ([`FitTarget::Trajectory`]), the three
//!   of the measured force `m (a_rec - a_sim)` ([`FitTarget::Force`]) or all nine, each
//!   divided by the noise standard deviation of its axis ([`NoiseModel`]; by default
//!   estimated from the recording's own sixth differences, [`difference_sigma`]).
//! - Its Jacobian comes from the variational equations of
//!   [`danaus_dynamics::variational`] integrated with the trajectory: `Phi = dy/dy0` for
//!   the start state, `Psi = dy/dp` for the parameters, and for the force rows the chain
//!   rule through the same linearisation, `A_v Phi` and `A_v Psi + B_v`
//!   ([`ScaledThorax::acceleration_sensitivities`]). No whole run is differenced.
//! - Levenberg-Marquardt with bounds minimises the cost `|r|^2`; at the end the
//!   Gauss-Newton covariance `s^2 (J^T J)^-1`, `s^2 = |r|^2 / (n - q)`, gives the standard
//!   errors and the correlations. A parameter whose Jacobian column is zero, or that
//!   takes part in a direction of the column-scaled Jacobian with a singular value below
//!   [`IdentifyOptions::identifiability_threshold`] of the largest, is reported as not
//!   identifiable and gets no number.
//!
//! The files: `parameters` (names, training window, fit target), `flight` (the ODE and
//! its sensitivities), `free` (the (62) ODE), `bodies` (the bodies at other parameter
//! values), `noise` (the weights), `problem` (the residual and its Jacobian),
//! `shooting` and `run_free` (the multiple shooting of (62)),
//! `solver` (Levenberg-Marquardt, statistics), `report` (agreement per sample set and
//! wingbeat), `error`.

mod bodies;
mod error;
mod flight;
mod free;
mod noise;
mod parameters;
mod problem;
mod report;
mod run;
mod run_free;
mod shooting;
mod solver;

pub use bodies::{ADDED_MASS_LOWER_BOUND, ModelVariants, moved_wing_mass_centres};
pub use error::IdentifyError;
pub use flight::{
    AccelerationSample, ODE_NEUTRAL, ODE_PARAMETERS, ScaledThorax, SensitiveSample, WingKinematics,
    offset_joint_motion,
};
pub use free::{FREE_COORDINATES, FreeSample, ScaledFree};
pub use noise::{DIFFERENCE_ORDER, NoiseModel, difference_sigma};
pub use parameters::{
    FULL_PARAMETERS, FitTarget, IdentifyModel, MASS_CENTRE_BOUND, OFFSET_BOUND, Parameter,
    WingbeatRange,
};
pub use report::{Agreement, BeforeAfter, WingbeatError};
pub use run::identify;
pub use run_free::identify_thorax;
pub use shooting::{
    ANGULAR_VELOCITY_BOUND, ATTITUDE_OFFSET_BOUND, MIN_SEGMENT_SAMPLES, NODE_NAMES, NodeEstimate,
    ThoraxFit, ThoraxRecording,
};

use danaus_dynamics::integrate::IntegratorOptions;
use danaus_lie::Vec3;
use nalgebra::SVector;
use serde::Serialize;

use problem::Problem;

/// A recorded flight: thorax position and velocity (and acceleration, for a force fit) at
/// increasing times.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Sample times (s), strictly increasing; the simulation starts at the first.
    pub times: Vec<f64>,
    /// Thorax position (m, `F_I`).
    pub position: Vec<Vec3>,
    /// Thorax velocity (m/s, `F_I`).
    pub velocity: Vec<Vec3>,
    /// Thorax acceleration (m/s^2, `F_I`), the smoothed second derivative of a trial:
    /// times the total mass, minus the weight, the measured force of Fig. 12. Needed by
    /// [`FitTarget::Force`] and [`FitTarget::Both`].
    pub acceleration: Option<Vec<Vec3>>,
}

impl Recording {
    /// Checks lengths, times and values.
    ///
    /// # Errors
    /// [`IdentifyError::Recording`] naming the series and the sample.
    pub fn validate(&self) -> Result<(), IdentifyError> {
        let bad = |field, index, reason: String| {
            Err(IdentifyError::Recording {
                field,
                index,
                reason,
            })
        };
        let n = self.times.len();
        if n < 2 {
            return bad("times", 0, format!("{n} samples, at least 2 needed"));
        }
        for (field, len) in [
            ("position", self.position.len()),
            ("velocity", self.velocity.len()),
            (
                "acceleration",
                self.acceleration.as_ref().map_or(n, Vec::len),
            ),
        ] {
            if len != n {
                return bad(field, len.min(n), format!("{len} samples for {n} times"));
            }
        }
        for i in 0..n {
            if !self.times[i].is_finite() || (i > 0 && self.times[i] <= self.times[i - 1]) {
                return bad("times", i, "not finite or not increasing".into());
            }
            if !self.position[i].iter().all(|x| x.is_finite()) {
                return bad("position", i, "not finite".into());
            }
            if !self.velocity[i].iter().all(|x| x.is_finite()) {
                return bad("velocity", i, "not finite".into());
            }
            if let Some(a) = &self.acceleration
                && !a[i].iter().all(|x| x.is_finite())
            {
                return bad("acceleration", i, "not finite".into());
            }
        }
        Ok(())
    }

    /// The number of complete wingbeats of period `period` from the first sample.
    pub fn wingbeats(&self, period: f64) -> usize {
        let span = self.times.last().copied().unwrap_or(0.0) - self.times[0];
        (span / period + 1e-9).floor().max(0.0) as usize
    }

    /// The wingbeat (from 1) of sample `i`, `None` in the incomplete tail.
    fn wingbeat_of(&self, i: usize, period: f64, available: usize) -> Option<usize> {
        let k = ((self.times[i] - self.times[0]) / period + 1e-9).floor() as usize + 1;
        // The end of the last complete wingbeat belongs to it.
        let k = if k == available + 1
            && self.times[i] - self.times[0] <= available as f64 * period + 1e-9 * period
        {
            available
        } else {
            k
        };
        (k <= available).then_some(k)
    }
}

/// How an identification runs.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyOptions {
    /// The free parameters (default [`Parameter::DEFAULT_FREE`]).
    pub free: Vec<Parameter>,
    /// The training wingbeats (`None`: every complete wingbeat).
    pub train: Option<WingbeatRange>,
    /// What the residual compares (default [`FitTarget::Trajectory`]).
    pub fit: FitTarget,
    /// The ODE parameters the fit starts from (and keeps for those not freed), default
    /// [`ODE_NEUTRAL`].
    pub initial: [f64; ODE_PARAMETERS],
    /// Bounds overriding [`Parameter::default_bounds`].
    pub bounds: Vec<(Parameter, f64, f64)>,
    /// The residual weights (`None`: [`NoiseModel::from_differences`] of the recording).
    pub noise: Option<NoiseModel>,
    /// Levenberg-Marquardt iterations at most (default 40).
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost by less than this fraction (1e-9).
    pub cost_tolerance: f64,
    /// Stop when every step component is below this fraction of `1 + |theta|` (1e-7).
    pub step_tolerance: f64,
    /// Singular values of the column-scaled Jacobian below this fraction of the largest
    /// mark a direction the data cannot see (default 1e-6: the sensitivities carry a
    /// relative error of about the integrator's tolerance and of the difference
    /// quotients, 1e-8 and below; a direction a thousand times more sensitive than that
    /// error but a million times less than the best one is not resolved either).
    pub identifiability_threshold: f64,
    /// The difference step of the variational equations' Jacobians (1e-6).
    pub step: f64,
    /// The integrator (default adaptive Dormand-Prince, `rtol` 1e-8, `atol` 1e-10).
    pub integrator: IntegratorOptions,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            free: Parameter::parse_list(Parameter::DEFAULT_FREE).expect("known names"),
            train: None,
            fit: FitTarget::Trajectory,
            initial: ODE_NEUTRAL,
            bounds: Vec::new(),
            noise: None,
            max_iterations: 40,
            cost_tolerance: 1e-9,
            step_tolerance: 1e-7,
            identifiability_threshold: 1e-6,
            step: 1e-6,
            integrator: IntegratorOptions::adaptive(1e-8, 1e-10),
        }
    }
}

/// One free parameter's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// Its name.
    pub name: String,
    /// The value the fit started from.
    pub initial: f64,
    /// The estimate (`None` when not identifiable).
    pub value: Option<f64>,
    /// Its standard error from the Gauss-Newton covariance (`None` when not identifiable).
    pub standard_error: Option<f64>,
    /// Whether the data determine it.
    pub identifiable: bool,
    /// Whether the estimate sits on a bound (its standard error then describes the
    /// unconstrained curvature only).
    pub at_bound: bool,
    /// The bounds.
    pub bounds: [f64; 2],
}

/// The result of [`identify`] (model (63)) or [`identify_thorax`] (model (62)).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Identification {
    /// The equations of motion flown.
    pub model: IdentifyModel,
    /// Whether Levenberg-Marquardt met its tolerance (the outputs are complete either way).
    pub converged: bool,
    /// Why it stopped.
    pub stop_reason: String,
    /// Iterations taken.
    pub iterations: usize,
    /// The free parameters, in the order given.
    pub parameters: Vec<Estimate>,
    /// The names of the parameters the data cannot determine.
    pub not_identifiable: Vec<String>,
    /// Correlations between the free parameters (`None` where one is not identifiable).
    pub correlation: Vec<Vec<Option<f64>>>,
    /// Condition number of the column-scaled Jacobian of every free parameter (`None`:
    /// infinite).
    pub condition_number: Option<f64>,
    /// The same over the identifiable parameters.
    pub condition_number_identifiable: Option<f64>,
    /// `s^2 = |r|^2 / (n - q)` at the end (about 1 when the model explains the data to
    /// the noise).
    pub residual_variance: f64,
    /// The residual weights used.
    pub noise: NoiseModel,
    /// The wingbeat period (s).
    pub period: f64,
    /// The complete wingbeats of the recording.
    pub wingbeats_available: usize,
    /// The training wingbeats.
    pub train: WingbeatRange,
    /// The agreement over the training wingbeats.
    pub training: BeforeAfter,
    /// The agreement over the other complete wingbeats (cross-validation), if any.
    pub prediction: Option<BeforeAfter>,
    /// The agreement per wingbeat.
    pub per_wingbeat: Vec<WingbeatError>,
    /// What the residual compared.
    pub fit: FitTarget,
    /// The full parameter vector at the end ([`Parameter::ALL`] order: start position,
    /// start velocity, lift, drag, rotational, stroke, pitch, stroke_plane,
    /// wing_mass_centre, added_mass, body_drag), the
    /// parameters not freed or not identifiable at their initial values: what flies the
    /// calibrated model.
    pub final_values: [f64; FULL_PARAMETERS],
    /// The free thorax's multiple shooting (model (62) only): the attitude noise, the
    /// segments' node states.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thorax: Option<ThoraxFit>,
    /// The simulated `(x, v)` at every recorded sample, before and after (model (62): each
    /// wingbeat flown from its own node).
    #[serde(skip)]
    pub simulated: [Vec<SVector<f64, 6>>; 2],
    /// The simulated thorax acceleration at every recorded sample, before and after.
    #[serde(skip)]
    pub simulated_acceleration: [Vec<Vec3>; 2],
}

impl Identification {
    /// The estimate of a parameter by name.
    pub fn estimate(&self, name: &str) -> Option<&Estimate> {
        self.parameters.iter().find(|e| e.name == name)
    }
}
