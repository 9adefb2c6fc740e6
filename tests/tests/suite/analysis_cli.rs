//! The analysis commands of the command line, end to end through `danaus::cli::run_args`:
//! the Floquet verdict of the default scenario's periodic orbit, and a sweep split into
//! shards whose merge equals the unsharded run byte for byte.

use danaus::cli::run_args;

/// `danaus floquet` on the embedded Monarch (model 63): the JSON says stable, every
/// multiplier is strictly inside the unit circle, and the table and JSON are written.
#[test]
fn floquet_of_the_default_scenario_is_stable() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("floquet");
    run_args([
        "danaus",
        "-q",
        "floquet",
        "--model",
        "position",
        "--convergence-wingbeats",
        "3",
        "--no-figures",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("floquet.json")).unwrap()).unwrap();
    assert_eq!(json["verdict"], "stable", "{json}");
    let multipliers = json["multipliers"].as_array().unwrap();
    assert_eq!(multipliers.len(), 3, "(63) acts on x_dot: 3 multipliers");
    let max = multipliers
        .iter()
        .map(|m| m["re"].as_f64().unwrap().hypot(m["im"].as_f64().unwrap()))
        .fold(0.0, f64::max);
    assert!(max < 1.0, "max |mu| = {max}");
    assert!(max > 0.0, "max |mu| = {max}");
    let reported = json["max_modulus"].as_f64().unwrap();
    assert!((reported - max).abs() < 1e-12, "{reported} vs {max}");
    // A stable orbit decays: positive e-folding time, -1 / ln |mu_max|.
    let decay = json["decay_time_wingbeats"].as_f64().unwrap();
    assert!(
        (decay + 1.0 / max.ln()).abs() < 1e-9 * decay.abs(),
        "{decay}"
    );
    let table = std::fs::read_to_string(out.join("floquet.md")).unwrap();
    assert!(table.contains("stable"), "{table}");
}

/// A bad model name is a one-line usage error and nothing is written.
#[test]
fn floquet_rejects_an_unknown_model() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("floquet");
    let e = run_args([
        "danaus",
        "-q",
        "floquet",
        "--model",
        "rigid",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert!(e.contains("rigid"), "{e}");
    assert!(!out.exists());
}

const TINY_SWEEP: &str = r#"
design = "grid"
outputs = ["forward_speed", "climb_rate"]
[base]
model = "position"
wingbeats = 2
average_wingbeats = 1
samples_per_wingbeat = 8
[[parameters]]
name = "abdomen_amplitude_scale"
min = 0.0
max = 2.0
count = 3
[[parameters]]
name = "abdomen_phase_deg"
min = 0.0
max = 180.0
count = 2
"#;

/// `danaus sweep` unsharded, then as shards 0/2 and 1/2, then `danaus sweep-merge`: the
/// merged CSV equals the unsharded one byte for byte, and the shards split the points.
#[test]
fn sharded_sweep_merges_to_the_unsharded_run() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("tiny.toml");
    std::fs::write(&spec, TINY_SWEEP).unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let s = spec.to_str().unwrap();
    run_args(["danaus", "-q", "sweep", s, "--no-figures", "--out", o]).unwrap();
    for shard in ["0/2", "1/2"] {
        run_args([
            "danaus",
            "-q",
            "sweep",
            s,
            "--shard",
            shard,
            "--no-figures",
            "--out",
            o,
        ])
        .unwrap();
    }
    let whole = std::fs::read(out.join("sweep.csv")).unwrap();
    let shard0 = std::fs::read_to_string(out.join("sweep-shard-0-of-2.csv")).unwrap();
    let shard1 = std::fs::read_to_string(out.join("sweep-shard-1-of-2.csv")).unwrap();
    // 6 points: indices 0, 2, 4 and 1, 3, 5 (two comment/header lines each).
    assert_eq!(shard0.lines().count(), 2 + 3, "{shard0}");
    assert_eq!(shard1.lines().count(), 2 + 3, "{shard1}");
    let merged = dir.path().join("merged.csv");
    run_args([
        "danaus",
        "-q",
        "sweep-merge",
        out.join("sweep-shard-1-of-2.csv").to_str().unwrap(),
        out.join("sweep-shard-0-of-2.csv").to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ])
    .unwrap();
    assert_eq!(std::fs::read(&merged).unwrap(), whole);
    let text = String::from_utf8(whole).unwrap();
    assert_eq!(text.lines().count(), 2 + 6, "{text}");
    assert!(
        text.starts_with("# danaus sweep, points = 6, spec = "),
        "{text}"
    );
    // Every output is a finite number.
    for line in text.lines().skip(2) {
        for field in line.split(',') {
            let v: f64 = field.parse().unwrap();
            assert!(v.is_finite(), "{line}");
        }
    }
    // A merge missing a shard is a one-line error naming the missing point.
    let e = run_args([
        "danaus",
        "-q",
        "sweep-merge",
        out.join("sweep-shard-0-of-2.csv").to_str().unwrap(),
        "--out",
        dir.path().join("bad.csv").to_str().unwrap(),
    ])
    .unwrap_err();
    assert!(e.contains("missing"), "{e}");
    assert!(!e.contains('\n'), "{e}");
    assert!(!dir.path().join("bad.csv").exists());
}
