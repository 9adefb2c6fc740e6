//! `danaus fly --monte-carlo N [--shard I/N]`: closed-loop flights from `N` perturbed
//! starts, run `r` perturbed by the `--perturb` amplitudes times deterministic uniform
//! samples in `[-1, 1]` (SplitMix64 of `r`), so a run's result does not depend on the
//! shard that flies it; and the merge of shards into the unsharded table, byte for byte.

use danaus_analysis::sweep::Shard;
use danaus_control::flight::monte_carlo_runs;
use serde::{Deserialize, Serialize};

use crate::control::fly::{FlyRequest, fly_trimmed};
use crate::control::mismatch::Mismatch;
use crate::control::trim::Trimmed;
use crate::error::{Error, Result};
use crate::output::csv::{Cell, CsvTable};
use crate::resolve::Resolved;

/// The columns of `monte_carlo.csv`: the run, its perturbation (the `--perturb` keys;
/// rates in rad/s), the outcome.
pub const COLUMNS: [&str; 14] = [
    "run_count",
    "vx_mps",
    "vy_mps",
    "vz_mps",
    "p_radps",
    "q_radps",
    "r_radps",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",
    "final_velocity_error_mps",
    "max_attitude_error_deg",
    "wingbeats_flown_count",
    "success_flag",
];

/// The `(rtol, atol)` a Monte Carlo's flights integrate with (unless its request names
/// its own [`FlyRequest::flight_tolerances`]): a hundred times looser than the trim's
/// (57)/(62) integrator, which Newton's convergence needs and the flight does not. The
/// error they add to a flight's final velocity error stays below a hundredth of the
/// success tolerance (test `monte_carlo_tolerances_keep_the_outcome`), and they halve the
/// work of a flight.
pub const MONTE_CARLO_TOLERANCES: (f64, f64) = (1e-7, 1e-9);

/// The largest Monte Carlo (runs), as `--monte-carlo` accepts it.
pub const MAX_RUNS: usize = 100_000;

/// One Monte Carlo run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonteCarloRow {
    /// The run index `r`.
    pub run: usize,
    /// Its start perturbation: `vx, vy, vz` (m/s), `p, q, r` (rad/s), `roll, pitch, yaw`
    /// (deg).
    pub perturbation: [f64; 9],
    /// `|x_dot - x_dot*|` after the flight (m/s; for a diverged flight the last wingbeat
    /// start's).
    pub final_velocity_error: f64,
    /// The largest attitude error at a wingbeat start (deg).
    pub max_attitude_error_deg: f64,
    /// Wingbeats flown.
    pub wingbeats_flown: usize,
    /// The flight's closed-loop success (not diverged, a stable loop, the RMS velocity,
    /// attitude and rate errors over the last ten wingbeats within their tolerances) and
    /// its final velocity error below the velocity tolerance (as danaus-control's
    /// `monte_carlo` counts a success).
    pub success: bool,
}

/// The settings every shard of one Monte Carlo shares (checked by the merge).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloSettings {
    /// Runs of the whole Monte Carlo.
    pub runs: usize,
    /// Wingbeats per run.
    pub wingbeats: usize,
    /// The success threshold (m/s).
    pub success_velocity_mps: f64,
    /// The success threshold on the RMS attitude error (deg).
    pub success_attitude_deg: f64,
    /// The success threshold on the RMS body-rate error (rad/s).
    pub success_rate_radps: f64,
    /// The insect flown against the one designed on.
    pub mismatch: Mismatch,
    /// The perturbation amplitudes, the `--perturb` keys in their units (m/s, deg/s, deg).
    pub perturbation_amplitudes: [f64; 9],
    /// `lqr` or `none`.
    pub controller: String,
    /// The relative tolerance of the flights' integrator ([`flight_tolerances`]).
    pub flight_rtol: f64,
    /// Its absolute tolerance.
    pub flight_atol: f64,
}

/// `monte_carlo.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloSummary {
    /// The settings.
    #[serde(flatten)]
    pub settings: MonteCarloSettings,
    /// Runs in this file (all of them unless a shard).
    pub rows: usize,
    /// Successful runs among them.
    pub successes: usize,
    /// `successes / rows`.
    pub success_rate: f64,
    /// The largest final velocity error (m/s).
    pub worst_final_velocity_error_mps: f64,
    /// The largest attitude error of any run (deg).
    pub worst_max_attitude_error_deg: f64,
}

/// The rows of a Monte Carlo (or of one shard), by run.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarloTable {
    /// The settings.
    pub settings: MonteCarloSettings,
    /// The rows, by increasing run index.
    pub rows: Vec<MonteCarloRow>,
}

