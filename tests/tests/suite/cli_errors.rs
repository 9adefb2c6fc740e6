//! The command line's error path: bad input -> an error of one line naming the cause, and
//! nothing written.

use danaus::cli::run_args;

#[test]
fn missing_scenario_file_is_one_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let e = run_args([
        "danaus",
        "-q",
        "simulate",
        "/no/such/scenario.toml",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert!(e.contains("/no/such/scenario.toml"), "{e}");
    assert!(!e.contains('\n'), "{e}");
    assert!(!out.exists(), "nothing may be written");
}

#[test]
fn malformed_scenario_is_one_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "model = \"prescribed-thorax\"\n[duration]\nwingbeats = -2\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let e = run_args([
        "danaus",
        "-q",
        "simulate",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert!(e.contains("duration.wingbeats"), "{e}");
    assert!(!out.exists());
}

#[test]
fn bad_morphology_file_in_scenario_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let morph = dir.path().join("insect.toml");
    std::fs::write(&morph, "this is not = = toml\n").unwrap();
    let sc = dir.path().join("s.toml");
    std::fs::write(&sc, "morphology = { file = \"insect.toml\" }\n").unwrap();
    let out = dir.path().join("out");
    let e = run_args([
        "danaus",
        "-q",
        "simulate",
        sc.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert!(e.contains("morphology"), "{e}");
    assert!(!e.contains('\n'), "{e}");
    assert!(!out.exists());
}

#[test]
fn mocap_on_a_non_trial_fails_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("trial.csv");
    std::fs::write(&bad, "Trajectories\n200,Hz\n,,T1,,\nFrame,Sub Frame,X,Y\n").unwrap();
    let out = dir.path().join("out");
    let e = run_args([
        "danaus",
        "-q",
        "mocap",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert!(e.contains("trial.csv"), "{e}");
    assert!(!e.contains('\n'), "{e}");
    assert!(!out.exists());
}

#[test]
fn a_good_run_writes_every_output_and_no_temporary_files() {
    let dir = tempfile::tempdir().unwrap();
    let sc = dir.path().join("s.toml");
    std::fs::write(&sc, "[duration]\nwingbeats = 1\n").unwrap();
    let out = dir.path().join("out");
    run_args([
        "danaus",
        "-q",
        "simulate",
        sc.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-figures",
    ])
    .unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "manifest.json",
            "scenario.toml",
            "trajectory.csv",
            "trajectory.mcap"
        ]
    );
}

/// clap's errors go through the same contract as every other error: one line, no usage
/// block, and nothing written.
#[test]
fn usage_errors_are_one_line_without_usage() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    for args in [
        &["danaus", "takeoff"][..],
        &["danaus", "simulate", "--bogus", "--out", o],
        &["danaus", "floquet", "--joint-damping", "-1", "--out", o],
        &["danaus", "sweep-merge", "a.csv"],
    ] {
        let e = run_args(args.iter().copied()).unwrap_err();
        assert!(!e.contains('\n') && !e.contains("Usage:"), "{args:?}: {e}");
        assert!(e.ends_with("(see --help)"), "{args:?}: {e}");
        assert!(!out.exists(), "{args:?}");
    }
}
