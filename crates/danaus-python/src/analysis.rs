//! The analyses: `danaus.floquet` (periodic orbit and Floquet multipliers, paper section
//! V.E), `danaus.abdomen_study` (Fig. 13) and the sweep pieces behind `danaus.sweep`.

use std::path::PathBuf;

use danaus::Resolved;
use danaus::analysis::{
    abdomen_csv, floquet_integrator, floquet_json, run_abdomen_study, run_floquet, sweep_evaluator,
};
use danaus::analysis_core::AnalysisError as CoreError;
use danaus::analysis_core::abdomen::{AbdomenStudyReport, DEFAULT_MODELS, mode_name};
use danaus::analysis_core::floquet::FloquetReport;
use danaus::analysis_core::sweep::{BuiltinEvaluator, SweepEvaluator, SweepResult, SweepSpec};
use danaus::analysis_core::torques::JointFeedback;
use danaus::{ModelKind, Scenario};
use numpy::{Complex64, PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyImportError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::IntoPyResult;
use crate::scenario::{PyScenario, model_arg, scenario_arg};

/// The joint-feedback frequency `floquet(model="full")` uses by default (Hz), as the
/// command line: about 12 wingbeat frequencies, where the multipliers are within 3 % of
/// those of (62).
const DEFAULT_JOINT_FREQUENCY_HZ: f64 = 120.0;

fn rows_to_array<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = rows.len();
    let m = rows.first().map_or(0, Vec::len);
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([n, m])
}

/// The Floquet analysis of a periodic flight: the fixed point of the stroke-to-stroke
/// Poincare map, its monodromy matrix and multipliers (`danaus floquet`).
#[pyclass(name = "FloquetResult", module = "danaus", frozen)]
pub struct PyFloquetResult {
    report: FloquetReport,
}

#[pymethods]
impl PyFloquetResult {
    fn __repr__(&self) -> String {
        format!(
            "FloquetResult(system={:?}, max_modulus={:.6}, verdict={:?})",
            self.report.system,
            self.report.max_modulus,
            self.report.verdict.to_string()
        )
    }

    /// The Floquet multipliers by decreasing modulus, complex128, shape `(n,)`.
    #[getter]
    fn multipliers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        let m: Vec<Complex64> = self
            .report
            .multipliers
            .iter()
            .map(|c| Complex64::new(c.re, c.im))
            .collect();
        PyArray1::from_vec(py, m)
    }

    /// `|mu|` of the multipliers, shape `(n,)`.
    #[getter]
    fn moduli<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(
            py,
            self.report
                .multipliers
                .iter()
                .map(|c| c.modulus())
                .collect(),
        )
    }

    /// The largest modulus (symmetry multipliers left out).
    #[getter]
    fn max_modulus(&self) -> f64 {
        self.report.max_modulus
    }

    /// `"stable"` iff every multiplier (but the symmetry ones) is inside the unit circle.
    #[getter]
    fn verdict(&self) -> String {
        self.report.verdict.to_string()
    }

    /// The e-folding time of the slowest mode (wingbeats; negative: growth).
    #[getter]
    fn decay_time_wingbeats(&self) -> f64 {
        self.report.decay_time_wingbeats
    }

    /// The period `T` (s).
    #[getter]
    fn period(&self) -> f64 {
        self.report.period
    }

    /// The labels of the reduced coordinates.
    #[getter]
    fn labels(&self) -> Vec<String> {
        self.report.labels.clone()
    }

    /// The fixed point in reduced coordinates (vectors as they are, attitudes as
    /// `log(R*)` in rad), shape `(n,)`.
    #[getter]
    fn fixed_point<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.report.fixed_point)
    }

    /// The monodromy matrix, shape `(n, n)`.
    #[getter]
    fn monodromy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows_to_array(py, &self.report.monodromy)
    }

    /// The report as the command line's `floquet.json` text.
    fn to_json(&self) -> PyResult<String> {
        floquet_json(&self.report).py()
    }

    /// The report as the command line's table (`floquet.md`).
    fn table(&self) -> String {
        self.report.render_table()
    }

    /// Writes `floquet.md`, `floquet.json` and, if `figures`, the figures into `dir`.
    ///
    /// Raises `WriteError`.
    #[pyo3(signature = (dir, figures = false))]
    fn write(&self, py: Python<'_>, dir: PathBuf, figures: bool) -> PyResult<Vec<PathBuf>> {
        let mut warnings = Vec::new();
        let written = py
            .detach(|| {
                danaus::analysis::write_floquet(&dir, &self.report, figures, &mut |w| {
                    warnings.push(w)
                })
            })
            .py()?;
        crate::warn_all(py, &warnings)?;
        Ok(written)
    }
}

