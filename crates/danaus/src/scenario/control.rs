//! The scenario's `[control]` table: how `danaus fly` updates the kinematic parameters at
//! the wingbeat starts (`[control.update]`) and whether it flies on the estimates of a
//! Kalman filter fed by noisy, delayed sensors (`[control.estimation]`). Every key has a
//! default, and the defaults are the loop `danaus fly` flew before these tables: the jump
//! on the true state. Unknown keys are rejected.
//!
//! ```toml
//! [control.update]
//! mode = "blend"                 # or "jump" (default): the parameters switch at once
//! fraction = 0.25                # blend length as a fraction of the new wingbeat, (0, 1]
//!
//! [control.estimation]
//! estimate = true                # fly on the filter's estimate (default false: the true state)
//! delay_wingbeats = 0.5          # measurement delay (wingbeats, fractional allowed; default 0)
//! [control.estimation.sensors]
//! seed = 7                       # the noise's seed (default 0)
//! [control.estimation.sensors.rate_gyro]
//! noise_std = 0.02               # rad/s; also enabled, bias_std
//! [control.estimation.sensors.attitude]
//! noise_std = 3.5e-3             # rad; also enabled
//! [control.estimation.sensors.velocity]
//! frame = "ground"               # or "air"; also enabled, noise_std (m/s)
//! [control.estimation.filter]
//! process_std = [1e-4, 1e-2, 1e-4]
//! initial_std = [0.01, 0.5, 0.01]
//!
//! [control.robustness]           # fly a perturbed insect, design on the nominal one
//! mass = 1.1                     # every mass x 1.1 (default 1); also wing_area, aero
//! wind = [0.2, 0.0, 0.0]         # m/s, F_I NED, met in flight only (default zero)
//! ```
//!
//! `[control.robustness]` is a [`Mismatch`] (what each factor scales:
//! [`crate::control::robustness`]); `--mismatch` replaces it.
//!
//! The sensor and filter tables are danaus-control's [`SensorOptions`] and
//! [`FilterOptions`] (their defaults: `docs/control-estimation.md`).

use danaus_control::{
    ControlError, EstimationOptions, FilterOptions, SensorOptions, UpdateMode, UpdateOptions,
};
use serde::{Deserialize, Serialize};

use crate::control::mismatch::Mismatch;
use crate::error::Result;

/// `[control]`: the update and the estimation of `danaus fly`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlOptions {
    /// `[control.update]`.
    pub update: UpdateTable,
    /// `[control.estimation]`.
    pub estimation: EstimationTable,
    /// `[control.robustness]`: the insect flown against the one designed on (default
    /// nominal).
    pub robustness: Mismatch,
}

/// `[control.update]`: danaus-control's [`UpdateOptions`] with the jump as the default
/// mode (the command line's behaviour before the smooth update).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UpdateTable {
    /// `"jump"` (default) or `"blend"`.
    pub mode: UpdateMode,
    /// The blend length as a fraction of the new wingbeat's period, in `(0, 1]` (default
    /// [`danaus_control::update::DEFAULT_BLEND_FRACTION`]); ignored by the jump.
    pub fraction: f64,
}

impl Default for UpdateTable {
    fn default() -> Self {
        Self {
            mode: UpdateMode::Jump,
            fraction: danaus_control::update::DEFAULT_BLEND_FRACTION,
        }
    }
}

impl UpdateTable {
    /// danaus-control's options.
    pub fn options(&self) -> UpdateOptions {
        UpdateOptions {
            mode: self.mode,
            fraction: self.fraction,
        }
    }
}

/// `[control.estimation]`: the sensors, their delay and the filter, and whether the loop
/// flies on the filter's estimate.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EstimationTable {
    /// Fly on the Kalman estimate (default false: on the true state; `--estimate`).
    pub estimate: bool,
    /// The measurement delay in wingbeats, whole or not, in `[0, 64]` (default 0;
    /// `--delay`); only with `estimate`.
    pub delay_wingbeats: f64,
    /// `[control.estimation.sensors]`.
    pub sensors: SensorOptions,
    /// `[control.estimation.filter]`.
    pub filter: FilterOptions,
}

