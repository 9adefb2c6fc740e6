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

use std::path::{Path, PathBuf};
use std::time::Instant;

use danaus::kinematics::AbdomenMode;
use danaus::mocap::MocapFit;
use danaus::morphology::Insect;
use danaus::report::TextTable;
use danaus::simulate::{FlightSummary, Trajectory, simulate_with};
use danaus::{Duration, Model, Scenario};
use rayon::prelude::*;
use serde_json::json;

use crate::workspace_root;

/// The recorded trial, relative to the workspace root.
pub const RECORDED_TRIAL: &str = "../shared/data/vicon/monarch_trial_196.csv";
/// The synthetic stand-in shipped with the project, relative to the workspace root.
pub const SYNTHETIC_TRIAL: &str = "data/trials/monarch_synthetic.csv";

/// Values the paper reports for trial 196 (reference-facts.md).
pub mod paper {
    /// Stroke-plane angle after the yaw correction (deg).
    pub const BETA_DEG: f64 = 25.42;
    /// Yaw offset of the stroke-plane normal (deg).
    pub const YAW_OFFSET_DEG: f64 = -7.77;
    /// Flapping frequency (Hz).
    pub const FLAPPING_HZ: f64 = 10.2247;
}

/// Wingbeats of the abdomen study (paper Fig. 13) and the trailing window averaged.
pub const ABDOMEN_WINGBEATS: f64 = 50.0;
/// The abdomen study averages over the last this many wingbeats.
pub const ABDOMEN_WINDOW: f64 = 10.0;

/// One check: a metric, its accepted interval and why.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Check {
    /// Metric name (key in metrics.json).
    pub metric: String,
    /// Measured value.
    pub value: f64,
    /// Accepted interval `[lo, hi]`.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Where the threshold comes from.
    pub rationale: String,
    /// `lo <= value <= hi`.
    pub pass: bool,
}

fn check(metric: &str, value: f64, lo: f64, hi: f64, rationale: &str) -> Check {
    Check {
        metric: metric.to_string(),
        value,
        lo,
        hi,
        rationale: rationale.to_string(),
        pass: value.is_finite() && value >= lo && value <= hi,
    }
}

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
    s.model = Model::PrescribedThorax;
    let f0 = &fit.processed.frames[0];
    s.initial.time = f0.time;
    s.initial.position = [0.0; 3];
    s.initial.velocity = [f0.velocity.x, f0.velocity.y, f0.velocity.z];
    let last = fit.processed.frames.last().map(|f| f.time).unwrap_or(0.5);
    s.duration = Duration::Seconds(last - f0.time);
    s.output.samples_per_wingbeat = 200;
    s
}

fn pick_trial(arg: Option<PathBuf>) -> Result<(PathBuf, bool), String> {
    if let Some(p) = arg {
        return Ok((p, false));
    }
    let root = workspace_root();
    let recorded = root.join(RECORDED_TRIAL);
    if recorded.exists() {
        return Ok((recorded, false));
    }
    if std::env::var("DANAUS_REQUIRE_SHARED").is_ok_and(|v| v == "1") {
        return Err(format!(
            "the recorded trial {} is missing and DANAUS_REQUIRE_SHARED=1",
            recorded.display()
        ));
    }
    eprintln!(
        "SKIPPED: recorded trial {} not found; validating against the synthetic trial {}",
        recorded.display(),
        SYNTHETIC_TRIAL
    );
    Ok((root.join(SYNTHETIC_TRIAL), true))
}