/// The Floquet analysis of a scenario's periodic orbit (`danaus floquet`), releasing the
/// GIL: Newton shooting for the fixed point of the stroke-to-stroke Poincare map, the
/// monodromy by variational equations, its eigenvalues.
///
/// - `scenario`: a `Scenario`, a scenario file path, or None (the embedded Monarch).
/// - `model`: `"prescribed-thorax"` (63, 3x3, fast), `"prescribed-wings"` (62, 9x9) or
///   `"full"` (57, 27x27).
/// - `rtol`, `atol`: integrator tolerances (default: the scenario's tightened to at most
///   1e-10 / 1e-12, which Newton needs); give both or neither.
/// - `convergence_wingbeats`: wingbeats of the forward run checking the convergence.
/// - `joint_frequency` (Hz), `joint_damping`: the PD joint feedback of the full model
///   (default 120 Hz, 0.7; other models: none).
///
/// Raises `ScenarioError` (and the scenario's file errors), `AnalysisError`,
/// `InvalidInputError` (joint feedback with another model), `ValueError` (only one of
/// rtol / atol, an unknown model).
#[pyfunction]
#[pyo3(signature = (
    scenario = None, *, model = "prescribed-thorax", rtol = None, atol = None,
    convergence_wingbeats = 20, joint_frequency = None, joint_damping = 0.7
))]
#[allow(clippy::too_many_arguments)]
pub fn floquet(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    model: &str,
    rtol: Option<f64>,
    atol: Option<f64>,
    convergence_wingbeats: usize,
    joint_frequency: Option<f64>,
    joint_damping: f64,
) -> PyResult<PyFloquetResult> {
    let scenario = scenario_arg(scenario)?;
    let model = model_arg(model)?;
    let tolerances = match (rtol, atol) {
        (Some(r), Some(a)) => Some((r, a)),
        (None, None) => None,
        _ => return Err(PyValueError::new_err("give both rtol and atol, or neither")),
    };
    let feedback = JointFeedback {
        frequency_hz: joint_frequency.unwrap_or(match model {
            ModelKind::Full => DEFAULT_JOINT_FREQUENCY_HZ,
            _ => 0.0,
        }),
        damping_ratio: joint_damping,
    };
    let report = py
        .detach(|| {
            let resolved = scenario.resolve()?;
            let integrator = floquet_integrator(&resolved, tolerances);
            run_floquet(
                &resolved,
                model,
                convergence_wingbeats,
                feedback,
                integrator,
            )
        })
        .py()?;
    Ok(PyFloquetResult { report })
}

/// The abdomen study of paper Fig. 13 (`danaus abdomen-study`): measured, fixed and
/// opposite abdomen undulation for models (63) and (62).
#[pyclass(name = "AbdomenStudy", module = "danaus", frozen)]
pub struct PyAbdomenStudy {
    report: AbdomenStudyReport,
}

#[pymethods]
impl PyAbdomenStudy {
    fn __repr__(&self) -> String {
        format!(
            "AbdomenStudy(cases={}, wingbeats={})",
            self.report.cases.len(),
            self.report.wingbeats
        )
    }

    fn __len__(&self) -> usize {
        self.report.cases.len()
    }