impl EstimationTable {
    /// danaus-control's options.
    pub fn options(&self) -> EstimationOptions {
        EstimationOptions {
            sensors: self.sensors,
            filter: self.filter,
            delay_wingbeats: self.delay_wingbeats,
        }
    }
}

/// A danaus-control error about `field` of a table as one line naming the scenario key
/// `prefix.field`.
pub(crate) fn keyed(prefix: &str, e: ControlError) -> String {
    match e {
        ControlError::InvalidInput { field, reason } => format!("{prefix}.{field}: {reason}"),
        other => format!("{prefix}: {other}"),
    }
}

impl ControlOptions {
    /// Whether every key is at its default (the table is then not written).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Checks the values serde cannot: the blend fraction, the sensors' levels, the
    /// filter's tuning, the delay, and a delay without the filter.
    ///
    /// # Errors
    /// One line naming the key, e.g. `control.estimation.delay_wingbeats: ...`.
    pub fn validate(&self) -> std::result::Result<(), String> {
        self.update
            .options()
            .validate()
            .map_err(|e| keyed("control", e))?;
        // The library names its fields from the estimation options down.
        self.estimation
            .options()
            .validate()
            .map_err(|e| keyed("control.estimation", e))?;
        if !self.estimation.estimate && self.estimation.delay_wingbeats != 0.0 {
            return Err(format!(
                "control.estimation.delay_wingbeats: a delay of {} wingbeats needs the filter \
                 (control.estimation.estimate = true or --estimate): the delay is the sensors'",
                self.estimation.delay_wingbeats
            ));
        }
        self.robustness
            .validate()
            .map_err(|m| format!("control.robustness.{m}"))
    }
}

/// `--delay`: a finite number of wingbeats in `[0, 64]`.
///
/// # Errors
/// The value named, as one line.
pub fn parse_delay(s: &str) -> std::result::Result<f64, String> {
    let max = danaus_control::estimation::MAX_DELAY_WINGBEATS;
    match s.trim().parse::<f64>() {
        Ok(d) if d.is_finite() && (0.0..=max).contains(&d) => Ok(d),
        _ => Err(format!(
            "`{s}` is not a number of wingbeats in [0, {max}] (fractional allowed)"
        )),
    }
}

/// `--update`: `blend` or `jump`.
///
/// # Errors
/// The value named, as one line.
pub fn parse_update_mode(s: &str) -> std::result::Result<UpdateMode, String> {
    match s {
        "blend" => Ok(UpdateMode::Blend),
        "jump" => Ok(UpdateMode::Jump),
        other => Err(format!("`{other}` is not blend or jump")),
    }
}

/// The update and estimation of one flight: the scenario's `[control]` with the command
/// line's `--update`, `--delay` and `--estimate` over it.
///
/// # Errors
/// [`crate::Error::Invalid`] naming `--delay` when a delay is asked without the filter;
/// the validation of [`ControlOptions::validate`] naming the key.
pub fn with_flags(
    scenario: &ControlOptions,
    update: Option<UpdateMode>,
    delay: Option<f64>,
    estimate: bool,
) -> Result<ControlOptions> {
    let mut c = *scenario;
    if let Some(m) = update {
        c.update.mode = m;
    }
    c.estimation.estimate |= estimate;
    if let Some(d) = delay {
        if !c.estimation.estimate {
            return Err(crate::Error::Invalid(format!(
                "--delay {d}: a delay needs the filter (--estimate): the delay is the sensors'"
            )));
        }
        c.estimation.delay_wingbeats = d;
    }
    c.validate().map_err(crate::Error::Invalid)?;
    Ok(c)
}
