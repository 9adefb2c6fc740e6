//! `danaus.control.trim`: a scenario's free model trimmed for hover or forward flight (the
//! facade's [`danaus::control::trim_scenario`], `danaus trim`), with the fields of
//! `trim.json`, the trimmed kinematics and a scenario that flies the trim open loop.

use std::path::PathBuf;
use std::sync::{Mutex, PoisonError};

use danaus::control::trim::{
    add_trim_files, bound_warnings, parse_cost, parse_target, start_time_warning,
};
use danaus::control::{TrimRequest, Trimmed, trim_scenario};
use danaus::control_core::Parameter;
use danaus::kinematics::KinematicsSpec;
use danaus::output::RunDir;
use danaus::{KinematicsSource, ModelKind, Resolved, Scenario};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::IntoPyResult;
use crate::scenario::{PyScenario, model_arg, scenario_arg};

/// How many unpickled trims a process keeps (see `TrimResult._from_pickle`).
pub const UNPICKLED_KEPT: usize = 4;

/// The trims unpickled in this process, by what their pickle carried, oldest first.
static UNPICKLED: Mutex<Vec<(String, Py<PyTrimResult>)>> = Mutex::new(Vec::new());

/// The file the trimmed scenario (`trimmed.toml`) names its kinematics by.
pub const KINEMATICS_FILE: &str = "kinematics.toml";

/// The trim options as Python passes them (strings, as the command line's flags).
#[derive(Debug, Clone, Copy)]
pub struct TrimOptions<'a> {
    /// `--model`: `"thorax"` (62), `"position"` (63), `"full"` (57), any alias; `None`:
    /// the scenario's model (the request's default, as `danaus trim`).
    pub model: Option<&'a str>,
    /// `--target`: `"hover"` or `"forward"`.
    pub target: &'a str,
    /// `--velocity` (m/s, F_I NED).
    pub velocity: Option<[f64; 3]>,
    /// `--cost`: `"change"` or `"power"`.
    pub cost: &'a str,
}

/// The facade's request of `options` and the free parameters `free` (names).
///
/// # Errors
/// `ValueError` for a name that is no model, target, cost or parameter; the facade
/// checks what a known name may do (an unsupported model or cost is its
/// `InvalidInputError`, raised by the trim).
pub fn request(options: TrimOptions<'_>, free: Option<Vec<String>>) -> PyResult<TrimRequest> {
    let model: Option<ModelKind> = options.model.map(model_arg).transpose()?;
    let target =
        parse_target(options.target).map_err(|e| PyValueError::new_err(format!("target: {e}")))?;
    let cost = parse_cost(options.cost).map_err(|e| PyValueError::new_err(format!("cost: {e}")))?;
    let free = free
        .map(|names| {
            names
                .iter()
                .map(|n| {
                    n.parse::<Parameter>()
                        .map_err(|e| PyValueError::new_err(format!("free: {e}")))
                })
                .collect::<PyResult<Vec<_>>>()
        })
        .transpose()?;
    Ok(TrimRequest {
        model,
        target,
        velocity: options.velocity,
        free,
        cost,
    })
}

/// A trimmed scenario: the fields of `trim.json`, the trimmed kinematics and the scenario
/// that flies the trim open loop for one wingbeat (`trimmed.toml`).
#[pyclass(name = "TrimResult", module = "danaus.control", frozen)]
pub struct PyTrimResult {
    /// The scenario as given (what a pickle carries).
    pub scenario: Scenario,
    /// The scenario trimmed, resolved.
    pub resolved: Resolved,
    /// The facade's trim.
    pub trimmed: Trimmed,
    /// The options as given (what a pickle carries, with [`Self::scenario`]).
    pub options: OwnedTrimOptions,
    /// The command line's warnings of this trim ([`trim_warnings`]).
    pub warnings: Vec<String>,
}

