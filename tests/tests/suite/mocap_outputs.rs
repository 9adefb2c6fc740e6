//! `danaus mocap` on the shipped synthetic trial: its outputs exist, the fitted kinematics
//! TOML loads back as a scenario's kinematics, and the fit recovers the kinematics the
//! synthetic trial encodes (the authors' fits).

use std::path::PathBuf;

use danaus::cli::run_args;
use danaus::kinematics::{Angle, FlightKinematics};
use danaus::{Scenario, simulate};

#[test]
fn mocap_outputs_round_trip_into_a_scenario() {
    let trial =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data/trials/monarch_synthetic.csv");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("mocap");
    run_args([
        "danaus",
        "-q",
        "mocap",
        trial.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-figures",
    ])
    .unwrap();
    for f in ["frames.csv", "kinematics.toml", "summary.txt"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let frames = std::fs::read_to_string(out.join("frames.csv")).unwrap();
    assert_eq!(frames.lines().count(), 1 + 99, "header + one row per frame");

    let fitted = FlightKinematics::load(&out.join("kinematics.toml")).unwrap();
    let paper = FlightKinematics::monarch_paper();
    assert!((fitted.frequency() - paper.frequency()).abs() < 0.05);
    // The fitted flapping angle follows the encoded one within a few degrees (0.2 mm
    // marker noise) over the trial.
    let worst = (0..=98)
        .map(|k| {
            let t = k as f64 / 200.0;
            (fitted.angle(Angle::Phi, t).value - paper.angle(Angle::Phi, t).value).abs()
        })
        .fold(0.0, f64::max);
    assert!(
        worst.to_degrees() < 3.0,
        "phi differs by {} deg",
        worst.to_degrees()
    );

    let sc = dir.path().join("s.toml");
    std::fs::write(
        &sc,
        "kinematics = { file = \"mocap/kinematics.toml\" }\n[duration]\nwingbeats = 1\n",
    )
    .unwrap();
    let s = Scenario::load(&sc).unwrap();
    let traj = simulate(&s).unwrap();
    assert!((traj.frequency - fitted.frequency()).abs() < 1e-12);
}
