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
