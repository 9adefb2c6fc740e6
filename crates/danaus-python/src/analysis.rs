//! The analyses: `danaus.floquet` (periodic orbit and Floquet multipliers, paper section
//! V.E) and `danaus.abdomen_study` (Fig. 13).

use std::path::PathBuf;

use danaus::analysis::{FloquetRequest, abdomen_csv, floquet_json, run_abdomen_study};
use danaus::analysis_core::abdomen::{AbdomenStudyReport, DEFAULT_MODELS, mode_name};
use danaus::analysis_core::floquet::FloquetReport;
use numpy::{Complex64, PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyImportError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPyResult;
use crate::scenario::{model_arg, scenario_arg};

pub(crate) fn rows_to_array<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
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
    scenario = None, *, model = FloquetRequest::DEFAULT_MODEL.name(), rtol = None, atol = None,
    convergence_wingbeats = FloquetRequest::DEFAULT_CONVERGENCE_WINGBEATS,
    joint_frequency = None, joint_damping = None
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
    joint_damping: Option<f64>,
) -> PyResult<PyFloquetResult> {
    let scenario = scenario_arg(scenario)?;
    let tolerances = match (rtol, atol) {
        (Some(r), Some(a)) => Some((r, a)),
        (None, None) => None,
        _ => return Err(PyValueError::new_err("give both rtol and atol, or neither")),
    };
    let request = FloquetRequest {
        model: model_arg(model)?,
        tolerances,
        convergence_wingbeats,
        joint_frequency_hz: joint_frequency,
        joint_damping,
    };
    // The request's own limits, checked before the scenario is resolved.
    request.validate().py()?;
    let report = py.detach(|| request.run(&scenario.resolve()?)).py()?;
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
    ///
    /// Raises `AnalysisError` when a mean is not finite (the CSV refuses it).
    fn to_csv(&self) -> PyResult<String> {
        abdomen_csv(&self.report).py()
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
