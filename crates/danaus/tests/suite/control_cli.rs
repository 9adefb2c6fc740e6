//! `danaus trim`, `danaus fly`, `danaus fly-merge`: the trim's report and its open-loop
//! scenario, the closed loop against no control on model (62), the Monte Carlo shard
//! merge, and bad options as one-line errors.

use std::path::Path;
use std::process::{Command, Output};

use danaus::Scenario;
use danaus::control::{
    ControllerKind, FlyRequest, MonteCarloTable, Perturbation, TrimRequest, fly_trimmed,
    merge_monte_carlo, monte_carlo_shard, trim_scenario,
};
use danaus::dynamics::ModelKind;

/// The (62) forward trim of the embedded Monarch, shared by the tests that fly it (here
/// and in `fly_smooth_cli`).
pub(super) fn trim_62() -> &'static (danaus::Resolved, danaus::control::Trimmed) {
    static TRIM: std::sync::OnceLock<(danaus::Resolved, danaus::control::Trimmed)> =
        std::sync::OnceLock::new();
    TRIM.get_or_init(|| {
        let resolved = Scenario::monarch_default().resolve().unwrap();
        let trimmed =
            trim_scenario(&resolved, &TrimRequest::forward(ModelKind::PrescribedWings)).unwrap();
        (resolved, trimmed)
    })
}

/// Runs the binary with `args` (and `--out out` when given).
pub(super) fn danaus(args: &[&str], out: Option<&Path>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_danaus"));
    c.args(args);
    if let Some(o) = out {
        c.arg("--out").arg(o);
    }
    c.output().unwrap()
}

/// The JSON document in `path`.
pub(super) fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The first and last rows of a CSV as maps column -> value.
pub(super) fn first_last(path: &Path) -> (Vec<String>, Vec<f64>, Vec<f64>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (header, rows[0].clone(), rows[rows.len() - 1].clone())
}

/// `trim --model position` writes trim.json with its keys and a residual below the trim
/// tolerance (1e-8 for (63)); `simulate trimmed.toml` flies one wingbeat open loop and
/// returns to its start velocity.
#[test]
fn trim_of_model_63_and_its_trimmed_scenario_returns_after_one_wingbeat() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("trim");
    let o = danaus(&["-q", "trim", "--model", "position"], Some(&out));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = json(&out.join("trim.json"));
    for key in [
        "residual",
        "iterations",
        "wall_time_s",
        "parameters",
        "mean_velocity",
        "open_loop_multipliers",
    ] {
        assert!(t.get(key).is_some(), "trim.json lacks {key}: {t}");
    }
    // danaus-control's (63) trim tolerance (TrimSpec::new).
    let tolerance = 1e-8;
    let residual = t["residual"].as_f64().unwrap();
    assert!(residual < tolerance, "{residual}");
    assert_eq!(t["parameters"].as_object().unwrap().len(), 14);
    // The mean-velocity rows are part of the residual vector: each within its norm.
    let v: Vec<f64> = t["mean_velocity"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for (a, b) in v.iter().zip([1.30, 0.0, -0.38]) {
        assert!((a - b).abs() <= residual + 1e-15, "{v:?}");
    }
    // Model (63) has three velocity multipliers.
    assert_eq!(t["open_loop_multipliers"].as_array().unwrap().len(), 3);
    assert!(out.join("kinematics.toml").is_file() && out.join("trimmed.toml").is_file());

    let sim = dir.path().join("sim");
    let o = danaus(
        &[
            "-q",
            "simulate",
            out.join("trimmed.toml").to_str().unwrap(),
            "--no-figures",
        ],
        Some(&sim),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, first, last) = first_last(&sim.join("trajectory.csv"));
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    // Bound: the trim's periodicity residual (< tolerance) plus the integration error of
    // one wingbeat at the trim's rtol 1e-10 over some 200 adaptive steps (the simulation
    // steps to its 100 output times, the trim did not): tolerance + 200 * 1e-10 * |v|.
    let bound = tolerance + 200.0 * 1e-10 * 1.4;
    for c in ["vx_mps", "vy_mps", "vz_mps"] {
        let d = (last[col(c)] - first[col(c)]).abs();
        assert!(d < bound, "{c}: {d:e} >= {bound:e}");
    }
    // And the wingbeat moved it by the commanded mean velocity times the period.
    let period = last[col("t_s")] - first[col("t_s")];
    let dx = last[col("x_m")] - first[col("x_m")];
    assert!((dx / period - 1.30).abs() < bound, "{}", dx / period);
}

