//! Bounded reading of kinematics files: only regular files, at most [`MAX_FILE_BYTES`].
//!
//! A path to a device (`/dev/zero`, `/dev/urandom`), a FIFO or a directory is refused
//! before it is opened (opening a FIFO would block, reading a device would never end), and
//! a regular file is read through a limit, so that no file given as kinematics can make
//! the reader allocate without bound.

use std::io::Read;
use std::path::Path;

/// The largest kinematics file read (bytes): 1 MiB. The authors' fits
/// (`monarch_paper.toml`) are 2.4 KB; a file of eight Fourier laws with 1000 harmonics
/// each is about 0.4 MB, so a larger one is not a kinematics description.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Reads the UTF-8 text of the regular file at `path`, refusing anything else and any
/// file larger than `limit` bytes.
///
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let p = dir.path().join("k.toml");
/// std::fs::write(&p, "frequency_hz = 10.0\n").unwrap();
/// assert_eq!(danaus_kinematics::file::read_text(&p, 100).unwrap(), "frequency_hz = 10.0\n");
/// assert!(danaus_kinematics::file::read_text(&p, 5).is_err());
/// assert!(danaus_kinematics::file::read_text(dir.path(), 100).is_err());
/// ```
///
/// # Errors
/// An [`std::io::Error`]: the operating system's, `InvalidInput` for a path that is not a
/// regular file, `FileTooLarge` for a file above `limit`, `InvalidData` for text that is
/// not UTF-8.
pub fn read_text(path: &Path, limit: u64) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind};
    let not_regular = || {
        Error::new(
            ErrorKind::InvalidInput,
            "not a regular file (a device, FIFO, socket or directory is never read)",
        )
    };
    let too_large = || {
        Error::new(
            ErrorKind::FileTooLarge,
            format!("larger than the limit of {limit} bytes"),
        )
    };
    if !std::fs::metadata(path)?.is_file() {
        return Err(not_regular());
    }
    let file = std::fs::File::open(path)?;
    // Checked again on the open file: the path may have changed in between.
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(not_regular());
    }
    if meta.len() > limit {
        return Err(too_large());
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    String::from_utf8(bytes).map_err(|e| Error::new(ErrorKind::InvalidData, e.utf8_error()))
}

/// A TOML parse error as one line, `line L, column C: <message>`, without the source
/// line the parser's own `Display` quotes: the text may be any file a path pointed at
/// (`/etc/passwd` given as kinematics), and an error must not echo its content.
pub(crate) fn toml_error_line(text: &str, err: &toml::de::Error) -> String {
    let message = err.message().trim().replace('\n', " ");
    match err.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}
