//! The error type of the crate.

use std::path::PathBuf;

use thiserror::Error;

/// Everything that can go wrong reading, validating or modifying a kinematics description.
///
/// Every variant that concerns one value names its field by its dotted TOML path, e.g.
/// `right_wing.phi.an_deg[2]` or `frequency_hz`.
#[derive(Debug, Error)]
pub enum KinematicsError {
    /// The file could not be read.
    #[error("cannot read kinematics file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// The TOML text is malformed, has an unknown key, a missing key or a value of the
    /// wrong type. The message from the TOML parser carries the line and column.
    #[error("invalid kinematics TOML in {origin}: {message}")]
    Parse {
        /// The file path, or `<string>` for [`crate::FlightKinematics::from_toml_str`].
        origin: String,
        /// The parser's description, with line, column and key.
        message: String,
    },
    /// A value is NaN or infinite.
    #[error("field `{field}` is not finite: {value}")]
    NonFinite {
        /// The dotted path of the field.
        field: String,
        /// The value met.
        value: f64,
    },
    /// A value lies outside its admissible range.
    #[error("field `{field}` = {value} is out of range: {expected}")]
    OutOfRange {
        /// The dotted path of the field.
        field: String,
        /// The value met.
        value: f64,
        /// The admissible range, in words.
        expected: &'static str,
    },
    /// The cosine and sine coefficient lists of a Fourier law differ in length.
    #[error("field `{field}`: an_deg has {an} coefficients but bn_deg has {bn}; they must match")]
    LengthMismatch {
        /// The dotted path of the law.
        field: String,
        /// Number of cosine coefficients.
        an: usize,
        /// Number of sine coefficients.
        bn: usize,
    },
    /// A name (of an angle, an abdomen mode) that is not known.
    #[error("unknown {what} `{name}`; expected one of: {expected}")]
    UnknownName {
        /// What was being named.
        what: &'static str,
        /// The name given.
        name: String,
        /// The accepted names.
        expected: &'static str,
    },
    /// A validation error inside a named file.
    #[error("in kinematics file {path}: {source}")]
    InFile {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: Box<KinematicsError>,
    },
}

impl KinematicsError {
    /// The dotted field path the error names, if it concerns one field.
    pub fn field(&self) -> Option<&str> {
        match self {
            Self::NonFinite { field, .. }
            | Self::OutOfRange { field, .. }
            | Self::LengthMismatch { field, .. } => Some(field),
            Self::InFile { source, .. } => source.field(),
            Self::Io { .. } | Self::Parse { .. } | Self::UnknownName { .. } => None,
        }
    }
}
