//! The xtask's error type: every failure names the file or the step and the cause.

use std::fmt;
use std::path::PathBuf;

/// What can stop `cargo xtask validate` or `cargo xtask bench`.
#[derive(Debug)]
pub enum XtaskError {
    /// The facade failed (reading the trial, simulating, writing an output).
    Danaus(danaus::Error),
    /// The abdomen study failed.
    Analysis(danaus::analysis_core::AnalysisError),
    /// A file or directory could not be written.
    Io {
        /// The path.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// A report could not be serialised.
    Json(serde_json::Error),
    /// `DANAUS_REQUIRE_SHARED=1` and the recorded trial is missing.
    MissingTrial(PathBuf),
    /// A result the validation needs is missing (e.g. a case of the abdomen study).
    Missing(String),
    /// `cargo bench` could not be run or failed.
    Bench(String),
}

impl fmt::Display for XtaskError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            XtaskError::Danaus(e) => write!(f, "{e}"),
            XtaskError::Analysis(e) => write!(f, "abdomen study: {e}"),
            XtaskError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            XtaskError::Json(e) => write!(f, "JSON: {e}"),
            XtaskError::MissingTrial(p) => write!(
                f,
                "the recorded trial {} is missing and DANAUS_REQUIRE_SHARED=1",
                p.display()
            ),
            XtaskError::Missing(what) => write!(f, "missing {what}"),
            XtaskError::Bench(what) => write!(f, "{what}"),
        }
    }
}

impl std::error::Error for XtaskError {}

impl From<danaus::Error> for XtaskError {
    fn from(e: danaus::Error) -> Self {
        XtaskError::Danaus(e)
    }
}

impl From<danaus::analysis_core::AnalysisError> for XtaskError {
    fn from(e: danaus::analysis_core::AnalysisError) -> Self {
        XtaskError::Analysis(e)
    }
}

impl From<serde_json::Error> for XtaskError {
    fn from(e: serde_json::Error) -> Self {
        XtaskError::Json(e)
    }
}
