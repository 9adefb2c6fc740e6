//! The smooth update and the estimation of `danaus fly`: the design chain of
//! danaus-control at a trim (`blended_sensitivities -> linearise_blended -> lqr_blended ->
//! SmoothController -> EstimatorDesign`, `docs/control-estimation.md`), the settings
//! [`FlyControl`] the scenario's `[control]` table and the flags `--update`, `--delay`,
//! `--estimate` give, their report in `closed_loop.json` and `estimation.csv`.
//!
//! With the default settings (the jump on the true state) the law is the one of
//! [`crate::control::design::design_at`] and no blended map is computed: the flight of the
//! command line before these settings, bit for bit.

use std::path::Path;

use danaus_control::update::NP2;
use danaus_control::{
    BlendedPlantOn, EstimationOptions, EstimatorDesign, SmoothController, Trim, UpdateMode,
    UpdateOptions, blended_sensitivities, linearise_blended, lqr_blended,
};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::control::design::{Controller, FLY_CONTROLS, design_at};
use crate::control::trim::Trimmed;
use crate::error::{Error, Result};
use crate::output::csv::{Cell, CsvTable};
use crate::resolve::Resolved;
use crate::scenario::ControlOptions;

/// `N = M + 3K` of a blended design of (62).
pub const N62: usize = 12;
/// `MA = M + N^2 + N NP2` of a blended design of (62).
pub const MA62: usize = 9 + 144 + 12 * NP2;
/// `N` of a blended design of (57).
pub const N57: usize = 30;
/// `MA` of a blended design of (57).
pub const MA57: usize = 18 + 900 + 30 * NP2;

/// How a flight updates its parameters and what it feeds the law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlyControl {
    /// The update at the wingbeat starts (default: the jump).
    pub update: UpdateOptions,
    /// The sensors, delay and filter the law is fed through; `None` (default): the true
    /// state.
    pub estimation: Option<EstimationOptions>,
}

impl Default for FlyControl {
    fn default() -> Self {
        Self {
            update: UpdateOptions::JUMP,
            estimation: None,
        }
    }
}

impl FlyControl {
    /// The settings of a scenario's `[control]` table (validated).
    pub fn of(control: &ControlOptions) -> Self {
        Self {
            update: control.update.options(),
            estimation: control
                .estimation
                .estimate
                .then(|| control.estimation.options()),
        }
    }

    /// Whether this is the jump on the true state (the command line's default).
    pub fn is_jump_on_state(&self) -> bool {
        self.update.mode == UpdateMode::Jump && self.estimation.is_none()
    }
}

/// `closed_loop.json`'s `estimation`: the settings flown and the filter's summary.
#[derive(Debug, Clone, Serialize)]
pub struct EstimationReport {
    /// The sensors, filter and delay (danaus-control's options).
    pub settings: EstimationOptions,
    /// The lag `L` after which a measurement arrives (wingbeats).
    pub lag_wingbeats: usize,
    /// When in the wingbeat the sensors are read (fraction; 0: the start).
    pub measurement_fraction: f64,
    /// The RMS over the wingbeats of `|estimate - truth|` of `(e, b)` (mixed units:
    /// m/s, rad/s, rad).
    pub estimation_error_rms: f64,
    /// The trace of the filter's covariance at the last wingbeat (mixed units squared).
    pub final_covariance_trace: f64,
}

/// One wingbeat of `estimation.csv`.
#[derive(Debug, Clone)]
pub struct EstimationRecord {
    /// The wingbeat index.
    pub wingbeat: usize,
    /// Its start time (s).
    pub t: f64,
    /// The true `(e_k, b)`.
    pub truth: Vec<f64>,
    /// The estimate the law used.
    pub estimate: Vec<f64>,
    /// The trace of its covariance.
    pub covariance_trace: f64,
}

impl EstimationRecord {
    /// The record of wingbeat `k` at `t`.
    pub fn new(
        k: usize,
        t: f64,
        truth: &DVector<f64>,
        estimate: &DVector<f64>,
        cov: &DMatrix<f64>,
    ) -> Self {
        Self {
            wingbeat: k,
            t,
            truth: truth.iter().copied().collect(),
            estimate: estimate.iter().copied().collect(),
            covariance_trace: cov.trace(),
        }
    }

    /// `|estimate - truth|`.
    pub fn error_norm(&self) -> f64 {
        self.truth
            .iter()
            .zip(&self.estimate)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
    }
}

/// The report of a flight's estimation records with `settings`.
pub fn estimation_report(
    settings: &EstimationOptions,
    records: &[EstimationRecord],
) -> EstimationReport {
    let (lag, delta) = settings.lag();
    let rms = if records.is_empty() {
        0.0
    } else {
        (records.iter().map(|r| r.error_norm().powi(2)).sum::<f64>() / records.len() as f64).sqrt()
    };
    EstimationReport {
        settings: *settings,
        lag_wingbeats: lag,
        measurement_fraction: if delta > 0.0 { 1.0 - delta } else { 0.0 },
        estimation_error_rms: rms,
        final_covariance_trace: records.last().map_or(0.0, |r| r.covariance_trace),
    }
}

/// The law, its multiplier moduli and the filter of a flight.
pub(crate) struct Design<const K: usize, const M: usize> {
    pub(crate) law: SmoothController<K, M>,
    pub(crate) moduli: Vec<f64>,
    pub(crate) filter: Option<EstimatorDesign<K, M>>,
}

