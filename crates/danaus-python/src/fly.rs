//! `danaus.control.fly`: the closed-loop flight of model (62) at a trim (the facade's
//! [`danaus::control::fly_trimmed`], `danaus fly`), with the per-wingbeat log of
//! `wingbeats.csv`, the trajectory of `trajectory.csv` and the fields of
//! `closed_loop.json`.

use danaus::control::design::parse_controller;
use danaus::control::fly::{FlightReport, parse_wind_sensing};
use danaus::control::{Flight, FlyRequest, Gust, Mismatch, Perturbation};
use danaus::output::csv::Cell;
use danaus::simulate::{Sample, Trajectory};
use danaus::{ModelKind, Scenario};
use numpy::PyArray1;
use pyo3::exceptions::{PyImportError, PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::errors::IntoPyResult;
use crate::scenario::scenario_arg;
use crate::trajectory::PyTrajectory;
use crate::trim::{OwnedTrimOptions, PyTrimResult, TrimOptions};
use danaus::control::wingbeats::{log_header, log_rows, wingbeats_csv};

/// `perturb` as the facade's perturbation: None is the command line's default
/// (`vx=0.1,vz=0.05,q=57.3,roll=1,pitch=2`), a str its `--perturb` text, a dict
/// `{key: value}` in the keys' units (`vx`, `vy`, `vz` m/s; `p`, `q`, `r` deg/s; `roll`,
/// `pitch`, `yaw` deg).
///
/// # Errors
/// `InvalidInputError` from the facade's parser (unknown key, a value beyond its limit),
/// `TypeError` for another type.
pub fn perturbation_arg(perturb: Option<&Bound<'_, PyAny>>) -> PyResult<Perturbation> {
    let text = match perturb {
        None => danaus::control::perturb::DEFAULT_PERTURBATION.to_string(),
        Some(p) if p.is_none() => danaus::control::perturb::DEFAULT_PERTURBATION.to_string(),
        Some(p) if p.is_instance_of::<PyString>() => p.extract::<String>()?,
        Some(p) => {
            let d = p.cast::<PyDict>().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(
                    "perturb: expected a dict {key: value}, a str KEY=VALUE,... or None",
                )
            })?;
            if d.is_empty() {
                return Ok(Perturbation::default());
            }
            let mut items = Vec::with_capacity(d.len());
            for (k, v) in d.iter() {
                // `{}` of an f64 is its shortest round-trip text: the value parsed back.
                items.push(format!(
                    "{}={}",
                    k.extract::<String>()?,
                    v.extract::<f64>()?
                ));
            }
            items.join(",")
        }
    };
    text.parse::<Perturbation>().py()
}

/// The fly options as Python passes them.
#[derive(Debug, Clone)]
pub struct FlyOptions<'a> {
    /// `lqr` or `none`.
    pub controller: &'a str,
    /// Wingbeats to fly.
    pub wingbeats: usize,
    /// The start perturbation.
    pub perturbation: Perturbation,
    /// The gust text (`step:x:0.05@0.5`).
    pub gust: Option<&'a str>,
    /// `ground` or `airspeed`.
    pub wind_sensing: &'a str,
    /// The success threshold (m/s).
    pub success_velocity: f64,
}

/// The facade's fly request of `options` with `samples` samples per wingbeat.
///
/// # Errors
/// `ValueError` for an unknown controller or sensing, a wingbeat count or threshold out
/// of range; the facade's `InvalidInputError` for a malformed gust.
pub fn fly_request(options: &FlyOptions<'_>, samples: usize) -> PyResult<FlyRequest> {
    let controller = parse_controller(options.controller)
        .map_err(|e| PyValueError::new_err(format!("controller: {e}")))?;
    let sensing = parse_wind_sensing(options.wind_sensing)
        .map_err(|e| PyValueError::new_err(format!("wind_sensing: {e}")))?;
    let gust = options.gust.map(|g| g.parse::<Gust>()).transpose().py()?;
    let request = FlyRequest {
        controller,
        wingbeats: options.wingbeats,
        perturbation: options.perturbation,
        gust,
        sensing,
        success_velocity_mps: options.success_velocity,
        samples_per_wingbeat: samples,
        ..FlyRequest::default()
    };
    // The command line's limits, from the request itself.
    request
        .validate()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(request)
}

