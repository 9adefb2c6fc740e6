//! `danaus.loads`: the tethered loads of a scenario (the facade's
//! [`danaus::loads::tethered_loads`], `danaus loads`): the cycle-mean force, moment and
//! power of every wing on a held body, the weight ratio, and the time series.

use danaus::loads::{LoadsOptions, LoadsTable, TetheredRun, tethered_loads};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyImportError, PyKeyError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPyResult;
use crate::scenario::scenario_arg;

/// A tethered run: `summary` holds the fields of `loads.json`, the series the columns of
/// `loads.csv` (time, per wing its body-frame force, moment and power, the totals).
#[pyclass(name = "TetheredLoads", module = "danaus", frozen)]
pub struct PyTetheredLoads {
    run: TetheredRun,
    header: Vec<String>,
    /// Row-major `instants x header.len()`.
    table: Vec<f64>,
}

impl PyTetheredLoads {
    fn column(&self, j: usize) -> Vec<f64> {
        self.table
            .iter()
            .skip(j)
            .step_by(self.header.len())
            .copied()
            .collect()
    }
}

#[pymethods]
impl PyTetheredLoads {
    fn __repr__(&self) -> String {
        let s = &self.run.summary;
        format!(
            "TetheredLoads(scenario={:?}, wings={}, weight_ratio={:.4}, units={:?})",
            s.scenario,
            s.per_wing.len(),
            s.weight_ratio,
            if s.units == "SI" {
                "SI"
            } else {
                "nondimensional"
            }
        )
    }

    /// The fields of `loads.json` as a dict: vectors (`mean_force_body_N`, ...,
    /// `window`) as float64 arrays of shape `(3,)` / `(2,)`, `scales` a dict, `per_wing`
    /// a list of one dict per wing (`name`, `mean_force_body_N`, `mean_force_inertial_N`,
    /// `mean_moment_body_Nm`, `mean_power_W`). Non-dimensional runs divide every `_N`,
    /// `_Nm`, `_W` value by its scale.
    ///
    /// Raises `InvalidInputError` for a summary with no JSON form.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::json::to_dict(py, &self.run.summary, "loads.json")
    }

    /// The command line's `loads.json` text.
    ///
    /// Raises `InvalidInputError` for a summary with no JSON form.
    fn to_json(&self) -> PyResult<String> {
        danaus::loads::summary_json(&self.run).py()
    }

    /// Mean upward force over the weight `m g` of the whole insect.
    #[getter]
    fn weight_ratio(&self) -> f64 {
        self.run.summary.weight_ratio
    }

    /// The wings' names, in the order of `summary["per_wing"]` and of the series.
    #[getter]
    fn wings(&self) -> Vec<String> {
        self.run
            .summary
            .per_wing
            .iter()
            .map(|w| w.name.clone())
            .collect()
    }

    /// The series' column names: those of `loads.csv` (`t_s`, `f_right_body_x_N`, ...,
    /// `power_W`; `_nd` when non-dimensional).
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.header.clone()
    }

    /// Instants of the series: `wingbeats * samples_per_wingbeat + 1`.
    fn __len__(&self) -> usize {
        self.run.series.len()
    }

    /// The series column `name`, float64 `(instants,)`.
    ///
    /// Raises `KeyError` for an unknown column.
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let j = self
            .header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| PyKeyError::new_err(format!("no loads column {name:?}")))?;
        Ok(PyArray1::from_vec(py, self.column(j)))
    }

    fn __contains__(&self, name: &str) -> bool {
        self.header.iter().any(|h| h == name)
    }

    /// The series as `{column: array}`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (j, name) in self.header.iter().enumerate() {
            d.set_item(name, PyArray1::from_vec(py, self.column(j)))?;
        }
        Ok(d)
    }

    /// The series as one float64 array `(instants, len(columns))`.
    fn to_numpy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        PyArray1::from_slice(py, &self.table).reshape([self.run.series.len(), self.header.len()])
    }

    /// The series as a `pandas.DataFrame` (requires pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|e| {
            PyImportError::new_err(format!("TetheredLoads.to_pandas needs pandas: {e}"))
        })?;
        pandas.call_method1("DataFrame", (self.to_dict(py)?,))
    }
}

/// The tethered loads of a scenario (`danaus loads`), releasing the GIL: the thorax held
/// at the scenario's `[initial]` velocity and attitude (`Omega = 0`) in its wind, every
/// wing pair flapping on its kinematics for `wingbeats` wingbeats, the cycle means over
/// the last by the periodic trapezoid rule on `samples_per_wingbeat` instants (blade
/// elements, paper eqs. (18)-(38), summed as in eq. (52)).
///
/// - `scenario`: a `Scenario`, a path, or None (the embedded Monarch).
/// - `wingbeats`: 1 to 1000; `samples_per_wingbeat`: 2 to 10 000, default the scenario's
///   `[output] samples_per_wingbeat` (as `danaus loads`).
/// - `nondimensional`: report in the units `R = f = rho = 1`.
///
/// A held state outside the quasi-steady model's validity range (advance ratio, Reynolds
/// number: `danaus::validity`, what `danaus loads` prints) is a `UserWarning`.
///
/// Raises `InvalidInputError` (options out of range, a scenario without aerodynamics,
/// loads that are not finite), `AeroError`, and the scenario's errors.
#[pyfunction]
#[pyo3(signature = (
    scenario = None, *, wingbeats = LoadsOptions::DEFAULT_WINGBEATS, samples_per_wingbeat = None,
    nondimensional = false
))]
pub fn loads(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    wingbeats: usize,
    samples_per_wingbeat: Option<usize>,
    nondimensional: bool,
) -> PyResult<PyTetheredLoads> {
    let scenario = scenario_arg(scenario)?;
    // As `danaus loads`: the scenario's `[output] samples_per_wingbeat` unless given.
    let options = match samples_per_wingbeat {
        Some(samples_per_wingbeat) => LoadsOptions {
            wingbeats,
            samples_per_wingbeat,
            nondimensional,
        },
        None => LoadsOptions::for_scenario(&scenario, wingbeats, nondimensional).py()?,
    };
    options.validate().py()?;
    let (run, warnings) = py
        .detach(|| -> danaus::Result<_> {
            let resolved = scenario.resolve()?;
            let run = tethered_loads(&resolved, &options)?;
            Ok((run, danaus::validity::validity_warnings(&resolved)))
        })
        .py()?;
    crate::warn_all(py, &warnings)?;
    let header = run.csv_header();
    let mut table = Vec::with_capacity(run.series.len() * header.len());
    for s in &run.series {
        table.extend(run.csv_row(s));
    }
    // As `danaus loads`: no NaN is handed on (the facade's check of `loads.json`).
    danaus::loads::summary_json(&run).py()?;
    Ok(PyTetheredLoads { run, header, table })
}
