//! `danaus.Trajectory`: a simulated run as numpy columns, the columns of the command
//! line's `trajectory.csv` (same names, same values), plus the attitude matrices.

use std::path::PathBuf;

use danaus::output::csv::{COLUMNS, Cell, NCOLUMNS, row};
use danaus::simulate::{Sample, Trajectory};
use danaus::{Resolved, lie::Mat3};
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::exceptions::{PyImportError, PyKeyError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPyResult;
use crate::scenario::value::PyScenario;

/// The index of the `downstroke_flag` column (a boolean column; the others are float64).
fn flag_column() -> usize {
    COLUMNS
        .iter()
        .position(|c| *c == "downstroke_flag")
        .unwrap_or(usize::MAX)
}

/// The samples as a row-major `n x NCOLUMNS` table of the `trajectory.csv` cells (flags
/// as 0.0 / 1.0).
pub fn table(samples: &[Sample]) -> Vec<f64> {
    let mut out = Vec::with_capacity(samples.len() * NCOLUMNS);
    for s in samples {
        out.extend(row(s).iter().map(|c| match c {
            Cell::Real(v) => *v,
            Cell::Flag(b) => f64::from(u8::from(*b)),
            Cell::Int(i) => *i as f64,
            Cell::Text(_) => f64::NAN,
        }));
    }
    out
}

/// A simulated trajectory. Columns are numpy arrays (one value per output sample), named
/// as in the command line's `trajectory.csv` (`<quantity>_<unit>`: `t_s`, `x_m`,
/// `vx_mps`, `phi_r_rad`, `f_aero_z_N`, ...): `traj["x_m"]`, `traj.columns`,
/// `traj.to_dict()`, `traj.to_pandas()`. Vectors are in the inertial NED frame unless the
/// column names another (`omega_*` in F_B, wing loads in the wing frames).
#[pyclass(name = "Trajectory", module = "danaus", frozen)]
pub struct PyTrajectory {
    resolved: Resolved,
    trajectory: Trajectory,
    /// Row-major `n x NCOLUMNS`.
    table: Vec<f64>,
}

impl PyTrajectory {
    /// Wraps a simulated trajectory and the resolved scenario it came from.
    pub fn new(resolved: Resolved, trajectory: Trajectory) -> Self {
        let table = table(&trajectory.samples);
        Self {
            resolved,
            trajectory,
            table,
        }
    }

    fn column(&self, j: usize) -> Vec<f64> {
        self.table
            .iter()
            .skip(j)
            .step_by(NCOLUMNS)
            .copied()
            .collect()
    }

    fn column_object<'py>(&self, py: Python<'py>, j: usize) -> Bound<'py, PyAny> {
        let values = self.column(j);
        if j == flag_column() {
            let flags: Vec<bool> = values.iter().map(|v| *v != 0.0).collect();
            PyArray1::from_vec(py, flags).into_any()
        } else {
            PyArray1::from_vec(py, values).into_any()
        }
    }

    fn vectors<'py>(
        &self,
        py: Python<'py>,
        get: impl Fn(&Sample) -> [f64; 3],
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.trajectory.samples.len();
        let flat: Vec<f64> = self.trajectory.samples.iter().flat_map(get).collect();
        PyArray1::from_vec(py, flat).reshape([n, 3])
    }

    fn matrices<'py>(
        &self,
        py: Python<'py>,
        get: impl Fn(&Sample) -> &Mat3,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let n = self.trajectory.samples.len();
        let mut flat = Vec::with_capacity(9 * n);
        for s in &self.trajectory.samples {
            let m = get(s);
            for i in 0..3 {
                for j in 0..3 {
                    flat.push(m[(i, j)]);
                }
            }
        }
        PyArray1::from_vec(py, flat).reshape([n, 3, 3])
    }
}

