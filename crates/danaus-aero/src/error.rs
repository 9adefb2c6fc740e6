//! The crate's error type.

use thiserror::Error;

/// What can go wrong when a [`crate::QuasiSteadyModel`] or its parts are built, or when
/// [`crate::QuasiSteadyModel::checked_wing_load`] is handed an unusable state. The plain
/// `wing_load` never fails: it is a closed-form sum over blade elements.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AeroError {
    /// The wing span `l` is not a positive finite length.
    #[error("wing span must be positive and finite, got {span} m")]
    InvalidSpan {
        /// The offending span (m).
        span: f64,
    },
    /// The chord `c(r)` is negative or not finite at a quadrature node.
    #[error("chord c(r) must be finite and non-negative, got c({r} m) = {chord} m")]
    InvalidChord {
        /// Spanwise position of the node (m).
        r: f64,
        /// The chord returned there (m).
        chord: f64,
    },
    /// The number of quadrature nodes (or panels) is outside the supported range.
    #[error("field `{field}`: {value} is outside 1..={max}")]
    InvalidNodeCount {
        /// Which option field (`nodes`, `panels`).
        field: &'static str,
        /// The requested count.
        value: usize,
        /// The largest supported count.
        max: usize,
    },
    /// The air density is not a positive finite number.
    #[error("air density must be positive and finite, got {density} kg/m^3")]
    InvalidDensity {
        /// The offending density (kg/m^3).
        density: f64,
    },
    /// An option field holds a value that makes no physical sense.
    #[error("aero option `{field}` = {value}: {reason}")]
    InvalidOption {
        /// The option field, dotted path as in the TOML (`coefficients.c_t`).
        field: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A state handed to [`crate::QuasiSteadyModel::checked_wing_load`] is unusable.
    #[error("aero input `{field}`: {reason}")]
    InvalidState {
        /// The offending field (`thorax.velocity`, `wing.attitude`, ...).
        field: &'static str,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A tabulated coefficient curve is malformed.
    #[error("tabulated coefficients, row {row}: {reason}")]
    InvalidTable {
        /// Zero-based row of the table where the problem was found.
        row: usize,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A species description's `[aero]` table does not read as [`crate::AeroOptions`]
    /// (see [`crate::AeroOptions::for_insect`]).
    #[error("insect description: {0}")]
    Species(#[from] danaus_morphology::MorphologyError),
    /// An actuator disc ([`crate::induced::ActuatorDisc`]) or its inflow input is unusable.
    #[error("induced flow `{field}` = {value}: {reason}")]
    InvalidDisc {
        /// The offending quantity (`disc.area`, `disc.normal`, `force`, ...).
        field: &'static str,
        /// The offending value (a norm for a vector).
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The momentum balance of [`crate::induced::momentum_inflow`] did not converge within
    /// `induced.max_iterations`.
    #[error(
        "induced flow: the momentum balance did not converge in {iterations} iterations \
         (relative residual {residual:e}, `induced.tolerance` = {tolerance:e})"
    )]
    InflowNotConverged {
        /// Iterations taken.
        iterations: usize,
        /// The last relative residual `|2 rho A |V + v_i| v_i - T| / T`.
        residual: f64,
        /// The requested tolerance.
        tolerance: f64,
    },
    /// A slender body ([`crate::body::SlenderBody`]) or its flow input is unusable.
    #[error("body aerodynamics `{field}` = {value}: {reason}")]
    InvalidBody {
        /// The offending quantity (`body.length`, `body.diameter`, `nu`, ...).
        field: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// An option that must be resolved against the wing before a model is built is still
    /// unset (see [`crate::AeroOptions::resolved_for_wing`]).
    #[error("aero option `{field}` is not resolved: {reason}")]
    Unresolved {
        /// The option field, dotted path as in the TOML.
        field: &'static str,
        /// What to do about it.
        reason: &'static str,
    },
    /// The `profile` key names no known profile ([`crate::AeroProfile`]).
    #[error(
        "aero option `profile` = {name:?}: unknown profile, expected one of \"paper\", \"as-run\", \"extended\""
    )]
    UnknownProfile {
        /// The name given.
        name: String,
    },
}
