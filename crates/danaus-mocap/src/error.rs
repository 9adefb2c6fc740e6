//! The crate's error type: every failure names the file, line, field, marker or frame.

use std::path::PathBuf;

/// Everything that can go wrong while reading a trial or turning it into kinematics.
#[derive(Debug, thiserror::Error)]
pub enum MocapError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The file ends before the named part of the layout.
    #[error("{source_name}: line {line}: file ends early, expected {expected}")]
    Truncated {
        /// File name or other description of the input.
        source_name: String,
        /// The 1-based line where the input ended.
        line: usize,
        /// What the reader was waiting for.
        expected: String,
    },
    /// The layout of the file is not what the reader understands.
    #[error("{source_name}: line {line}: {reason}")]
    Format {
        /// File name or other description of the input.
        source_name: String,
        /// The 1-based line (or record) of the problem.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A row has more (or, in the middle of the file, fewer) cells than the header implies.
    #[error("{source_name}: line {line}: {found} columns, expected {expected}")]
    ColumnCount {
        /// File name or other description of the input.
        source_name: String,
        /// The 1-based line.
        line: usize,
        /// Columns the header implies (2 + 3 per marker).
        expected: usize,
        /// Columns found on the line.
        found: usize,
    },
    /// A cell that must hold a number does not.
    #[error("{source_name}: line {line}, column {column} ({field}): not a finite number: {text:?}")]
    NonNumeric {
        /// File name or other description of the input.
        source_name: String,
        /// The 1-based line.
        line: usize,
        /// The 1-based column.
        column: usize,
        /// The field, e.g. `RW1 X` or `Frame`.
        field: String,
        /// The offending text.
        text: String,
    },
    /// A coordinate cell holds a number beyond the accepted range.
    #[error(
        "{source_name}: line {line}, column {column} ({field}): {text} is beyond {limit} m: not a position in a capture volume"
    )]
    OutOfRange {
        /// File name or other description of the input.
        source_name: String,
        /// The 1-based line (or record).
        line: usize,
        /// The 1-based column.
        column: usize,
        /// The field, e.g. `RW1 X`.
        field: String,
        /// The offending text.
        text: String,
        /// The limit (m), [`crate::vicon_csv::MAX_COORDINATE`].
        limit: f64,
    },
    /// The thorax markers are implausibly close or far apart for the marker set: the
    /// declared length unit is probably wrong.
    #[error(
        "{source_name}: the median distance of {front} and {back} is {spacing:.3e} m, outside the marker set's {min:.0e}..{max:.0e} m: is the units row right?"
    )]
    ImplausibleScale {
        /// File name or other description of the input.
        source_name: String,
        /// Front thorax marker.
        front: String,
        /// Back thorax marker.
        back: String,
        /// The median distance over the frames where both are present (m).
        spacing: f64,
        /// Smallest plausible distance (m).
        min: f64,
        /// Largest plausible distance (m).
        max: f64,
    },
    /// A warning, turned into an error by a strict option.
    #[error("{source_name}: {warning} (an error in strict mode)")]
    Strict {
        /// File name or other description of the input.
        source_name: String,
        /// The warning.
        warning: String,
    },
    /// The path is not a regular file (a directory, device, FIFO or socket): such a file
    /// may never end (`/dev/zero`) or block, so the readers refuse it before reading.
    #[error("{path}: not a regular file ({kind}); give the path of a trial file")]
    NotAFile {
        /// The path.
        path: PathBuf,
        /// What it is instead (`directory`, `character device`, `FIFO`, ...).
        kind: String,
    },
    /// The markers do not sit where their roles in the marker set put them on the body
    /// (swapped roles, or a marker whose coordinates are in another unit).
    #[error("{source_name}: {role}: {reason}")]
    Anatomy {
        /// File name or other description of the input.
        source_name: String,
        /// The role (or roles) concerned, e.g. `left_wing/right_wing` or `marker A2`.
        role: String,
        /// What is wrong, with the measured numbers.
        reason: String,
    },
    /// The input exceeds a reader's size limit (checked before allocating for it).
    #[error("{source_name}: more {what} than the limit of {limit}")]
    TooLarge {
        /// File name or other description of the input.
        source_name: String,
        /// What is counted (`rows`, `columns`, ...).
        what: String,
        /// The limit.
        limit: usize,
    },
    /// Two markers carry the same label.
    #[error("{source_name}: line {line}: marker {name:?} appears twice")]
    DuplicateMarker {
        /// File name or other description of the input.
        source_name: String,
        /// The 1-based line of the marker-name row.
        line: usize,
        /// The repeated label.
        name: String,
    },
    /// A marker the marker set needs is not in the trial at all.
    #[error("{source_name}: required marker {name:?} ({role}) is not in the trial")]
    MissingMarker {
        /// The trial (file name or other description).
        source_name: String,
        /// The label.
        name: String,
        /// Its role in the marker set.
        role: String,
    },
    /// A required marker has a gap that was too long to fill.
    #[error(
        "required marker {marker:?} has an unfilled gap over frames {first_frame}..={last_frame}"
    )]
    UnfilledGap {
        /// The label.
        marker: String,
        /// First VICON frame number of the gap.
        first_frame: i64,
        /// Last VICON frame number of the gap.
        last_frame: i64,
    },
    /// The wing markers and the root of a wing do not span a plane in a frame.
    #[error(
        "frame {frame}: the {wing} wing markers and root do not span a plane (eigenvalues {eigenvalues:?})"
    )]
    DegeneratePlane {
        /// VICON frame number.
        frame: i64,
        /// `right` or `left`.
        wing: String,
        /// Eigenvalues of the scatter matrix, ascending (m^2).
        eigenvalues: [f64; 3],
    },
    /// Two markers that define an axis coincide, or an axis is vertical where a horizontal
    /// second axis is needed.
    #[error("frame {frame}: cannot build the {body} frame: {reason}")]
    DegenerateAxis {
        /// VICON frame number.
        frame: i64,
        /// `thorax`, `abdomen`, `right wing`, ...
        body: String,
        /// What degenerated.
        reason: String,
    },
    /// The marker-set description is invalid.
    #[error("marker set: {0}")]
    MarkerSet(String),
    /// An option or argument is out of range.
    #[error("invalid argument {name}: {reason}")]
    InvalidArgument {
        /// The argument.
        name: String,
        /// Why.
        reason: String,
    },
    /// A fit or estimate failed (too few samples, singular system, no convergence).
    #[error("{}fit of {series}: {reason}", prefix(source_name))]
    Fit {
        /// The trial the series comes from; empty where the fit was given bare samples
        /// ([`crate::fourier`]), filled in by [`crate::fit_kinematics`].
        source_name: String,
        /// The series (e.g. `phi`).
        series: String,
        /// Why.
        reason: String,
    },
    /// The wing-angle inverse map failed in a frame.
    #[error("frame {frame}: {wing} wing angles: {source}")]
    Angles {
        /// VICON frame number.
        frame: i64,
        /// `right` or `left`.
        wing: String,
        /// The underlying error.
        source: danaus_lie::LieError,
    },
    /// Writing an output failed.
    #[error("writing {what}: {reason}")]
    Output {
        /// The output.
        what: String,
        /// Why.
        reason: String,
    },
}

/// `"name: "` for a non-empty source name, nothing otherwise.
fn prefix(source_name: &str) -> String {
    if source_name.is_empty() {
        String::new()
    } else {
        format!("{source_name}: ")
    }
}

impl MocapError {
    /// The error with `source_name` filled in where it names no trial yet (a
    /// [`MocapError::Fit`] from the Fourier routines, which see bare samples).
    pub fn in_source(self, source_name: &str) -> Self {
        match self {
            Self::Fit {
                source_name: s,
                series,
                reason,
            } if s.is_empty() => Self::Fit {
                source_name: source_name.to_string(),
                series,
                reason,
            },
            other => other,
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, MocapError>;