    /// One entry per case (model, abdomen mode): `{"model", "abdomen"}` (lists of str),
    /// `forward_speed`, `climb_rate` (m/s), `power_right`, `power_left`,
    /// `power_abdomen`, `power_total` (W, means over the last wingbeats) and `diverged`
    /// (bool) as arrays: the columns of `abdomen_study.csv`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.report.cases;
        let d = PyDict::new(py);
        d.set_item(
            "model",
            c.iter().map(|c| c.model.name()).collect::<Vec<_>>(),
        )?;
        d.set_item(
            "abdomen",
            c.iter().map(|c| mode_name(c.mode)).collect::<Vec<_>>(),
        )?;
        let col = |f: &dyn Fn(&danaus::analysis_core::abdomen::AbdomenCase) -> f64| {
            PyArray1::from_vec(py, c.iter().map(f).collect())
        };
        d.set_item("forward_speed", col(&|c| c.forward_speed))?;
        d.set_item("climb_rate", col(&|c| c.climb_rate))?;
        d.set_item("power_right", col(&|c| c.joint_power[0]))?;
        d.set_item("power_left", col(&|c| c.joint_power[1]))?;
        d.set_item("power_abdomen", col(&|c| c.joint_power[2]))?;
        d.set_item("power_total", col(&|c| c.total_power))?;
        d.set_item(
            "diverged",
            PyArray1::from_vec(py, c.iter().map(|c| c.steadiness.diverged).collect()),
        )?;
        Ok(d)
    }

    /// The cases as a `pandas.DataFrame` (requires pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|e| {
            PyImportError::new_err(format!("AbdomenStudy.to_pandas needs pandas: {e}"))
        })?;
        pandas.call_method1("DataFrame", (self.to_dict(py)?,))
    }

    /// The command line's `abdomen_study.csv` text.
    fn to_csv(&self) -> String {
        abdomen_csv(&self.report)
    }

    /// The command line's table (`abdomen_study.md`).
    fn table(&self) -> String {
        self.report.render_table()
    }

    /// One warning per case whose run diverged (its means do not describe a steady
    /// flight).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.report.warnings()
    }

    /// Wingbeats simulated per case.
    #[getter]
    fn wingbeats(&self) -> usize {
        self.report.wingbeats
    }

    /// Writes `abdomen_study.md`, `abdomen_study.csv` and, if `figures`, the figures.
    ///
    /// Raises `WriteError`.
    #[pyo3(signature = (dir, figures = false))]
    fn write(&self, py: Python<'_>, dir: PathBuf, figures: bool) -> PyResult<Vec<PathBuf>> {
        let mut warnings = Vec::new();
        let written = py
            .detach(|| {
                danaus::analysis::write_abdomen_study(&dir, &self.report, figures, &mut |w| {
                    warnings.push(w)
                })
            })
            .py()?;
        crate::warn_all(py, &warnings)?;
        Ok(written)
    }
}

/// The abdomen study of paper Fig. 13 on a scenario's insect, kinematics, `[dynamics]`,
/// `[integrator]` and `[initial]`, releasing the GIL.
///
/// - `scenario`: a `Scenario`, a path, or None (the embedded Monarch).
/// - `wingbeats`: wingbeats per case (the paper: 50).
/// - `model`: only this model (`"prescribed-thorax"` or `"prescribed-wings"`); default
///   both.
///
/// Raises `InvalidInputError` (wingbeats out of range), `AnalysisError`, `ValueError`
/// (unknown model), and the scenario's errors.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, wingbeats = 50, model = None))]
pub fn abdomen_study(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    wingbeats: usize,
    model: Option<&str>,
) -> PyResult<PyAbdomenStudy> {
    let scenario = scenario_arg(scenario)?;
    let models = match model {
        Some(m) => vec![model_arg(m)?],
        None => DEFAULT_MODELS.to_vec(),
    };
    let report = py
        .detach(|| run_abdomen_study(&scenario.resolve()?, models, wingbeats))
        .py()?;
    Ok(PyAbdomenStudy { report })
}

/// A parameter sweep (grid or Latin hypercube) over a scenario, as the sweep TOML of
/// `danaus sweep`: `SweepSpec.from_toml(text)`, `SweepSpec.load(path)`. Pickles through
/// its text.
#[pyclass(name = "SweepSpec", module = "danaus", frozen, from_py_object)]
#[derive(Debug, Clone)]
pub struct PySweepSpec {
    /// The parsed spec.
    pub spec: SweepSpec,
    text: String,
    origin: String,
}

#[pymethods]
impl PySweepSpec {
    /// Parses sweep TOML text (`origin` names it in errors).
    ///
    /// Raises `AnalysisError` (bad TOML, unknown key or parameter, bad value).
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_toml(text: &str, origin: &str) -> PyResult<Self> {
        let spec = SweepSpec::from_toml_str(text, origin)
            .map_err(danaus::Error::Analysis)
            .py()?;
        Ok(Self {
            spec,
            text: text.to_string(),
            origin: origin.to_string(),
        })
    }

    /// Reads a sweep TOML file.
    ///
    /// Raises `ReadError`, `AnalysisError`.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path)
            .map_err(|source| danaus::Error::Read {
                path: path.clone(),
                source,
            })
            .py()?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// The TOML text it was read from.
    fn to_toml(&self) -> String {
        self.text.clone()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from_toml = py.get_type::<Self>().getattr("from_toml")?;
        let this = slf.get();
        let args = (this.text.clone(), this.origin.clone());
        PyTuple::new(
            py,
            [from_toml.into_any(), args.into_pyobject(py)?.into_any()],
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "SweepSpec(points={}, parameters={:?}, outputs={:?})",
            self.spec.total_points(),
            self.parameter_names(),
            self.spec.outputs
        )
    }

