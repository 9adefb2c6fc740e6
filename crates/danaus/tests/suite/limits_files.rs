//! Bounded reading of every input file outside motion capture: devices, FIFOs and
//! directories are refused by type before they are opened, regular files above their
//! documented size by their length, and a parse error names the position without quoting
//! the file.

use std::path::{Path, PathBuf};
use std::process::Command;

use danaus::analysis::merge_shard_files;
use danaus::analysis_core::sweep::SweepSpec;
use danaus::files::{MAX_TOML_BYTES, read_text};
use danaus::{KinematicsSource, MorphologySource, Scenario};

fn danaus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_danaus"))
}

/// `/dev/zero` where it exists (it never ends: read, it would exhaust memory rather than
/// fail the test), else a directory, which is not a regular file either.
fn endless(dir: &Path) -> PathBuf {
    let zero = Path::new("/dev/zero");
    if zero.exists() {
        zero.to_path_buf()
    } else {
        dir.to_path_buf()
    }
}

fn assert_refused(e: impl std::fmt::Display, path: &Path) {
    let e = e.to_string();
    assert!(e.contains(&path.display().to_string()), "{e}");
    assert!(e.contains("not a regular file"), "{e}");
    assert!(!e.contains('\n'), "{e}");
}

/// Each reader of the facade and of the crates below it refuses a device: the scenario,
/// the kinematics and morphology files it names, a marker set, a sweep spec and the shard
/// files of a merge.
#[test]
fn every_reader_refuses_a_device() {
    let dir = tempfile::tempdir().unwrap();
    let dev = endless(dir.path());
    assert_refused(Scenario::load(&dev).unwrap_err(), &dev);
    let mut s = Scenario::monarch_default();
    s.kinematics = KinematicsSource::File(dev.clone());
    assert_refused(s.resolve().unwrap_err(), &dev);
    let mut s = Scenario::monarch_default();
    s.morphology = MorphologySource::File(dev.clone());
    assert_refused(s.resolve().unwrap_err(), &dev);
    assert_refused(danaus::mocap::load_marker_set(&dev).unwrap_err(), &dev);
    assert_refused(SweepSpec::load(&dev).unwrap_err(), &dev);
    assert_refused(
        merge_shard_files(std::slice::from_ref(&dev)).unwrap_err(),
        &dev,
    );
}

/// The binary: `simulate /dev/zero`, `morphology /dev/zero` and `sweep /dev/zero` end at
/// once with one `error:` line naming the file, exit code 1.
#[test]
fn the_commands_refuse_a_device_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let dev = endless(dir.path());
    let out = dir.path().join("out");
    for args in [
        vec![
            "simulate".into(),
            dev.clone(),
            "--no-figures".into(),
            "--out".into(),
            out.clone(),
        ],
        vec!["morphology".into(), dev.clone()],
        vec!["sweep".into(), dev.clone(), "--out".into(), out.clone()],
    ] {
        let o = danaus().args(&args).output().unwrap();
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error: "), "{err}");
        assert_refused(err.trim_end(), &dev);
        assert!(!out.exists());
    }
}

/// The size limit is exact: a valid scenario padded to `MAX_TOML_BYTES` loads, one byte
/// more is refused naming the limit.
#[test]
fn the_scenario_size_limit_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("big.toml");
    let text = "model = \"prescribed-thorax\"\n";
    let pad = MAX_TOML_BYTES as usize - text.len() - 2;
    let at_limit = format!("{text}#{}\n", " ".repeat(pad));
    assert_eq!(at_limit.len() as u64, MAX_TOML_BYTES);
    std::fs::write(&p, &at_limit).unwrap();
    Scenario::load(&p).unwrap();
    std::fs::write(&p, format!("{at_limit} ")).unwrap();
    let e = Scenario::load(&p).unwrap_err().to_string();
    assert!(
        e.contains(&format!("limit of {MAX_TOML_BYTES} bytes")),
        "{e}"
    );
    assert!(read_text(&p, MAX_TOML_BYTES).is_err());
}

/// A scenario whose kinematics file is not TOML (a system file named by mistake), and a
/// sweep spec that is not: the error gives the file and the position, never its lines.
#[test]
fn parse_errors_name_the_position_without_quoting_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let secret = dir.path().join("shadow");
    std::fs::write(&secret, "root:$6$secret-hash$:19000:0:99999:7:::\n").unwrap();
    let mut s = Scenario::monarch_default();
    s.kinematics = KinematicsSource::File(secret.clone());
    let e = s.resolve().unwrap_err().to_string();
    assert!(e.contains("shadow") && e.contains("line 1, column"), "{e}");
    assert!(!e.contains("secret-hash"), "{e}");
    let e = SweepSpec::load(&secret).unwrap_err().to_string();
    assert!(e.contains("line 1, column"), "{e}");
    assert!(!e.contains("secret-hash"), "{e}");
    let e = danaus::morphology::Insect::load(&secret)
        .unwrap_err()
        .to_string();
    assert!(e.contains("shadow") && e.contains("line 1, column"), "{e}");
    assert!(!e.contains("secret-hash"), "{e}");
}