/// The thresholds, documented in the report. The paper (section V.C, Fig. 12) says its
/// quasi-steady model "generates greater lift and thrust, and consequently causing higher
/// climb rate and forward velocity" while agreeing qualitatively; the ratio bands accept
/// an over-prediction of that kind and reject a model that loses the flight (ratio near 0
/// or negative) or runs away.
fn checks(metrics: &Metrics, synthetic: bool) -> Vec<Check> {
    let (beta_ref, yaw_ref, f_ref, src) = if synthetic {
        (
            25.4292,
            -7.77,
            10.2247,
            "the values the synthetic trial encodes",
        )
    } else {
        (
            paper::BETA_DEG,
            paper::YAW_OFFSET_DEG,
            paper::FLAPPING_HZ,
            "the paper's value for trial 196",
        )
    };
    vec![
        check(
            "beta_deg",
            metrics.beta_deg,
            beta_ref - 0.5,
            beta_ref + 0.5,
            &format!(
                "within 0.5 deg of {beta_ref} deg, {src} (recorded trial: 0.31 deg off, the frame window alone moves it by 1 deg, docs/equations/danaus-mocap.md; the synthetic trial with 0.2 mm noise recovers its 25.43 deg to 0.2 deg)"
            ),
        ),
        check(
            "stroke_yaw_offset_deg",
            metrics.stroke_yaw_offset_deg,
            yaw_ref - 1.0,
            yaw_ref + 1.0,
            &format!(
                "within 1 deg of {yaw_ref} deg, {src} (recorded trial: 0.70 deg off, no window of 3+ wingbeats reaches the paper's value, docs/equations/danaus-mocap.md; a 0.1-0.2 mm marker error moves it by ~0.5 deg)"
            ),
        ),
        check(
            "flapping_hz",
            metrics.flapping_hz,
            f_ref - 0.15,
            f_ref + 0.15,
            &format!(
                "within 0.15 Hz of {f_ref} Hz, {src} (1/(3 T) of the 0.49 s trial is 0.7 Hz; the fit resolves far better)"
            ),
        ),
        check(
            "forward_speed_ratio",
            metrics.forward_speed_ratio,
            0.8,
            2.0,
            "simulated/measured mean forward speed: the paper's model over-predicts thrust (Fig. 12); Danaus measures 1.24 on trial 196 and about 1.6 on the synthetic trial (whose markers move at a steady 1 m/s that no force balance produced), so up to 2x is accepted; below 0.8 the model has lost its thrust",
        ),
        check(
            "climb_rate_ratio",
            metrics.climb_rate_ratio,
            0.6,
            3.0,
            "simulated/measured mean climb rate: the paper's model over-predicts lift (Fig. 12); the climb is the small difference of lift and weight, so its ratio is more sensitive (Danaus: 1.55 on trial 196, about 2.0 synthetic): 0.6 to 3 accepted, and it must climb",
        ),
        check(
            "position_rms_m",
            metrics.position_rms_m,
            0.0,
            0.30,
            "RMS position error over the trial (~0.65 m flown): the over-predicted speeds accumulate into a drift that grows linearly (Danaus: 0.11 m on trial 196, 0.18 m synthetic); 0.30 m bounds it at the paper's level of disagreement",
        ),
        check(
            "velocity_rms_mps",
            metrics.velocity_rms_mps,
            0.0,
            1.0,
            "RMS velocity error: the within-stroke velocity swing is ~+-0.5 m/s measured and ~+-0.4 m/s simulated, plus the mean-speed excess (Danaus: 0.43 m/s on trial 196, 0.79 synthetic); 1 m/s RMS is the paper's qualitative agreement",
        ),
        check(
            "abdomen_ordering",
            if metrics.abdomen_ordering_as_paper {
                1.0
            } else {
                0.0
            },
            1.0,
            1.0,
            "the paper's section V.D finding: measured undulation > fixed abdomen > opposite phase, for both the forward speed and the climb rate (1 = holds); Danaus finds margins of ~0.02 m/s forward and ~0.03 m/s climb between neighbours",
        ),
    ]
}