/// Model (62): the LQR brings the default perturbed start back to the trim (success,
/// stable closed loop), no control lets it diverge; both from one trim.
#[test]
fn lqr_converges_and_no_control_diverges_on_model_62() {
    let (resolved, trimmed) = trim_62();
    assert!(
        trimmed.report.residual < 1e-7,
        "{}",
        trimmed.report.residual
    );
    // docs/control.md: the (62) forward trim is open-loop unstable.
    assert!(trimmed.report.open_loop_multipliers[0] > 1.0);
    let mut request = FlyRequest {
        controller: ControllerKind::Lqr,
        wingbeats: 100,
        perturbation: danaus::control::perturb::DEFAULT_PERTURBATION
            .parse()
            .unwrap(),
        gust: None,
        sensing: Default::default(),
        success_velocity_mps: 1e-4,
        samples_per_wingbeat: 0,
        ..Default::default()
    };
    let lqr = fly_trimmed(resolved, trimmed, &request, &mut |_| {}, &mut |_| {}).unwrap();
    let r = &lqr.report;
    assert!(r.diverged.is_none(), "{:?}", r.diverged);
    assert!(r.closed_loop.success, "{r:?}");
    assert!(r.closed_loop.max_closed_loop_modulus < 1.0);
    // The error decays at least as the largest closed-loop multiplier predicts, from
    // ~0.1 m/s: 0.1 * |mu|^90 after 90 of the 100 wingbeats (ten times that as margin for
    // the transient of the non-normal A - BK).
    let predicted = 10.0 * 0.1 * r.closed_loop.max_closed_loop_modulus.powi(90);
    assert!(
        r.final_velocity_error_mps < predicted.max(1e-6),
        "{} vs {predicted:e}",
        r.final_velocity_error_mps
    );
    // A sensed 0.05 m/s head-wind step: a uniform wind enters only through the airspeed,
    // so the law brings the airspeed back to the trim's and the ground velocity then
    // differs from it by exactly the wind (to the same 1e-4 m/s).
    let gusty = FlyRequest {
        gust: Some("step:x:-0.05@0.5".parse().unwrap()),
        sensing: danaus::control_core::WindSensing::Airspeed,
        ..request.clone()
    };
    let g = fly_trimmed(resolved, trimmed, &gusty, &mut |_| {}, &mut |_| {}).unwrap();
    assert!(g.report.closed_loop.success, "{:?}", g.report);
    let last = g.records.last().unwrap();
    assert!(
        (last.log.velocity_error - 0.05).abs() < 1e-4,
        "{:?}",
        last.log
    );
    assert_eq!(last.log.wind, [-0.05, 0.0, 0.0]);
    request.controller = ControllerKind::None;
    request.wingbeats = 30;
    let none = fly_trimmed(resolved, trimmed, &request, &mut |_| {}, &mut |_| {}).unwrap();
    assert!(!none.report.closed_loop.success);
    assert!(none.report.closed_loop.max_closed_loop_modulus > 1.0);
    assert!(
        none.report.diverged.is_some()
            || none.report.final_velocity_error_mps > 100.0 * lqr.report.final_velocity_error_mps,
        "{:?}",
        none.report
    );
}