fn xyz(v: &danaus::lie::Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

#[pymethods]
impl PyTrajectory {
    fn __len__(&self) -> usize {
        self.trajectory.samples.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Trajectory(name={:?}, model={:?}, samples={}, t_end={} s)",
            self.trajectory.name,
            self.trajectory.model.name(),
            self.trajectory.samples.len(),
            self.trajectory.end_time()
        )
    }

    /// The column `name` (see `columns`) as a 1-D array: float64, except the boolean
    /// `downstroke_flag`. Raises `KeyError` for an unknown name.
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        match COLUMNS.iter().position(|c| *c == name) {
            Some(j) => Ok(self.column_object(py, j)),
            None => Err(PyKeyError::new_err(format!(
                "{name:?} is not a trajectory column (see Trajectory.columns)"
            ))),
        }
    }

    fn __contains__(&self, name: &str) -> bool {
        COLUMNS.contains(&name)
    }

    /// The column names, in the order of `trajectory.csv`.
    #[getter]
    fn columns(&self) -> Vec<&'static str> {
        COLUMNS.to_vec()
    }

    /// Every column as `{name: array}`, in the order of `columns`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (j, name) in COLUMNS.iter().enumerate() {
            d.set_item(name, self.column_object(py, j))?;
        }
        Ok(d)
    }

    /// The columns as a `pandas.DataFrame` (requires pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|e| {
            PyImportError::new_err(format!("Trajectory.to_pandas needs pandas: {e}"))
        })?;
        pandas.call_method1("DataFrame", (self.to_dict(py)?,))
    }

    /// The whole table as a float64 array of shape `(n, len(columns))` (flags as 0.0 /
    /// 1.0).
    fn to_numpy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.trajectory.samples.len();
        PyArray1::from_vec(py, self.table.clone()).reshape([n, NCOLUMNS])
    }

    /// Sample times `t` (s), shape `(n,)`.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.trajectory.samples.iter().map(|s| s.t).collect())
    }

    /// Thorax position `x` (m, NED), shape `(n, 3)`.
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.vectors(py, |s| xyz(&s.position))
    }

    /// Thorax velocity `x_dot` (m/s, NED), shape `(n, 3)`.
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.vectors(py, |s| xyz(&s.velocity))
    }

    /// Thorax acceleration `x_ddot` (m/s^2, NED), shape `(n, 3)`.
    #[getter]
    fn acceleration<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.vectors(py, |s| xyz(&s.acceleration))
    }

    /// Thorax angular velocity `Omega` (rad/s, F_B), shape `(n, 3)`.
    #[getter]
    fn angular_velocity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.vectors(py, |s| xyz(&s.angular_velocity))
    }

    /// Total aerodynamic force (N, NED), shape `(n, 3)`.
    #[getter]
    fn aero_force<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.vectors(py, |s| xyz(&s.aero_force))
    }

    /// Thorax attitude `R` (F_B -> F_I), shape `(n, 3, 3)`.
    #[getter]
    fn attitude<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        self.matrices(py, |s| &s.attitude)
    }

    /// Right-wing attitude `Q_R` (F_R -> F_B), eq. (3), shape `(n, 3, 3)`.
    #[getter]
    fn right_wing_attitude<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        self.matrices(py, |s| &s.right_wing_attitude)
    }

    /// Left-wing attitude `Q_L` (F_L -> F_B), eq. (6), shape `(n, 3, 3)`.
    #[getter]
    fn left_wing_attitude<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        self.matrices(py, |s| &s.left_wing_attitude)
    }

    /// Abdomen attitude `Q_A` (F_A -> F_B), shape `(n, 3, 3)`.
    #[getter]
    fn abdomen_attitude<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        self.matrices(py, |s| &s.abdomen_attitude)
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        &self.trajectory.name
    }

    /// The model integrated (`"prescribed-thorax"`, `"prescribed-wings"`, `"full"`).
    #[getter]
    fn model(&self) -> &'static str {
        self.trajectory.model.name()
    }

    /// Wingbeat frequency `f` (Hz).
    #[getter]
    fn frequency(&self) -> f64 {
        self.trajectory.frequency
    }

    /// Right-hand-side evaluations of the integrator.
    #[getter]
    fn rhs_evaluations(&self) -> usize {
        self.trajectory.stats.rhs_evaluations
    }

    /// Accepted integrator steps.
    #[getter]
    fn steps(&self) -> usize {
        self.trajectory.stats.accepted_steps
    }

    /// Wall-clock time of the integration (s).
    #[getter]
    fn wall_time(&self) -> f64 {
        self.trajectory.wall_time
    }

    /// The scenario that was run.
    #[getter]
    fn scenario(&self) -> PyScenario {
        PyScenario {
            inner: self.resolved.scenario.clone(),
        }
    }

    /// Mean forward speed (m/s, along `x`), climb rate (m/s, `-z`) and the span (s) over
    /// the samples with `t >= t_from` (s): `{"forward_speed", "climb_rate", "duration"}`.
    #[pyo3(signature = (t_from = None))]
    fn summary<'py>(&self, py: Python<'py>, t_from: Option<f64>) -> PyResult<Bound<'py, PyDict>> {
        let s = self
            .trajectory
            .summary_from(t_from.unwrap_or(f64::NEG_INFINITY));
        let d = PyDict::new(py);
        d.set_item("forward_speed", s.forward_speed)?;
        d.set_item("climb_rate", s.climb_rate)?;
        d.set_item("duration", s.duration)?;
        Ok(d)
    }

    /// Writes the files of `danaus simulate` into `dir` (published together, or not at
    /// all): `trajectory.csv`, `trajectory.mcap`, `scenario.toml`, `manifest.json`, and
    /// the figures when `figures`. Returns the paths written. Figures that cannot be drawn
    /// are warnings (Python `warnings.warn`), not errors.
    ///
    /// Raises `WriteError`.
    #[pyo3(signature = (dir, figures = false))]
    fn write(&self, py: Python<'_>, dir: PathBuf, figures: bool) -> PyResult<Vec<PathBuf>> {
        let mut warnings = Vec::new();
        let written = py
            .detach(|| {
                danaus::output::write_run(
                    &dir,
                    &self.resolved,
                    &self.trajectory,
                    figures,
                    &mut |w| warnings.push(w),
                )
            })
            .py()?;
        crate::warn_all(py, &warnings)?;
        Ok(written)
    }
}
