//! `danaus identify --model thorax` (the free thorax (62), multiple shooting) through the
//! binary: the run directory on the repository's synthetic trial and on the recorded
//! trial (when it is beside the workspace), and the one-line errors of bad input.

use std::path::{Path, PathBuf};

use danaus::Scenario;
use danaus::dynamics::ModelKind;

use super::identify_cli::{identify, json, stderr, synthetic_trial};

/// On the synthetic trial, one training wingbeat: `identify.json` names the model and
/// holds the node of the wingbeat, the attitude noise and the attitude agreement;
/// `identified.toml` is a (62) scenario starting at that node (its time, position,
/// velocity, body rate and pitch, read back from the text) and flying the identified
/// lift scale folded into the Sane-Dickinson coefficients.
#[test]
fn model_thorax_writes_the_report_and_a_free_thorax_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = identify(
        &synthetic_trial(),
        &out,
        &[
            "--model",
            "thorax",
            "--train",
            "1",
            "--free",
            "x0,v0,lift,drag",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = json(&out);
    assert_eq!(j["model"], "thorax");
    let nodes = j["thorax"]["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 1);
    assert_eq!(nodes[0]["wingbeat"], 1);
    assert!(j["thorax"]["attitude_noise"][1].as_f64().unwrap() > 0.0);
    let t = &j["training"];
    let (before, after) = (
        t["before"]["weighted_rms"].as_f64().unwrap(),
        t["after"]["weighted_rms"].as_f64().unwrap(),
    );
    assert!(after < before, "{after} >= {before}");
    assert!(t["after"]["attitude_rms"].is_f64());
    let text = std::fs::read_to_string(out.join("identified.toml")).unwrap();
    let s = Scenario::from_toml_str(&text, "identified.toml").unwrap();
    assert_eq!(s.model, ModelKind::PrescribedWings);
    let v: Vec<f64> = nodes[0]["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(s.initial.time, nodes[0]["time"].as_f64().unwrap());
    for a in 0..3 {
        assert!((s.initial.position[a] - v[a]).abs() < 1e-12);
        assert!((s.initial.velocity[a] - v[3 + a]).abs() < 1e-12);
        assert!((s.initial.angular_velocity.unwrap()[a] - v[6 + a]).abs() < 1e-9);
    }
    let pitch = nodes[0]["thorax_pitch"].as_f64().unwrap();
    assert!((s.initial.thorax_pitch.unwrap() - pitch).abs() < 1e-9);
    assert!(s.description.unwrap().contains("Model (62) calibrated"));
}

/// Bad input with `--model thorax`: a scenario of model (63), a force fit, a training
/// window beyond the trial: one-line errors naming the item, before any output.
#[test]
fn model_thorax_bad_input_is_a_one_line_error() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("position.toml");
    std::fs::write(&scenario, "model = \"prescribed-thorax\"\n").unwrap();
    let cases: [(&[&str], &str); 3] = [
        (
            &[
                "--model",
                "thorax",
                "--scenario",
                scenario.to_str().unwrap(),
            ],
            "prescribed-wings (62)",
        ),
        (
            &["--model", "thorax", "--fit", "force"],
            "(62) fits the trajectory only",
        ),
        (
            &["--model", "thorax", "--train", "1-99"],
            "training window `1-99`",
        ),
    ];
    for (k, (args, expected)) in cases.iter().enumerate() {
        let out = dir.path().join(format!("out{k}"));
        let o = identify(&synthetic_trial(), &out, args);
        assert_ne!(o.status.code(), Some(0), "{args:?}");
        let e = stderr(&o);
        assert!(e.contains(expected), "{args:?}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
        assert!(!out.join("identify.json").exists());
    }
}

/// The recorded trial beside the workspace (`DANAUS_SHARED_DIR` or
/// `<workspace>/../shared`), `--model thorax --train 1-3`: end to end, `identify.json`
/// names the model and the fit lowers the weighted residual of the fitted wingbeats.
/// Absent, the test says so and passes, unless `DANAUS_REQUIRE_SHARED=1`.
#[test]
fn recorded_trial_is_identified_with_the_free_thorax() {
    let shared = std::env::var_os("DANAUS_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared"));
    let trial = shared.join("data/vicon/monarch_trial_196.csv");
    if !trial.exists() {
        assert!(
            std::env::var("DANAUS_REQUIRE_SHARED").as_deref() != Ok("1"),
            "DANAUS_REQUIRE_SHARED=1 but the recorded trial {} is absent",
            trial.display()
        );
        eprintln!("skipped: the recorded trial {} is absent", trial.display());
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = identify(&trial, &out, &["--model", "thorax", "--train", "1-3"]);
    eprintln!("{}", String::from_utf8_lossy(&o.stdout));
    let j = json(&out);
    assert_eq!(j["model"], "thorax");
    // Converged or not, the outputs are written; unconverged, the command fails.
    assert_eq!(
        o.status.code() == Some(0),
        j["converged"] == true,
        "{}",
        stderr(&o)
    );
    let t = &j["training"];
    let before = t["before"]["weighted_rms"].as_f64().unwrap();
    let after = t["after"]["weighted_rms"].as_f64().unwrap();
    assert!(after < before, "{after} >= {before}");
    assert!(j["prediction"]["after"]["velocity_rms"].is_f64());
    assert!(out.join("identified.toml").exists());
}
