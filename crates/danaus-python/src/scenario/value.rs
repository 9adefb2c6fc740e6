//! The value of `danaus.Scenario` (the facade's scenario), below its methods
//! ([`super`]) so that the types that hand a scenario back (a trajectory's `scenario`)
//! need not import the module that simulates it.

use danaus::Scenario;
use pyo3::prelude::*;

use crate::errors::IntoPyResult;

/// One simulation run: morphology, kinematics, model, initial condition, dynamics options,
/// duration, integrator and output sampling (the facade's scenario TOML, unknown keys
/// rejected). Attributes are checked when set: a value the scenario cannot hold raises
/// `ScenarioError` and leaves it unchanged.
///
/// Units: SI, vectors in the inertial NED frame, angles in radians unless the name ends in
/// `_deg`.
///
/// >>> s = danaus.Scenario.default()   # the paper's Fig. 12 run, model (63)
/// >>> s.wingbeats = 2
/// >>> t = s.simulate()
#[pyclass(name = "Scenario", module = "danaus", from_py_object)]
#[derive(Debug, Clone)]
pub struct PyScenario {
    /// The facade's scenario.
    pub inner: Scenario,
}

impl PyScenario {
    /// Applies `change` to a copy, validates it and keeps it only when valid.
    pub(super) fn update(
        &mut self,
        change: impl FnOnce(&mut Scenario) -> PyResult<()>,
    ) -> PyResult<()> {
        let mut s = self.inner.clone();
        change(&mut s)?;
        s.validate(s.display_name()).py()?;
        self.inner = s;
        Ok(())
    }
}
