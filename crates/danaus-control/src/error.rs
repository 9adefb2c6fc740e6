//! The crate's error type.

use thiserror::Error;

/// What can go wrong in trim, linearisation, LQR design or closed-loop flight. Every
/// variant names the input or the stage that failed and why.
#[derive(Debug, Error)]
pub enum ControlError {
    /// The dynamics (model construction, evaluation or integration) failed.
    #[error("{context}: {source}")]
    Dynamics {
        /// Where, e.g. "trim iteration 3".
        context: String,
        /// The dynamics error.
        #[source]
        source: danaus_dynamics::DynamicsError,
    },
    /// An analysis routine (eigenvalues) failed.
    #[error("{context}: {source}")]
    Analysis {
        /// Where.
        context: String,
        /// The analysis error.
        #[source]
        source: danaus_analysis::AnalysisError,
    },
    /// A species' aerodynamic options could not be read.
    #[error("{context}: {source}")]
    Aero {
        /// Where.
        context: String,
        /// The aerodynamics error.
        #[source]
        source: danaus_aero::AeroError,
    },
    /// The kinematics could not be built or modified.
    #[error("{context}: {source}")]
    Kinematics {
        /// Where.
        context: String,
        /// The kinematics error.
        #[source]
        source: danaus_kinematics::KinematicsError,
    },
    /// An option or input value makes no sense.
    #[error("invalid {field}: {reason}")]
    InvalidInput {
        /// The option, e.g. `free[2]` or `q`.
        field: String,
        /// Why it was rejected.
        reason: String,
    },
    /// The trim iteration did not converge.
    #[error(
        "trim did not converge after {iterations} iterations: residual {residual:.3e} \
         (tolerance {tolerance:.1e}); {reason}"
    )]
    NoConvergence {
        /// Iterations taken.
        iterations: usize,
        /// The last residual norm.
        residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
        /// What stopped it.
        reason: String,
    },
    /// The Riccati iteration failed (not stabilisable, singular solve, no convergence).
    #[error("discrete Riccati equation: {reason}")]
    Riccati {
        /// Why.
        reason: String,
    },
    /// A failure inside one case of a study or one step of a flight.
    #[error("{context}: {source}")]
    Within {
        /// Which case or step, e.g. "abdomen mode fixed".
        context: String,
        /// The error.
        #[source]
        source: Box<ControlError>,
    },
    /// A value became NaN or infinite.
    #[error("non-finite value in {what}")]
    NonFinite {
        /// Which quantity.
        what: String,
    },
}

impl ControlError {
    /// A [`ControlError::Dynamics`] with its context.
    pub fn dynamics(context: impl Into<String>, source: danaus_dynamics::DynamicsError) -> Self {
        Self::Dynamics {
            context: context.into(),
            source,
        }
    }

    /// This error inside `context` ([`ControlError::Within`]).
    pub fn within(self, context: impl Into<String>) -> Self {
        Self::Within {
            context: context.into(),
            source: Box::new(self),
        }
    }

    /// A [`ControlError::InvalidInput`].
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidInput {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// The crate's result type.
pub type Result<T, E = ControlError> = std::result::Result<T, E>;
