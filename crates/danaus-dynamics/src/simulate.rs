//! Drivers: integrate a model with the Lie-group integrators and sample the whole vehicle
//! state with the derived outputs at the requested times.

use crate::config::{Configuration, Vec15, Velocity};
use crate::error::DynamicsError;
use crate::integrate::{IntegratorOptions, State, Stats, integrate};
use crate::models::Model;
use crate::multibody::DerivedOutputs;

/// The vehicle at one output time.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// `g = (x, R, Q_R, Q_L, Q_A)`.
    pub configuration: Configuration,
    /// `xi`.
    pub velocity: Velocity,
    /// `xi_dot`.
    pub acceleration: Vec15,
    /// Torques, powers, energies, momenta and loads.
    pub outputs: DerivedOutputs,
}

/// A sampled trajectory: the model states and the samples at the output times.
#[derive(Debug, Clone)]
pub struct Trajectory<const K: usize, const M: usize> {
    /// The model's own states at the output times.
    pub states: Vec<State<K, M>>,
    /// The whole vehicle with the derived outputs at the output times.
    pub samples: Vec<Sample>,
    /// Integrator statistics.
    pub stats: Stats,
}

/// Integrates `model` from `(t0, y0)` to each of `output_times` (non-decreasing, `>= t0`)
/// with `options`, and evaluates the derived outputs there.
///
/// # Errors
/// The integration's error (it names the time and the cause), or a failing evaluation.
pub fn simulate<const K: usize, const M: usize, O: Model<K, M>>(
    model: &O,
    t0: f64,
    y0: &State<K, M>,
    output_times: &[f64],
    options: &IntegratorOptions,
) -> Result<Trajectory<K, M>, DynamicsError> {
    let sol = integrate(model, t0, y0, output_times, options)?;
    let mut samples = Vec::with_capacity(sol.states.len());
    for (t, y) in sol.times.iter().zip(sol.states.iter()) {
        samples.push(sample(model, *t, y)?);
    }
    Ok(Trajectory {
        states: sol.states,
        samples,
        stats: sol.stats,
    })
}

/// The vehicle and its derived outputs at `(t, y)`.
///
/// # Errors
/// A failing evaluation.
pub fn sample<const K: usize, const M: usize, O: Model<K, M>>(
    model: &O,
    t: f64,
    y: &State<K, M>,
) -> Result<Sample, DynamicsError> {
    let e = model.evaluate(t, y)?;
    Ok(Sample {
        t,
        configuration: e.configuration,
        velocity: e.velocity,
        acceleration: e.acceleration,
        outputs: model.multibody().outputs(&e),
    })
}

/// `n + 1` equally spaced times from `t0` to `t1` inclusive.
pub fn linspace(t0: f64, t1: f64, n: usize) -> Vec<f64> {
    let n = n.max(1);
    (0..=n)
        .map(|k| t0 + (t1 - t0) * k as f64 / n as f64)
        .collect()
}
