//! Sweeps: shard merge equals the single run byte for byte, Latin-hypercube
//! stratification, grid order, spec and shard errors.

use danaus_analysis::sweep::{
    BaseCase, BuiltinEvaluator, Shard, SplitMix64, SweepEvaluator, SweepResult, SweepSpec,
    latin_hypercube, merge_shards, run_sweep,
};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A cheap analytic evaluator (the shard logic does not depend on the physics).
struct Analytic;
impl SweepEvaluator for Analytic {
    fn evaluate(&self, p: &[(String, f64)]) -> danaus_analysis::Result<Vec<(String, f64)>> {
        let x = p[0].1;
        let y = p.get(1).map(|q| q.1).unwrap_or(0.0);
        Ok(vec![
            ("f".into(), (x * 1.3).sin() * y.exp() / 3.0),
            ("g".into(), x * y),
        ])
    }
}

const GRID: &str = r#"
design = "grid"
outputs = ["f", "g"]
[[parameters]]
name = "a"
min = -1.0
max = 2.0
count = 7
[[parameters]]
name = "b"
min = 0.0
max = 0.5
count = 5
"#;

#[test]
fn merged_shards_equal_the_single_run_byte_for_byte() {
    let spec = SweepSpec::from_toml_str(GRID, "grid").unwrap();
    let calls = AtomicUsize::new(0);
    let single = run_sweep(&spec, Shard::ALL, &Analytic, &|_, _| {
        calls.fetch_add(1, Ordering::Relaxed);
    })
    .unwrap()
    .to_csv();
    assert_eq!(
        calls.load(Ordering::Relaxed),
        35,
        "one progress call per point"
    );
    for n in [1, 2, 3, 8, 40] {
        let mut shards: Vec<(String, String)> = (0..n)
            .map(|i| {
                let s = Shard::parse(&format!("{i}/{n}")).unwrap();
                (
                    format!("shard{i}.csv"),
                    run_sweep(&spec, s, &Analytic, &|_, _| {}).unwrap().to_csv(),
                )
            })
            .collect();
        shards.reverse(); // order of the files does not matter
        assert_eq!(merge_shards(&shards).unwrap(), single, "{n} shards");
        if n > 1 {
            // A missing shard and a duplicated shard are both detected.
            let without0: Vec<(String, String)> = shards
                .iter()
                .filter(|s| s.0 != "shard0.csv")
                .cloned()
                .collect();
            let missing = merge_shards(&without0).unwrap_err().to_string();
            assert!(missing.contains("missing"), "{missing}");
            let mut dup = shards.clone();
            dup.push(shards.last().unwrap().clone()); // shard 0: holds point 0
            let e = merge_shards(&dup).unwrap_err().to_string();
            assert!(e.contains("twice"), "{e}");
        }
    }
    // Rows in point order, last parameter fastest.
    let lines: Vec<&str> = single.lines().collect();
    assert!(lines[0].starts_with("# danaus sweep, points = 35, spec = "));
    assert_eq!(lines[1], "point_count,a,b,f,g");
    assert!(lines[2].starts_with("0,-1.0,0.0,"));
    assert!(lines[3].starts_with("1,-1.0,0.125,"));
    assert!(lines[36].starts_with("34,2.0,0.5,"));
}

#[test]
fn latin_hypercube_puts_one_point_in_every_stratum() {
    for (n, seed) in [(1usize, 0u64), (7, 1), (100, 42), (257, 9)] {
        let ranges = [(0.0, 1.0), (-3.0, 5.0), (10.0, 10.5)];
        let pts = latin_hypercube(n, &ranges, seed);
        assert_eq!(pts.len(), n);
        for (j, (lo, hi)) in ranges.iter().enumerate() {
            let mut seen = vec![false; n];
            for p in &pts {
                let s = ((p[j] - lo) / (hi - lo) * n as f64).floor() as usize;
                assert!(
                    s < n && !seen[s],
                    "dimension {j}: stratum {s} twice or outside"
                );
                seen[s] = true;
            }
            assert!(seen.iter().all(|s| *s));
        }
        assert_eq!(pts, latin_hypercube(n, &ranges, seed), "deterministic");
    }
    assert_ne!(
        latin_hypercube(10, &[(0.0, 1.0)], 1),
        latin_hypercube(10, &[(0.0, 1.0)], 2)
    );
    // splitmix64 reference values (seed 1234567, Vigna's splitmix64.c).
    let mut r = SplitMix64::new(1234567);
    assert_eq!(r.next_u64(), 6457827717110365317);
    assert_eq!(r.next_u64(), 3203168211198807973);
    // Uniform in [0, 1): mean near 1/2.
    let mut r = SplitMix64::new(5);
    let mean: f64 = (0..20000).map(|_| r.next_f64()).sum::<f64>() / 20000.0;
    assert!((mean - 0.5).abs() < 0.01);
}

#[test]
fn lhs_spec_shards_and_merges() {
    let text = r#"
design = "latin_hypercube"
points = 23
seed = 7
outputs = ["g"]
[[parameters]]
name = "a"
min = 0.0
max = 1.0
[[parameters]]
name = "b"
min = 1.0
max = 2.0
"#;
    let spec = SweepSpec::from_toml_str(text, "lhs").unwrap();
    let single = run_sweep(&spec, Shard::ALL, &Analytic, &|_, _| {})
        .unwrap()
        .to_csv();
    let shards: Vec<(String, String)> = (0..4)
        .map(|i| {
            (
                format!("{i}"),
                run_sweep(&spec, Shard { index: i, count: 4 }, &Analytic, &|_, _| {})
                    .unwrap()
                    .to_csv(),
            )
        })
        .collect();
    assert_eq!(merge_shards(&shards).unwrap(), single);
}