/// A flown closed loop: the per-wingbeat log (`wingbeats.csv`'s columns), the trajectory
/// (`trajectory.csv`'s) and the report (`closed_loop.json`'s fields).
#[pyclass(name = "Flight", module = "danaus.control", frozen)]
pub struct PyFlight {
    flight: Flight,
    header: Vec<String>,
    /// Column-major log, `header.len()` columns.
    columns: Vec<Vec<f64>>,
    trajectory: Py<PyTrajectory>,
}

impl PyFlight {
    fn new(
        py: Python<'_>,
        trim: &PyTrimResult,
        flight: Flight,
        samples: Vec<Sample>,
    ) -> PyResult<Self> {
        let header = log_header();
        let mut columns = vec![Vec::with_capacity(flight.records.len()); header.len()];
        for row in log_rows(&flight) {
            for (j, c) in row.iter().enumerate() {
                columns[j].push(match c {
                    Cell::Real(v) => *v,
                    Cell::Flag(b) => f64::from(u8::from(*b)),
                    Cell::Int(i) => *i as f64,
                    Cell::Text(_) => f64::NAN,
                });
            }
        }
        let resolved = &trim.resolved;
        let trajectory = Trajectory {
            name: resolved.scenario.display_name().to_string(),
            model: ModelKind::PrescribedWings,
            frequency: resolved.kinematics.frequency(),
            samples,
            stats: Default::default(),
            wall_time: flight.report.wall_time_s,
        };
        let trajectory = Py::new(py, PyTrajectory::new(resolved.clone(), trajectory))?;
        Ok(Self {
            flight,
            header,
            columns,
            trajectory,
        })
    }

    fn report(&self) -> &FlightReport {
        &self.flight.report
    }

    fn column<'py>(&self, py: Python<'py>, j: usize) -> Bound<'py, PyAny> {
        let name = &self.header[j];
        let values = &self.columns[j];
        if name.ends_with("_flag") {
            PyArray1::from_vec(py, values.iter().map(|v| *v != 0.0).collect()).into_any()
        } else if name.ends_with("_count") {
            PyArray1::from_vec(py, values.iter().map(|v| *v as i64).collect()).into_any()
        } else {
            PyArray1::from_slice(py, values).into_any()
        }
    }
}

#[pymethods]
impl PyFlight {
    fn __repr__(&self) -> String {
        let r = self.report();
        format!(
            "Flight(controller={:?}, wingbeats_flown={}, success={}, final_velocity_error_mps={:.3e})",
            r.controller.name(),
            r.wingbeats_flown,
            r.closed_loop.success,
            r.final_velocity_error_mps
        )
    }

    /// Number of wingbeat starts flown (rows of the log).
    fn __len__(&self) -> usize {
        self.flight.records.len()
    }

