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
    /// A matrix that should be a rotation (section II.A, `R^T R = I`, `det R = 1`) is not:
    /// NaN, infinite, far from orthogonal, or a reflection.
    #[error("not a rotation matrix: {reason}")]
    NotARotation {
        /// What is wrong with it.
        reason: String,
    },
    /// An input of eqs. (5)/(8) (an angle, rate or angular velocity) is NaN or infinite.
    #[error("{quantity} is not finite: {value:?}")]
    NonFinite {
        /// Which input it was.
        quantity: &'static str,
        /// Its value.
        value: [f64; 3],
    },
}
