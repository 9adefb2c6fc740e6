//! `danaus.gym`'s engine: a batch of (62) wingbeat environments about a trim
//! (danaus-control's [`WingbeatEnvironments`]), stepped in Rust without the GIL. The
//! Gymnasium classes (`danaus/gym.py`) wrap it.

use danaus::control_core::environment::FAILURE_COST;
use danaus::control_core::{
    AnyTrim, ControlError, EnvironmentOptions, SensorOptions, WingbeatEnvironments,
};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::{IntoPyResult, InvalidInputError};
use crate::fly::perturbation_arg;
use crate::trim::PyTrimResult;

/// danaus-control's error as Python's: a bad option or action is `InvalidInputError`
/// (as the facade's invalid input), the rest the facade's mapping.
fn control_error(e: ControlError) -> PyErr {
    match e {
        e @ ControlError::InvalidInput { .. } => InvalidInputError::new_err(e.to_string()),
        e => crate::errors::to_py(&danaus::Error::from(e)),
    }
}

/// A batch of independent flights of model (62) about a trim, one wingbeat per step.
///
/// - `trim`: a `TrimResult` of the free-thorax model (`danaus.control.trim(model="thorax")`).
/// - `num_envs`: the flights of the batch.
/// - `max_wingbeats`: wingbeats before a flight is truncated.
/// - `perturb`: the largest start perturbation per key (as `danaus.control.fly`'s
///   `perturb`: a dict in the keys' units, a `--perturb` string, or None for its
///   default); each start is a uniform draw within it.
/// - `sensors`: `"default"` (danaus-control's noisy rate gyro, attitude and velocity
///   sensors) or `"exact"` (the true error).
///
/// Actions are the deviations of `controls` from the trimmed parameters (rad, or relative
/// for the amplitude), clamped to the trim's bounds; observations the sensors' reading of
/// the wingbeat-start error (velocity m/s, rates rad/s, attitude rad); the reward is the
/// LQR's stage cost `-(e^T e + u^T u)`.
///
/// Raises `InvalidInputError` (a trim of another model, options out of range) and
/// `ValueError` (an unknown `sensors`).
#[pyclass(name = "WingbeatBatch", module = "danaus.gym")]
pub struct PyWingbeatBatch {
    inner: WingbeatEnvironments,
}

#[pymethods]
impl PyWingbeatBatch {
    #[new]
    #[pyo3(signature = (trim, *, num_envs = 1, max_wingbeats = 50, perturb = None, sensors = "default"))]
    fn new(
        trim: PyRef<'_, PyTrimResult>,
        num_envs: usize,
        max_wingbeats: usize,
        perturb: Option<&Bound<'_, PyAny>>,
        sensors: &str,
    ) -> PyResult<Self> {
        let sensors = match sensors {
            "default" => SensorOptions::default(),
            "exact" => SensorOptions::exact(),
            other => {
                return Err(PyValueError::new_err(format!(
                    "sensors: `{other}` is not default or exact"
                )));
            }
        };
        let p = perturbation_arg(perturb)?;
        let mut perturbation = [0.0; 9];
        perturbation[..3].copy_from_slice(&p.velocity);
        perturbation[3..6].copy_from_slice(&p.angular_velocity);
        perturbation[6..].copy_from_slice(&p.attitude);
        let perturbation = perturbation.map(f64::abs);
        let AnyTrim::Thorax(t) = &trim.trimmed.state else {
            return Err(InvalidInputError::new_err(format!(
                "danaus.gym flies the free-thorax model (62); this trim is of {} \
                 (trim with model=\"thorax\")",
                trim.trimmed.model
            )));
        };
        let body = trim.resolved.multibody().py()?;
        let options = EnvironmentOptions {
            max_wingbeats,
            perturbation,
            sensors,
            ..EnvironmentOptions::default()
        };
        let inner = WingbeatEnvironments::new(
            body,
            trim.resolved.kinematics.clone(),
            t,
            &trim.trimmed.spec.bounds,
            trim.trimmed.spec.integrator,
            options,
            num_envs,
        )
        .map_err(control_error)?;
        Ok(Self { inner })
    }

    /// The number of flights.
    #[getter]
    fn num_envs(&self) -> usize {
        self.inner.len()
    }

    /// The control parameters' names, one per action component.
    #[getter]
    fn controls(&self) -> Vec<&'static str> {
        self.inner.controls().iter().map(|c| c.name()).collect()
    }

    /// Entries of one observation.
    #[getter]
    fn observation_size(&self) -> usize {
        self.inner.observation_size()
    }

    /// The action box `(low, high)`: the trim's bounds minus the trimmed parameters.
    #[getter]
    fn action_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let (lo, hi) = self.inner.action_bounds();
        (PyArray1::from_vec(py, lo), PyArray1::from_vec(py, hi))
    }

    /// The reward of a wingbeat whose integration fails (`-FAILURE_COST`).
    #[getter]
    fn failure_reward(&self) -> f64 {
        -FAILURE_COST
    }

    /// Restarts flight `index` from the start drawn with `seed`; returns its first
    /// observation, shape `(observation_size,)`.
    ///
    /// Raises `InvalidInputError` for an index out of range.
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        index: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let o = self.inner.reset(index, seed).map_err(control_error)?;
        Ok(PyArray1::from_vec(py, o))
    }

    /// The true wingbeat-start error of flight `index` (velocity, rates, attitude), shape
    /// `(9,)`: what the reward weighs.
    ///
    /// Raises `InvalidInputError` for an index out of range.
    fn error<'py>(&self, py: Python<'py>, index: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if index >= self.inner.len() {
            return Err(InvalidInputError::new_err(format!(
                "index: {index} is not below {}",
                self.inner.len()
            )));
        }
        Ok(PyArray1::from_slice(py, &self.inner.error(index)))
    }

    /// Steps every flight by one wingbeat, in parallel with the GIL released: `actions`
    /// of shape `(num_envs, len(controls))`. Returns `(observations, rewards,
    /// terminated, truncated)`, shapes `(num_envs, observation_size)` and `(num_envs,)`.
    ///
    /// Raises `InvalidInputError` (a shape that does not match, a non-finite action).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
    )> {
        let a = actions.as_array();
        let nc = self.inner.controls().len();
        if a.ncols() != nc || a.nrows() != self.inner.len() {
            return Err(InvalidInputError::new_err(format!(
                "actions: shape ({}, {}), expected ({}, {nc})",
                a.nrows(),
                a.ncols(),
                self.inner.len()
            )));
        }
        let flat: Vec<f64> = a.iter().copied().collect();
        let inner = &mut self.inner;
        let step = py.detach(|| inner.step(&flat)).map_err(control_error)?;
        let rows = self.inner.observation_size();
        let obs = PyArray1::from_vec(py, step.observations).reshape([self.inner.len(), rows])?;
        Ok((
            obs,
            PyArray1::from_vec(py, step.rewards),
            PyArray1::from_vec(py, step.terminated),
            PyArray1::from_vec(py, step.truncated),
        ))
    }

    fn __repr__(&self) -> String {
        format!(
            "WingbeatBatch(num_envs={}, controls={:?}, observation_size={})",
            self.inner.len(),
            self.controls(),
            self.inner.observation_size()
        )
    }
}
