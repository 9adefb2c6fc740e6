//! Options, statistics and observers of the integrators: the data shared by the driver
//! and the methods (its own module, so that neither imports the other).

use serde::{Deserialize, Serialize};

use super::IntegrationError;
use super::State;

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Adaptive Dormand-Prince 5(4) in Munthe-Kaas form, with dense output (the default).
    #[default]
    Dopri5,
    /// Fixed-step RKMK4: classical RK4 in Munthe-Kaas form; needs `h`.
    Rkmk4,
    /// Fixed-step Dormand-Prince (the fifth-order solution, no error control); needs `h`.
    /// Meant for convergence studies.
    Dopri5Fixed,
    /// Fixed-step third-order Crouch-Grossman method; needs `h`. For comparison.
    CrouchGrossman3,
}

impl Method {
    /// `true` for the methods that take a fixed step `h`.
    pub fn is_fixed_step(self) -> bool {
        !matches!(self, Method::Dopri5)
    }

    /// The global order of the method's (propagated) solution.
    pub fn order(self) -> u32 {
        match self {
            Method::Dopri5 | Method::Dopri5Fixed => 5,
            Method::Rkmk4 => 4,
            Method::CrouchGrossman3 => 3,
        }
    }
}

/// The largest `max_steps` accepted: 1e8 steps, a run of 1e5 wingbeats (the facade's
/// longest scenario) at 1000 steps per wingbeat, five times what Dormand-Prince takes
/// at the default tolerances on the Monarch. At 10 to 30 us per step of the cheapest
/// model that is already 0.3 to 0.8 hours of computation for one integration; a larger
/// limit only delays the report of a run that cannot finish.
pub const MAX_STEPS_LIMIT: usize = 100_000_000;

/// Integration options. Serde (TOML/JSON) round-trips; unknown fields are rejected and
/// missing ones take the [`Default`] values: Dormand-Prince 5(4) with `rtol = 1e-8`,
/// `atol = 1e-10`, the one default of every Danaus command (a scenario without
/// `[integrator]` gets exactly this).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorOptions {
    /// The method (default [`Method::Dopri5`]).
    pub method: Method,
    /// Relative tolerance of the adaptive method (default 1e-8; 0 or at least 1e-14, the
    /// round-off limit).
    pub rtol: f64,
    /// Absolute tolerance of the adaptive method (default 1e-10).
    pub atol: f64,
    /// The step of a fixed-step method (required there), or the first trial step of the
    /// adaptive method (`None`: chosen automatically).
    pub h: Option<f64>,
    /// The smallest step the adaptive method may take before it reports
    /// [`IntegrationError::StepSizeUnderflow`] (default 0: only the round-off limit
    /// `|t| * 1e-14` of the time variable applies).
    pub h_min: f64,
    /// The largest step of the adaptive method (`None`: unlimited).
    pub h_max: Option<f64>,
    /// The largest number of steps, accepted plus rejected, before
    /// [`IntegrationError::MaxStepsExceeded`] (default 1 000 000, at most
    /// [`MAX_STEPS_LIMIT`]). A fixed step `h` (or the adaptive method's `h_max`) that needs
    /// more steps than this over the output span is refused before the first step.
    pub max_steps: usize,
}

impl Default for IntegratorOptions {
    fn default() -> Self {
        Self {
            method: Method::Dopri5,
            rtol: 1e-8,
            atol: 1e-10,
            h: None,
            h_min: 0.0,
            h_max: None,
            max_steps: 1_000_000,
        }
    }
}

impl IntegratorOptions {
    /// Fixed-step options for `method` with step `h`.
    pub fn fixed(method: Method, h: f64) -> Self {
        Self {
            method,
            h: Some(h),
            ..Self::default()
        }
    }

    /// Adaptive Dormand-Prince options with the given tolerances.
    pub fn adaptive(rtol: f64, atol: f64) -> Self {
        Self {
            method: Method::Dopri5,
            rtol,
            atol,
            ..Self::default()
        }
    }