/// The metrics written to metrics.json.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Metrics {
    /// Trial processed.
    pub trial: String,
    /// `true` when the synthetic stand-in was used.
    pub synthetic: bool,
    /// Stroke-plane angle (deg).
    pub beta_deg: f64,
    /// Stroke-plane yaw offset (deg).
    pub stroke_yaw_offset_deg: f64,
    /// Stroke-plane normal in F_B before the yaw correction.
    pub stroke_plane_normal: [f64; 3],
    /// Fitted wingbeat frequency (Hz).
    pub flapping_hz: f64,
    /// RMS position error (m).
    pub position_rms_m: f64,
    /// RMS velocity error (m/s).
    pub velocity_rms_mps: f64,
    /// Measured mean forward speed (m/s).
    pub measured_forward_speed_mps: f64,
    /// Measured mean climb rate (m/s).
    pub measured_climb_rate_mps: f64,
    /// Simulated mean forward speed (m/s).
    pub simulated_forward_speed_mps: f64,
    /// Simulated mean climb rate (m/s).
    pub simulated_climb_rate_mps: f64,
    /// Simulated/measured forward speed.
    pub forward_speed_ratio: f64,
    /// Simulated/measured climb rate.
    pub climb_rate_ratio: f64,
    /// Abdomen study: measured undulation, mean forward speed (m/s) over the last 10 of 50 wingbeats.
    pub abdomen_measured_forward_speed_mps: f64,
    /// Measured undulation, climb rate (m/s).
    pub abdomen_measured_climb_rate_mps: f64,
    /// Abdomen fixed at its mean: forward speed (m/s).
    pub abdomen_fixed_forward_speed_mps: f64,
    /// Abdomen fixed: climb rate (m/s).
    pub abdomen_fixed_climb_rate_mps: f64,
    /// Opposite phase: forward speed (m/s).
    pub abdomen_opposite_forward_speed_mps: f64,
    /// Opposite phase: climb rate (m/s).
    pub abdomen_opposite_climb_rate_mps: f64,
    /// Whether measured > fixed > opposite holds for both speeds (the paper's finding).
    pub abdomen_ordering_as_paper: bool,
    /// RHS evaluations of the trial simulation.
    pub rhs_evaluations: usize,
    /// Wall time of the whole validation (s).
    pub wall_time_s: f64,
}

/// Runs the validation; `Ok(false)` when a check fails.
pub fn run(trial: Option<PathBuf>, out: Option<PathBuf>) -> Result<bool, String> {
    let start = Instant::now();
    let (trial, synthetic) = pick_trial(trial)?;
    let out = out.unwrap_or_else(|| workspace_root().join("target").join("validate"));
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let insect = Insect::monarch();
    let fit = danaus::mocap::fit_trial_for(&trial, &insect).map_err(|e| e.to_string())?;

    // The trial simulation (Fig. 12).
    let scenario = trial_scenario(&fit);
    let traj = simulate_with(&scenario, &insect, fit.kinematics.clone(), &mut |_| {})
        .map_err(|e| e.to_string())?;
    let (ep, ev) = errors(&fit, &traj);
    let measured = measured_summary(&fit);
    let simulated = traj.summary();

    // The abdomen study (Fig. 13): 50 wingbeats, the last 10 averaged.
    let modes = [
        ("measured", AbdomenMode::Measured),
        ("fixed", AbdomenMode::Fixed),
        ("opposite", AbdomenMode::Opposite),
    ];
    let study: Vec<Result<(String, Trajectory), String>> = modes
        .par_iter()
        .map(|(label, mode)| {
            let mut s = scenario.clone();
            s.name = Some(format!("abdomen {label}"));
            s.duration = Duration::Wingbeats(ABDOMEN_WINGBEATS);
            s.output.samples_per_wingbeat = 50;
            let k = fit.kinematics.with_abdomen(*mode);
            simulate_with(&s, &insect, k, &mut |_| {})
                .map(|t| (label.to_string(), t))
                .map_err(|e| e.to_string())
        })
        .collect();
    let study: Vec<(String, Trajectory)> = study.into_iter().collect::<Result<_, _>>()?;
    let window = |t: &Trajectory| t.summary_from(t.end_time() - ABDOMEN_WINDOW / t.frequency);
    let ab: Vec<FlightSummary> = study.iter().map(|(_, t)| window(t)).collect();
    let ordering = ab[0].forward_speed > ab[1].forward_speed
        && ab[1].forward_speed > ab[2].forward_speed
        && ab[0].climb_rate > ab[1].climb_rate
        && ab[1].climb_rate > ab[2].climb_rate;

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
    let runs: Vec<(&str, &Trajectory)> = study.iter().map(|(l, t)| (l.as_str(), t)).collect();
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
        ("abdomen_study", danaus::figures::abdomen_figure(&runs)),
    ];
    let figure_files = danaus::output::write_figures(&out, &figs, &mut |w| warnings.push(w));
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let kin = out.join("fitted_kinematics.toml");
    danaus::output::write_bytes_atomic(&kin, fit.kinematics.to_toml_string().as_bytes())
        .map_err(|e| e.to_string())?;
    danaus::output::write_trajectory_csv(&out.join("trajectory.csv"), &traj)
        .map_err(|e| e.to_string())?;

    let mut metrics = metrics;
    metrics.wall_time_s = start.elapsed().as_secs_f64();
    let table = metrics_table(&metrics, &checks);
    let abdomen = abdomen_table(&metrics);
    let report = report_markdown(&metrics, &checks, &figure_files, &out, &fit, &warnings);
    let json =
        json!({ "metrics": metrics, "checks": checks, "all_pass": checks.iter().all(|c| c.pass) });
    let mut flat = serde_json::to_value(&metrics).unwrap_or_default();
    if let (Some(obj), Some(extra)) = (flat.as_object_mut(), json.as_object()) {
        obj.insert("checks".into(), extra["checks"].clone());
        obj.insert("all_pass".into(), extra["all_pass"].clone());
    }
    danaus::output::write_bytes_atomic(
        &out.join("metrics.json"),
        serde_json::to_string_pretty(&flat)
            .unwrap_or_default()
            .as_bytes(),
    )
    .map_err(|e| e.to_string())?;
    danaus::output::write_bytes_atomic(&out.join("report.md"), report.as_bytes())
        .map_err(|e| e.to_string())?;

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
                "FAILED: {} = {:.4} outside [{}, {}]: {}",
                c.metric, c.value, c.lo, c.hi, c.rationale
            );
        }
        Ok(false)
    }
}

