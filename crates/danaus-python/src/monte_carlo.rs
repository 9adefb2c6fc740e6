//! The pieces behind `danaus.control.monte_carlo`: `MonteCarloRun` (one perturbed flight
//! of a Monte Carlo, a picklable callable that releases the GIL, so any `map` runs them:
//! Dask, pools) and `MonteCarloResult` (the rows, the command line's `monte_carlo.csv`).
//! Run `r` is the facade's: its perturbation is drawn from `r` alone
//! ([`danaus::control::monte_carlo_shard`] of the one-run shard `r/runs`), so the result
//! does not depend on where or in which order the runs are flown.

use danaus::analysis_core::sweep::Shard;
use danaus::control::monte_carlo::{COLUMNS, MAX_RUNS, settings};
use danaus::control::{
    FlyRequest, MonteCarloRow, MonteCarloTable, Perturbation, merge_monte_carlo, monte_carlo_shard,
};
use numpy::PyArray1;
use pyo3::exceptions::{PyImportError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::IntoPyResult;
use crate::fly::{FlyOptions, fly_request, perturbation_arg};
use crate::trim::PyTrimResult;

/// One row as Python returns it: `(run, perturbation[9], final_velocity_error,
/// max_attitude_error_deg, wingbeats_flown, success)`.
type Row = (usize, [f64; 9], f64, f64, usize, bool);

/// The flights of a Monte Carlo about a trim: `run(r)` flies run `r` (releasing the GIL)
/// and returns its row `(r, perturbation, final_velocity_error, max_attitude_error_deg,
/// wingbeats_flown, success)`. Pickles as the trim (which trims again when unpickled)
/// and the flight options.
#[pyclass(name = "MonteCarloRun", module = "danaus.control", frozen)]
pub struct PyMonteCarloRun {
    trim: Py<PyTrimResult>,
    runs: usize,
    request: FlyRequest,
    controller: String,
    gust: Option<String>,
    wind_sensing: String,
}

impl PyMonteCarloRun {
    fn build(trim: Py<PyTrimResult>, runs: usize, options: &FlyOptions<'_>) -> PyResult<Self> {
        if !(1..=MAX_RUNS).contains(&runs) {
            return Err(PyValueError::new_err(format!(
                "runs: {runs} is not in [1, {MAX_RUNS}]"
            )));
        }
        Ok(Self {
            trim,
            runs,
            request: fly_request(options, 0)?,
            controller: options.controller.into(),
            gust: options.gust.map(String::from),
            wind_sensing: options.wind_sensing.into(),
        })
    }

    /// Flies run `r` (the facade's one-run shard `r / runs`).
    fn row(&self, r: usize) -> danaus::Result<MonteCarloRow> {
        if r >= self.runs {
            return Err(danaus::Error::Invalid(format!(
                "Monte Carlo run {r}: there are {} runs",
                self.runs
            )));
        }
        let t = self.trim.get();
        let shard = Shard {
            index: r,
            count: self.runs,
        };
        let table = monte_carlo_shard(
            &t.resolved,
            &t.trimmed,
            &self.request,
            self.runs,
            shard,
            &|| {},
        )?;
        table.rows.first().copied().ok_or_else(|| {
            danaus::Error::Invalid(format!("Monte Carlo run {r}: the shard flew no run"))
        })
    }
}

#[pymethods]
impl PyMonteCarloRun {
    /// The Monte Carlo of `runs` flights about `trim` (a `TrimResult` of model (62)),
    /// each from the trim perturbed by `perturb`'s amplitudes times uniform samples in
    /// `[-1, 1]`; the other options as `danaus.control.fly`.
    ///
    /// Raises `ValueError` (runs not in [1, 100000], an unknown name),
    /// `InvalidInputError` (a perturbation or gust the facade rejects).
    #[new]
    #[pyo3(signature = (
        trim, runs, *, controller = "lqr",
        wingbeats = danaus::control::FlyRequest::DEFAULT_WINGBEATS, perturb = None,
        gust = None, wind_sensing = "ground",
        success_velocity = danaus::control::FlyRequest::DEFAULT_SUCCESS_VELOCITY_MPS
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        trim: Py<PyTrimResult>,
        runs: usize,
        controller: &str,
        wingbeats: usize,
        perturb: Option<&Bound<'_, PyAny>>,
        gust: Option<&str>,
        wind_sensing: &str,
        success_velocity: f64,
    ) -> PyResult<Self> {
        let options = FlyOptions {
            controller,
            wingbeats,
            perturbation: perturbation_arg(perturb)?,
            gust,
            wind_sensing,
            success_velocity,
        };
        Self::build(trim, runs, &options)
    }

    /// Rebuilds a pickled run; the perturbation amplitudes in SI units (`vx, vy, vz`
    /// m/s, `p, q, r` rad/s, `roll, pitch, yaw` rad), so they come back bit for bit.
    #[staticmethod]
    #[allow(clippy::too_many_arguments)]
    fn _from_pickle(
        trim: Py<PyTrimResult>,
        runs: usize,
        controller: &str,
        wingbeats: usize,
        perturbation: [f64; 9],
        gust: Option<&str>,
        wind_sensing: &str,
        success_velocity: f64,
    ) -> PyResult<Self> {
        let p = perturbation;
        let options = FlyOptions {
            controller,
            wingbeats,
            perturbation: Perturbation {
                velocity: [p[0], p[1], p[2]],
                angular_velocity: [p[3], p[4], p[5]],
                attitude: [p[6], p[7], p[8]],
            },
            gust,
            wind_sensing,
            success_velocity,
        };
        Self::build(trim, runs, &options)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let p = &this.request.perturbation;
        let mut amplitudes = [0.0; 9];
        amplitudes[0..3].copy_from_slice(&p.velocity);
        amplitudes[3..6].copy_from_slice(&p.angular_velocity);
        amplitudes[6..9].copy_from_slice(&p.attitude);
        let f = py.get_type::<Self>().getattr("_from_pickle")?;
        let args = (
            this.trim.clone_ref(py),
            this.runs,
            this.controller.clone(),
            this.request.wingbeats,
            amplitudes,
            this.gust.clone(),
            this.wind_sensing.clone(),
            this.request.success_velocity_mps,
        );
        PyTuple::new(py, [f.into_any(), args.into_pyobject(py)?.into_any()])
    }

    /// Flies run `r` and returns its row.
    ///
    /// Raises `InvalidInputError` (r out of range) and the flight's errors other than
    /// divergence (a diverged run is a row with `success` False).
    fn __call__(&self, py: Python<'_>, r: usize) -> PyResult<Row> {
        let row = py.detach(|| self.row(r)).py()?;
        Ok((
            row.run,
            row.perturbation,
            row.final_velocity_error,
            row.max_attitude_error_deg,
            row.wingbeats_flown,
            row.success,
        ))
    }

    /// Number of runs.
    fn __len__(&self) -> usize {
        self.runs
    }

    /// Flies every run in Rust on all cores (rayon), as `danaus fly --monte-carlo`
    /// does: the reference the `map`-driven runs are checked against.
    ///
    /// Raises the flights' errors other than divergence.
    fn run_all(&self, py: Python<'_>) -> PyResult<PyMonteCarloResult> {
        let t = self.trim.get();
        let table = py
            .detach(|| {
                monte_carlo_shard(
                    &t.resolved,
                    &t.trimmed,
                    &self.request,
                    self.runs,
                    Shard::ALL,
                    &|| {},
                )
            })
            .py()?;
        Ok(PyMonteCarloResult { table })
    }
}

