//! Identification: the model parameters that make a simulation of model (63) match a
//! recorded flight, with their uncertainties.
//!
//! The simulation starts from the recording's first sample and flies the prescribed
//! kinematics (a fit of the trial's own) under [`ScaledThorax`]: model (63) with the
//! translational lift and drag coefficients and the rotational coefficient multiplied
//! by free scales ([`danaus_aero::model::CoefficientScales`]). The free parameters are
//! named ([`Parameter`]); the start position and velocity are nuisance parameters.
//!
//! - The residual stacks, at every recorded sample of the training wingbeats, the six
//!   components of `(x_rec - x_sim, v_rec - v_sim)`, each divided by the noise standard
//!   deviation of its axis ([`NoiseModel`]; by default estimated from the recording's
//!   own sixth differences, [`difference_sigma`]).
//! - Its Jacobian comes from the variational equations of
//!   [`danaus_dynamics::variational`] integrated with the trajectory: `Phi = dy/dy0` for
//!   the start state, `Psi = dy/dp` for the scales. No whole run is differenced.
//! - Levenberg-Marquardt with bounds minimises the cost `|r|^2`; at the end the
//!   Gauss-Newton covariance `s^2 (J^T J)^-1`, `s^2 = |r|^2 / (n - q)`, gives the standard
//!   errors and the correlations. A parameter whose Jacobian column is zero, or that
//!   takes part in a direction of the column-scaled Jacobian with a singular value below
//!   [`IdentifyOptions::identifiability_threshold`] of the largest, is reported as not
//!   identifiable and gets no number.
//!
//! The files: `parameters` (names, training window), `flight` (the ODE and its
//! sensitivities), `noise` (the weights), `solver` (Levenberg-Marquardt, statistics),
//! `report` (agreement per sample set and wingbeat), `error`.

mod error;
mod flight;
mod noise;
mod parameters;
mod report;
mod run;
mod solver;

pub use error::IdentifyError;
pub use flight::{ODE_PARAMETERS, ScaledThorax, SensitiveSample};
pub use noise::{DIFFERENCE_ORDER, NoiseModel, difference_sigma};
pub use parameters::{Parameter, WingbeatRange};
pub use report::{Agreement, BeforeAfter, WingbeatError};
pub use run::identify;

use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{JointMotion, ThoraxAttitude};
use danaus_lie::Vec3;
use nalgebra::{DMatrix, DVector, SVector};
use serde::Serialize;

use solver::LeastSquares;

/// A recorded flight: thorax position and velocity at increasing times.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Sample times (s), strictly increasing; the simulation starts at the first.
    pub times: Vec<f64>,
    /// Thorax position (m, `F_I`).
    pub position: Vec<Vec3>,
    /// Thorax velocity (m/s, `F_I`).
    pub velocity: Vec<Vec3>,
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
    /// The scales the fit starts from (and keeps for the scales not freed).
    pub initial_scales: [f64; 3],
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
            initial_scales: [1.0; 3],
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

/// The result of [`identify`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Identification {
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
    /// The full parameter vector at the end ([`Parameter::ALL`] order: start position,
    /// start velocity, lift, drag, rotational), the parameters not freed or not
    /// identifiable at their initial values: what flies the calibrated model.
    pub final_values: [f64; 9],
    /// The simulated `(x, v)` at every recorded sample, before and after.
    #[serde(skip)]
    pub simulated: [Vec<SVector<f64, 6>>; 2],
}

impl Identification {
    /// The estimate of a parameter by name.
    pub fn estimate(&self, name: &str) -> Option<&Estimate> {
        self.parameters.iter().find(|e| e.name == name)
    }
}

/// The weighted least-squares problem over the training samples.
struct Problem<'p, 'a, P: JointMotion, A: ThoraxAttitude> {
    flight: &'p ScaledThorax<'a, P, A>,
    recording: &'p Recording,
    training: Vec<usize>,
    times: Vec<f64>,
    sigmas: [f64; 6],
    free: Vec<Parameter>,
    base: [f64; 9],
    options: &'p IdentifyOptions,
}

impl<P: JointMotion, A: ThoraxAttitude> Problem<'_, '_, P, A> {
    fn full(&self, theta: &DVector<f64>) -> [f64; 9] {
        let mut all = self.base;
        for (k, p) in self.free.iter().enumerate() {
            all[p.index()] = theta[k];
        }
        all
    }

    fn at(&self, all: &[f64; 9]) -> String {
        Parameter::ALL
            .iter()
            .map(|p| format!("{} = {:.6}", p.name(), all[p.index()]))
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn split(all: &[f64; 9]) -> (SVector<f64, 6>, SVector<f64, 3>) {
        (
            SVector::<f64, 6>::from_column_slice(&all[..6]),
            SVector::<f64, 3>::from_column_slice(&all[6..]),
        )
    }

    fn residual_of(&self, states: &[SVector<f64, 6>]) -> DVector<f64> {
        let mut r = DVector::zeros(6 * self.training.len());
        for (k, &i) in self.training.iter().enumerate() {
            for a in 0..3 {
                r[6 * k + a] = (self.recording.position[i][a] - states[k][a]) / self.sigmas[a];
                r[6 * k + 3 + a] =
                    (self.recording.velocity[i][a] - states[k][3 + a]) / self.sigmas[3 + a];
            }
        }
        r
    }
}

impl<P: JointMotion, A: ThoraxAttitude> LeastSquares for Problem<'_, '_, P, A> {
    type Error = IdentifyError;

    fn residual(&mut self, theta: &DVector<f64>) -> Result<DVector<f64>, IdentifyError> {
        let all = self.full(theta);
        let (y0, p) = Self::split(&all);
        let t0 = self.recording.times[0];
        let states = self
            .flight
            .states(t0, &y0, &p, &self.times, &self.options.integrator)
            .map_err(|source| IdentifyError::Integration {
                at: self.at(&all),
                source,
            })?;
        Ok(self.residual_of(&states))
    }

    fn jacobian(
        &mut self,
        theta: &DVector<f64>,
    ) -> Result<(DVector<f64>, DMatrix<f64>), IdentifyError> {
        let all = self.full(theta);
        let (y0, p) = Self::split(&all);
        let t0 = self.recording.times[0];
        let mut flags = [false; ODE_PARAMETERS];
        for f in &self.free {
            if f.index() >= 6 {
                flags[f.index() - 6] = true;
            }
        }
        let samples = self
            .flight
            .sensitivities(
                t0,
                &y0,
                &p,
                flags,
                self.options.step,
                &self.times,
                &self.options.integrator,
            )
            .map_err(|source| IdentifyError::Integration {
                at: self.at(&all),
                source,
            })?;
        let states: Vec<SVector<f64, 6>> = samples.iter().map(|s| s.state).collect();
        let r = self.residual_of(&states);
        let mut j = DMatrix::zeros(r.len(), self.free.len());
        for (k, s) in samples.iter().enumerate() {
            for (c, f) in self.free.iter().enumerate() {
                let column = if f.index() < 6 {
                    s.phi.column(f.index()).into_owned()
                } else {
                    s.psi.column(f.index() - 6).into_owned()
                };
                for row in 0..6 {
                    // r = (rec - sim) / sigma
                    j[(6 * k + row, c)] = -column[row] / self.sigmas[row];
                }
            }
        }
        Ok((r, j))
    }
}
