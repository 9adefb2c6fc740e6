//! Two bugs of `danaus loads` (issue 20, section 6), each with the test that failed before
//! its fix: the command ignored `[output] samples_per_wingbeat` (always 200 instants), and
//! `--nondimensional` divided by the first pair's span instead of a declared reference
//! length.

use danaus::Scenario;
use danaus::loads::{LoadsOptions, tethered_loads};
use danaus::morphology::Insect;

/// `danaus loads` on a scenario with `[output] samples_per_wingbeat = 16` averages on 16
/// instants: `loads.json` says so, `loads.csv` has `2 * 16 + 1` rows for two wingbeats,
/// and the means are the library's with 16 instants (the same arithmetic; the JSON
/// reading costs up to 2 ulp).
/// A scenario with one instant is refused naming the key.
#[test]
fn the_loads_command_uses_the_scenarios_samples_per_wingbeat() {
    let dir = tempfile::tempdir().unwrap();
    let mut scenario = Scenario::monarch_default();
    scenario.output.samples_per_wingbeat = 16;
    let file = dir.path().join("sixteen.toml");
    std::fs::write(&file, scenario.to_toml_string().unwrap()).unwrap();
    let out = dir.path().join("loads");
    let args = |f: &std::path::Path| {
        vec![
            "danaus".to_string(),
            "-q".into(),
            "loads".into(),
            f.display().to_string(),
            "--wingbeats".into(),
            "2".into(),
            "--no-figures".into(),
            "--out".into(),
            out.display().to_string(),
        ]
    };
    danaus::cli::run_args(args(&file)).unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("loads.json")).unwrap()).unwrap();
    assert_eq!(json["samples_per_wingbeat"], 16);
    let csv = std::fs::read_to_string(out.join("loads.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 16 + 1);
    let resolved = Scenario::load(&file).unwrap().resolve().unwrap();
    let run = tethered_loads(
        &resolved,
        &LoadsOptions {
            wingbeats: 2,
            samples_per_wingbeat: 16,
            nondimensional: false,
        },
    )
    .unwrap();
    // serde_json's default float parser may round the last digit differently (it is not
    // correctly rounded without its float_roundtrip feature): 2 ulp.
    for (k, v) in run.summary.mean_force_body_N.iter().enumerate() {
        let read = json["mean_force_body_N"][k].as_f64().unwrap();
        assert!(
            (read - v).abs() <= 2.0 * f64::EPSILON * v.abs(),
            "{read} vs {v}"
        );
    }

    scenario.output.samples_per_wingbeat = 1;
    let one = dir.path().join("one.toml");
    std::fs::write(&one, scenario.to_toml_string().unwrap()).unwrap();
    let e = danaus::cli::run_args(args(&one)).unwrap_err();
    assert!(e.contains("[output] samples_per_wingbeat = 1"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
}

/// With `reference_length = L` in the species file the non-dimensional force is the SI
/// force over `rho f^2 L^4`, the moment over `rho f^2 L^5` and the power over
/// `rho f^3 L^5` (one division each: 4 ulp relative is the bound of the scale's own
/// rounding, a product of 7 factors, plus the division); without the key `L` is the
/// first pair's span. A non-positive length is refused naming the key.
#[test]
fn nondimensional_loads_use_the_declared_reference_length() {
    let length = 0.05;
    let text = format!("reference_length = {length}\n{}", Insect::monarch_toml());
    let mut resolved = Scenario::monarch_default().resolve().unwrap();
    let span = resolved.insect.wing().span();
    assert_eq!(resolved.insect.reference_length(), span);
    resolved.insect = Insect::from_toml_str(&text).unwrap();
    assert_eq!(resolved.insect.reference_length(), length);
    let run = |nondimensional| {
        tethered_loads(
            &resolved,
            &LoadsOptions {
                wingbeats: 1,
                samples_per_wingbeat: 32,
                nondimensional,
            },
        )
        .unwrap()
        .summary
    };
    let (si, nd) = (run(false), run(true));
    assert_eq!(nd.scales.length_m, length);
    let rho = resolved.insect.air_density;
    let f = resolved.frequency();
    let force = rho * f * f * length.powi(4);
    let close = |a: f64, b: f64| (a - b).abs() <= 8.0 * f64::EPSILON * b.abs();
    for k in 0..3 {
        assert!(
            close(nd.mean_force_body_N[k], si.mean_force_body_N[k] / force),
            "{k}"
        );
        assert!(
            close(
                nd.mean_moment_body_Nm[k],
                si.mean_moment_body_Nm[k] / (force * length)
            ),
            "{k}"
        );
    }
    assert!(close(
        nd.mean_power_W,
        si.mean_power_W / (force * length * f)
    ));
    // The round trip keeps the key; a bad value names it.
    let back = Insect::from_toml_str(&resolved.insect.to_toml_string()).unwrap();
    assert_eq!(back.reference_length(), length);
    let bad = format!("reference_length = -1.0\n{}", Insect::monarch_toml());
    let e = Insect::from_toml_str(&bad).unwrap_err().to_string();
    assert!(e.contains("reference_length"), "{e}");
}