fn metrics_table(m: &Metrics, checks: &[Check]) -> TextTable {
    let mut t = TextTable::new(["metric", "value", "accepted", "paper / reference", "check"]);
    let paper_of = |name: &str| match name {
        "beta_deg" => format!("{}", paper::BETA_DEG),
        "stroke_yaw_offset_deg" => format!("{}", paper::YAW_OFFSET_DEG),
        "flapping_hz" => format!("{}", paper::FLAPPING_HZ),
        "forward_speed_ratio" | "climb_rate_ratio" => "> 1 (over-predicts)".to_string(),
        _ => "-".to_string(),
    };
    for c in checks {
        t.row([
            c.metric.clone(),
            format!("{:.4}", c.value),
            format!("[{}, {}]", c.lo, c.hi),
            paper_of(&c.metric),
            if c.pass { "pass".into() } else { "FAIL".into() },
        ]);
    }
    t.row([
        "measured forward speed (m/s)".to_string(),
        format!("{:.4}", m.measured_forward_speed_mps),
        String::new(),
        String::new(),
        String::new(),
    ]);
    t.row([
        "simulated forward speed (m/s)".to_string(),
        format!("{:.4}", m.simulated_forward_speed_mps),
        String::new(),
        String::new(),
        String::new(),
    ]);
    t.row([
        "measured climb rate (m/s)".to_string(),
        format!("{:.4}", m.measured_climb_rate_mps),
        String::new(),
        String::new(),
        String::new(),
    ]);
    t.row([
        "simulated climb rate (m/s)".to_string(),
        format!("{:.4}", m.simulated_climb_rate_mps),
        String::new(),
        String::new(),
        String::new(),
    ]);
    t
}

fn abdomen_table(m: &Metrics) -> TextTable {
    let mut t = TextTable::new([
        "abdomen (50 wingbeats, last 10)",
        "forward speed (m/s)",
        "climb rate (m/s)",
    ]);
    for (l, f, c) in [
        (
            "measured undulation",
            m.abdomen_measured_forward_speed_mps,
            m.abdomen_measured_climb_rate_mps,
        ),
        (
            "fixed at its mean",
            m.abdomen_fixed_forward_speed_mps,
            m.abdomen_fixed_climb_rate_mps,
        ),
        (
            "opposite phase",
            m.abdomen_opposite_forward_speed_mps,
            m.abdomen_opposite_climb_rate_mps,
        ),
    ] {
        t.row([l.to_string(), format!("{f:.4}"), format!("{c:.4}")]);
    }
    t.row([
        "measured > fixed > opposite (paper)".to_string(),
        if m.abdomen_ordering_as_paper {
            "holds".into()
        } else {
            "does not hold".into()
        },
        String::new(),
    ]);
    t
}