/// A Monte Carlo's rows, by run: the command line's `monte_carlo.csv` and `.json`.
#[pyclass(name = "MonteCarloResult", module = "danaus.control", frozen)]
pub struct PyMonteCarloResult {
    table: MonteCarloTable,
}

#[pymethods]
impl PyMonteCarloResult {
    /// Assembles the rows returned by `MonteCarloRun` (any order) into the result:
    /// every run exactly once (the facade's merge of one-run shards).
    ///
    /// Raises `InvalidInputError` when a run is missing, repeated or out of range.
    #[staticmethod]
    fn from_rows(run: &Bound<'_, PyMonteCarloRun>, rows: &Bound<'_, PyAny>) -> PyResult<Self> {
        let run = run.get();
        let settings = settings(&run.request, run.runs);
        let mut shards = Vec::new();
        for row in rows.try_iter()? {
            let (r, perturbation, fve, mae, flown, success): Row = row?.extract()?;
            shards.push((
                format!("run {r}"),
                MonteCarloTable {
                    settings: settings.clone(),
                    rows: vec![MonteCarloRow {
                        run: r,
                        perturbation,
                        final_velocity_error: fve,
                        max_attitude_error_deg: mae,
                        wingbeats_flown: flown,
                        success,
                    }],
                },
            ));
        }
        let table = merge_monte_carlo(&shards).py()?;
        Ok(Self { table })
    }

