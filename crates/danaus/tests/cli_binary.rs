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
