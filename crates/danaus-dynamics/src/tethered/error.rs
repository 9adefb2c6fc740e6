//! [`TetheredError`]: what can go wrong in a tethered run.

use thiserror::Error;

use crate::error::DynamicsError;

/// What can go wrong in a tethered run. The `Display` text is one line naming what failed
/// and why (the scenario key or command-line flag where there is one).
#[derive(Debug, Error)]
pub enum TetheredError {
    /// A sampling out of its range (the text names the flag or key).
    #[error("{0}")]
    Sampling(String),
    /// No wings to hold.
    #[error("a tethered insect needs wings")]
    NoWings,
    /// An induced air velocity list of another length than the wings.
    #[error("one induced air velocity per wing is needed")]
    AirPerWing,
    /// Not one kinematics per wing pair.
    #[error(
        "a tethered insect with {pairs} wing pairs needs one kinematics per pair, got {kinematics}"
    )]
    NoKinematics {
        /// The insect's wing pairs.
        pairs: usize,
        /// The kinematics given.
        kinematics: usize,
    },
    /// The induced flow's fixed point did not converge ([`super::induced::solve_inflow`]).
    #[error(
        "the induced flow of the {pair} pair did not converge in [dynamics.aero.induced] \
         max_iterations = {max_iterations} wingbeats (last change {change:.3e} m/s, \
         tolerance = {tolerance:e} relative)"
    )]
    InducedFlow {
        /// The pair's name.
        pair: String,
        /// `[dynamics.aero.induced] max_iterations`.
        max_iterations: usize,
        /// The last change `|G(v_i) - v_i|` (m/s).
        change: f64,
        /// The relative tolerance used ([`super::induced::fixed_point_tolerance`]).
        tolerance: f64,
    },
    /// The aerodynamics refused a wing, a body, a disc or a momentum solve.
    #[error(transparent)]
    Aero(#[from] danaus_aero::AeroError),
    /// The wing models of the pairs could not be built ([`crate::pair_models_at`]).
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
}
