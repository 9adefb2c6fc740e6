//! The `danaus` binary itself: exit codes and the one-line `error:` on stderr.

use std::process::Command;

fn danaus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_danaus"))
}

#[test]
fn bad_file_exits_non_zero_with_one_error_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = danaus()
        .args(["simulate", "/no/such.toml", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(err.contains("/no/such.toml"), "{err}");
    assert!(o.stdout.is_empty());
    assert!(!out.exists());
}

#[test]
fn morphology_prints_the_table_and_quiet_prints_nothing() {
    let o = danaus().arg("morphology").output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("m_B") && text.contains("J_Rxx"), "{text}");
    let q = danaus().args(["--quiet", "morphology"]).output().unwrap();
    assert!(q.status.success());
    assert!(q.stdout.is_empty());
}

/// Inputs that once aborted, panicked, ate memory or "succeeded" with time frozen: each is
/// rejected when read, with exit code 1 and one `error:` line naming the key and its limit.
#[test]
fn out_of_limit_inputs_exit_1_with_one_line_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str); 5] = [
        ("[duration]\nwingbeats = 1e9\n", "duration.wingbeats"),
        ("[duration]\nwingbeats = 1e30\n", "duration.wingbeats"),
        (
            "[output]\nsamples_per_wingbeat = 100000000\n",
            "output.samples_per_wingbeat",
        ),
        (
            "[output]\nsamples_per_wingbeat = 4000000000\n",
            "output.samples_per_wingbeat",
        ),
        ("[initial]\ntime = -1e30\n", "initial.time"),
    ];
    for (k, (text, key)) in cases.iter().enumerate() {
        let sc = dir.path().join(format!("s{k}.toml"));
        std::fs::write(&sc, text).unwrap();
        let out = dir.path().join(format!("out{k}"));
        let o = danaus()
            .arg("simulate")
            .arg(&sc)
            .arg("--out")
            .arg(&out)
            .arg("--no-figures")
            .output()
            .unwrap();
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(o.status.code(), Some(1), "{text}: {err}");
        assert_eq!(err.lines().count(), 1, "{text}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(key),
            "{text}: {err}"
        );
        assert!(!out.exists(), "{text}: nothing may be written");
    }
    let o = danaus()
        .args([
            "floquet",
            "--convergence-wingbeats",
            "1000000000",
            "--no-figures",
            "--out",
        ])
        .arg(dir.path().join("fq"))
        .output()
        .unwrap();
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("convergence_wingbeats"), "{err}");
}

/// The one error contract covers clap's own errors: an unknown subcommand, an unknown flag,
/// a bad value and a missing argument each exit 1 with exactly one `error:` line on stderr
/// (no usage block), nothing on stdout, and nothing written (run in an empty directory,
/// which must stay empty).
#[test]
fn usage_errors_exit_1_with_one_line_and_write_nothing() {
    let cases: [(&[&str], &str); 7] = [
        (&["floquet", "--joint-damping", "-1"], ">= 0"),
        (&["floquet", "--rtol", "0", "--atol", "1e-12"], "> 0"),
        (&["takeoff"], "takeoff"),
        (&["simulate", "--no-such-flag"], "--no-such-flag"),
        (&["floquet", "--joint-damping", "abc"], "--joint-damping"),
        (&["sweep-merge", "a.csv"], "--out"),
        (&["mocap"], "TRIAL"),
    ];
    for (args, named) in cases {
        let dir = tempfile::tempdir().unwrap();
        let o = danaus()
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error: "), "{args:?}: {err}");
        assert!(err.contains(named), "{args:?} must name {named}: {err}");
        assert!(!err.contains("Usage:"), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "{args:?}"
        );
    }
    // No subcommand at all is the same kind of error, not a help page.
    let o = danaus().output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(String::from_utf8(o.stderr).unwrap().lines().count(), 1);
}

/// Asking for help or the version is not an error: stdout, exit 0, stderr empty.
#[test]
fn help_and_version_print_on_stdout_with_exit_0() {
    for args in [
        &["--help"][..],
        &["simulate", "--help"],
        &["--version"],
        &["help"],
    ] {
        let o = danaus().args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        assert!(o.stderr.is_empty(), "{args:?}");
        let text = String::from_utf8(o.stdout).unwrap();
        assert!(text.contains("danaus"), "{args:?}: {text}");
    }
}

