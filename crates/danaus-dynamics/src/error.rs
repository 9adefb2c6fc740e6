//! The crate's error type.

use thiserror::Error;

use crate::integrate::{IntegrationError, RhsError};

/// What can go wrong when a model is built, evaluated or integrated.
#[derive(Debug, Error)]
pub enum DynamicsError {
    /// An option has a value that makes no sense.
    #[error("dynamics option `{field}`: {reason}")]
    InvalidOption {
        /// The option, e.g. `wind[2]`.
        field: String,
        /// Why it was rejected.
        reason: String,
    },
    /// An initial condition has a value outside its limits.
    #[error("initial condition `{field}`: {reason}")]
    InvalidInitial {
        /// The key, e.g. `initial.time`.
        field: String,
        /// The value and the limit it breaks.
        reason: String,
    },
    /// The aerodynamic model could not be built.
    #[error("aerodynamic model: {0}")]
    Aero(#[from] danaus_aero::AeroError),
    /// A state, input or intermediate value is NaN or infinite.
    #[error("non-finite value at t = {t}: {what}")]
    NonFinite {
        /// The time of the evaluation.
        t: f64,
        /// Which quantity.
        what: String,
    },
    /// A matrix that must be inverted is singular (or not positive definite).
    #[error("singular {what} at t = {t}")]
    Singular {
        /// The time of the evaluation.
        t: f64,
        /// Which matrix.
        what: String,
    },
    /// An attitude is not a rotation matrix.
    #[error("invalid attitude at t = {t}: {what}")]
    NotARotation {
        /// The time of the evaluation.
        t: f64,
        /// Which attitude and how far from SO(3).
        what: String,
    },
    /// A recorded input cannot answer a request (e.g. a time outside its samples).
    #[error("recorded input: {0}")]
    Recorded(String),
    /// The integration stopped (the time and cause are in the inner error).
    #[error("integration failed: {0}")]
    Integration(#[from] IntegrationError),
}

impl From<DynamicsError> for RhsError {
    fn from(e: DynamicsError) -> Self {
        match e {
            DynamicsError::Singular { t, what } => RhsError::Singular {
                what: format!("{what} (t = {t})"),
            },
            DynamicsError::NonFinite { t, what } => RhsError::InvalidState {
                reason: format!("non-finite {what} (t = {t})"),
            },
            DynamicsError::NotARotation { t, what } => RhsError::InvalidState {
                reason: format!("{what} (t = {t})"),
            },
            other => RhsError::wrap(other.to_string(), other),
        }
    }
}