    /// Number of points of the whole sweep.
    #[getter]
    fn total_points(&self) -> usize {
        self.spec.total_points()
    }

    /// The swept parameters' names, in spec order.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.spec
            .parameters
            .iter()
            .map(|p| p.name.clone())
            .collect()
    }

    /// The output names, in spec order.
    #[getter]
    fn output_names(&self) -> Vec<String> {
        self.spec.outputs.clone()
    }

    /// The parameter values of every point, shape `(total_points, len(parameter_names))`
    /// (point `k` is row `k`).
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let points = self.spec.points().map_err(danaus::Error::Analysis).py()?;
        let rows: Vec<Vec<f64>> = points
            .iter()
            .map(|p| p.iter().map(|(_, v)| *v).collect())
            .collect();
        rows_to_array(py, &rows)
    }
}

/// One point of a sweep as a picklable callable: `point(k)` evaluates point `k` of `spec`
/// on `scenario` (releasing the GIL) and returns `(k, parameter values, output values)`.
/// `danaus.sweep` maps it over the points with any `map`.
#[pyclass(name = "SweepPoint", module = "danaus", frozen)]
pub struct PySweepPoint {
    spec: PySweepSpec,
    scenario: Option<Scenario>,
    points: Vec<Vec<(String, f64)>>,
    evaluator: BuiltinEvaluator,
}

impl PySweepPoint {
    /// Evaluates point `k` (the facade's evaluator; errors as `danaus sweep` names them).
    pub fn evaluate(&self, k: usize) -> danaus::Result<(Vec<f64>, Vec<f64>)> {
        let params = self.points.get(k).ok_or_else(|| {
            danaus::Error::Invalid(format!(
                "sweep point {k}: the sweep has {} points",
                self.points.len()
            ))
        })?;
        let describe = || {
            params
                .iter()
                .map(|(n, v)| format!("{n}={v}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let point_error = |source: CoreError| {
            danaus::Error::Analysis(CoreError::SweepPoint {
                index: k,
                params: describe(),
                source: Box::new(source),
            })
        };
        let out = self.evaluator.evaluate(params).map_err(point_error)?;
        let values = self
            .spec
            .spec
            .outputs
            .iter()
            .map(|name| {
                out.iter()
                    .find(|(n, _)| n == name)
                    .map(|(_, v)| *v)
                    .ok_or_else(|| {
                        point_error(CoreError::invalid(
                            "outputs",
                            format!("the evaluator gave no output `{name}`"),
                        ))
                    })
            })
            .collect::<danaus::Result<Vec<f64>>>()?;
        Ok((params.iter().map(|(_, v)| *v).collect(), values))
    }
}

#[pymethods]
impl PySweepPoint {
    /// The evaluator of `spec` on `scenario` (a `Scenario`, or None for the embedded
    /// Monarch): the scenario is resolved once, here.
    ///
    /// Raises the scenario's errors and `AnalysisError`.
    #[new]
    #[pyo3(signature = (spec, scenario = None))]
    fn new(py: Python<'_>, spec: PySweepSpec, scenario: Option<PyScenario>) -> PyResult<Self> {
        let scenario = scenario.map(|s| s.inner);
        let (points, evaluator) = py
            .detach(|| -> danaus::Result<_> {
                let resolved: Option<Resolved> = match &scenario {
                    Some(s) => Some(s.resolve()?),
                    None => None,
                };
                let points = spec.spec.points()?;
                Ok((points, sweep_evaluator(&spec.spec, resolved.as_ref())))
            })
            .py()?;
        Ok(Self {
            spec,
            scenario,
            points,
            evaluator,
        })
    }

    fn __call__<'py>(&self, py: Python<'py>, k: usize) -> PyResult<Bound<'py, PyTuple>> {
        let (params, values) = py.detach(|| self.evaluate(k)).py()?;
        (k, params, values).into_pyobject(py)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let cls = py.get_type::<Self>();
        let scenario = this.scenario.clone().map(|inner| PyScenario { inner });
        let args = (this.spec.clone(), scenario);
        PyTuple::new(py, [cls.into_any(), args.into_pyobject(py)?.into_any()])
    }

    /// Number of points.
    fn __len__(&self) -> usize {
        self.points.len()
    }
}

/// The result of a sweep: one row per point, in point order.
#[pyclass(name = "SweepResult", module = "danaus", frozen)]
pub struct PySweepResult {
    result: SweepResult,
}