#[test]
fn bad_specs_and_shards_are_typed_errors() {
    let unknown_key = GRID.replace("design = \"grid\"", "design = \"grid\"\ncolour = 3");
    let e = SweepSpec::from_toml_str(&unknown_key, "f.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("f.toml") && e.contains("colour"), "{e}");
    let no_count = GRID.replace("count = 5", "");
    assert!(
        SweepSpec::from_toml_str(&no_count, "g")
            .unwrap_err()
            .to_string()
            .contains("count")
    );
    let inverted = GRID.replace("max = 2.0", "max = -5.0");
    assert!(SweepSpec::from_toml_str(&inverted, "h").is_err());
    // The full model (57) cannot be swept (its torques belong to one (62) orbit).
    let full = format!("{GRID}[base]\nmodel = \"full\"\n");
    let e = SweepSpec::from_toml_str(&full, "full.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("base.model") && e.contains("(57)"), "{e}");
    for s in ["3/3", "a/2", "1", "0/0", "-1/2"] {
        assert!(Shard::parse(s).is_err(), "{s}");
    }
    assert_eq!(Shard::parse("2/5").unwrap(), Shard { index: 2, count: 5 });
    // Unknown parameter names are reported with the point.
    let spec = SweepSpec::from_toml_str(
        &GRID
            .replace("\"a\"", "\"no_such\"")
            .replace("[\"f\", \"g\"]", "[\"forward_speed\"]"),
        "x",
    )
    .unwrap();
    let ev = BuiltinEvaluator::monarch(BaseCase::default());
    let e = run_sweep(&spec, Shard::ALL, &ev, &|_, _| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("no_such") && e.contains("sweep point"), "{e}");
    // Malformed shard files.
    assert!(merge_shards(&[("x".into(), "garbage".into())]).is_err());
    assert!(merge_shards(&[]).is_err());
}

/// The built-in evaluator on the Monarch: frequency and wing mass are applied (a higher
/// frequency flies faster; zero abdomen amplitude equals the fixed abdomen study case),
/// and the sweep of `abdomen_amplitude_scale` in {-1, 0, 1} reproduces the opposite /
/// fixed / measured ordering of the abdomen study for (63).
#[test]
fn builtin_evaluator_applies_its_parameters() {
    let base = BaseCase {
        wingbeats: 8,
        average_wingbeats: 2,
        samples_per_wingbeat: 8,
        ..BaseCase::default()
    };
    let ev = BuiltinEvaluator::monarch(base);
    let get = |params: &[(&str, f64)]| {
        let p: Vec<(String, f64)> = params.iter().map(|(n, v)| (n.to_string(), *v)).collect();
        let out = ev.evaluate(&p).unwrap();
        out.iter().find(|(n, _)| n == "forward_speed").unwrap().1
    };
    let slow = get(&[("frequency_hz", 9.0)]);
    let fast = get(&[("frequency_hz", 11.0)]);
    assert!(fast > slow, "f = 11 Hz: {fast}, f = 9 Hz: {slow}");
    let (_, k) = ev
        .configure(&[
            ("frequency_hz".into(), 9.0),
            ("stroke_plane_deg".into(), 30.0),
        ])
        .unwrap();
    assert_eq!(k.frequency(), 9.0);
    assert!((k.stroke_plane_angle().to_degrees() - 30.0).abs() < 1e-12);
    let (insect, _) = ev.configure(&[("wing_mass_scale".into(), 2.0)]).unwrap();
    assert!((insect.wing_mass() - 2.0 * ev.insect.wing_mass()).abs() < 1e-15);
    let (_, k) = ev
        .configure(&[("phi.amplitude_scale".into(), 0.5)])
        .unwrap();
    let (_, k0) = ev.configure(&[]).unwrap();
    let mean = k0.mean(danaus_kinematics::Angle::Phi);
    let t = 0.013;
    let a = k.angle(danaus_kinematics::Angle::Phi, t).value - mean;
    let a0 = k0.angle(danaus_kinematics::Angle::Phi, t).value - mean;
    assert!((a - 0.5 * a0).abs() < 1e-12);
    let [opp, fixed, measured] = [-1.0, 0.0, 1.0].map(|s| get(&[("abdomen_amplitude_scale", s)]));
    assert!(opp < fixed && fixed < measured, "{opp} {fixed} {measured}");
}

/// `sweep.csv` names its columns `<quantity>_<unit>` (the facade's CSV convention), the
/// point index is an integer, and the file reads back to the spec's names exactly.
#[test]
fn sweep_csv_columns_carry_their_units_and_read_back() {
    let result = SweepResult {
        total_points: 2,
        parameters: vec!["frequency_hz".into(), "right.phi.phase_deg".into()],
        outputs: vec!["forward_speed".into(), "power_total".into()],
        rows: vec![
            (0, vec![9.0, -30.0], vec![1.25, 2.5e-4]),
            (1, vec![11.0, 30.0], vec![1.5, -1e-300]),
        ],
        spec_hash: None,
    };
    let csv = result.to_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[1],
        "point_count,frequency_Hz,right_phi_phase_deg,forward_speed_mps,power_total_W"
    );
    assert_eq!(lines[2], "0,9.0,-30.0,1.25,0.00025");
    assert_eq!(lines[3].split(',').next(), Some("1"));
    assert_eq!(
        SweepResult::from_csv(&csv, "sweep.csv", Some(2)).unwrap(),
        result
    );
    let old = csv.replace("point_count,", "index,");
    let e = SweepResult::from_csv(&old, "old.csv", Some(2))
        .unwrap_err()
        .to_string();
    assert!(e.contains("old.csv") && e.contains("point_count"), "{e}");
}