fn report_markdown(
    m: &Metrics,
    checks: &[Check],
    figures: &[PathBuf],
    out: &Path,
    fit: &MocapFit,
    warnings: &[String],
) -> String {
    let mut s = String::new();
    s.push_str("# Danaus validation report\n\n");
    s.push_str(&format!(
        "Trial: `{}`{}. Generated by `cargo xtask validate` in {:.1} s.\n\n",
        m.trial,
        if m.synthetic {
            " (the synthetic stand-in: the recorded trial was not found beside the workspace)"
        } else {
            ""
        },
        m.wall_time_s
    ));
    s.push_str("## Checks\n\n");
    s.push_str(
        "| metric | value | accepted | result | why this threshold |\n|---|---|---|---|---|\n",
    );
    for c in checks {
        s.push_str(&format!(
            "| `{}` | {:.4} | [{}, {}] | {} | {} |\n",
            c.metric,
            c.value,
            c.lo,
            c.hi,
            if c.pass { "pass" } else { "**FAIL**" },
            c.rationale
        ));
    }
    s.push_str("\n## Trial simulation (paper Fig. 12)\n\n");
    s.push_str("The prescribed-thorax model (63) with the kinematics fitted to the trial, from the trial's own initial velocity (Savitzky-Golay estimate at the first frame).\n\n");
    s.push_str(&format!(
        "| | measured | simulated | ratio |\n|---|---|---|---|\n| mean forward speed (m/s) | {:.4} | {:.4} | {:.3} |\n| mean climb rate (m/s) | {:.4} | {:.4} | {:.3} |\n\n",
        m.measured_forward_speed_mps,
        m.simulated_forward_speed_mps,
        m.forward_speed_ratio,
        m.measured_climb_rate_mps,
        m.simulated_climb_rate_mps,
        m.climb_rate_ratio
    ));
    s.push_str(&format!(
        "RMS errors over the trial: position {:.4} m, velocity {:.4} m/s; {} right-hand-side evaluations.\n\n",
        m.position_rms_m, m.velocity_rms_mps, m.rhs_evaluations
    ));
    s.push_str("## Stroke plane and fit (paper section V.B, Fig. 11)\n\n");
    s.push_str(&format!(
        "| | Danaus | paper |\n|---|---|---|\n| stroke-plane normal (F_B) | [{:.4}, {:.4}, {:.4}] | [-0.8948, -0.1222, 0.4294] |\n| yaw offset (deg) | {:.3} | {} |\n| beta (deg) | {:.3} | {} |\n| flapping frequency (Hz) | {:.4} | {} |\n\nThe paper's printed normal has the y sign of the mirror image of its own text (right wing tip ahead); with the y sign flipped it is 0.705 deg from ours. See docs/equations/danaus-mocap.md.\n\n",
        m.stroke_plane_normal[0],
        m.stroke_plane_normal[1],
        m.stroke_plane_normal[2],
        m.stroke_yaw_offset_deg,
        paper::YAW_OFFSET_DEG,
        m.beta_deg,
        paper::BETA_DEG,
        m.flapping_hz,
        paper::FLAPPING_HZ
    ));
    s.push_str("```text\n");
    s.push_str(&danaus::mocap_pipeline::summary_table(
        &fit.processed,
        Some(&fit.fit),
    ));
    s.push_str("```\n\n");
    s.push_str("## Abdomen study (paper Fig. 13)\n\n");
    s.push_str("Model (63), the fitted kinematics, 50 wingbeats from the trial's initial velocity; speeds are the mean over the last 10 wingbeats. The paper finds measured > fixed > opposite for both speeds.\n\n");
    s.push_str(&abdomen_table(m).markdown());
    s.push_str(&format!(
        "\nThe paper's ordering {}.\n\n",
        if m.abdomen_ordering_as_paper {
            "holds"
        } else {
            "does not hold here"
        }
    ));
    s.push_str("## Figures\n\n");
    for f in figures
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "png"))
    {
        let name = f.strip_prefix(out).unwrap_or(f).display().to_string();
        s.push_str(&format!("- [{name}]({name}) ![{name}]({name})\n"));
    }
    for w in warnings {
        s.push_str(&format!("- warning: {w}\n"));
    }
    s.push_str("\nOther outputs: `metrics.json`, `trajectory.csv` (the trial simulation), `fitted_kinematics.toml`.\n");
    s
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

    #[test]
    fn a_check_fails_outside_and_on_nan() {
        assert!(check("a", 1.0, 0.0, 2.0, "").pass);
        assert!(!check("a", 3.0, 0.0, 2.0, "").pass);
        assert!(!check("a", f64::NAN, 0.0, 2.0, "").pass);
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
