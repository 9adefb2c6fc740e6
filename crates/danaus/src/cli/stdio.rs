//! Standard output and standard error that never panic.
//!
//! `println!` panics when stdout is a closed pipe (`danaus simulate --json | true` under
//! `set -o pipefail`) or a full device (`> /dev/full`): Rust ignores `SIGPIPE`, so the
//! write fails with `EPIPE` and the macro turns that into a panic, exit code 101 and a
//! backtrace. Here every write is fallible: a failed write to stdout is an
//! [`Error::Write`] naming [`STDOUT`], a failed write to stderr is remembered, and
//! [`super::main_entry`] ends as Unix tools do: a broken pipe quietly with exit code 141
//! (128 + `SIGPIPE`, what a shell reports for a tool the signal ended), any other failure
//! (`ENOSPC`) as one `error:` line and exit code 1.

use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::{Error, Result};

/// The name standard output has in errors.
pub const STDOUT: &str = "<standard output>";
/// The name standard error has in errors.
pub const STDERR: &str = "<standard error>";
/// The exit code after a broken pipe: 128 + `SIGPIPE` (13).
pub const BROKEN_PIPE_EXIT: u8 = 141;

/// The first failed write of this process to stdout or stderr that a caller could not
/// return (a [`super::Ui::say`] line, a warning); taken by [`take_failure`].
static FAILURE: Mutex<Option<Error>> = Mutex::new(None);

fn stream_error(name: &str, source: io::Error) -> Error {
    Error::Write {
        path: PathBuf::from(name),
        source,
    }
}

/// Whether an earlier write failed (later ones are skipped: the stream is gone).
fn failed() -> bool {
    FAILURE.lock().map(|f| f.is_some()).unwrap_or(true)
}

/// Remembers `e` if it is the first failure.
pub(super) fn remember(e: Error) {
    if let Ok(mut f) = FAILURE.lock()
        && f.is_none()
    {
        *f = Some(e);
    }
}

/// The remembered failure, if any (and forgets it).
pub(super) fn take_failure() -> Option<Error> {
    FAILURE.lock().ok().and_then(|mut f| f.take())
}

/// Writes `text` to stdout as it is and flushes.
///
/// # Errors
/// [`Error::Write`] naming [`STDOUT`] with the operating system's cause.
pub(super) fn out_raw(text: &str) -> Result<()> {
    let mut o = io::stdout().lock();
    o.write_all(text.as_bytes())
        .and_then(|()| o.flush())
        .map_err(|e| stream_error(STDOUT, e))
}

/// Writes `text` and a newline to stdout.
///
/// # Errors
/// As [`out_raw`].
pub(super) fn out(text: &str) -> Result<()> {
    out_raw(&format!("{text}\n"))
}

/// [`out`] for a line no caller can fail on: a failure is remembered for the end of the
/// command, and no later line is written.
pub(super) fn out_or_remember(text: &str) {
    if failed() {
        return;
    }
    if let Err(e) = out(text) {
        remember(e);
    }
}

/// Writes `text` and a newline to stderr; a failure is remembered (there is nowhere else
/// to report it) and the command then fails.
pub(super) fn err(text: &str) {
    let mut e = io::stderr().lock();
    if let Err(source) = writeln!(e, "{text}").and_then(|()| e.flush()) {
        remember(stream_error(STDERR, source));
    }
}

/// Whether `e` is a closed pipe on stdout or stderr.
pub fn is_broken_pipe(e: &Error) -> bool {
    matches!(e, Error::Write { path, source }
        if source.kind() == io::ErrorKind::BrokenPipe
            && (path == Path::new(STDOUT) || path == Path::new(STDERR)))
}
