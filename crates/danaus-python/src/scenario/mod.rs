//! `danaus.Scenario`: one simulation run (the facade's [`danaus::Scenario`], TOML data
//! only), with attribute access to its main fields and pickling through its TOML text.

use std::path::PathBuf;

use danaus::analysis_core::abdomen::mode_name;
use danaus::dynamics::integrate::Method;
use danaus::kinematics::AbdomenMode;
use danaus::{Duration, KinematicsSource, ModelKind, MorphologySource, Scenario};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors::{IntoPyResult, InvalidInputError, ScenarioError};
use crate::trajectory::PyTrajectory;

pub use value::PyScenario;

pub mod value;

fn model_name(m: ModelKind) -> &'static str {
    m.name()
}

fn source_path(p: &std::path::Path) -> String {
    p.display().to_string()
}

#[pymethods]
impl PyScenario {
    /// The embedded default: the paper's Fig. 12 run (model (63), the authors' Fourier
    /// fits, `x(0) = 0`, `x_dot(0) = [1, 0, -0.3]` m/s NED, 5 wingbeats).
    #[staticmethod]
    fn default() -> Self {
        Self {
            inner: Scenario::monarch_default(),
        }
    }

    /// Reads a scenario TOML file; relative paths inside it resolve against its
    /// directory.
    ///
    /// Raises `ReadError` (missing file), `ScenarioError` (bad TOML, unknown key, bad
    /// value; the message names the line).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Ok(Self {
            inner: Scenario::load(&path).py()?,
        })
    }

    /// Parses scenario TOML text. `origin` names it in error messages; `base_dir` is the
    /// directory relative paths inside it resolve against (default: the working
    /// directory).
    ///
    /// Raises `ScenarioError`.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>", base_dir = None))]
    fn from_toml(text: &str, origin: &str, base_dir: Option<PathBuf>) -> PyResult<Self> {
        let mut inner = Scenario::from_toml_str(text, origin).py()?;
        inner.base_dir = base_dir;
        Ok(Self { inner })
    }

    /// The scenario as TOML text (`Scenario.from_toml(s.to_toml())` equals `s`).
    fn to_toml(&self) -> PyResult<String> {
        self.inner.to_toml_string().py()
    }

    /// Pickles through the TOML text and the base directory.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.borrow();
        let from_toml = py.get_type::<Self>().getattr("from_toml")?;
        let args = (
            this.inner.to_toml_string().py()?,
            "<pickle>",
            this.inner.base_dir.clone(),
        );
        PyTuple::new(
            py,
            [from_toml.into_any(), args.into_pyobject(py)?.into_any()],
        )
    }

    /// Two scenarios are equal when they write the same TOML and resolve relative paths
    /// against the same directory: what a pickle carries. (A scenario read from text also
    /// remembers which `[dynamics.aero]` keys its text wrote, which is not part of it.)
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Self>().is_ok_and(|o| {
            let o = &o.borrow().inner;
            o.base_dir == self.inner.base_dir
                && match (o.to_toml_string(), self.inner.to_toml_string()) {
                    (Ok(a), Ok(b)) => a == b,
                    _ => false,
                }
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, model={:?}, duration={})",
            self.inner.display_name(),
            model_name(self.inner.model),
            match self.inner.duration {
                Duration::Wingbeats(n) => format!("{n} wingbeats"),
                Duration::Seconds(s) => format!("{s} s"),
            }
        )
    }

    /// A copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    /// Simulates the scenario (releasing the GIL) and returns its `Trajectory`.
    ///
    /// A start outside the quasi-steady model's validity range (advance ratio, Reynolds
    /// number: `danaus::validity`, what `danaus simulate` prints) is a `UserWarning`.
    ///
    /// Raises `ReadError`, `MorphologyError`, `KinematicsError`, `MocapError` (files the
    /// scenario names), `DynamicsError`, `IntegrationError` (naming the time).
    fn simulate(&self, py: Python<'_>) -> PyResult<PyTrajectory> {
        let s = self.inner.clone();
        let (resolved, trajectory) = py
            .detach(move || -> danaus::Result<_> {
                let resolved = s.resolve()?;
                let t = danaus::simulate::simulate_resolved(&resolved, &mut |_| {})?;
                Ok((resolved, t))
            })
            .py()?;
        crate::warn_all(py, &danaus::validity::validity_warnings(&resolved))?;
        Ok(PyTrajectory::new(resolved, trajectory))
    }

    /// Short name (figure titles, file names), or None.
    #[getter]
    fn name(&self) -> Option<String> {
        self.inner.name.clone()
    }
    #[setter]
    fn set_name(&mut self, v: Option<String>) {
        self.inner.name = v;
    }

    /// Free text, or None.
    #[getter]
    fn description(&self) -> Option<String> {
        self.inner.description.clone()
    }
    #[setter]
    fn set_description(&mut self, v: Option<String>) {
        self.inner.description = v;
    }

    /// The equations of motion: `"prescribed-thorax"` (eq. 63), `"prescribed-wings"`
    /// (eq. 62) or `"full"` (eq. 57); aliases `"position"`, `"thorax"`, `"63"`, ... are
    /// accepted when set.
    #[getter]
    fn model(&self) -> &'static str {
        model_name(self.inner.model)
    }
    #[setter]
    fn set_model(&mut self, v: &str) -> PyResult<()> {
        let m: ModelKind = v
            .parse()
            .map_err(|e| ScenarioError::new_err(format!("model: {e}")))?;
        self.inner.model = m;
        Ok(())
    }

    /// `"monarch"` (the embedded Monarch of Table 1) or the path of a morphology TOML.
    #[getter]
    fn morphology(&self) -> String {
        match &self.inner.morphology {
            MorphologySource::Monarch => "monarch".into(),
            MorphologySource::File(p) => source_path(p),
        }
    }
    #[setter]
    fn set_morphology(&mut self, v: PathBuf) {
        self.inner.morphology = if v.as_os_str() == "monarch" {
            MorphologySource::Monarch
        } else {
            MorphologySource::File(v)
        };
    }

    /// Where the kinematics come from: `"monarch-paper"`, `"file:<path>"`,
    /// `"trial:<path>"` (fitted from a motion-capture trial) or `"inline"`. Set it with
    /// `"monarch-paper"`, `"file:<path>"` or `"trial:<path>"`.
    #[getter]
    fn kinematics(&self) -> String {
        match &self.inner.kinematics {
            KinematicsSource::MonarchPaper => "monarch-paper".into(),
            KinematicsSource::File(p) => format!("file:{}", source_path(p)),
            KinematicsSource::Trial(p) => format!("trial:{}", source_path(p)),
            KinematicsSource::Inline(_) => "inline".into(),
        }
    }
    #[setter]
    fn set_kinematics(&mut self, v: &str) -> PyResult<()> {
        self.inner.kinematics = if v == "monarch-paper" {
            KinematicsSource::MonarchPaper
        } else if let Some(p) = v.strip_prefix("file:") {
            KinematicsSource::File(p.into())
        } else if let Some(p) = v.strip_prefix("trial:") {
            KinematicsSource::Trial(p.into())
        } else {
            return Err(ScenarioError::new_err(format!(
                "kinematics: {v:?} is not \"monarch-paper\", \"file:<path>\" or \"trial:<path>\""
            )));
        };
        Ok(())
    }

    /// Abdomen override of the study of Fig. 13: `"measured"`, `"fixed"`, `"opposite"`,
    /// or None (the kinematics' own).
    #[getter]
    fn abdomen(&self) -> Option<&'static str> {
        self.inner.abdomen.map(mode_name)
    }
    #[setter]
    fn set_abdomen(&mut self, v: Option<&str>) -> PyResult<()> {
        self.inner.abdomen = match v {
            None => None,
            Some(s) => Some(
                s.parse::<AbdomenMode>()
                    .map_err(|e| ScenarioError::new_err(format!("abdomen: {e}")))?,
            ),
        };
        Ok(())
    }

    /// Duration in wingbeats, or None when it is given in seconds. Setting it replaces
    /// `seconds`.
    #[getter]
    fn wingbeats(&self) -> Option<f64> {
        match self.inner.duration {
            Duration::Wingbeats(n) => Some(n),
            Duration::Seconds(_) => None,
        }
    }
    #[setter]
    fn set_wingbeats(&mut self, v: f64) -> PyResult<()> {
        self.update(|s| {
            s.duration = Duration::Wingbeats(v);
            Ok(())
        })
    }

    /// Duration in seconds (s), or None when it is given in wingbeats. Setting it
    /// replaces `wingbeats`.
    #[getter]
    fn seconds(&self) -> Option<f64> {
        match self.inner.duration {
            Duration::Seconds(s) => Some(s),
            Duration::Wingbeats(_) => None,
        }
    }
    #[setter]
    fn set_seconds(&mut self, v: f64) -> PyResult<()> {
        self.update(|s| {
            s.duration = Duration::Seconds(v);
            Ok(())
        })
    }

    /// Output samples per wingbeat (1 to 10 000).
    #[getter]
    fn samples_per_wingbeat(&self) -> u32 {
        self.inner.output.samples_per_wingbeat
    }
    #[setter]
    fn set_samples_per_wingbeat(&mut self, v: u32) -> PyResult<()> {
        self.update(|s| {
            s.output.samples_per_wingbeat = v;
            Ok(())
        })
    }

    /// Start time `t0` (s).
    #[getter]
    fn initial_time(&self) -> f64 {
        self.inner.initial.time
    }
    #[setter]
    fn set_initial_time(&mut self, v: f64) -> PyResult<()> {
        self.update(|s| {
            s.initial.time = v;
            Ok(())
        })
    }

    /// Initial thorax position `x(t0)` (m, NED), a 3-tuple.
    #[getter]
    fn initial_position(&self) -> (f64, f64, f64) {
        let p = self.inner.initial.position;
        (p[0], p[1], p[2])
    }
    #[setter]
    fn set_initial_position(&mut self, v: [f64; 3]) -> PyResult<()> {
        self.update(|s| {
            s.initial.position = v;
            Ok(())
        })
    }

    /// Initial thorax velocity `x_dot(t0)` (m/s, NED), a 3-tuple.
    #[getter]
    fn initial_velocity(&self) -> (f64, f64, f64) {
        let v = self.inner.initial.velocity;
        (v[0], v[1], v[2])
    }
    #[setter]
    fn set_initial_velocity(&mut self, v: [f64; 3]) -> PyResult<()> {
        self.update(|s| {
            s.initial.velocity = v;
            Ok(())
        })
    }

    /// Initial thorax pitch (rad) for models (62) and (57), or None (the thorax law at
    /// `t0`).
    #[getter]
    fn initial_thorax_pitch(&self) -> Option<f64> {
        self.inner.initial.thorax_pitch
    }
    #[setter]
    fn set_initial_thorax_pitch(&mut self, v: Option<f64>) -> PyResult<()> {
        self.update(|s| {
            s.initial.thorax_pitch = v;
            Ok(())
        })
    }

    /// Gravity on (`[dynamics] gravity`).
    #[getter]
    fn gravity(&self) -> bool {
        self.inner.dynamics.gravity
    }
    #[setter]
    fn set_gravity(&mut self, v: bool) {
        self.inner.dynamics.gravity = v;
    }

    /// Aerodynamic forces on (`[dynamics] aerodynamics`).
    #[getter]
    fn aerodynamics(&self) -> bool {
        self.inner.dynamics.aerodynamics
    }
    #[setter]
    fn set_aerodynamics(&mut self, v: bool) {
        self.inner.dynamics.aerodynamics = v;
    }

    /// Uniform wind (m/s, NED), a 3-tuple.
    #[getter]
    fn wind(&self) -> (f64, f64, f64) {
        let w = self.inner.dynamics.wind;
        (w[0], w[1], w[2])
    }
    #[setter]
    fn set_wind(&mut self, v: [f64; 3]) -> PyResult<()> {
        self.update(|s| {
            s.dynamics.wind = v;
            Ok(())
        })
    }

    /// Integrator method: `"dopri5"` (adaptive, the default), `"rkmk4"`,
    /// `"dopri5_fixed"` or `"crouch_grossman3"` (fixed step `h`).
    #[getter]
    fn integrator(&self) -> &'static str {
        match self.inner.integrator.method {
            Method::Dopri5 => "dopri5",
            Method::Rkmk4 => "rkmk4",
            Method::Dopri5Fixed => "dopri5_fixed",
            Method::CrouchGrossman3 => "crouch_grossman3",
        }
    }

    /// Relative tolerance of the adaptive integrator.
    #[getter]
    fn rtol(&self) -> f64 {
        self.inner.integrator.rtol
    }
    #[setter]
    fn set_rtol(&mut self, v: f64) -> PyResult<()> {
        self.update(|s| {
            s.integrator.rtol = v;
            Ok(())
        })
    }

    /// Absolute tolerance of the adaptive integrator.
    #[getter]
    fn atol(&self) -> f64 {
        self.inner.integrator.atol
    }
    #[setter]
    fn set_atol(&mut self, v: f64) -> PyResult<()> {
        self.update(|s| {
            s.integrator.atol = v;
            Ok(())
        })
    }

    /// Directory that relative paths in the scenario resolve against, or None.
    #[getter]
    fn base_dir(&self) -> Option<PathBuf> {
        self.inner.base_dir.clone()
    }
    #[setter]
    fn set_base_dir(&mut self, v: Option<PathBuf>) {
        self.inner.base_dir = v;
    }
}

/// A scenario argument: a `Scenario`, a path to a scenario file, or None (the default).
pub fn scenario_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Scenario> {
    match obj {
        None => Ok(Scenario::monarch_default()),
        Some(o) if o.is_none() => Ok(Scenario::monarch_default()),
        Some(o) => {
            if let Ok(s) = o.cast::<PyScenario>() {
                return Ok(s.borrow().inner.clone());
            }
            match o.extract::<PathBuf>() {
                Ok(p) => Scenario::load(&p).py(),
                Err(_) => Err(InvalidInputError::new_err(format!(
                    "scenario: expected a Scenario, a path or None, got {}",
                    o.get_type().name()?
                ))),
            }
        }
    }
}

/// A model argument by name (`"prescribed-thorax"`, `"position"`, `"63"`, ...).
pub fn model_arg(name: &str) -> PyResult<ModelKind> {
    name.parse()
        .map_err(|e| PyValueError::new_err(format!("model: {e}")))
}