/// The warnings `danaus trim` prints for a trim of `resolved`: a scenario start time,
/// which the trim ignores, and free parameters that end on their bounds (the facade's
/// [`start_time_warning`] and [`bound_warnings`]).
pub fn trim_warnings(resolved: &Resolved, trimmed: &Trimmed) -> Vec<String> {
    start_time_warning(resolved)
        .into_iter()
        .chain(bound_warnings(trimmed))
        .collect()
}

/// [`TrimOptions`] and the free parameters' names, owned.
#[derive(Debug, Clone)]
pub struct OwnedTrimOptions {
    /// See [`TrimOptions::model`].
    pub model: Option<String>,
    /// See [`TrimOptions::target`].
    pub target: String,
    /// See [`TrimOptions::velocity`].
    pub velocity: Option<[f64; 3]>,
    /// The free parameters' names.
    pub free: Option<Vec<String>>,
    /// See [`TrimOptions::cost`].
    pub cost: String,
}

impl OwnedTrimOptions {
    /// The options of `options` and `free`.
    pub fn new(options: TrimOptions<'_>, free: Option<Vec<String>>) -> Self {
        Self {
            model: options.model.map(str::to_owned),
            target: options.target.into(),
            velocity: options.velocity,
            free,
            cost: options.cost.into(),
        }
    }

    /// The facade's request (see [`request`]).
    ///
    /// # Errors
    /// As [`request`].
    pub fn request(&self) -> PyResult<TrimRequest> {
        request(
            TrimOptions {
                model: self.model.as_deref(),
                target: &self.target,
                velocity: self.velocity,
                cost: &self.cost,
            },
            self.free.clone(),
        )
    }
}

impl PyTrimResult {
    /// Trims `scenario` as `options` ask, releasing the GIL.
    ///
    /// # Errors
    /// As [`request`], the scenario's and the trim's errors.
    pub fn run(py: Python<'_>, scenario: &Scenario, options: OwnedTrimOptions) -> PyResult<Self> {
        let request = options.request()?;
        let (resolved, trimmed) = py
            .detach(|| -> danaus::Result<_> {
                let resolved = scenario.resolve()?;
                let trimmed = trim_scenario(&resolved, &request)?;
                Ok((resolved, trimmed))
            })
            .py()?;
        let warnings = trim_warnings(&resolved, &trimmed);
        Ok(Self {
            scenario: scenario.clone(),
            resolved,
            trimmed,
            options,
            warnings,
        })
    }

    /// `trimmed.toml`: the open-loop scenario naming [`KINEMATICS_FILE`].
    fn scenario_file(&self) -> danaus::Result<Scenario> {
        self.trimmed.scenario(&self.resolved, KINEMATICS_FILE)
    }
}

#[pymethods]
impl PyTrimResult {
    /// Trims again from what a pickle carries (the trim is deterministic: the same
    /// result, value for value). The last [`UNPICKLED_KEPT`] trims unpickled are kept, so
    /// a process (a Dask worker) that unpickles the same trim for every task trims once.
    #[staticmethod]
    fn _from_pickle(
        py: Python<'_>,
        scenario: PyScenario,
        model: Option<String>,
        target: String,
        velocity: Option<[f64; 3]>,
        free: Option<Vec<String>>,
        cost: String,
    ) -> PyResult<Py<Self>> {
        let options = OwnedTrimOptions {
            model,
            target,
            velocity,
            free,
            cost,
        };
        let key = format!(
            "{}\n{:?}\n{options:?}",
            scenario.inner.to_toml_string().py()?,
            scenario.inner.base_dir
        );
        let kept = |py| {
            // A panic elsewhere cannot leave the list inconsistent: take it anyway.
            let c = UNPICKLED.lock().unwrap_or_else(PoisonError::into_inner);
            c.iter()
                .find(|(k, _)| *k == key)
                .map(|(_, t): &(String, Py<Self>)| t.clone_ref(py))
        };
        if let Some(t) = kept(py) {
            return Ok(t);
        }
        let t = Py::new(py, Self::run(py, &scenario.inner, options)?)?;
        let mut c = UNPICKLED.lock().unwrap_or_else(PoisonError::into_inner);
        if c.len() == UNPICKLED_KEPT {
            c.remove(0);
        }
        c.push((key, t.clone_ref(py)));
        Ok(t)
    }