/// The runs `r < runs` of `shard` ([`Shard::contains`]), flown in parallel: each from the
/// trim perturbed by `request.perturbation` scaled entry by entry by uniform samples of
/// `16 r + i`, without samples.
///
/// # Errors
/// [`Error::Invalid`] for zero runs or more than [`MAX_RUNS`]; the errors of [`fly_trimmed`] other than divergence.
pub fn monte_carlo_shard(
    resolved: &Resolved,
    trimmed: &Trimmed,
    request: &FlyRequest,
    runs: usize,
    shard: Shard,
    progress: &(dyn Fn() + Sync),
) -> Result<MonteCarloTable> {
    if !(1..=MAX_RUNS).contains(&runs) {
        return Err(Error::Invalid(format!(
            "--monte-carlo {runs}: between 1 and {MAX_RUNS} runs"
        )));
    }
    let mine: Vec<usize> = (0..runs).filter(|r| shard.contains(*r)).collect();
    let rows = monte_carlo_runs(&mine, &|r, u| {
        let perturbation = request.perturbation.scaled(u);
        let one = FlyRequest {
            perturbation,
            samples_per_wingbeat: 0,
            flight_tolerances: Some(flight_tolerances(request)),
            ..request.clone()
        };
        let flight = fly_trimmed(resolved, trimmed, &one, &mut |_| {}, &mut |_| {})?;
        progress();
        let mut p = perturbation.in_key_units();
        for v in &mut p[3..6] {
            *v = v.to_radians();
        }
        Ok::<_, Error>(MonteCarloRow {
            run: r,
            perturbation: p,
            final_velocity_error: flight.report.final_velocity_error_mps,
            max_attitude_error_deg: flight.report.closed_loop.max_attitude_error_deg,
            wingbeats_flown: flight.report.wingbeats_flown,
            success: flight.report.closed_loop.success
                && flight.report.final_velocity_error_mps < request.success_velocity_mps,
        })
    })?;
    Ok(MonteCarloTable {
        settings: settings(request, runs),
        rows,
    })
}

/// The `(rtol, atol)` of a Monte Carlo's flights: the request's, else
/// [`MONTE_CARLO_TOLERANCES`].
pub fn flight_tolerances(request: &FlyRequest) -> (f64, f64) {
    request.flight_tolerances.unwrap_or(MONTE_CARLO_TOLERANCES)
}

/// The settings of a Monte Carlo of `runs` runs of `request`.
pub fn settings(request: &FlyRequest, runs: usize) -> MonteCarloSettings {
    let (flight_rtol, flight_atol) = flight_tolerances(request);
    MonteCarloSettings {
        runs,
        wingbeats: request.wingbeats,
        success_velocity_mps: request.success_velocity_mps,
        success_attitude_deg: request.success_attitude_deg,
        success_rate_radps: request.success_rate_radps,
        mismatch: request.mismatch,
        perturbation_amplitudes: request.perturbation.in_key_units(),
        controller: request.controller.name().into(),
        flight_rtol,
        flight_atol,
    }
}

impl MonteCarloTable {
    /// The summary of the rows.
    pub fn summary(&self) -> MonteCarloSummary {
        let successes = self.rows.iter().filter(|r| r.success).count();
        MonteCarloSummary {
            settings: self.settings.clone(),
            rows: self.rows.len(),
            successes,
            success_rate: if self.rows.is_empty() {
                0.0
            } else {
                successes as f64 / self.rows.len() as f64
            },
            worst_final_velocity_error_mps: self
                .rows
                .iter()
                .map(|r| r.final_velocity_error)
                .fold(0.0, f64::max),
            worst_max_attitude_error_deg: self
                .rows
                .iter()
                .map(|r| r.max_attitude_error_deg)
                .fold(0.0, f64::max),
        }
    }

    /// The CSV text ([`COLUMNS`]; numbers in shortest round-trip form, so a merge that
    /// parses and rewrites them reproduces the text).
    ///
    /// # Errors
    /// A non-finite value (named by line and column).
    pub fn to_csv(&self, name: &str) -> Result<String> {
        let mut t = CsvTable::new(Vec::new(), name.as_ref(), &COLUMNS)?;
        for r in &self.rows {
            let mut cells = vec![Cell::Int(r.run as i64)];
            cells.extend(r.perturbation.iter().map(|v| Cell::Real(*v)));
            cells.extend([
                Cell::Real(r.final_velocity_error),
                Cell::Real(r.max_attitude_error_deg),
                Cell::Int(r.wingbeats_flown as i64),
                Cell::Flag(r.success),
            ]);
            t.write_row(&cells)?;
        }
        let bytes = t.finish()?;
        String::from_utf8(bytes).map_err(|e| Error::Invalid(format!("{name}: {e}")))
    }

