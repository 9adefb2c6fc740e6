//! The errors of an identification, each naming the item at fault.

use thiserror::Error;

/// What can make an identification impossible before or while it runs. A fit that merely
/// does not converge is not an error here: its [`super::Identification`] says
/// `converged: false`.
#[derive(Debug, Error)]
pub enum IdentifyError {
    /// A free-parameter name that does not exist.
    #[error("unknown parameter `{name}` (known: {known})")]
    UnknownParameter {
        /// The name as given.
        name: String,
        /// The names that exist, comma-separated.
        known: String,
    },
    /// A fit target (`--fit`) that does not exist.
    #[error("fit target `{name}` does not exist (known: {known})")]
    UnknownFit {
        /// The name as given.
        name: String,
        /// The targets that exist.
        known: &'static str,
    },
    /// A parameter that the flight cannot free: not in its aerodynamics (naming the key that
    /// turns it on), or not a parameter of the motion at all.
    #[error("parameter `{name}`: {reason}")]
    Unavailable {
        /// The parameter's name.
        name: String,
        /// Why, and what turns it on.
        reason: String,
    },
    /// A model (`--model`) that does not exist or is not identified.
    #[error("model `{name}`: {reason}")]
    Model {
        /// The name as given.
        name: String,
        /// Why it was refused.
        reason: String,
    },
    /// A parameter named twice in the free list.
    #[error("parameter `{name}` is listed twice")]
    DuplicateParameter {
        /// The parameter's name.
        name: String,
    },
    /// A training window that is malformed or longer than the recording.
    #[error("training window `{window}`: {reason}")]
    TrainingWindow {
        /// The window as given (e.g. `1-3`).
        window: String,
        /// Why it was refused (e.g. the recording holds only 4 complete wingbeats).
        reason: String,
    },
    /// A recording that cannot be fitted (lengths, times, values).
    #[error("recording {field}[{index}]: {reason}")]
    Recording {
        /// The series (`times`, `position`, `velocity`).
        field: &'static str,
        /// The sample index.
        index: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// An option out of its range.
    #[error("identify option `{field}`: {reason}")]
    Option {
        /// The option's name.
        field: &'static str,
        /// Why it was refused.
        reason: String,
    },
    /// A fit that stopped before meeting its tolerance (its outputs are still written,
    /// with `converged: false`).
    #[error("the fit did not converge after {iterations} iterations: {reason}")]
    NotConverged {
        /// Iterations taken.
        iterations: usize,
        /// Why it stopped.
        reason: String,
    },
    /// The simulation (or its variational equations) failed at a parameter vector.
    #[error("simulation at {at}: {source}")]
    Integration {
        /// The parameter values, `name = value, ...`.
        at: String,
        /// The integrator's error.
        #[source]
        source: danaus_dynamics::integrate::IntegrationError,
    },
}