/// The (62) trim's open-loop scenario (`Trimmed::scenario`, the kinematics inline here)
/// returns to its start after one wingbeat: velocity, attitude and angular velocity.
#[test]
fn trimmed_scenario_of_model_62_returns_after_one_wingbeat() {
    let (resolved, trimmed) = trim_62();
    let mut s = trimmed.scenario(resolved, "kinematics.toml").unwrap();
    s.kinematics = danaus::KinematicsSource::Inline(Box::new(trimmed.kinematics.spec().clone()));
    let text = s.to_toml_string().unwrap();
    let s = Scenario::from_toml_str(&text, "trimmed").unwrap();
    let run = danaus::simulate(&s).unwrap();
    let (a, b) = (run.samples[0], *run.samples.last().unwrap());
    // Bound: the trim's residual (< its tolerance 1e-7) plus the integration error of one
    // wingbeat at rtol 1e-9 over some 200 adaptive steps, relative to |y| ~ 1 + |Omega|
    // (Omega ~ 10 rad/s): 1e-7 + 200 * 1e-9 * 11.
    let rtol = trimmed.spec.integrator.rtol;
    let bound = trimmed.spec.tolerance + 200.0 * rtol * 11.0;
    let dv = (b.velocity - a.velocity).norm();
    let dw = (b.angular_velocity - a.angular_velocity).norm();
    let deta = danaus::lie::so3::log(&(a.attitude.transpose() * b.attitude)).norm();
    assert!(
        dv < bound && dw < bound && deta < bound,
        "{dv:e} {dw:e} {deta:e} vs {bound:e}"
    );
}

/// Two shards merged (through their CSV and JSON texts) equal the unsharded Monte Carlo
/// byte for byte.
#[test]
fn monte_carlo_shards_merge_into_the_unsharded_result() {
    let (resolved, trimmed) = trim_62();
    let request = FlyRequest {
        controller: ControllerKind::Lqr,
        wingbeats: 4,
        perturbation: "vx=0.05,vz=0.02,roll=1,pitch=1,q=20"
            .parse::<Perturbation>()
            .unwrap(),
        gust: None,
        sensing: Default::default(),
        success_velocity_mps: 1e-2,
        samples_per_wingbeat: 0,
        ..Default::default()
    };
    let shard = |s: &str| danaus::analysis_core::sweep::Shard::parse(s).unwrap();
    let all = monte_carlo_shard(resolved, trimmed, &request, 5, shard("0/1"), &|| {}).unwrap();
    let mut parts = Vec::new();
    for s in ["1/2", "0/2"] {
        let t = monte_carlo_shard(resolved, trimmed, &request, 5, shard(s), &|| {}).unwrap();
        let (csv, js) = (t.to_csv("s.csv").unwrap(), t.summary_json().unwrap());
        parts.push((s.to_string(), MonteCarloTable::parse(s, &csv, &js).unwrap()));
    }
    assert_eq!(parts[0].1.rows.len(), 2);
    let merged = merge_monte_carlo(&parts).unwrap();
    assert_eq!(merged.to_csv("m").unwrap(), all.to_csv("m").unwrap());
    assert_eq!(merged.summary_json().unwrap(), all.summary_json().unwrap());
    // A shard given twice or missing is named.
    let twice = [parts[0].clone(), parts[0].clone(), parts[1].clone()];
    assert!(
        merge_monte_carlo(&twice)
            .unwrap_err()
            .to_string()
            .contains("two shards")
    );
    let missing = merge_monte_carlo(&parts[..1]).unwrap_err().to_string();
    assert!(missing.contains("in no shard"), "{missing}");
}