    /// The summary as pretty JSON text.
    ///
    /// # Errors
    /// [`Error::Invalid`] if the summary cannot be serialised (a non-finite number).
    pub fn summary_json(&self) -> Result<String> {
        serde_json::to_string_pretty(&self.summary())
            .map(|s| s + "\n")
            .map_err(|e| Error::Invalid(format!("monte_carlo.json: {e}")))
    }

    /// Reads a table from its CSV text and its JSON summary's settings; `name` names the
    /// file in errors. Every row must be consistent with the settings and with itself (a
    /// success ends below the success threshold), runs increase, and the summary must be the
    /// summary of the rows (counts, successes, worst errors): a row edited by hand is
    /// refused rather than merged.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the file and line: another header, a malformed or
    /// non-finite cell, an inconsistent row, a summary that is not the rows'.
    pub fn parse(name: &str, csv: &str, json: &str) -> Result<Self> {
        let bad = |m: String| Error::Invalid(format!("{name}: {m}"));
        let summary: MonteCarloSummary =
            serde_json::from_str(json).map_err(|e| bad(format!("summary: {e}")))?;
        let mut lines = csv.lines();
        if lines.next() != Some(COLUMNS.join(",").as_str()) {
            return Err(bad("line 1: not the header of monte_carlo.csv".into()));
        }
        let mut rows = Vec::new();
        for (i, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            let lineno = i + 2;
            if cells.len() != COLUMNS.len() {
                return Err(bad(format!("line {lineno}: {} cells", cells.len())));
            }
            let real = |c: usize| -> Result<f64> {
                cells[c]
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        bad(format!(
                            "line {lineno} column {}: `{}`",
                            COLUMNS[c], cells[c]
                        ))
                    })
            };
            let int = |c: usize| -> Result<usize> {
                cells[c].parse::<usize>().map_err(|_| {
                    bad(format!(
                        "line {lineno} column {}: `{}`",
                        COLUMNS[c], cells[c]
                    ))
                })
            };
            let mut perturbation = [0.0; 9];
            for (k, v) in perturbation.iter_mut().enumerate() {
                *v = real(1 + k)?;
            }
            rows.push(MonteCarloRow {
                run: int(0)?,
                perturbation,
                final_velocity_error: real(10)?,
                max_attitude_error_deg: real(11)?,
                wingbeats_flown: int(12)?,
                success: match cells[13] {
                    "0" => false,
                    "1" => true,
                    other => {
                        return Err(bad(format!("line {lineno} column success_flag: `{other}`")));
                    }
                },
            });
            let r = rows[rows.len() - 1];
            check_row(&r, &summary.settings).map_err(|m| bad(format!("line {lineno}: {m}")))?;
            if rows.len() > 1 && rows[rows.len() - 2].run >= r.run {
                return Err(bad(format!(
                    "line {lineno}: run {} does not follow run {}",
                    r.run,
                    rows[rows.len() - 2].run
                )));
            }
        }
        let table = Self {
            settings: summary.settings.clone(),
            rows,
        };
        let own = table.summary();
        if own != summary {
            return Err(bad(format!(
                "the summary (rows {}, successes {}, worst final velocity error {:e} m/s, \
                 worst attitude error {:e} deg) is not that of the rows ({}, {}, {:e}, {:e}): \
                 the files were edited or come from two runs",
                summary.rows,
                summary.successes,
                summary.worst_final_velocity_error_mps,
                summary.worst_max_attitude_error_deg,
                own.rows,
                own.successes,
                own.worst_final_velocity_error_mps,
                own.worst_max_attitude_error_deg
            )));
        }
        Ok(table)
    }
}

/// Whether a row can be what [`monte_carlo_shard`] wrote under `settings`: its run below
/// `settings.runs`, at most `settings.wingbeats` flown, and a success only with a final
/// velocity error below the threshold (the definition of a success).
fn check_row(r: &MonteCarloRow, settings: &MonteCarloSettings) -> std::result::Result<(), String> {
    if r.run >= settings.runs {
        return Err(format!(
            "run {} of a Monte Carlo of {}",
            r.run, settings.runs
        ));
    }
    if r.wingbeats_flown > settings.wingbeats {
        return Err(format!(
            "{} wingbeats flown of {}",
            r.wingbeats_flown, settings.wingbeats
        ));
    }
    if r.success && r.final_velocity_error >= settings.success_velocity_mps {
        return Err(format!(
            "success_flag 1 contradicts the final velocity error {:e} m/s, not below the \
             success threshold {:e} m/s",
            r.final_velocity_error, settings.success_velocity_mps
        ));
    }
    Ok(())
}