    /// Checks every field, naming the first bad one.
    ///
    /// # Errors
    /// [`IntegrationError::InvalidInput`] naming the field and why it is bad.
    pub fn validate(&self) -> Result<(), IntegrationError> {
        let bad = |field: &str, reason: String| {
            Err(IntegrationError::InvalidInput {
                field: field.to_string(),
                reason,
            })
        };
        if self.method.is_fixed_step() {
            match self.h {
                None => {
                    return bad(
                        "h",
                        format!("the fixed-step method {:?} needs a step size", self.method),
                    );
                }
                Some(h) if !(h.is_finite() && h > 0.0) => {
                    return bad("h", format!("step size {h} is not positive and finite"));
                }
                _ => {}
            }
        } else {
            if !(self.rtol.is_finite() && self.rtol >= 0.0) {
                return bad(
                    "rtol",
                    format!("{} is not a non-negative number", self.rtol),
                );
            }
            if !(self.atol.is_finite() && self.atol >= 0.0) {
                return bad(
                    "atol",
                    format!("{} is not a non-negative number", self.atol),
                );
            }
            if self.rtol == 0.0 && self.atol == 0.0 {
                return bad("rtol", "rtol and atol are both zero".to_string());
            }
            if self.rtol > 0.0 && self.rtol < 1e-14 {
                return bad(
                    "rtol",
                    format!("{} is below the round-off limit 1e-14", self.rtol),
                );
            }
            if let Some(h) = self.h
                && !(h.is_finite() && h > 0.0)
            {
                return bad("h", format!("initial step {h} is not positive and finite"));
            }
        }
        if !(self.h_min.is_finite() && self.h_min >= 0.0) {
            return bad(
                "h_min",
                format!("{} is not a non-negative number", self.h_min),
            );
        }
        if let Some(h_max) = self.h_max
            && !(h_max > 0.0 && h_max >= self.h_min)
        {
            return bad(
                "h_max",
                format!("{h_max} is not positive or is below h_min = {}", self.h_min),
            );
        }
        if self.max_steps == 0 {
            return bad("max_steps", "must be at least 1".to_string());
        }
        if self.max_steps > MAX_STEPS_LIMIT {
            return bad(
                "max_steps",
                format!("{} is above the limit {MAX_STEPS_LIMIT}", self.max_steps),
            );
        }
        Ok(())
    }

    /// The fewest steps the options take over `span` seconds: `span / h` for a
    /// fixed-step method, `span / h_max` for the adaptive one with a largest step
    /// (`None` without one: its step count is found only by running it).
    pub fn min_steps(&self, span: f64) -> Option<f64> {
        let h = if self.method.is_fixed_step() {
            self.h
        } else {
            self.h_max
        }?;
        // The driver's own rounding: 1e-9 keeps ceil(3.0000000000000004) at 3.
        Some(((span / h) * (1.0 - 1e-9)).ceil())
    }

    /// Checks that [`Self::min_steps`] over `span` is within `max_steps`, so that a run
    /// that must exceed the limit is refused before its first step rather than after
    /// `max_steps` of them.
    ///
    /// # Errors
    /// [`IntegrationError::InvalidInput`] naming `h` (fixed step) or `h_max`.
    pub fn check_span(&self, span: f64) -> Result<(), IntegrationError> {
        match self.min_steps(span) {
            Some(n) if n > self.max_steps as f64 => Err(IntegrationError::InvalidInput {
                field: if self.method.is_fixed_step() {
                    "h"
                } else {
                    "h_max"
                }
                .to_string(),
                reason: format!(
                    "a step of at most {:e} s needs {n:e} steps over the {span:e} s span, \
                     above max_steps = {}",
                    if self.method.is_fixed_step() {
                        self.h
                    } else {
                        self.h_max
                    }
                    .unwrap_or(f64::NAN),
                    self.max_steps
                ),
            }),
            _ => Ok(()),
        }
    }
}

/// Work statistics of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Stats {
    /// Steps taken and kept.
    pub accepted_steps: usize,
    /// Steps rejected by the error control (adaptive method only).
    pub rejected_steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
}

/// Receives the state at each requested output time, in order (e.g. to record derived
/// quantities such as energies or loads without storing the states).
pub trait Observer<const K: usize, const M: usize> {
    /// Called once per output time `t` with the state there.
    fn observe(&mut self, t: f64, y: &State<K, M>);
}

impl<const K: usize, const M: usize, F: FnMut(f64, &State<K, M>)> Observer<K, M> for F {
    fn observe(&mut self, t: f64, y: &State<K, M>) {
        self(t, y)
    }
}