    /// The log column `name` (a `wingbeats.csv` column), `(wingbeats_flown,)`: float64,
    /// `wingbeat_count` int64, `saturated_flag` bool.
    ///
    /// Raises `KeyError` for an unknown column.
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let j = self
            .header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| PyKeyError::new_err(format!("no log column {name:?}")))?;
        Ok(self.column(py, j))
    }

    fn __contains__(&self, name: &str) -> bool {
        self.header.iter().any(|h| h == name)
    }

    /// The log's column names: those of `wingbeats.csv`.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.header.clone()
    }

    /// The per-wingbeat log, `{column: array}` (see `__getitem__`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (j, name) in self.header.iter().enumerate() {
            d.set_item(name, self.column(py, j))?;
        }
        Ok(d)
    }

    /// The per-wingbeat log as a `pandas.DataFrame` (requires pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py
            .import("pandas")
            .map_err(|e| PyImportError::new_err(format!("Flight.to_pandas needs pandas: {e}")))?;
        pandas.call_method1("DataFrame", (self.to_dict(py)?,))
    }

    /// The command line's `wingbeats.csv` text.
    ///
    /// Raises `InvalidInputError` for a non-finite value.
    fn wingbeats_csv(&self) -> PyResult<String> {
        wingbeats_csv(&self.flight).py()
    }

    /// The trajectory flown, sampled `samples_per_wingbeat` times a wingbeat (the columns
    /// of `trajectory.csv`); empty with `samples_per_wingbeat=0`.
    #[getter]
    fn trajectory(&self, py: Python<'_>) -> Py<PyTrajectory> {
        self.trajectory.clone_ref(py)
    }

    /// `closed_loop.json`'s fields as a dict (vectors as numpy arrays; a non-finite
    /// number as None).
    ///
    /// Raises `InvalidInputError` for a report with no JSON form.
    #[getter(report)]
    fn report_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::json::to_dict(py, self.report(), "closed_loop.json")
    }

    /// The command line's `closed_loop.json` text.
    ///
    /// Raises `InvalidInputError` for a report with no JSON form.
    fn to_json(&self) -> PyResult<String> {
        crate::json::pretty(self.report(), "closed_loop.json")
    }

    /// Closed loop stable, not diverged, and the RMS velocity, attitude and rate errors of
    /// the last ten wingbeats below `success_velocity`, `success_attitude` and
    /// `success_rate`.
    #[getter]
    fn success(&self) -> bool {
        self.report().closed_loop.success
    }

    /// Why the flight stopped early (velocity or attitude error beyond the divergence
    /// limits, a failing integration), or None.
    #[getter]
    fn diverged(&self) -> Option<String> {
        self.report().diverged.clone()
    }

    /// Wingbeats flown (fewer than asked when the flight diverged).
    #[getter]
    fn wingbeats_flown(&self) -> usize {
        self.report().wingbeats_flown
    }

    /// `|x_dot - x_dot*|` after the last wingbeat flown (m/s; NaN if none was).
    #[getter]
    fn final_velocity_error_mps(&self) -> f64 {
        self.report().final_velocity_error_mps
    }

    /// The moduli of the closed-loop multipliers (`controller="none"`: the open-loop
    /// ones), decreasing.
    #[getter]
    fn closed_loop_multipliers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.report().closed_loop.closed_loop_multipliers)
    }

    /// Wall time of the flight (s).
    #[getter]
    fn wall_time_s(&self) -> f64 {
        self.report().wall_time_s
    }

    /// The trimmed parameters `p*` flown about, every parameter in danaus-control's order.
    #[getter]
    fn trim_params<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.flight.trim_params)
    }
}