    /// Pickles as the scenario and the options: unpickling trims again (on a Dask
    /// worker, once per worker).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let o = &this.options;
        let f = py.get_type::<Self>().getattr("_from_pickle")?;
        let args = (
            PyScenario {
                inner: this.scenario.clone(),
            },
            o.model.clone(),
            o.target.clone(),
            o.velocity,
            o.free.clone(),
            o.cost.clone(),
        );
        PyTuple::new(py, [f.into_any(), args.into_pyobject(py)?.into_any()])
    }

    fn __repr__(&self) -> String {
        let r = &self.trimmed.report;
        format!(
            "TrimResult(model={:?}, residual={:.3e}, iterations={}, mean_velocity=[{:.4}, \
             {:.4}, {:.4}])",
            self.trimmed.model.name(),
            r.residual,
            r.iterations,
            r.mean_velocity[0],
            r.mean_velocity[1],
            r.mean_velocity[2]
        )
    }

    /// The model trimmed: `"prescribed-thorax"` (63) or `"prescribed-wings"` (62).
    #[getter]
    fn model(&self) -> &'static str {
        self.trimmed.model.name()
    }

    /// The final residual norm of the periodicity and velocity conditions.
    #[getter]
    fn residual(&self) -> f64 {
        self.trimmed.report.residual
    }

    /// The tolerance the residual was driven below.
    #[getter]
    fn tolerance(&self) -> f64 {
        self.trimmed.spec.tolerance
    }

    /// Newton iterations.
    #[getter]
    fn iterations(&self) -> usize {
        self.trimmed.report.iterations
    }

    /// Wall time of the trim (s).
    #[getter]
    fn wall_time_s(&self) -> f64 {
        self.trimmed.report.wall_time_s
    }

    /// Every kinematic parameter of danaus-control, name -> trimmed value (rad, or a
    /// relative change for amplitudes and the frequency; `docs/control.md`).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.trimmed.report.parameters {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The command line's warnings of this trim (issued as `UserWarning`s by `trim` and
    /// `fly`): an ignored scenario start time, free parameters on their bounds.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// The free parameters' names, as trimmed.
    #[getter]
    fn free(&self) -> Vec<&'static str> {
        self.trimmed.spec.free.iter().map(|p| p.name()).collect()
    }

    /// The mean velocity over the trimmed wingbeat (m/s, F_I NED), shape `(3,)`.
    #[getter]
    fn mean_velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.trimmed.report.mean_velocity)
    }

    /// The moduli of the open-loop Floquet multipliers at the trim, decreasing.
    #[getter]
    fn open_loop_multipliers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.trimmed.report.open_loop_multipliers)
    }

    /// The scenario's kinematics with the trimmed parameters written into the laws, as
    /// the command line's `kinematics.toml` text.
    #[getter]
    fn kinematics_toml(&self) -> String {
        self.trimmed.kinematics.to_toml_string()
    }

    /// The scenario that flies the trim open loop for one wingbeat from the trimmed start
    /// (`trimmed.toml`), with the trimmed kinematics inline, so it simulates as it is.
    ///
    /// Raises `ReadError` when a morphology path cannot be made absolute.
    #[getter]
    fn scenario(&self) -> PyResult<PyScenario> {
        let mut inner = self.scenario_file().py()?;
        inner.kinematics = KinematicsSource::Inline(Box::new(KinematicsSpec::from(
            self.trimmed.kinematics.clone(),
        )));
        Ok(PyScenario { inner })
    }

    /// The report as the command line's `trim.json` text.
    ///
    /// Raises `InvalidInputError` for a report with no JSON form.
    fn to_json(&self) -> PyResult<String> {
        crate::json::pretty(&self.trimmed.report, "trim.json")
    }

    /// The `trim.json` fields as a dict (vectors as numpy arrays).
    ///
    /// Raises `InvalidInputError` for a report with no JSON form.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::json::to_dict(py, &self.trimmed.report, "trim.json")
    }

    /// Writes the files of `danaus trim` into `dir` as one run directory: `trim.json`,
    /// `kinematics.toml`, `trimmed.toml` (naming `kinematics.toml`) and `manifest.json`,
    /// published together. Returns the paths written.
    ///
    /// Raises `WriteError` (naming the path), `ReadError`.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<Vec<PathBuf>> {
        py.detach(|| -> danaus::Result<Vec<PathBuf>> {
            let mut run = RunDir::create(&dir, "trim")?;
            run.note("scenario", self.resolved.scenario.display_name());
            run.note(
                "aero_profile",
                self.resolved.scenario.dynamics.aero.profile.name(),
            );
            run.note("model", &self.trimmed.model.to_string());
            add_trim_files(&mut run, &self.trimmed)?;
            run.write_bytes(
                "trimmed.toml",
                self.scenario_file()?.to_toml_string()?.as_bytes(),
            )?;
            run.commit()
        })
        .py()
    }
}

