//! The error contract of the command line: parsing (clap's errors folded to one line),
//! running and the binary's exit codes.

use std::process::ExitCode;

use super::{Cli, run};
use crate::{Error, Result};
use clap::Parser;

/// One line: the error's text with any embedded newlines folded.
pub fn one_line(e: &Error) -> String {
    let text = e.to_string();
    text.split('\n')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// What the command line asked for, once parsed.
#[derive(Debug)]
pub enum Parsed {
    /// A command to run.
    Run(Cli),
    /// `--help` or `--version`: print this text on stdout and exit 0.
    Print(String),
}

/// Parses `args` (the first is the program name) under the one error contract of the
/// command line: `--help` / `--version` give [`Parsed::Print`] (clap's text, usage
/// included); every other clap error (an unknown subcommand or flag, a bad value, a
/// missing argument) becomes one line, clap's first line with its tips folded in, without
/// the usage text.
///
/// # Errors
/// [`Error::Usage`] with that line.
pub fn parse_args<I, T>(args: I) -> Result<Parsed>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    use clap::error::ErrorKind;
    match Cli::try_parse_from(args) {
        Ok(cli) => Ok(Parsed::Run(cli)),
        Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
            Ok(Parsed::Print(e.render().to_string()))
        }
        Err(e) => Err(Error::Usage(clap_one_line(&e.render().to_string()))),
    }
}

/// clap's rendered error as one line: the `error:` line and any `tip:` lines, joined by
/// `; `, without the `Usage:` block and the `For more information` hint.
fn clap_one_line(rendered: &str) -> String {
    let mut parts = Vec::new();
    for line in rendered.lines().map(str::trim) {
        if line.starts_with("Usage:") || line.starts_with("For more information") {
            break;
        }
        if line.is_empty() {
            continue;
        }
        parts.push(line.strip_prefix("error: ").unwrap_or(line).to_string());
    }
    let text = parts.join("; ");
    if text.is_empty() {
        "invalid command line; see danaus --help".to_string()
    } else {
        format!("{text} (see --help)")
    }
}

/// A failed command line run: the one line `main_entry` prints after `error: ` and the
/// process exit code (1 for every failure, clap's usage errors included; 2 is never used).
///
/// It dereferences to the line, so `failure.contains("...")` reads like a match on what
/// the user sees.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{line}")]
pub struct CliFailure {
    /// The error as one line ([`one_line`]), without the `error: ` prefix.
    pub line: String,
    /// The exit code of the binary.
    pub exit_code: u8,
}

impl CliFailure {
    /// The exit code of every failure.
    pub const EXIT_CODE: u8 = 1;

    /// The failure of `error`: [`one_line`] of it and [`Self::EXIT_CODE`].
    pub fn new(error: &Error) -> Self {
        CliFailure {
            line: one_line(error),
            exit_code: Self::EXIT_CODE,
        }
    }
}

impl std::ops::Deref for CliFailure {
    type Target = str;
    fn deref(&self) -> &str {
        &self.line
    }
}

impl From<Error> for CliFailure {
    fn from(error: Error) -> Self {
        CliFailure::new(&error)
    }
}

/// Parses `args` (the first is the program name) and runs them, as the binary does:
/// `--help` and `--version` print their text and succeed; every error becomes a
/// [`CliFailure`] (usage errors folded to one line as in [`parse_args`]).
///
/// # Errors
/// [`CliFailure`]: the one line the binary prints and its exit code.
pub fn run_args<I, T>(args: I) -> std::result::Result<(), CliFailure>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    match parse_args(args)? {
        Parsed::Run(cli) => Ok(run(cli)?),
        Parsed::Print(text) => Ok(super::stdio::out_raw(&text)?),
    }
}

/// The binary's `main`: [`run_args`] on the process arguments; a failure prints
/// `error: <one line>` on stderr and exits with its code (1); `--help` / `--version`
/// print on stdout with exit code 0. A closed stdout or stderr (a broken pipe) ends
/// quietly with exit code 141, as a Unix tool ended by `SIGPIPE`
/// ([`super::stdio::BROKEN_PIPE_EXIT`]); nothing panics on a failed write.
pub fn main_entry() -> ExitCode {
    let result = match parse_args(std::env::args_os()) {
        Ok(Parsed::Run(cli)) => run(cli),
        Ok(Parsed::Print(text)) => super::stdio::out_raw(&text),
        Err(e) => Err(e),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if super::stdio::is_broken_pipe(&e) => {
            ExitCode::from(super::stdio::BROKEN_PIPE_EXIT)
        }
        Err(e) => {
            let f = CliFailure::new(&e);
            super::stdio::err(&format!("error: {}", f.line));
            ExitCode::from(f.exit_code)
        }
    }
}
