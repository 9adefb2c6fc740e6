//! `cargo xtask validate`: the paper's validation (sections V.B-V.D) end to end.
//!
//! 1. Process the recorded trial (`../shared/data/vicon/monarch_trial_196.csv` beside the
//!    workspace; with `DANAUS_REQUIRE_SHARED=1` its absence is an error; otherwise the
//!    synthetic stand-in `data/trials/monarch_synthetic.csv`; `--trial PATH` for any other).
//! 2. Fit the kinematics (danaus-mocap, the paper's Fourier orders).
//! 3. Simulate the trial with the fitted kinematics from the trial's own initial velocity
//!    with the prescribed-thorax model (63), and compare with the measured thorax motion.
//! 4. The abdomen study: 50 wingbeats each with the measured, fixed and opposite abdomen.
//! 5. Write `target/validate/report.md`, `metrics.json` and the figures; print the table;
//!    fail (exit 1) when a check misses its threshold.

use std::path::PathBuf;
use std::time::Instant;

use danaus::analysis_core::abdomen::{self, AbdomenStudyInput};
use danaus::kinematics::AbdomenMode;
use danaus::mocap::MocapFit;
use danaus::morphology::Insect;
use danaus::simulate::{FlightSummary, Trajectory, simulate_resolved};
use danaus::{Duration, ModelKind, Scenario};
use serde_json::json;

use crate::error::XtaskError;
use crate::workspace_root;

mod checks;
pub mod errata;
pub mod profiles;
mod report;

use checks::checks;
pub use checks::{Check, Metrics};
use report::{abdomen_table, metrics_table, report_markdown};

/// The recorded trial, relative to the workspace root.
pub const RECORDED_TRIAL: &str = "../shared/data/vicon/monarch_trial_196.csv";
/// The synthetic stand-in shipped with the project, relative to the workspace root.
pub const SYNTHETIC_TRIAL: &str = "data/trials/monarch_synthetic.csv";

/// Values the paper and its authors report for trial 196 (`docs/equations/danaus-mocap.md`).
pub mod paper {
    /// Stroke-plane angle after the yaw correction (deg).
    pub const BETA_DEG: f64 = 25.42;
    /// Yaw offset of the stroke-plane normal (deg).
    pub const YAW_OFFSET_DEG: f64 = -7.77;
    /// Flapping frequency (Hz).
    pub const FLAPPING_HZ: f64 = 10.2247;
}

/// Wingbeats of the abdomen study (paper Fig. 13) and the trailing window averaged.
pub const ABDOMEN_WINGBEATS: usize = 50;
/// The abdomen study averages over the last this many wingbeats.
pub const ABDOMEN_WINDOW: usize = 10;

/// Linear interpolation of `(xs, ys)` at `x` (clamped at the ends).
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    if x <= xs[0] {
        return ys[0];
    }
    let n = xs.len();
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let k = xs.partition_point(|&v| v <= x) - 1;
    let w = (x - xs[k]) / (xs[k + 1] - xs[k]);
    ys[k] * (1.0 - w) + ys[k + 1] * w
}

