//! The pure-Rust timings the benchmark (`bench/bench.py`) compares the Python calls
//! against: the same work, timed inside Rust without crossing into Python.

use std::time::Instant;

use pyo3::prelude::*;

use crate::aero::{Arr, PyQuasiSteady};
use crate::errors::IntoPyResult;
use crate::scenario::PyScenario;

/// The best of `repeats` wall times (s) of the facade's `simulate(&scenario)` in Rust
/// (resolve, integrate, record the samples), with the GIL released.
#[pyfunction]
#[pyo3(signature = (scenario, repeats = 5))]
pub fn simulate_seconds(
    py: Python<'_>,
    scenario: PyRef<'_, PyScenario>,
    repeats: usize,
) -> PyResult<f64> {
    let s = scenario.inner.clone();
    py.detach(|| {
        let mut best = f64::INFINITY;
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            let t = danaus::simulate(&s)?;
            best = best.min(start.elapsed().as_secs_f64());
            std::hint::black_box(t);
        }
        Ok(best)
    })
    .py()
}

/// The best of `repeats` wall times (s) of the pure-Rust loop of
/// `QuasiSteady.wing_load(side, attitude, angular_velocity)`: the states are read from
/// the arrays once, untimed; the timed part evaluates every load into the per-part
/// buffers the Python call hands to numpy without copying.
#[pyfunction]
#[pyo3(signature = (aero, side, attitude, angular_velocity, repeats = 5))]
pub fn wing_load_seconds(
    py: Python<'_>,
    aero: PyRef<'_, PyQuasiSteady>,
    side: &str,
    attitude: Arr<'_>,
    angular_velocity: Arr<'_>,
    repeats: usize,
) -> PyResult<f64> {
    let states = aero.states(
        side,
        &attitude,
        &angular_velocity,
        None,
        None,
        None,
        None,
        None,
        None,
        None,
    )?;
    let model: &PyQuasiSteady = &aero;
    Ok(py.detach(|| {
        let mut best = f64::INFINITY;
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            let parts = model.evaluate(&states);
            best = best.min(start.elapsed().as_secs_f64());
            std::hint::black_box(parts);
        }
        best
    }))
}

/// The best of `repeats` wall times (s) of the facade's `fly_trimmed` in Rust for
/// `wingbeats` wingbeats about `trim` with the command line's default options (LQR, the
/// default perturbation, the scenario's samples per wingbeat, kept in a `Vec` as
/// `danaus.control.fly` keeps them), with the GIL released.
#[pyfunction]
#[pyo3(signature = (trim, wingbeats, repeats = 5))]
pub fn fly_seconds(
    py: Python<'_>,
    trim: PyRef<'_, crate::trim::PyTrimResult>,
    wingbeats: usize,
    repeats: usize,
) -> PyResult<f64> {
    let options = crate::fly::FlyOptions {
        controller: "lqr",
        wingbeats,
        perturbation: crate::fly::perturbation_arg(None)?,
        gust: None,
        wind_sensing: "ground",
        success_velocity: danaus::control::FlyRequest::DEFAULT_SUCCESS_VELOCITY_MPS,
    };
    let samples = trim.resolved.scenario.output.samples_per_wingbeat as usize;
    let request = crate::fly::fly_request(&options, samples)?;
    let t: &crate::trim::PyTrimResult = &trim;
    py.detach(|| {
        let mut best = f64::INFINITY;
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            let mut kept = Vec::new();
            let flight = danaus::control::fly_trimmed(
                &t.resolved,
                &t.trimmed,
                &request,
                &mut |s| kept.push(*s),
                &mut |_| {},
            )?;
            best = best.min(start.elapsed().as_secs_f64());
            std::hint::black_box((flight, kept));
        }
        Ok(best)
    })
    .py()
}
