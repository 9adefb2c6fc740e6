//! The [`integrate`] driver.

use super::fixed::{crouch_grossman3_step, rkmk4_step};
use super::options::{IntegratorOptions, Method, Observer, Stats};
use super::rk::check_state;
use super::{IntegrationError, LieOde, State};

/// The states at the output times and the work statistics.
#[derive(Debug, Clone)]
pub struct Solution<const K: usize, const M: usize> {
    /// The output times, as requested.
    pub times: Vec<f64>,
    /// The state at each output time.
    pub states: Vec<State<K, M>>,
    /// Work statistics.
    pub stats: Stats,
}

impl<const K: usize, const M: usize> Solution<K, M> {
    /// The state at the last output time, if any.
    pub fn last(&self) -> Option<&State<K, M>> {
        self.states.last()
    }
}

/// Integrates `ode` from `(t0, y0)` and returns the states at `output_times`
/// (non-decreasing, each `>= t0`; `t0` itself may appear and returns `y0`).
///
/// Example: a rotation at constant body rate.
/// ```
/// use danaus_dynamics::integrate::{integrate, IntegratorOptions, RhsError, State, Tangent};
/// use danaus_lie::Vec3;
/// let spin = |_t: f64, _y: &State<1, 0>| -> Result<Tangent<1, 0>, RhsError> {
///     Ok(Tangent::new([Vec3::new(0.0, 0.0, 1.0)], Default::default()))
/// };
/// let sol = integrate(&spin, 0.0, &State::identity(), &[1.0], &IntegratorOptions::default())?;
/// let r = sol.states[0].rotations[0];
/// assert!((r[(1, 0)] - 1f64.sin()).abs() < 1e-12);
/// # Ok::<(), danaus_dynamics::integrate::IntegrationError>(())
/// ```
///
/// # Errors
/// As [`integrate_observed`].
pub fn integrate<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    ode: &O,
    t0: f64,
    y0: &State<K, M>,
    output_times: &[f64],
    options: &IntegratorOptions,
) -> Result<Solution<K, M>, IntegrationError> {
    let mut states = Vec::with_capacity(output_times.len());
    let stats = integrate_observed(ode, t0, y0, output_times, options, &mut |_t,
                                                                             y: &State<
        K,
        M,
    >| {
        states.push(*y)
    })?;
    Ok(Solution {
        times: output_times.to_vec(),
        states,
        stats,
    })
}

/// Like [`integrate`], but hands each output state to `observer` instead of storing it,
/// and returns only the statistics. On error the observer has seen every output time
/// before the failure.
///
/// # Errors
/// [`IntegrationError::InvalidInput`] for bad options or output times, or a fixed step
/// `h` (adaptive: `h_max`) that needs more than `max_steps` steps to the last output
/// time ([`IntegratorOptions::check_span`], before any step is taken);
/// [`IntegrationError::Rhs`] when the right-hand side fails, [`IntegrationError::NonFinite`]
/// when the state stops being finite, [`IntegrationError::StepSizeUnderflow`],
/// [`IntegrationError::MaxStepsExceeded`] or [`IntegrationError::StepTooLarge`] when the
/// step control gives up; each names the time.
pub fn integrate_observed<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    ode: &O,
    t0: f64,
    y0: &State<K, M>,
    output_times: &[f64],
    options: &IntegratorOptions,
    observer: &mut dyn Observer<K, M>,
) -> Result<Stats, IntegrationError> {
    options.validate()?;
    validate_times(t0, output_times)?;
    if let Some(&t_end) = output_times.last() {
        options.check_span(t_end - t0)?;
    }
    check_state(t0, y0, "initial state")?;
    match options.method {
        Method::Dopri5 => {
            super::dopri5::integrate_adaptive(ode, t0, y0, output_times, options, observer)
        }
        m => integrate_fixed(ode, t0, y0, output_times, options, m, observer),
    }
}

/// Checks that the output times are finite, `>= t0` and non-decreasing.
fn validate_times(t0: f64, output_times: &[f64]) -> Result<(), IntegrationError> {
    if !t0.is_finite() {
        return Err(IntegrationError::InvalidInput {
            field: "t0".into(),
            reason: format!("{t0} is not finite"),
        });
    }
    let mut prev = t0;
    for (i, &t) in output_times.iter().enumerate() {
        if !t.is_finite() || t < prev {
            return Err(IntegrationError::InvalidInput {
                field: format!("output_times[{i}]"),
                reason: format!(
                    "{t} is not finite or is before the previous time {prev} \
                     (output times must be non-decreasing and >= t0)"
                ),
            });
        }
        prev = t;
    }
    Ok(())
}

/// Fixed-step integration: between consecutive output times the interval is split into
/// `ceil(dt / h)` equal steps, so every output time is hit exactly and the steps are
/// uniform when the output spacing is a multiple of `h`.
fn integrate_fixed<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    ode: &O,
    t0: f64,
    y0: &State<K, M>,
    output_times: &[f64],
    options: &IntegratorOptions,
    method: Method,
    observer: &mut dyn Observer<K, M>,
) -> Result<Stats, IntegrationError> {
    let h_nominal = options.h.unwrap_or(f64::NAN);
    let mut stats = Stats::default();
    let mut t = t0;
    let mut y = *y0;
    for &t_out in output_times {
        let span = t_out - t;
        if span > 0.0 {
            // The 1e-9 guards against ceil(3.0000000000000004) = 4 from round-off.
            let n = ((span / h_nominal) * (1.0 - 1e-9)).ceil().max(1.0);
            if stats.accepted_steps as f64 + n > options.max_steps as f64 {
                let done = options.max_steps - stats.accepted_steps;
                let h = span / n;
                // Take the steps that remain, then report where we stopped.
                let mut ti = t;
                for i in 0..done {
                    y = fixed_step(ode, method, ti, &y, h, &mut stats)?;
                    ti = t + (i + 1) as f64 * h;
                }
                return Err(IntegrationError::MaxStepsExceeded {
                    t: ti,
                    max_steps: options.max_steps,
                });
            }
            let n = n as usize;
            let h = span / n as f64;
            for i in 0..n {
                let ti = t + i as f64 * h;
                let hi = if i + 1 == n { t_out - ti } else { h };
                y = fixed_step(ode, method, ti, &y, hi, &mut stats)?;
                check_state(ti + hi, &y, "state after step")?;
            }
            t = t_out;
        }
        observer.observe(t_out, &y);
    }
    Ok(stats)
}

/// One step of a fixed-step method.
fn fixed_step<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    ode: &O,
    method: Method,
    t: f64,
    y: &State<K, M>,
    h: f64,
    stats: &mut Stats,
) -> Result<State<K, M>, IntegrationError> {
    let out = match method {
        Method::Rkmk4 => rkmk4_step(ode, t, y, h, stats),
        Method::CrouchGrossman3 => crouch_grossman3_step(ode, t, y, h, stats),
        Method::Dopri5Fixed | Method::Dopri5 => {
            super::dopri5::dopri5_step(ode, t, y, h, stats).map(|s| s.state)
        }
    }?;
    stats.accepted_steps += 1;
    Ok(out)
}
