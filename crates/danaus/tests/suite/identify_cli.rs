//! `danaus identify` through the binary: the run directory on the repository's synthetic
//! trial, the scenario it writes flying the calibrated model, the one-line errors, and
//! (when it is beside the workspace) the recorded trial.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use danaus::Scenario;
use danaus::aero::model::CoefficientScales;
use danaus::dynamics::{Model, PrescribedThoraxModel};
use danaus::lie::Vec3;

fn danaus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_danaus"))
}

/// The repository's synthetic trial.
pub fn synthetic_trial() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/trials/monarch_synthetic.csv")
}

/// `danaus identify TRIAL --out OUT EXTRA...`.
pub fn identify(trial: &Path, out: &Path, extra: &[&str]) -> Output {
    danaus()
        .arg("identify")
        .arg(trial)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

/// A run's standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

/// `DIR/identify.json`.
pub fn json(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("identify.json")).unwrap()).unwrap()
}

/// On the synthetic trial: `identify.json` with every free parameter, the training and
/// prediction agreement and per-wingbeat errors; `identified.toml` a scenario whose model
/// (63) is the calibrated one: its accelerations equal those of the original model with
/// the identified scales applied in the hot path, to round-off (the Sane-Dickinson
/// coefficients scaled and the pitch axis moved are the same forces).
#[test]
fn identify_writes_the_report_and_a_scenario_flying_the_calibrated_model() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = identify(
        &synthetic_trial(),
        &out,
        &["--free", "v0,lift,drag,rotational", "--train", "1-3"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = json(&out);
    assert_eq!(j["converged"], true);
    assert_eq!(j["parameters"].as_array().unwrap().len(), 6);
    assert_eq!(j["train"]["last"], 3);
    let available = j["wingbeats_available"].as_u64().unwrap() as usize;
    assert!(available > 3);
    assert_eq!(j["per_wingbeat"].as_array().unwrap().len(), available);
    assert!(j["prediction"]["after"]["forward_speed_ratio"].is_f64());
    let before = j["training"]["before"]["weighted_rms"].as_f64().unwrap();
    let after = j["training"]["after"]["weighted_rms"].as_f64().unwrap();
    assert!(after <= before, "{after} > {before}");

    let v: Vec<f64> = j["final_values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let calibrated = Scenario::load(&out.join("identified.toml"))
        .unwrap()
        .resolve()
        .unwrap();
    assert_eq!(calibrated.scenario.initial.velocity, [v[3], v[4], v[5]]);
    let original = danaus::identify::identify_scenario(None, &synthetic_trial())
        .unwrap()
        .resolve()
        .unwrap();
    let scales = CoefficientScales {
        lift: v[6],
        drag: v[7],
        rotational: v[8],
    };
    let (b0, b1) = (
        original.multibody().unwrap(),
        calibrated.multibody().unwrap(),
    );
    let k = &original.kinematics;
    let model = PrescribedThoraxModel::new(b1, k.clone(), k.clone());
    for t in [0.013, 0.041, 0.077] {
        let y = PrescribedThoraxModel::<danaus::kinematics::FlightKinematics>::state(
            &Vec3::zeros(),
            &Vec3::new(v[3], v[4], v[5]),
        );
        let e = model.evaluate(t, &y).unwrap();
        let omega_dot: Vec3 = e.acceleration.fixed_rows::<3>(3).into_owned();
        let joints = [6, 9, 12].map(|o| e.acceleration.fixed_rows::<3>(o).into_owned());
        let s = b0
            .position_acceleration_scaled(
                t,
                &e.configuration,
                &e.velocity,
                &omega_dot,
                &joints,
                &scales,
            )
            .unwrap();
        let (a1, a0) = (
            e.acceleration.fixed_rows::<3>(0),
            s.acceleration.fixed_rows::<3>(0),
        );
        // A few roundings of the force sums (|a| ~ g): 1e-12 relative.
        assert!(
            (a1 - a0).norm() < 1e-12 * (a0.norm() + 9.81),
            "t = {t}: {a1} vs {a0}"
        );
    }
}

/// Bad input: an unknown parameter name and a training window beyond the trial, each a
/// one-line error naming the item, before any output is published.
#[test]
fn bad_names_and_windows_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let o = identify(
        &synthetic_trial(),
        &dir.path().join("a"),
        &["--free", "lift,camber"],
    );
    assert_ne!(o.status.code(), Some(0));
    let e = stderr(&o);
    assert!(e.contains("unknown parameter `camber`"), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    let o = identify(
        &synthetic_trial(),
        &dir.path().join("b"),
        &["--train", "2-9"],
    );
    assert_ne!(o.status.code(), Some(0));
    let e = stderr(&o);
    assert!(
        e.contains("training window `2-9`") && e.contains("complete wingbeats"),
        "{e}"
    );
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(!dir.path().join("b/identify.json").exists());
    // A scenario in its own wake (the extended profile): refused naming the key.
    let scenario = dir.path().join("extended.toml");
    std::fs::write(
        &scenario,
        "name = \"extended\"\nmodel = \"prescribed-thorax\"\n[dynamics.aero]\nprofile = \"extended\"\n",
    )
    .unwrap();
    let o = identify(
        &synthetic_trial(),
        &dir.path().join("c"),
        &["--scenario", scenario.to_str().unwrap()],
    );
    assert_ne!(o.status.code(), Some(0));
    let e = stderr(&o);
    assert!(e.contains("[dynamics.aero.induced] enabled"), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(!dir.path().join("c/identify.json").exists());
}

/// `--fit both` with the kinematic offsets free on the synthetic trial: converged, the
/// figures written beside the report (or a warning naming them, without a font), and
/// `identified.toml` carrying the offsets in its inline kinematics: the flapping and
/// pitch means and the stroke-plane angle moved by exactly the estimates.
#[test]
fn offsets_and_the_force_fit_reach_the_scenario_and_the_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = identify(
        &synthetic_trial(),
        &out,
        &[
            "--free",
            "v0,lift,drag,stroke,pitch,stroke_plane",
            "--fit",
            "both",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = json(&out);
    assert_eq!(j["converged"], true);
    assert_eq!(j["fit"], "both");
    assert!(j["training"]["after"]["force_rms"].is_f64());
    for stem in ["identify_trajectory", "identify_correlation"] {
        assert!(
            out.join(format!("{stem}.png")).exists() || stderr(&o).contains(stem),
            "{stem}: {}",
            stderr(&o)
        );
    }
    let v: Vec<f64> = j["final_values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(v.len(), 15);
    let calibrated = Scenario::load(&out.join("identified.toml"))
        .unwrap()
        .resolve()
        .unwrap();
    let original = danaus::identify::identify_scenario(None, &synthetic_trial())
        .unwrap()
        .resolve()
        .unwrap();
    use danaus::kinematics::Angle;
    let (k0, k1) = (&original.kinematics, &calibrated.kinematics);
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    assert!(close(k1.mean(Angle::Phi), k0.mean(Angle::Phi) + v[9]));
    assert!(close(k1.mean(Angle::Theta), k0.mean(Angle::Theta) + v[10]));
    assert!(close(
        k1.stroke_plane_angle(),
        k0.stroke_plane_angle() + v[11]
    ));
}

/// An unknown `--fit` target is a one-line error naming it, before any output.
#[test]
fn an_unknown_fit_target_is_a_one_line_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = identify(&synthetic_trial(), &out, &["--fit", "energy"]);
    assert_ne!(o.status.code(), Some(0));
    let e = stderr(&o);
    assert!(
        e.contains("fit target `energy`") && e.contains("trajectory, force, both"),
        "{e}"
    );
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(!out.join("identify.json").exists());
}

/// A fit stopped before its tolerance (one iteration allowed) still publishes its
/// outputs, with `converged: false`, and then fails with a one-line error.
#[test]
fn an_unconverged_fit_writes_its_outputs_and_fails() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = identify(&synthetic_trial(), &out, &["--max-iterations", "1"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("did not converge after 1 iterations"), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    let j = json(&out);
    assert_eq!(j["converged"], false);
    assert_eq!(j["iterations"], 1);
    assert!(out.join("identified.toml").exists());
}

/// The recorded trial beside the workspace (`DANAUS_SHARED_DIR` or `<workspace>/../shared`):
/// identified on wingbeats 1-3 and predicted on the rest. Absent, the test says so and
/// passes, unless `DANAUS_REQUIRE_SHARED=1`.
#[test]
fn recorded_trial_is_identified_and_cross_validated() {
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
    let o = identify(&trial, &out, &["--train", "1-3"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = json(&out);
    eprintln!("{}", String::from_utf8_lossy(&o.stdout));
    assert_eq!(j["converged"], true);
    let t = &j["training"];
    let before = t["before"]["weighted_rms"].as_f64().unwrap();
    let after = t["after"]["weighted_rms"].as_f64().unwrap();
    assert!(after < before, "{after} >= {before}");
    // The target: forward and climb speed within 5 % of the recording on the
    // fitted wingbeats (the paper's model alone over-predicts both).
    for key in ["forward_speed_ratio", "climb_speed_ratio"] {
        let r = t["after"][key].as_f64().unwrap();
        assert!((r - 1.0).abs() < 0.05, "{key} = {r}");
    }
    assert!(j["prediction"]["after"]["velocity_rms"].is_f64());
}

/// The round trip of the wing mass-centre offset: identify frees it on the synthetic trial,
/// `identified.toml` (as text, read back) carries it in `wing_mass_centre_offset_m`, and
/// model (63) of that scenario, flown from the fitted start state at the recorded frames
/// with no parameter applied, is identify's own simulated trajectory after the fit (to
/// the integrator's tolerance: the two runs differ only by the round-off of the folded
/// pitch axis). The same scenario without the key flies measurably elsewhere.
#[test]
fn identified_toml_flies_the_wing_mass_centre_offset() {
    use danaus::identify::{IdentifyRequest, identified_scenario, identify_resolved};
    let trial = synthetic_trial();
    let resolved = danaus::identify::identify_scenario(None, &trial)
        .unwrap()
        .resolve()
        .unwrap();
    let request = IdentifyRequest {
        free: "v0,lift,wing_mass_centre".into(),
        train: Some("1-2".into()),
        ..IdentifyRequest::new(&trial)
    };
    let id = identify_resolved(&resolved, &request).unwrap().result;
    assert!(id.converged, "{}", id.stop_reason);
    let delta = id.final_values[12];
    let text = identified_scenario(&resolved, &id)
        .unwrap()
        .to_toml_string()
        .unwrap();
    let scenario = Scenario::from_toml_str(&text, "identified.toml").unwrap();
    assert_eq!(scenario.wing_mass_centre_offset_m, Some(delta));
    let with = gap_to_fit(&scenario, &resolved, &id);
    let without = gap_to_fit(
        &Scenario {
            wing_mass_centre_offset_m: None,
            ..scenario.clone()
        },
        &resolved,
        &id,
    );
    eprintln!("delta = {delta:.3e} m: gap {with:.3e} m with the key, {without:.3e} m without");
    // rtol 1e-8 over the trial's metre-scale positions.
    assert!(
        with < 1e-6,
        "with the key: {with:.3e} m (delta = {delta:.3e} m)"
    );
    assert!(without > 100.0 * 1e-6, "without the key: {without:.3e} m");
}

/// A lifting-line scenario's calibration goes to `[dynamics.aero.scales]` (the
/// Sane-Dickinson constants cannot hold it): read back from its text, `identified.toml`
/// flies identify's own simulated trajectory after the fit; with the scales reset to 1 it
/// flies elsewhere.
#[test]
fn identified_toml_carries_the_lifting_line_scales() {
    use danaus::identify::{IdentifyRequest, identified_scenario, identify_resolved};
    let trial = synthetic_trial();
    let mut base = Scenario::monarch_default();
    base.dynamics.aero.coefficients =
        danaus::aero::CoefficientModel::LiftingLine(danaus::aero::LiftingLineSuction::default());
    let resolved = danaus::identify::identify_scenario(Some(base), &trial)
        .unwrap()
        .resolve()
        .unwrap();
    let request = IdentifyRequest {
        free: "v0,lift,drag".into(),
        train: Some("1-2".into()),
        ..IdentifyRequest::new(&trial)
    };
    let id = identify_resolved(&resolved, &request).unwrap().result;
    assert!(id.converged, "{}", id.stop_reason);
    let (lift, drag) = (id.final_values[6], id.final_values[7]);
    let text = identified_scenario(&resolved, &id)
        .unwrap()
        .to_toml_string()
        .unwrap();
    let scenario = Scenario::from_toml_str(&text, "identified.toml").unwrap();
    let scales = scenario.dynamics.aero.scales;
    assert_eq!(
        (scales.lift, scales.drag, scales.rotational),
        (lift, drag, 1.0)
    );
    let with = gap_to_fit(&scenario, &resolved, &id);
    let mut unscaled = scenario.clone();
    unscaled.dynamics.aero.scales = CoefficientScales::UNIT;
    let without = gap_to_fit(&unscaled, &resolved, &id);
    eprintln!(
        "lift x{lift:.4}, drag x{drag:.4}: gap {with:.3e} m with the scales, {without:.3e} m without"
    );
    // rtol 1e-8 over the trial's metre-scale positions, as above.
    assert!(with < 1e-6, "with the scales: {with:.3e} m");
    assert!(
        without > 100.0 * 1e-6,
        "without the scales: {without:.3e} m"
    );
}

/// The largest distance between the positions `s` flies as model (63) from the fitted
/// start state of `id` (at the trial's frame times, identify's integrator, the neutral
/// scales) and identify's own simulated positions after the fit.
fn gap_to_fit(
    s: &Scenario,
    resolved: &danaus::Resolved,
    id: &danaus::analysis_core::identify::Identification,
) -> f64 {
    use danaus::analysis_core::identify::{IdentifyOptions, ODE_NEUTRAL, ScaledThorax};
    let times = &id_times(resolved);
    let y0 = nalgebra::SVector::<f64, 6>::from_column_slice(&id.final_values[..6]);
    let r = s.resolve().unwrap();
    let body = r.multibody().unwrap();
    let flight = ScaledThorax {
        body: &body,
        joints: &r.kinematics,
        attitude: &r.kinematics,
        variants: None,
    };
    let p = nalgebra::SVector::from(ODE_NEUTRAL);
    let flown = flight
        .states(
            times[0],
            &y0,
            &p,
            times,
            &IdentifyOptions::default().integrator,
        )
        .unwrap();
    flown
        .iter()
        .zip(&id.simulated[1])
        .map(|(a, b)| (a.fixed_rows::<3>(0) - b.fixed_rows::<3>(0)).norm())
        .fold(0.0, f64::max)
}

/// The recorded frame times of a resolved trial.
fn id_times(resolved: &danaus::Resolved) -> Vec<f64> {
    let fit = resolved.measured.as_ref().unwrap();
    fit.processed.frames.iter().map(|f| f.time).collect()
}

/// `wing_mass_centre_offset_m` is checked: not finite, moving the centre off the wing, or
/// on a scenario that `simulate` flies on the linked body (the bodies' loads on), each a
/// one-line error naming the key.
#[test]
fn the_wing_mass_centre_offset_key_is_checked() {
    let base = Scenario::monarch_default();
    let with = |delta: f64, bodies: bool| {
        let mut s = base.clone();
        s.wing_mass_centre_offset_m = Some(delta);
        s.dynamics.aero.body.enabled = bodies;
        s
    };
    assert!(with(0.003, false).resolve().is_ok());
    for (s, cause) in [
        (with(f64::NAN, false), "finite"),
        (with(0.2, false), "off the wing"),
        (with(-0.2, false), "off the wing"),
        (with(0.003, true), "linked body"),
    ] {
        let e = s
            .validate("test")
            .and_then(|_| s.resolve().map(|_| ()))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("wing_mass_centre_offset_m") && e.contains(cause) && !e.contains('\n'),
            "{e}"
        );
    }
}
