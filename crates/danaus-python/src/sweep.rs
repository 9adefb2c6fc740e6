//! The pieces behind `danaus.sweep`: `SweepSpec` (the sweep TOML of `danaus sweep`),
//! `SweepPoint` (one point, a picklable callable that releases the GIL) and `SweepResult`
//! (the rows, the command line's `sweep.csv`).

use std::path::PathBuf;

use danaus::Resolved;
use danaus::Scenario;
use danaus::analysis::sweep_evaluator;
use danaus::analysis_core::AnalysisError as CoreError;
use danaus::analysis_core::sweep::{BuiltinEvaluator, SweepEvaluator, SweepResult, SweepSpec};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyImportError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::analysis::rows_to_array;
use crate::errors::IntoPyResult;
use crate::scenario::PyScenario;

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
        let text = danaus::files::read_text(&path, danaus::files::MAX_TOML_BYTES).py()?;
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
                Ok((points, sweep_evaluator(&spec.spec, resolved.as_ref())?))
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
                spec_hash: Some(spec.spec.spec_hash()),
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
            let evaluator = sweep_evaluator(&spec.spec, resolved.as_ref())?;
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
