//! The crate's error type.

use thiserror::Error;

/// What can go wrong in an analysis. Every variant names the input or the stage that
/// failed and why.
#[derive(Debug, Error)]
pub enum AnalysisError {
    /// The dynamics (model construction, evaluation or integration) failed.
    #[error("{context}: {source}")]
    Dynamics {
        /// Where: e.g. "Poincare map, Newton iteration 2".
        context: String,
        /// The dynamics error.
        #[source]
        source: danaus_dynamics::DynamicsError,
    },
    /// The kinematics could not be modified as requested (sweep parameter, abdomen mode).
    #[error("{context}: {source}")]
    Kinematics {
        /// Where: e.g. "sweep point 17, parameter `frequency_hz`".
        context: String,
        /// The kinematics error.
        #[source]
        source: danaus_kinematics::KinematicsError,
    },
    /// The morphology could not be modified (e.g. a non-positive wing mass).
    #[error("{context}: {source}")]
    Morphology {
        /// Where.
        context: String,
        /// The morphology error.
        #[source]
        source: danaus_morphology::MorphologyError,
    },
    /// An identification could not run ([`crate::identify::IdentifyError`]).
    #[error("identify: {0}")]
    Identify(#[from] crate::identify::IdentifyError),
    /// An option or input value makes no sense.
    #[error("invalid {field}: {reason}")]
    InvalidInput {
        /// The option, e.g. `newton_tolerance` or `parameters[1].count`.
        field: String,
        /// Why it was rejected.
        reason: String,
    },
    /// Newton shooting did not converge.
    #[error(
        "Newton shooting did not converge after {iterations} iterations: residual {residual:.3e} \
         (tolerance {tolerance:.1e}); {reason}"
    )]
    NoConvergence {
        /// Iterations taken.
        iterations: usize,
        /// The last residual norm.
        residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
        /// What stopped it (line search failed, iteration limit, ...).
        reason: String,
    },
    /// A value became NaN or infinite.
    #[error("non-finite value in {what}")]
    NonFinite {
        /// Which quantity.
        what: String,
    },
    /// The eigenvalue solver failed.
    #[error("eigenvalue decomposition of the {n}x{n} monodromy matrix failed: {reason}")]
    Eigen {
        /// Dimension.
        n: usize,
        /// faer's reason.
        reason: String,
    },
    /// A sweep TOML file could not be parsed or is invalid.
    #[error("sweep spec {origin}: {message}")]
    SweepSpec {
        /// The file (or `<string>`).
        origin: String,
        /// The parser's message with line and column, or the invalid field.
        message: String,
    },
    /// A sweep evaluator failed at one point.
    #[error("sweep point {index} ({params}): {source}")]
    SweepPoint {
        /// The point index.
        index: usize,
        /// `name=value` list of the point's parameters.
        params: String,
        /// The evaluator's error.
        #[source]
        source: Box<AnalysisError>,
    },
    /// A shard CSV is malformed, or the shards are incomplete or overlap.
    #[error("shard {file}, line {line}: {message}")]
    Shard {
        /// The shard's name or path.
        file: String,
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}

/// The crate's result type.
pub type Result<T, E = AnalysisError> = std::result::Result<T, E>;

impl AnalysisError {
    /// Wraps a dynamics error with its context.
    pub fn dynamics(context: impl Into<String>, source: danaus_dynamics::DynamicsError) -> Self {
        Self::Dynamics {
            context: context.into(),
            source,
        }
    }

    /// An [`AnalysisError::InvalidInput`].
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidInput {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// A dynamics option rejected by its own check (e.g. [`danaus_dynamics::JointGains`])
/// keeps its field name; any other dynamics error is wrapped with its context.
impl From<danaus_dynamics::DynamicsError> for AnalysisError {
    fn from(e: danaus_dynamics::DynamicsError) -> Self {
        match e {
            danaus_dynamics::DynamicsError::InvalidOption { field, reason } => {
                AnalysisError::InvalidInput { field, reason }
            }
            source => AnalysisError::Dynamics {
                context: "dynamics".into(),
                source,
            },
        }
    }
}