/// Root-mean-square of the Euclidean norms of `errors`.
pub fn rms(errors: &[[f64; 3]]) -> f64 {
    if errors.is_empty() {
        return f64::NAN;
    }
    (errors
        .iter()
        .map(|e| e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
        .sum::<f64>()
        / errors.len() as f64)
        .sqrt()
}

/// Mean forward speed (along +x, the aligned flight line) and climb rate (-z) of the
/// measured thorax between the first and the last frame.
pub fn measured_summary(fit: &MocapFit) -> FlightSummary {
    let f = &fit.processed.frames;
    let (a, b) = (&f[0], &f[f.len() - 1]);
    let dt = b.time - a.time;
    FlightSummary {
        forward_speed: (b.x.x - a.x.x) / dt,
        climb_rate: -(b.x.z - a.x.z) / dt,
        duration: dt,
    }
}

/// The uncertainty of the measured mean speeds `(forward, climb)` (m/s): the trial spans
/// about five wingbeats but not a whole number of them, so the end-to-end displacement
/// carries part of the within-stroke oscillation. Its size is measured as the difference
/// between the end-to-end mean and the least-squares slope of the position over all frames
/// (which weights the oscillation down), plus the marker noise's share `2 sigma / T`
/// (sigma = 0.2 mm, danaus-mocap's synthetic noise and the VICON system's accuracy).
pub fn measured_uncertainty(fit: &MocapFit) -> (f64, f64) {
    let f = &fit.processed.frames;
    let n = f.len() as f64;
    let t_mean = f.iter().map(|r| r.time).sum::<f64>() / n;
    let slope = |k: usize| {
        let x_mean = f.iter().map(|r| r.x[k]).sum::<f64>() / n;
        let num: f64 = f
            .iter()
            .map(|r| (r.time - t_mean) * (r.x[k] - x_mean))
            .sum();
        let den: f64 = f.iter().map(|r| (r.time - t_mean).powi(2)).sum();
        num / den
    };
    let m = measured_summary(fit);
    let noise = 2.0 * 2e-4 / m.duration;
    (
        (m.forward_speed - slope(0)).abs() + noise,
        (m.climb_rate + slope(2)).abs() + noise,
    )
}

/// Simulated-minus-measured position and velocity errors at the measured frame times
/// (positions relative to the first frame, as the simulation starts at x = 0).
pub fn errors(fit: &MocapFit, traj: &Trajectory) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let t: Vec<f64> = traj.samples.iter().map(|s| s.t).collect();
    let x0 = fit.processed.frames[0].x;
    let mut ep = Vec::new();
    let mut ev = Vec::new();
    for f in &fit.processed.frames {
        let mut p = [0.0; 3];
        let mut v = [0.0; 3];
        for k in 0..3 {
            let xs: Vec<f64> = traj.samples.iter().map(|s| s.position[k]).collect();
            let vs: Vec<f64> = traj.samples.iter().map(|s| s.velocity[k]).collect();
            p[k] = interpolate(&t, &xs, f.time) - (f.x[k] - x0[k]);
            v[k] = interpolate(&t, &vs, f.time) - f.velocity[k];
        }
        ep.push(p);
        ev.push(v);
    }
    (ep, ev)
}

/// The scenario of the validation run: model (63), the trial's initial velocity, the
/// trial's duration, dense output.
pub fn trial_scenario(fit: &MocapFit) -> Scenario {
    let mut s = Scenario::monarch_default();
    s.name = Some("trial".into());
    s.model = ModelKind::PrescribedThorax;
    let f0 = &fit.processed.frames[0];
    s.initial.time = f0.time;
    s.initial.position = [0.0; 3];
    s.initial.velocity = [f0.velocity.x, f0.velocity.y, f0.velocity.z];
    let last = fit.processed.frames.last().map(|f| f.time).unwrap_or(0.5);
    s.duration = Duration::Seconds(last - f0.time);
    s.output.samples_per_wingbeat = 200;
    s
}

/// Runs `scenario` on `insect` and the kinematics `k` fitted once from the trial.
fn simulate_with(
    scenario: &Scenario,
    insect: &Insect,
    k: danaus::kinematics::FlightKinematics,
    progress: danaus::simulate::Progress<'_>,
) -> danaus::Result<Trajectory> {
    simulate_resolved(&scenario.resolve_with(insect.clone(), k)?, progress)
}

fn pick_trial(arg: Option<PathBuf>) -> Result<(PathBuf, bool), XtaskError> {
    if let Some(p) = arg {
        return Ok((p, false));
    }
    let root = workspace_root();
    let recorded = root.join(RECORDED_TRIAL);
    if recorded.exists() {
        return Ok((recorded, false));
    }
    if std::env::var("DANAUS_REQUIRE_SHARED").is_ok_and(|v| v == "1") {
        return Err(XtaskError::MissingTrial(recorded));
    }
    eprintln!(
        "SKIPPED: recorded trial {} not found; validating against the synthetic trial {}",
        recorded.display(),
        SYNTHETIC_TRIAL
    );
    Ok((root.join(SYNTHETIC_TRIAL), true))
}