/// The design of `control` at the trim `t` of `plant` (`N = M + 3K`,
/// `MA = M + N^2 + N NP2`): for the jump the law of [`design_at`] (`K_u = 0`), for the
/// blend the LQR of the blended map (`Q = I`, `R = I`; zero for `controller = none`)
/// with the multipliers of the map of `(e_k, u_{k-1})`; with estimation the filter on the
/// blended map of the same update.
///
/// # Errors
/// danaus-control's design errors (the integration, the Riccati equation, the sensors).
pub(crate) fn design<const K: usize, const M: usize, const N: usize, const MA: usize>(
    resolved: &Resolved,
    t: &Trim<K, M>,
    trimmed: &Trimmed,
    plant: &BlendedPlantOn<K, M>,
    controller: Controller,
    control: &FlyControl,
) -> Result<Design<K, M>> {
    let bounds = trimmed.spec.bounds;
    let update = control.update;
    let jump = update.mode == UpdateMode::Jump;
    let (mut law, mut moduli) = (None, Vec::new());
    if jump {
        let (l, m) = design_at(t, &bounds, controller)?;
        let n = FLY_CONTROLS.len();
        law = Some(SmoothController {
            law: l,
            previous_gain: DMatrix::zeros(n, n),
            update,
        });
        moduli = m;
    }
    if jump && control.estimation.is_none() {
        let law = law.expect("designed above");
        return Ok(Design {
            law,
            moduli,
            filter: None,
        });
    }
    let body = resolved.multibody()?;
    let p = plant(&body, &resolved.kinematics);
    let (integrator, step) = (trimmed.spec.integrator, trimmed.spec.rhs_step);
    let s = blended_sensitivities::<_, K, M, N, MA>(
        p.as_ref(),
        &t.start,
        &t.params,
        &t.params,
        &update,
        &FLY_CONTROLS,
        1.0,
        &integrator,
        step,
    )?;
    let lin = linearise_blended(&s, &FLY_CONTROLS)?;
    let law = match law {
        Some(l) => l,
        None => {
            let (n, m) = (lin.a.nrows(), FLY_CONTROLS.len());
            let gain = match controller {
                Controller::Lqr => {
                    let d = lqr_blended(&lin, &DMatrix::identity(n, n), &DMatrix::identity(m, m))?;
                    moduli = d
                        .closed_loop_multipliers
                        .iter()
                        .map(|z| z.modulus())
                        .collect();
                    d.gain
                }
                Controller::None => {
                    moduli = lin
                        .augmented
                        .open_loop_multipliers
                        .iter()
                        .map(|z| z.modulus())
                        .collect();
                    DMatrix::zeros(m, n + m)
                }
            };
            SmoothController::new(
                t.start,
                t.params,
                FLY_CONTROLS.to_vec(),
                &gain,
                bounds,
                update,
            )?
        }
    };
    let filter = match &control.estimation {
        None => None,
        Some(o) => Some(EstimatorDesign::new::<_, N, MA>(
            p.as_ref(),
            &t.start,
            &t.params,
            &lin,
            &update,
            o,
            &integrator,
            step,
        )?),
    };
    Ok(Design {
        law,
        moduli,
        filter,
    })
}

/// The names of the `n + 3` entries of `(e, b)` for a model of `k` attitudes: the velocity
/// error, the angular-velocity errors, the attitude errors (per body after the thorax:
/// `omega1_x`, ...), the gyro bias; with their units.
fn state_names(n: usize, k: usize) -> Vec<String> {
    let axes = ["x", "y", "z"];
    let body = |b: usize| if k == 1 { String::new() } else { b.to_string() };
    let mut out = Vec::with_capacity(n + 3);
    for a in axes {
        out.push(format!("v{a}_mps"));
    }
    for b in 0..k {
        for a in axes {
            out.push(format!("omega{}_{a}_radps", body(b)));
        }
    }
    for b in 0..k {
        for a in axes {
            out.push(format!("eta{}_{a}_rad", body(b)));
        }
    }
    for a in axes {
        out.push(format!("gyro_bias_{a}_radps"));
    }
    out
}

/// `estimation.csv` of a flight's estimation `records` ([`crate::control::Flight::estimation`]): per wingbeat the true `(e, b)`, the estimate, the norm
/// of their difference and the trace of the filter's covariance (`true_*`, `estimate_*`,
/// `estimation_error_nd`, `covariance_trace_nd`).
///
/// # Errors
/// A non-finite value (named by line and column).
pub fn estimation_csv(records: &[EstimationRecord]) -> Result<String> {
    let Some(first) = records.first() else {
        return Err(Error::Invalid(
            "estimation.csv: the flight was not flown on estimates".into(),
        ));
    };
    let n = first.truth.len() - 3;
    // n = M + 3K - 3 = 6 K + 3 for the models with K attitudes and M = 3 + 3 + 3 K.
    let k = (n - 3) / 6;
    let names = state_names(n, k);
    let mut header = vec!["wingbeat_count".to_string(), "t_s".to_string()];
    header.extend(names.iter().map(|s| format!("true_{s}")));
    header.extend(names.iter().map(|s| format!("estimate_{s}")));
    header.push("estimation_error_nd".into());
    header.push("covariance_trace_nd".into());
    let cols: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut t = CsvTable::new(Vec::new(), Path::new("estimation.csv"), &cols)?;
    for r in records {
        let mut cells = vec![Cell::Int(r.wingbeat as i64), Cell::Real(r.t)];
        cells.extend(r.truth.iter().map(|v| Cell::Real(*v)));
        cells.extend(r.estimate.iter().map(|v| Cell::Real(*v)));
        cells.push(Cell::Real(r.error_norm()));
        cells.push(Cell::Real(r.covariance_trace));
        t.write_row(&cells)?;
    }
    String::from_utf8(t.finish()?).map_err(|e| Error::Invalid(format!("estimation.csv: {e}")))
}