/// The file stem of a Monte Carlo run: `monte_carlo`, or `monte_carlo-shard-I-of-N`.
pub fn file_stem(shard: Shard) -> String {
    if shard.count == 1 {
        "monte_carlo".into()
    } else {
        format!("monte_carlo-shard-{}-of-{}", shard.index, shard.count)
    }
}

/// Merges shard tables into the table of the whole Monte Carlo: the same settings, every
/// run `0..runs` exactly once.
///
/// # Errors
/// [`Error::Invalid`] naming the shard whose settings differ, more than [`MAX_RUNS`] runs,
/// a run given twice, or the first missing run.
pub fn merge_monte_carlo(shards: &[(String, MonteCarloTable)]) -> Result<MonteCarloTable> {
    let Some((_, first)) = shards.first() else {
        return Err(Error::Invalid("fly-merge: no shards".into()));
    };
    let settings = first.settings.clone();
    if settings.runs > MAX_RUNS {
        return Err(Error::Invalid(format!(
            "fly-merge: {}: runs = {} is above the limit {MAX_RUNS}",
            shards[0].0, settings.runs
        )));
    }
    let mut rows: Vec<Option<MonteCarloRow>> = vec![None; settings.runs];
    for (name, t) in shards {
        if t.settings != settings {
            return Err(Error::Invalid(format!(
                "fly-merge: {name} is another Monte Carlo (settings differ from the first shard's)"
            )));
        }
        for r in &t.rows {
            let slot = rows.get_mut(r.run).ok_or_else(|| {
                Error::Invalid(format!(
                    "fly-merge: {name}: run {} of {}",
                    r.run, settings.runs
                ))
            })?;
            if slot.replace(*r).is_some() {
                return Err(Error::Invalid(format!(
                    "fly-merge: {name}: run {} is in two shards",
                    r.run
                )));
            }
        }
    }
    let rows = rows
        .into_iter()
        .enumerate()
        .map(|(k, r)| r.ok_or_else(|| Error::Invalid(format!("fly-merge: run {k} is in no shard"))))
        .collect::<Result<Vec<_>>>()?;
    Ok(MonteCarloTable { settings, rows })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A shard of two runs under threshold 1e-4 m/s: run 0 succeeded, run 1 did not.
    fn table() -> MonteCarloTable {
        let row = |run, error: f64, success| MonteCarloRow {
            run,
            perturbation: [0.01; 9],
            final_velocity_error: error,
            max_attitude_error_deg: 0.5,
            wingbeats_flown: 20,
            success,
        };
        MonteCarloTable {
            settings: MonteCarloSettings {
                runs: 2,
                wingbeats: 20,
                success_velocity_mps: 1e-4,
                success_attitude_deg: 1e-2,
                success_rate_radps: 1e-2,
                mismatch: Mismatch::default(),
                perturbation_amplitudes: [0.1; 9],
                controller: "lqr".into(),
                flight_rtol: MONTE_CARLO_TOLERANCES.0,
                flight_atol: MONTE_CARLO_TOLERANCES.1,
            },
            rows: vec![row(0, 1e-6, true), row(1, 0.3, false)],
        }
    }

    /// The files read back; a row edited to success, a NaN cell, or a summary of other
    /// rows are refused naming the file and line.
    #[test]
    fn edited_shards_are_refused_naming_the_file_and_line() {
        let t = table();
        let csv = t.to_csv("mc.csv").unwrap();
        let json = t.summary_json().unwrap();
        assert_eq!(MonteCarloTable::parse("mc.csv", &csv, &json).unwrap(), t);
        // Run 1's success flag edited from 0 to 1 (the last cell of line 3).
        let mut lines: Vec<String> = csv.lines().map(str::to_string).collect();
        lines[2] = format!("{}1", &lines[2][..lines[2].len() - 1]);
        let edited = lines.join("\n") + "\n";
        let e = MonteCarloTable::parse("mc.csv", &edited, &json)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("mc.csv") && e.contains("line 3") && e.contains("success_flag"),
            "{e}"
        );
        // The flag edited in both files: the row still contradicts its own error.
        let mut both = t.clone();
        both.rows[1].success = true;
        let e = MonteCarloTable::parse("mc.csv", &edited, &both.summary_json().unwrap())
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3"), "{e}");
        // A non-finite cell.
        let nan = csv.replace("0.3,", "NaN,");
        let e = MonteCarloTable::parse("mc.csv", &nan, &json)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3") && e.contains("NaN"), "{e}");
        // A row edited to a smaller error without touching the summary.
        let smaller = csv.replace("0.3,", "0.2,");
        let e = MonteCarloTable::parse("mc.csv", &smaller, &json)
            .unwrap_err()
            .to_string();
        assert!(e.contains("summary"), "{e}");
    }
}