#[pymethods]
impl PySweepResult {
    /// Assembles the rows `(k, parameter values, output values)` returned by
    /// `SweepPoint` (any order) into the result of `spec`.
    ///
    /// Raises `ValueError` when a point is missing, repeated or of the wrong length.
    #[staticmethod]
    fn from_rows(spec: PySweepSpec, rows: &Bound<'_, PyAny>) -> PyResult<Self> {
        let total = spec.spec.total_points();
        let (np, no) = (spec.spec.parameters.len(), spec.spec.outputs.len());
        let mut slots: Vec<Option<(Vec<f64>, Vec<f64>)>> = vec![None; total];
        for row in rows.try_iter()? {
            let (k, p, o): (usize, Vec<f64>, Vec<f64>) = row?.extract()?;
            if k >= total || p.len() != np || o.len() != no {
                return Err(PyValueError::new_err(format!(
                    "sweep row {k}: not a point of this sweep ({total} points, {np} \
                     parameters, {no} outputs)"
                )));
            }
            if slots[k].replace((p, o)).is_some() {
                return Err(PyValueError::new_err(format!("sweep row {k} given twice")));
            }
        }
        let mut out = Vec::with_capacity(total);
        for (k, slot) in slots.into_iter().enumerate() {
            let (p, o) =
                slot.ok_or_else(|| PyValueError::new_err(format!("sweep row {k} is missing")))?;
            out.push((k, p, o));
        }
        Ok(Self {
            result: SweepResult {
                total_points: total,
                parameters: spec
                    .spec
                    .parameters
                    .iter()
                    .map(|p| p.name.clone())
                    .collect(),
                outputs: spec.spec.outputs.clone(),
                rows: out,
            },
        })
    }

    fn __len__(&self) -> usize {
        self.result.rows.len()
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Self>()
            .is_ok_and(|o| o.get().result == self.result)
    }

    fn __repr__(&self) -> String {
        format!(
            "SweepResult(points={}, parameters={:?}, outputs={:?})",
            self.result.rows.len(),
            self.result.parameters,
            self.result.outputs
        )
    }

    /// The parameter values, shape `(points, parameters)`.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = self.result.rows.iter().map(|r| r.1.clone()).collect();
        rows_to_array(py, &rows)
    }

    /// The output values, shape `(points, outputs)`.
    #[getter]
    fn outputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = self.result.rows.iter().map(|r| r.2.clone()).collect();
        rows_to_array(py, &rows)
    }

    /// The parameter names.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.result.parameters.clone()
    }

    /// The output names.
    #[getter]
    fn output_names(&self) -> Vec<String> {
        self.result.outputs.clone()
    }

    /// `{"point": int64 array, <parameter>: array, ..., <output>: array, ...}`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let rows = &self.result.rows;
        d.set_item(
            "point",
            PyArray1::from_vec(py, rows.iter().map(|r| r.0 as i64).collect()),
        )?;
        for (j, name) in self.result.parameters.iter().enumerate() {
            d.set_item(
                name,
                PyArray1::from_vec(py, rows.iter().map(|r| r.1[j]).collect()),
            )?;
        }
        for (j, name) in self.result.outputs.iter().enumerate() {
            d.set_item(
                name,
                PyArray1::from_vec(py, rows.iter().map(|r| r.2[j]).collect()),
            )?;
        }
        Ok(d)
    }

    /// The result as a `pandas.DataFrame` (requires pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|e| {
            PyImportError::new_err(format!("SweepResult.to_pandas needs pandas: {e}"))
        })?;
        pandas.call_method1("DataFrame", (self.to_dict(py)?,))
    }

    /// The command line's `sweep.csv` text (byte for byte).
    fn to_csv(&self) -> String {
        self.result.to_csv()
    }
}

/// Runs the whole sweep in Rust on all cores (rayon), as `danaus sweep` does; the
/// reference `danaus.sweep(spec, map=...)` is checked against.
///
/// Raises the scenario's errors and `AnalysisError` (naming the failing point).
#[pyfunction]
#[pyo3(signature = (spec, scenario = None))]
pub fn run_sweep_parallel(
    py: Python<'_>,
    spec: PySweepSpec,
    scenario: Option<PyScenario>,
) -> PyResult<PySweepResult> {
    let result = py
        .detach(|| -> danaus::Result<SweepResult> {
            let resolved = match &scenario {
                Some(s) => Some(s.inner.resolve()?),
                None => None,
            };
            let evaluator = sweep_evaluator(&spec.spec, resolved.as_ref());
            Ok(danaus::analysis_core::sweep::run_sweep(
                &spec.spec,
                danaus::analysis_core::sweep::Shard::ALL,
                &evaluator,
                &|_, _| {},
            )?)
        })
        .py()?;
    Ok(PySweepResult { result })
}
