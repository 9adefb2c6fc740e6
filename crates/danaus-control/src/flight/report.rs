//! The summary of a closed-loop flight (`closed_loop.json`) and what counts as a success:
//! the velocity, the attitude and the body rates over the last ten wingbeats together.

use serde::Serialize;

use super::WingbeatLog;

/// A flight whose wingbeat-start velocity error exceeds this (m/s, several times the
/// Monarch's flight speed) or whose attitude error exceeds [`DIVERGED_ATTITUDE_DEG`] has
/// diverged (tumbled): `danaus fly` stops it there, the learning environment terminates
/// it.
pub const DIVERGED_VELOCITY_MPS: f64 = 5.0;
/// See [`DIVERGED_VELOCITY_MPS`] (deg).
pub const DIVERGED_ATTITUDE_DEG: f64 = 90.0;

/// What a successful flight reaches over its last ten wingbeats: RMS errors at the
/// wingbeat starts below these, the velocity, the attitude and the body rates together.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SuccessTolerances {
    /// RMS of `|x_dot - x_dot*|` (m/s).
    pub velocity_mps: f64,
    /// RMS of `|log(R*^T R)|` (deg).
    pub attitude_deg: f64,
    /// RMS of `|Omega - Omega*|` (rad/s).
    pub rate_radps: f64,
}

impl SuccessTolerances {
    /// The velocity tolerance alone (the attitude and rates unbounded): success as
    /// [`ClosedLoopReport::new`] judged it before the attitude and the rates counted.
    pub fn velocity_only(velocity_mps: f64) -> Self {
        Self {
            velocity_mps,
            attitude_deg: f64::INFINITY,
            rate_radps: f64::INFINITY,
        }
    }
}

/// The summary the facade writes as `closed_loop.json`.
#[derive(Debug, Clone, Serialize)]
pub struct ClosedLoopReport {
    /// Moduli of the eigenvalues of `A - B K`, decreasing.
    pub closed_loop_multipliers: Vec<f64>,
    /// The largest of them.
    pub max_closed_loop_modulus: f64,
    /// RMS velocity error over the last ten wingbeats (m/s).
    pub velocity_error_rms_last10_mps: f64,
    /// RMS attitude error `|log(R*^T R)|` over the last ten wingbeats (deg).
    pub attitude_error_rms_last10_deg: f64,
    /// RMS body-rate error `|Omega - Omega*|` over the last ten wingbeats (rad/s).
    pub angular_velocity_error_rms_last10_radps: f64,
    /// The largest attitude error over the flight (deg).
    pub max_attitude_error_deg: f64,
    /// Whether any command was clipped by the bounds.
    pub parameters_saturated: bool,
    /// Closed loop stable and the last ten wingbeats within the tolerances (velocity,
    /// attitude and rates together, [`SuccessTolerances`]).
    pub success: bool,
}

impl ClosedLoopReport {
    /// The summary of a flight `log` with the closed-loop multiplier moduli; success
    /// means a stable closed loop and a final RMS velocity error below
    /// `success_velocity_mps` ([`Self::with_tolerances`] of
    /// [`SuccessTolerances::velocity_only`]).
    pub fn new(moduli: Vec<f64>, log: &[WingbeatLog], success_velocity_mps: f64) -> Self {
        Self::with_tolerances(
            moduli,
            log,
            &SuccessTolerances::velocity_only(success_velocity_mps),
        )
    }

    /// The summary of a flight `log` with the closed-loop multiplier moduli; success
    /// means a stable closed loop and RMS velocity, attitude and rate errors over the last
    /// ten wingbeats each below its tolerance.
    pub fn with_tolerances(
        moduli: Vec<f64>,
        log: &[WingbeatLog],
        tolerances: &SuccessTolerances,
    ) -> Self {
        let last = &log[log.len().saturating_sub(10)..];
        let rms = |f: &dyn Fn(&WingbeatLog) -> f64| {
            if last.is_empty() {
                0.0
            } else {
                (last.iter().map(|l| f(l).powi(2)).sum::<f64>() / last.len() as f64).sqrt()
            }
        };
        let v = rms(&|l| l.velocity_error);
        let a = rms(&|l| l.attitude_error_deg);
        let w = rms(&|l| l.angular_velocity_error);
        let max_mod = moduli.iter().copied().fold(0.0, f64::max);
        let within = |e: f64, tol: f64| e.is_finite() && e < tol;
        Self {
            max_closed_loop_modulus: max_mod,
            closed_loop_multipliers: moduli,
            velocity_error_rms_last10_mps: v,
            attitude_error_rms_last10_deg: a,
            angular_velocity_error_rms_last10_radps: w,
            max_attitude_error_deg: log.iter().map(|l| l.attitude_error_deg).fold(0.0, f64::max),
            parameters_saturated: log.iter().any(|l| l.saturated),
            success: max_mod < 1.0
                && within(v, tolerances.velocity_mps)
                && within(a, tolerances.attitude_deg)
                && within(w, tolerances.rate_radps),
        }
    }
}