/// `danaus fly` on the command line writes every output of a flight; `--controller none`
/// fails with exit 1 and one line, its outputs written with `success` false.
#[test]
fn fly_writes_its_outputs_and_a_failed_flight_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("none");
    let o = danaus(
        &["fly", "--controller", "none", "--wingbeats", "12"],
        Some(&out),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error: ")).collect();
    assert_eq!(errors.len(), 1, "{err}");
    assert!(errors[0].contains("flight failed"), "{err}");
    let report = json(&out.join("closed_loop.json"));
    for key in [
        "closed_loop_multipliers",
        "max_closed_loop_modulus",
        "velocity_error_rms_last10_mps",
        "max_attitude_error_deg",
        "parameters_saturated",
        "success",
    ] {
        assert!(report.get(key).is_some(), "closed_loop.json lacks {key}");
    }
    assert_eq!(report["success"], false);
    for f in [
        "trajectory.csv",
        "trajectory.mcap",
        "wingbeats.csv",
        "trim.json",
        "kinematics.toml",
        "manifest.json",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // Either the figure is drawn (PNG + SVG) or its failure is a warning.
    assert!(
        out.join("closed_loop.png").is_file() || err.contains("warning: figure closed_loop"),
        "{err}"
    );
}

/// Bad values of the free-flight options: exit 1, one `error:` line naming the value,
/// nothing written.
#[test]
fn bad_options_exit_1_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["fly", "--perturb", "vw=1"], "vw"),
        (&["fly", "--perturb", "roll=1e9"], "roll"),
        (&["fly", "--gust", "gale:x:1"], "gust"),
        (&["fly", "--gust", "step:q:1@0"], "axis"),
        (&["trim", "--velocity", "1,2"], "VX,VY,VZ"),
        (&["trim", "--velocity", "1,nan,0"], "nan"),
    ];
    for (k, (args, named)) in cases.iter().enumerate() {
        let out = dir.path().join(format!("o{k}"));
        let o = danaus(args, Some(&out));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(named),
            "{args:?}: {err}"
        );
        assert!(!out.exists(), "{args:?}");
    }
    // A warning (the start time the trim ignores) is an error under --strict, met before
    // the trim runs: nothing written.
    let sc = dir.path().join("late.toml");
    std::fs::write(&sc, "[initial]\ntime = 0.01\n").unwrap();
    let out = dir.path().join("strict");
    let o = danaus(&["--strict", "trim", sc.to_str().unwrap()], Some(&out));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("initial] time") && err.contains("--strict"),
        "{err}"
    );
    assert!(!out.exists());
    let o = danaus(&["fly-merge", dir.path().to_str().unwrap()], None);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("Monte Carlo CSV"), "{err}");
}

/// `abdomen-study --model 62` flies the free thorax closed loop by default: every abdomen
/// mode is trimmed to the commanded velocity (within the (62) trim tolerance, 1e-7),
/// stabilised (closed-loop multipliers inside the unit circle while the open loop has one
/// outside), and, held over 50 wingbeats from the perturbed start, steady; `--open-loop`
/// runs the paper's open-loop study instead, without the closed-loop file.
#[test]
fn abdomen_study_of_model_62_is_closed_loop_by_default() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ab");
    let o = danaus(
        &[
            "-q",
            "abdomen-study",
            "--model",
            "62",
            "--wingbeats",
            "50",
            "--no-figures",
        ],
        Some(&out),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = json(&out.join("abdomen_study_closed_loop.json"));
    let cases = s["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 3, "measured, fixed, opposite");
    for c in cases {
        assert!(c["trim_residual"].as_f64().unwrap() < 1e-7, "{c}");
        assert!(c["open_loop_max_modulus"].as_f64().unwrap() > 1.0, "{c}");
        assert!(c["closed_loop_max_modulus"].as_f64().unwrap() < 1.0, "{c}");
        assert_eq!(c["steady"], serde_json::Value::Bool(true), "{c}");
    }
    assert!(
        !out.join("abdomen_study.csv").exists(),
        "(62) alone: no open-loop table"
    );

    let open = dir.path().join("open");
    let o = danaus(
        &[
            "-q",
            "abdomen-study",
            "--model",
            "62",
            "--open-loop",
            "--wingbeats",
            "2",
            "--no-figures",
        ],
        Some(&open),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(open.join("abdomen_study.csv").exists());
    assert!(!open.join("abdomen_study_closed_loop.json").exists());
}