/// Trims a scenario's free model (`danaus trim`), releasing the GIL: Newton on the
/// kinematic parameters `free` for a periodic wingbeat with the commanded mean velocity,
/// from the scenario's kinematics (`p = 0`) and initial velocity.
///
/// - `scenario`: a `Scenario`, a scenario file path, or None (the embedded Monarch).
/// - `model`: `"thorax"` (`"prescribed-wings"`, 62), `"position"`
///   (`"prescribed-thorax"`, 63) or any model name the scenario accepts; default None:
///   the scenario's `model`, as `danaus trim` (the embedded Monarch's is 63); the facade
///   rejects the models it cannot trim (`InvalidInputError`).
/// - `target`: `"forward"` (`velocity`, default the recorded 1.30 m/s forward, 0.38 m/s
///   climb) or `"hover"` (zero mean velocity).
/// - `velocity`: the commanded mean velocity `(vx, vy, vz)` (m/s, F_I NED) of `"forward"`.
/// - `free`: the free parameters' names (default: `stroke_amplitude`, `mean_stroke`,
///   `pitch_offset`; hover adds `stroke_plane`, `pitch_phase`).
/// - `cost`: what the underdetermined trim minimises, `"change"` (default) or any cost
///   the facade knows (`"power"`); an unsupported one is its `InvalidInputError`.
///
/// Warns (`UserWarning`) as `danaus trim` does: a scenario start time is ignored, a free
/// parameter ended on its bound.
///
/// Raises `InvalidInputError` (a model or cost the facade cannot trim, a velocity for
/// hover), `AnalysisError` (a parameter given twice, no convergence: the iterations and
/// the last residual), `ValueError` (an unknown name), and the scenario's errors.
#[pyfunction]
#[pyo3(signature = (
    scenario = None, *, model = None, target = "forward", velocity = None, free = None,
    cost = "change"
))]
pub fn trim(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    model: Option<&str>,
    target: &str,
    velocity: Option<[f64; 3]>,
    free: Option<Vec<String>>,
    cost: &str,
) -> PyResult<PyTrimResult> {
    let scenario = scenario_arg(scenario)?;
    let options = OwnedTrimOptions::new(
        TrimOptions {
            model,
            target,
            velocity,
            cost,
        },
        free,
    );
    let t = PyTrimResult::run(py, &scenario, options)?;
    crate::warn_all(py, &t.warnings)?;
    Ok(t)
}