/// Flies the closed loop of model (62) at a trim (`danaus fly`), releasing the GIL: the
/// per-wingbeat LQR on six kinematic parameters, or none, from a perturbed start,
/// optionally in a gust. A diverging flight is a result (`success` False,
/// `diverged` saying why), not an error.
///
/// - `scenario`: a `Scenario`, a path or None (the embedded Monarch); trimmed first with
///   `model`, `target`, `velocity`, `free`, `cost` as in `trim`. Or give `trim`, a
///   `TrimResult` of model (62), to fly about it (then no `scenario`).
/// - `controller`: `"lqr"` or `"none"` (the trimmed parameters every wingbeat).
/// - `wingbeats`: wingbeats to fly (1 to 100 000).
/// - `perturb`: the start perturbation, a dict in the keys' units (`vx`, `vy`, `vz` m/s;
///   `p`, `q`, `r` deg/s; `roll`, `pitch`, `yaw` deg), a `--perturb` string, or None for
///   the command line's default `vx=0.1,vz=0.05,q=57.3,roll=1,pitch=2`; `{}` for none.
/// - `gust`: `"step:AXIS:SPEED@T"` or `"sine:AXIS:AMP:FREQ"`, or None.
/// - `wind_sensing`: `"ground"` or `"airspeed"`.
/// - `success_velocity`: the success threshold (m/s).
/// - `samples_per_wingbeat`: trajectory samples per wingbeat (default the scenario's).
/// - `mismatch`: fly a perturbed insect, the law designed on the nominal one: a
///   `--mismatch` string (`"mass=1.1,aero=0.9,wind_x=0.2"`: `mass`, `inertia`, `wing_area`,
///   `aero` factors in [0.25, 4], `wind_x`, `wind_y`, `wind_z` m/s), or None for the scenario's
///   `[control.robustness]` (nominal by default).
/// - `success_attitude`, `success_rate`: success also needs the RMS attitude (deg) and
///   body-rate (rad/s) errors of the last ten wingbeats below these.
///
/// Raises `InvalidInputError` (a perturbation or gust the facade rejects, a trim of
/// model (63), an unsupported trim option), `AnalysisError` (the trim or the LQR design
/// failed), `ValueError` (an unknown name, a count out of range, both `scenario` and
/// `trim`), and the scenario's errors.
#[pyfunction]
#[pyo3(signature = (
    scenario = None, *, trim = None, controller = "lqr",
    wingbeats = FlyRequest::DEFAULT_WINGBEATS, perturb = None, gust = None,
    wind_sensing = "ground", success_velocity = FlyRequest::DEFAULT_SUCCESS_VELOCITY_MPS,
    samples_per_wingbeat = None, model = "thorax", target = "forward", velocity = None,
    free = None, cost = "change", mismatch = None,
    success_attitude = FlyRequest::DEFAULT_SUCCESS_ATTITUDE_DEG,
    success_rate = FlyRequest::DEFAULT_SUCCESS_RATE_RADPS
))]
#[allow(clippy::too_many_arguments)]
pub fn fly(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    trim: Option<Py<PyTrimResult>>,
    controller: &str,
    wingbeats: usize,
    perturb: Option<&Bound<'_, PyAny>>,
    gust: Option<&str>,
    wind_sensing: &str,
    success_velocity: f64,
    samples_per_wingbeat: Option<usize>,
    model: &str,
    target: &str,
    velocity: Option<[f64; 3]>,
    free: Option<Vec<String>>,
    cost: &str,
    mismatch: Option<&str>,
    success_attitude: f64,
    success_rate: f64,
) -> PyResult<PyFlight> {
    let options = FlyOptions {
        controller,
        wingbeats,
        perturbation: perturbation_arg(perturb)?,
        gust,
        wind_sensing,
        success_velocity,
    };
    let trim = match trim {
        Some(t) => {
            if scenario.is_some_and(|s| !s.is_none()) {
                return Err(PyValueError::new_err(
                    "give a scenario or a trim to fly about, not both",
                ));
            }
            t
        }
        None => {
            let mut s: Scenario = scenario_arg(scenario)?;
            let options = OwnedTrimOptions::new(
                TrimOptions {
                    model: Some(model),
                    target,
                    velocity,
                    cost,
                },
                free,
            );
            // As `danaus fly`: the scenario's model is the one trimmed and flown.
            if let Some(m) = options.request()?.model {
                s.model = m;
            }
            let t = PyTrimResult::run(py, &s, options)?;
            crate::warn_all(py, &t.warnings)?;
            Py::new(py, t)?
        }
    };
    let t = trim.get();
    let samples =
        samples_per_wingbeat.unwrap_or(t.resolved.scenario.output.samples_per_wingbeat as usize);
    if samples > danaus::scenario::MAX_SAMPLES_PER_WINGBEAT as usize {
        return Err(PyValueError::new_err(format!(
            "samples_per_wingbeat: {samples} is above {}",
            danaus::scenario::MAX_SAMPLES_PER_WINGBEAT
        )));
    }
    let mut request = fly_request(&options, samples)?;
    request.mismatch = match mismatch {
        Some(m) => m.parse::<Mismatch>().py()?,
        None => t.resolved.scenario.control.robustness,
    };
    request.success_attitude_deg = success_attitude;
    request.success_rate_radps = success_rate;
    request
        .validate()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let (flight, collected) = py
        .detach(|| -> danaus::Result<_> {
            let mut collected = Vec::new();
            let flight = danaus::control::fly_trimmed(
                &t.resolved,
                &t.trimmed,
                &request,
                &mut |s| collected.push(*s),
                &mut |_| {},
            )?;
            Ok((flight, collected))
        })
        .py()?;
    PyFlight::new(py, t, flight, collected)
}
