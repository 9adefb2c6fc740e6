//! Errors of the right-hand side and of the integration.

use thiserror::Error;

/// A failure to evaluate a right-hand side (see [`crate::integrate::LieOde::eval`]).
#[derive(Debug, Error)]
pub enum RhsError {
    /// A matrix that must be inverted (e.g. the mass matrix J_g, eq. 54) is singular.
    #[error("singular {what}")]
    Singular {
        /// What was singular, e.g. "mass matrix J_g".
        what: String,
    },
    /// The state itself is invalid for this model.
    #[error("invalid state: {reason}")]
    InvalidState {
        /// Why the state was rejected.
        reason: String,
    },
    /// Any other failure, with its cause.
    #[error("{message}")]
    Other {
        /// A description of the failure.
        message: String,
        /// The underlying error, if any.
        #[source]
        source: Option<Box<dyn std::error::Error + Send + Sync + 'static>>,
    },
}

impl RhsError {
    /// A plain [`RhsError::Other`] from a message.
    pub fn msg(message: impl Into<String>) -> Self {
        Self::Other {
            message: message.into(),
            source: None,
        }
    }

    /// A [`RhsError::Other`] wrapping an underlying error.
    pub fn wrap(
        message: impl Into<String>,
        source: impl std::error::Error + Send + Sync + 'static,
    ) -> Self {
        Self::Other {
            message: message.into(),
            source: Some(Box::new(source)),
        }
    }
}

/// Why an integration stopped before reaching its last output time.
#[derive(Debug, Error)]
pub enum IntegrationError {
    /// The right-hand side reported an error.
    #[error("right-hand side failed at t = {t}: {source}")]
    Rhs {
        /// The time of the failing evaluation (a stage time).
        t: f64,
        /// The model's error.
        #[source]
        source: RhsError,
    },
    /// A NaN or infinity appeared in the initial state, in a right-hand-side value, or in
    /// the error estimate.
    #[error("non-finite value at t = {t}: {what}")]
    NonFinite {
        /// The time at which it was found.
        t: f64,
        /// Which quantity, e.g. "right-hand side, vector component 3".
        what: String,
    },
    /// The adaptive step size fell below the minimum step (options `h_min`, or the
    /// round-off limit of `t`).
    #[error("step size underflow at t = {t}: h = {h:e} is below the minimum step")]
    StepSizeUnderflow {
        /// The time of the step that could not be taken.
        t: f64,
        /// The step size that was too small.
        h: f64,
    },
    /// The maximum number of steps (options `max_steps`) was taken before the end.
    #[error("maximum number of steps ({max_steps}) exceeded at t = {t}")]
    MaxStepsExceeded {
        /// The time reached.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
    /// A fixed step would rotate an attitude by more than the method can represent
    /// (the Munthe-Kaas coordinates need `|u| < pi`).
    #[error("step too large at t = {t}: h = {h:e} rotates an attitude by {angle} rad (limit pi)")]
    StepTooLarge {
        /// The time of the step.
        t: f64,
        /// The step size.
        h: f64,
        /// The rotation angle `|u_k|` a stage reached.
        angle: f64,
    },
    /// The options or the output times are invalid.
    #[error("invalid {field}: {reason}")]
    InvalidInput {
        /// The offending option or argument, e.g. `rtol` or `output_times[3]`.
        field: String,
        /// Why it is invalid.
        reason: String,
    },
}