/// A scenario far outside the quasi-steady model's range (1e6 m/s: advance ratio 3.7e5,
/// Reynolds 1.4e9) runs with its warnings on stderr, one line each, before anything is
/// written; `--strict` makes the first an error of one line and nothing is written.
#[test]
fn a_scenario_outside_the_validity_range_warns_and_strict_fails() {
    let dir = tempfile::tempdir().unwrap();
    let sc = dir.path().join("fast.toml");
    std::fs::write(
        &sc,
        "[initial]\nvelocity = [1e6, 0.0, 0.0]\n[duration]\nwingbeats = 0.05\n",
    )
    .unwrap();
    let run = |out: &std::path::Path, strict: bool| {
        let mut c = danaus();
        c.arg("simulate")
            .arg(&sc)
            .arg("--no-figures")
            .arg("--out")
            .arg(out);
        if strict {
            c.arg("--strict");
        }
        c.output().unwrap()
    };
    let out = dir.path().join("out");
    let o = run(&out, false);
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(o.status.code(), Some(0), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 2, "{err}");
    assert!(lines[0].starts_with("warning: ") && lines[0].contains("advance ratio"));
    assert!(lines[1].starts_with("warning: ") && lines[1].contains("Reynolds"));
    assert!(out.join("trajectory.csv").exists());
    let strict = dir.path().join("strict");
    let o = run(&strict, true);
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("error: ") && err.contains("advance ratio") && err.contains("--strict")
    );
    assert!(!strict.exists(), "nothing may be written under --strict");
    // The Fig. 12 scenario is inside the range: no warning, and --strict runs it.
    let fine = dir.path().join("fine.toml");
    std::fs::write(&fine, "[duration]\nwingbeats = 0.05\n").unwrap();
    let o = danaus()
        .args(["--strict", "simulate", "--no-figures", "--out"])
        .arg(dir.path().join("fine"))
        .arg(&fine)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A morphology whose content is invalid (a negative thorax mass) names its file and the
/// key, both through a scenario and through `danaus morphology FILE`.
#[test]
fn a_bad_morphology_names_its_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let monarch = danaus::morphology::Insect::monarch().to_toml_string();
    let mut spec: toml::Table = toml::from_str(&monarch).unwrap();
    spec["thorax"]["mass"] = toml::Value::Float(-1.0);
    let morph = dir.path().join("heavy_insect.toml");
    std::fs::write(&morph, toml::to_string(&spec).unwrap()).unwrap();
    let sc = dir.path().join("s.toml");
    std::fs::write(&sc, "morphology = { file = \"heavy_insect.toml\" }\n").unwrap();
    let out = dir.path().join("out");
    let from_scenario = danaus()
        .arg("simulate")
        .arg(&sc)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let from_command = danaus().arg("morphology").arg(&morph).output().unwrap();
    for o in [from_scenario, from_command] {
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains("heavy_insect.toml") && err.contains("thorax.mass"),
            "{err}"
        );
    }
    assert!(!out.exists());
}

/// A run longer than the samples kept in memory for the figures and the summary
/// (`cli::KEPT_SAMPLES`): every sample still reaches `trajectory.csv` as the integrator
/// produces it, and the manifest says how the kept samples were thinned.
#[test]
fn a_long_run_streams_every_sample_to_disk() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("long.toml");
    // 25 wingbeats x 1000 samples = 25 001 samples, more than KEPT_SAMPLES = 20 000.
    std::fs::write(
        &scenario,
        "[duration]\nwingbeats = 25\n[output]\nsamples_per_wingbeat = 1000\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = danaus()
        .args(["--quiet", "simulate"])
        .arg(&scenario)
        .arg("--out")
        .arg(&out)
        .arg("--no-figures")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 25 * 1000 + 1);
    let manifest = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    assert!(manifest.contains("\"samples\""), "{manifest}");
    assert!(manifest.contains("25001"), "{manifest}");
    assert!(manifest.contains("figure_samples_every"), "{manifest}");
    assert_eq!(danaus::cli::KEPT_SAMPLES, 20_000);
}
