//! The scenario format: unknown keys are errors that name the key and the line; every
//! shipped scenario loads.

use std::path::PathBuf;

use danaus::Scenario;

#[test]
fn unknown_keys_are_rejected_with_key_and_line() {
    let dir = tempfile::tempdir().unwrap();
    for (text, key, line) in [
        ("modle = \"full\"\n", "modle", 1),
        (
            "[initial]\nposition = [0.0, 0.0, 0.0]\nspeed = 1.0\n",
            "speed",
            3,
        ),
        (
            "[dynamics.aero]\nnodes = 8\nturbulence = true\n",
            "turbulence",
            3,
        ),
        ("wind = [1.0, 0.0, 0.0]\n", "wind", 1),
        (
            "[integrator]\nmethod = \"dopri5\"\ntolerance = 1e-6\n",
            "tolerance",
            3,
        ),
        ("[duration]\nstrokes = 5\n", "strokes", 2),
    ] {
        let p = dir.path().join("bad.toml");
        std::fs::write(&p, text).unwrap();
        let e = Scenario::load(&p).unwrap_err().to_string();
        assert!(e.contains(key), "{e}");
        assert!(e.contains(&format!("line {line}")), "{e}");
        assert!(e.contains("bad.toml"), "{e}");
        assert!(!e.contains('\n'), "one line: {e}");
    }
}

#[test]
fn every_shipped_scenario_loads() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data/scenarios");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let s = Scenario::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            if matches!(s.kinematics, danaus::KinematicsSource::Trial(_)) {
                // Resolved by `shipped_trial_scenario_resolves` (needs the recorded trial).
                continue;
            }
            s.resolve()
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            n += 1;
        }
    }
    assert!(n >= 1);
}

/// The shipped scenario whose kinematics are fitted to the recorded trial resolves (the
/// trial is read and fitted); ignored, with the reason shown, without `../shared`.
#[test]
#[cfg_attr(
    not(danaus_shared),
    ignore = "needs ../shared/data (the recorded trial)"
)]
fn shipped_trial_scenario_resolves() {
    let p =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data/scenarios/monarch_trial_196.toml");
    let r = Scenario::load(&p).unwrap().resolve().unwrap();
    assert!(r.measured.is_some(), "the fit is kept for the figures");
    assert!((r.kinematics.frequency() - 10.2247).abs() < 0.15);
}
