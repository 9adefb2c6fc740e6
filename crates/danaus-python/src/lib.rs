//! # danaus-python
//!
//! The `danaus` Python package's native module `danaus._danaus` (pyo3, stable ABI for
//! Python >= 3.9): the facade's scenarios, simulations, motion capture, morphology,
//! aerodynamics and analyses, with numpy arrays in and out. The Python package
//! (`python/danaus/`) re-exports it and adds type stubs; `README.md` is its manual.
//!
//! - [`errors`]: the `danaus.DanausError` hierarchy (one class per kind of
//!   [`danaus::Error`], the command line's one-line messages).
//! - [`scenario`]: `danaus.Scenario` (TOML data, attribute access, pickling).
//! - [`trajectory`]: `danaus.Trajectory` (the `trajectory.csv` columns as arrays).
//! - [`mocap`]: `danaus.mocap.process` (a trial -> per-frame columns, stroke plane, fit).
//! - [`morphology`]: `danaus.Morphology` (Table 1, the mass model).
//! - [`aero`]: `danaus.aero.QuasiSteady` (one wing's load at arrays of states).
//! - [`analysis`]: `danaus.floquet`, `danaus.abdomen_study`.
//! - [`sweep`]: the pieces of `danaus.sweep` (`SweepSpec`, `SweepPoint`, `SweepResult`).
//! - [`trim`]: `danaus.control.trim` (`TrimResult`: `trim.json`, the trimmed kinematics
//!   and scenario, `write` as `danaus trim`).
//! - [`command`]: `danaus.control.fly_command` (a command profile on (62), `command.json`).
//! - [`fly`]: `danaus.control.fly` (`Flight`: the per-wingbeat log of `wingbeats.csv`,
//!   the trajectory, `closed_loop.json`).
//! - [`gym`]: `danaus.gym`'s engine (`WingbeatBatch`: (62) flights about a trim stepped a
//!   wingbeat per action without the GIL).
//! - [`monte_carlo`]: the pieces of `danaus.control.monte_carlo` (`MonteCarloRun`,
//!   `MonteCarloResult`: `monte_carlo.csv`).
//! - [`loads`]: `danaus.loads` (`TetheredLoads`: `loads.json`, the series of `loads.csv`).
//! - [`identify`]: `danaus.identify` (`identify.json` as a dict; `danaus identify`).
//! - [`json`]: the facade's JSON reports as dicts with numpy arrays.
//! - [`bench`]: the pure-Rust timings of `bench/bench.py`.
//!
//! Every long call releases the GIL (`Python::detach`), so threads and Dask workers run
//! in parallel.

pub mod aero;
pub mod analysis;
pub mod arrays;
pub mod bench;
pub mod command;
pub mod errors;
pub mod fly;
pub mod gym;
pub mod identify;
pub mod json;
pub mod loads;
pub mod mocap;
pub mod monte_carlo;
pub mod morphology;
pub mod scenario;
pub mod sweep;
pub mod trajectory;
pub mod trim;

use pyo3::prelude::*;

/// Issues every warning of `warnings` as a Python `UserWarning`.
pub(crate) fn warn_all(py: Python<'_>, warnings: &[String]) -> PyResult<()> {
    let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
    for w in warnings {
        let message = std::ffi::CString::new(w.replace('\0', " "))?;
        PyErr::warn(py, &category, &message, 1)?;
    }
    Ok(())
}

/// The native module `danaus._danaus`.
#[pymodule]
fn _danaus(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<trajectory::PyTrajectory>()?;
    m.add_class::<morphology::PyMorphology>()?;
    m.add_class::<aero::PyQuasiSteady>()?;
    m.add_class::<mocap::PyMocapResult>()?;
    m.add_function(wrap_pyfunction!(mocap::process, m)?)?;
    m.add_function(wrap_pyfunction!(mocap::write_synthetic_trial, m)?)?;
    m.add_function(wrap_pyfunction!(mocap::convert, m)?)?;
    m.add_class::<analysis::PyFloquetResult>()?;
    m.add_class::<analysis::PyAbdomenStudy>()?;
    m.add_class::<sweep::PySweepSpec>()?;
    m.add_class::<sweep::PySweepPoint>()?;
    m.add_class::<sweep::PySweepResult>()?;
    m.add_function(wrap_pyfunction!(analysis::floquet, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::abdomen_study, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::run_sweep_parallel, m)?)?;
    m.add_class::<trim::PyTrimResult>()?;
    m.add_class::<fly::PyFlight>()?;
    m.add_function(wrap_pyfunction!(trim::trim, m)?)?;
    m.add_function(wrap_pyfunction!(fly::fly, m)?)?;
    m.add_function(wrap_pyfunction!(command::fly_command, m)?)?;
    m.add_class::<gym::PyWingbeatBatch>()?;
    m.add_class::<monte_carlo::PyMonteCarloRun>()?;
    m.add_class::<monte_carlo::PyMonteCarloResult>()?;
    m.add_class::<loads::PyTetheredLoads>()?;
    m.add_function(wrap_pyfunction!(loads::loads, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add_function(wrap_pyfunction!(bench::simulate_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(bench::wing_load_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(bench::fly_seconds, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use pyo3::prelude::*;

    #[pyfunction]
    fn panics() -> usize {
        let empty: Vec<usize> = Vec::new();
        empty[1]
    }

    /// A Rust panic inside a function called from Python is a Python exception
    /// (`pyo3_runtime.PanicException`), not an abort of the interpreter: Python code
    /// catches it and goes on. (Caught in Python: pyo3 resumes the panic when Rust
    /// fetches a PanicException itself.)
    #[test]
    fn a_panic_becomes_a_python_exception() {
        Python::initialize();
        Python::attach(|py| {
            let locals = pyo3::types::PyDict::new(py);
            locals
                .set_item("f", wrap_pyfunction!(panics, py).unwrap())
                .unwrap();
            py.run(
                c"try:\n    f()\nexcept BaseException as e:\n    name, msg = type(e).__name__, str(e)\n",
                None,
                Some(&locals),
            )
            .unwrap();
            let name: String = locals.get_item("name").unwrap().unwrap().extract().unwrap();
            let msg: String = locals.get_item("msg").unwrap().unwrap().extract().unwrap();
            assert_eq!(name, "PanicException");
            assert!(msg.contains("index out of bounds"), "{msg}");
        });
    }

    /// Each kind of facade error is raised as its class, which is a DanausError, with
    /// the command line's one-line message.
    #[test]
    fn errors_become_their_classes() {
        Python::initialize();
        Python::attach(|py| {
            let e = danaus::Error::Scenario {
                origin: "s.toml".into(),
                message: "line 3, column 1: unknown field `velocty`".into(),
            };
            let py_err = crate::errors::to_py(&e);
            assert!(py_err.is_instance_of::<crate::errors::ScenarioError>(py));
            assert!(py_err.is_instance_of::<crate::errors::DanausError>(py));
            assert_eq!(py_err.value(py).to_string(), e.to_string());
        });
    }
}