    fn __len__(&self) -> usize {
        self.table.rows.len()
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Self>()
            .is_ok_and(|o| o.get().table == self.table)
    }

    fn __repr__(&self) -> String {
        let s = self.table.summary();
        format!(
            "MonteCarloResult(runs={}, success_rate={:.3}, worst_final_velocity_error_mps={:.3e})",
            s.rows, s.success_rate, s.worst_final_velocity_error_mps
        )
    }

    /// The fraction of successful runs.
    #[getter]
    fn success_rate(&self) -> f64 {
        self.table.summary().success_rate
    }

    /// `monte_carlo.json`'s fields as a dict (settings, successes, success rate, worst
    /// errors).
    ///
    /// Raises `InvalidInputError` for a summary with no JSON form.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::json::to_dict(py, &self.table.summary(), "monte_carlo.json")
    }

    /// The columns of `monte_carlo.csv`: `run_count` (int64), the perturbation (`vx_mps`,
    /// ..., `p_radps`, ..., `roll_deg`, ...), `final_velocity_error_mps`,
    /// `max_attitude_error_deg`, `wingbeats_flown_count` (int64), `success_flag` (bool).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rows = &self.table.rows;
        let d = PyDict::new(py);
        d.set_item(
            COLUMNS[0],
            PyArray1::from_vec(py, rows.iter().map(|r| r.run as i64).collect()),
        )?;
        for k in 0..9 {
            d.set_item(
                COLUMNS[1 + k],
                PyArray1::from_vec(py, rows.iter().map(|r| r.perturbation[k]).collect()),
            )?;
        }
        d.set_item(
            COLUMNS[10],
            PyArray1::from_vec(py, rows.iter().map(|r| r.final_velocity_error).collect()),
        )?;
        d.set_item(
            COLUMNS[11],
            PyArray1::from_vec(py, rows.iter().map(|r| r.max_attitude_error_deg).collect()),
        )?;
        d.set_item(
            COLUMNS[12],
            PyArray1::from_vec(py, rows.iter().map(|r| r.wingbeats_flown as i64).collect()),
        )?;
        d.set_item(
            COLUMNS[13],
            PyArray1::from_vec(py, rows.iter().map(|r| r.success).collect()),
        )?;
        Ok(d)
    }

    /// The rows as a `pandas.DataFrame` (requires pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|e| {
            PyImportError::new_err(format!("MonteCarloResult.to_pandas needs pandas: {e}"))
        })?;
        pandas.call_method1("DataFrame", (self.to_dict(py)?,))
    }

    /// The command line's `monte_carlo.csv` text.
    ///
    /// Raises `InvalidInputError` for a non-finite value.
    fn to_csv(&self) -> PyResult<String> {
        self.table.to_csv("monte_carlo.csv").py()
    }

    /// The command line's `monte_carlo.json` text.
    ///
    /// Raises `InvalidInputError` for a summary with no JSON form.
    fn to_json(&self) -> PyResult<String> {
        self.table.summary_json().py()
    }
}
