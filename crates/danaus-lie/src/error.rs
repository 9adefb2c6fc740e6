use thiserror::Error;

/// Errors of the Lie-group maps.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LieError {
    /// The wing angle map of eq. (5)/(8) has determinant `-cos(psi)` and is singular where
    /// the deviation angle reaches +-pi/2; the Euler angles are not defined there.
    #[error("deviation angle psi = {psi} rad is at the singularity |psi| = pi/2 of eqs. (3)-(8)")]
    SingularDeviation {
        /// The deviation angle that was met.
        psi: f64,
    },
    /// A matrix that should be a rotation is not (NaN, infinite, or far from orthogonal).
    #[error("not a rotation matrix: {reason}")]
    NotARotation {
        /// What is wrong with it.
        reason: String,
    },
}