/// Runs the validation; `Ok(false)` when a check fails.
///
/// # Errors
/// A trial that cannot be read or fitted, a failing simulation or study, an output that
/// cannot be written.
pub fn run(trial: Option<PathBuf>, out: Option<PathBuf>) -> Result<bool, XtaskError> {
    let start = Instant::now();
    let (trial, synthetic) = pick_trial(trial)?;
    let out = out.unwrap_or_else(|| workspace_root().join("target").join("validate"));
    std::fs::create_dir_all(&out).map_err(|source| XtaskError::Io {
        path: out.clone(),
        source,
    })?;
    let insect = Insect::monarch();
    let fit = danaus::mocap::fit_trial_for(&trial, &insect)?;

    // The trial simulation (Fig. 12).
    let scenario = trial_scenario(&fit);
    let traj = simulate_with(&scenario, &insect, fit.kinematics.clone(), &mut |_| {})?;
    let (ep, ev) = errors(&fit, &traj);
    let measured = measured_summary(&fit);
    let uncertainty = measured_uncertainty(&fit);
    let simulated = traj.summary();

    // The errata-impact table: the paper as its authors ran it, choice by choice.
    let base = scenario.resolve_with(insect.clone(), fit.kinematics.clone())?;
    let errata_impact = errata::errata_impact(&base, &measured)?;
    // What each term of the `extended` aerodynamics does to the same run.
    let profile_impact = profiles::profile_impact(&base, &measured)?;

    // The abdomen study (Fig. 13): danaus-analysis' study on the fitted kinematics from
    // the trial's initial condition, model (63), 50 wingbeats, the last 10 averaged.
    let mut input = AbdomenStudyInput::new(insect.clone(), fit.kinematics.clone());
    input.initial = scenario.initial.clone();
    input.dynamics = scenario.dynamics.clone();
    input.integrator = scenario.integrator;
    input.models = vec![ModelKind::PrescribedThorax];
    input.wingbeats = ABDOMEN_WINGBEATS;
    input.average_wingbeats = ABDOMEN_WINDOW;
    input.samples_per_wingbeat = 50;
    let study = abdomen::study(&input)?;
    let case = |mode| {
        study
            .case(ModelKind::PrescribedThorax, mode)
            .ok_or_else(|| XtaskError::Missing(format!("abdomen study case {mode:?}")))
    };
    let ab = [
        case(AbdomenMode::Measured)?,
        case(AbdomenMode::Fixed)?,
        case(AbdomenMode::Opposite)?,
    ];
    let ordering = study.orderings.iter().all(|o| o.holds);

    let sp = &fit.processed.stroke_plane;
    let metrics = Metrics {
        trial: trial.display().to_string(),
        synthetic,
        beta_deg: sp.beta.to_degrees(),
        stroke_yaw_offset_deg: sp.yaw_offset.to_degrees(),
        stroke_plane_normal: [sp.normal.x, sp.normal.y, sp.normal.z],
        flapping_hz: fit.fit.frequency,
        position_rms_m: rms(&ep),
        velocity_rms_mps: rms(&ev),
        measured_forward_speed_mps: measured.forward_speed,
        measured_climb_rate_mps: measured.climb_rate,
        measured_forward_speed_uncertainty_mps: uncertainty.0,
        measured_climb_rate_uncertainty_mps: uncertainty.1,
        simulated_forward_speed_mps: simulated.forward_speed,
        simulated_climb_rate_mps: simulated.climb_rate,
        forward_speed_ratio: simulated.forward_speed / measured.forward_speed,
        climb_rate_ratio: simulated.climb_rate / measured.climb_rate,
        abdomen_measured_forward_speed_mps: ab[0].forward_speed,
        abdomen_measured_climb_rate_mps: ab[0].climb_rate,
        abdomen_fixed_forward_speed_mps: ab[1].forward_speed,
        abdomen_fixed_climb_rate_mps: ab[1].climb_rate,
        abdomen_opposite_forward_speed_mps: ab[2].forward_speed,
        abdomen_opposite_climb_rate_mps: ab[2].climb_rate,
        abdomen_ordering_as_paper: ordering,
        rhs_evaluations: traj.stats.rhs_evaluations,
        wall_time_s: 0.0,
    };
    let checks = checks(&metrics, synthetic);

    // Figures.
    let mut warnings = Vec::new();
    let series: Vec<danaus::figures::AbdomenSeries> = ab
        .iter()
        .map(|c| danaus::figures::AbdomenSeries::from_study_case(c, &study))
        .collect();
    let figs = [
        (
            "fitted_kinematics",
            danaus::figures::fitted_kinematics_figure(&fit),
        ),
        (
            "wing_kinematics",
            danaus::figures::wing_kinematics_figure(&traj, Some(&fit.processed)),
        ),
        (
            "thorax",
            danaus::figures::thorax_figure(&traj, Some(&fit.processed)),
        ),
        (
            "abdomen_study",
            danaus::figures::abdomen_series_figure(&series),
        ),
    ];
    let figure_files = danaus::output::write_figures(&out, &figs, &mut |w| warnings.push(w));
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let kin = out.join("fitted_kinematics.toml");
    danaus::output::write_bytes_atomic(&kin, fit.kinematics.to_toml_string().as_bytes())?;
    danaus::output::write_trajectory_csv(&out.join("trajectory.csv"), &traj)?;

    let mut metrics = metrics;
    metrics.wall_time_s = start.elapsed().as_secs_f64();
    let table = metrics_table(&metrics, &checks);
    let abdomen = abdomen_table(&metrics);
    let report = report_markdown(
        &metrics,
        &checks,
        &figure_files,
        &out,
        &fit,
        &warnings,
        &errata_impact,
    );
    let json = json!({
        "metrics": metrics,
        "checks": checks,
        "all_pass": checks.iter().all(|c| c.pass),
        "errata_impact": errata_impact,
        "profile_impact": profile_impact,
    });
    let mut flat = serde_json::to_value(&metrics)?;
    if let (Some(obj), Some(extra)) = (flat.as_object_mut(), json.as_object()) {
        for key in ["checks", "all_pass", "errata_impact", "profile_impact"] {
            obj.insert(key.into(), extra[key].clone());
        }
    }
    danaus::output::write_bytes_atomic(
        &out.join("metrics.json"),
        serde_json::to_string_pretty(&flat)?.as_bytes(),
    )?;
    danaus::output::write_bytes_atomic(&out.join("report.md"), report.as_bytes())?;

    println!(
        "Validation against {}{}",
        metrics.trial,
        if synthetic {
            " (synthetic stand-in)"
        } else {
            ""
        }
    );
    println!();
    print!("{}", table.render());
    println!();
    print!("{}", abdomen.render());
    println!();
    println!("Errata impact on the trial run (the paper as its authors ran it, choice by choice):");
    print!("{}", errata::errata_table(&errata_impact.trial).render());
    println!();
    println!("The paper's Fig. 12 start, as written and as run:");
    print!("{}", errata::errata_table(&errata_impact.fig12).render());
    println!();
    println!("The aerodynamic profiles on the trial run (each extended term alone and removed):");
    print!("{}", errata::errata_table(&profile_impact).render());
    println!();
    println!("report: {}", out.join("report.md").display());
    println!("metrics: {}", out.join("metrics.json").display());
    let failed: Vec<&Check> = checks.iter().filter(|c| !c.pass).collect();
    if failed.is_empty() {
        println!(
            "all {} checks pass ({:.1} s)",
            checks.len(),
            metrics.wall_time_s
        );
        Ok(true)
    } else {
        for c in &failed {
            eprintln!(
                "FAILED: {} = {} outside [{}, {}]: {}",
                c.metric, c.value, c.lo, c.hi, c.rationale
            );
        }
        Ok(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_exact_on_lines_and_clamps() {
        let xs = [0.0, 1.0, 3.0];
        let ys = [1.0, 3.0, 7.0];
        assert_eq!(interpolate(&xs, &ys, 2.0), 5.0);
        assert_eq!(interpolate(&xs, &ys, -1.0), 1.0);
        assert_eq!(interpolate(&xs, &ys, 9.0), 7.0);
    }

    #[test]
    fn rms_of_constant_error() {
        assert!((rms(&[[3.0, 4.0, 0.0], [0.0, 0.0, 5.0]]) - 5.0).abs() < 1e-15);
    }
}

#[cfg(test)]
mod run_tests {
    use super::*;

    /// The whole validation on the shipped synthetic trial: every check passes and every
    /// documented output exists with the required metrics.
    #[test]
    fn validation_on_the_synthetic_trial_passes_and_writes_its_outputs() {
        let out = std::env::temp_dir().join(format!("danaus-validate-{}", std::process::id()));
        let trial = workspace_root().join(SYNTHETIC_TRIAL);
        let pass = run(Some(trial), Some(out.clone())).unwrap();
        assert!(pass);
        let metrics: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap())
                .unwrap();
        for key in [
            "beta_deg",
            "stroke_yaw_offset_deg",
            "flapping_hz",
            "position_rms_m",
            "velocity_rms_mps",
            "forward_speed_ratio",
            "climb_rate_ratio",
            "abdomen_measured_forward_speed_mps",
            "abdomen_fixed_forward_speed_mps",
            "abdomen_opposite_forward_speed_mps",
            "abdomen_measured_climb_rate_mps",
        ] {
            assert!(metrics[key].as_f64().is_some_and(f64::is_finite), "{key}");
        }
        // The synthetic trial encodes beta = 25.4292 deg and f = 10.2247 Hz.
        assert!((metrics["beta_deg"].as_f64().unwrap() - 25.4292).abs() < 0.5);
        assert!((metrics["flapping_hz"].as_f64().unwrap() - 10.2247).abs() < 0.05);
        let report = std::fs::read_to_string(out.join("report.md")).unwrap();
        assert!(report.contains("## Checks") && report.contains("thorax.png"));
        for f in [
            "thorax.png",
            "abdomen_study.png",
            "trajectory.csv",
            "fitted_kinematics.toml",
        ] {
            assert!(out.join(f).exists(), "{f}");
        }
        std::fs::remove_dir_all(&out).unwrap();
    }
}
