//! Bounded reading: only regular files within the documented size are read, and a parse
//! error names the position without quoting the file.

use danaus_kinematics::file::{MAX_FILE_BYTES, read_text};
use danaus_kinematics::{FlightKinematics, KinematicsError};

fn io_kind(e: KinematicsError) -> std::io::ErrorKind {
    match e {
        KinematicsError::Io { source, .. } => source.kind(),
        other => panic!("expected an I/O error, got {other:?}"),
    }
}

/// `/dev/zero` never ends and a directory has no text: both are refused before a byte is
/// read (the test would run out of memory, not fail, if the device were read).
#[test]
fn devices_and_directories_are_refused_before_reading() {
    let zero = std::path::Path::new("/dev/zero");
    if zero.exists() {
        let e = FlightKinematics::load(zero).unwrap_err();
        assert!(e.to_string().contains("/dev/zero"), "{e}");
        assert!(e.to_string().contains("not a regular file"), "{e}");
        assert_eq!(io_kind(e), std::io::ErrorKind::InvalidInput);
    }
    let dir = tempfile::tempdir().unwrap();
    let e = FlightKinematics::load(dir.path()).unwrap_err();
    assert_eq!(io_kind(e), std::io::ErrorKind::InvalidInput);
}

/// A FIFO with no writer would block `open` for ever; it is refused by its type.
#[cfg(unix)]
#[test]
fn a_fifo_is_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("k.toml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !matches!(made, Ok(s) if s.success()) {
        return; // no mkfifo on this system: nothing to check
    }
    let e = FlightKinematics::load(&fifo).unwrap_err();
    assert_eq!(io_kind(e), std::io::ErrorKind::InvalidInput);
}

/// The limit is exact: a valid file padded to `MAX_FILE_BYTES` loads, one byte more is
/// refused as too large (and the file is not read to its end to find out).
#[test]
fn the_size_limit_is_exact() {
    let text = FlightKinematics::monarch_paper().to_toml_string();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("k.toml");
    let pad = MAX_FILE_BYTES as usize - text.len() - 2;
    let at_limit = format!("{text}#{}\n", " ".repeat(pad));
    assert_eq!(at_limit.len() as u64, MAX_FILE_BYTES);
    std::fs::write(&p, &at_limit).unwrap();
    assert_eq!(
        FlightKinematics::load(&p).unwrap(),
        FlightKinematics::monarch_paper()
    );
    std::fs::write(&p, format!("{at_limit} ")).unwrap();
    let e = FlightKinematics::load(&p).unwrap_err();
    assert!(e.to_string().contains(&MAX_FILE_BYTES.to_string()), "{e}");
    assert_eq!(io_kind(e), std::io::ErrorKind::FileTooLarge);
    // Non-UTF-8 bytes are a typed error too.
    std::fs::write(&p, [0xff, 0xfe, 0x00]).unwrap();
    assert_eq!(
        io_kind(FlightKinematics::load(&p).unwrap_err()),
        std::io::ErrorKind::InvalidData
    );
    assert_eq!(
        read_text(&p, 2).unwrap_err().kind(),
        std::io::ErrorKind::FileTooLarge
    );
}

/// A file that is not TOML (a system file given as kinematics) gives its position and the
/// parser's reason, never its content.
#[test]
fn a_parse_error_names_the_position_but_does_not_quote_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("passwd");
    std::fs::write(&p, "root:x:0:0:secret-gecos:/root:/bin/sh\n").unwrap();
    let e = FlightKinematics::load(&p).unwrap_err().to_string();
    assert!(e.contains("passwd") && e.contains("line 1, column"), "{e}");
    assert!(!e.contains("secret-gecos") && !e.contains('\n'), "{e}");
}
