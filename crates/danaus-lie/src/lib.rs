//! # danaus-lie
//!
//! The Lie-group mathematics of the Danaus butterfly model (paper section II):
//!
//! - [`so3`]: the rotation group SO(3): the hat and vee maps (eq. 2), the exponential
//!   (Rodrigues) and logarithm, the left and right Jacobians of the exponential and their
//!   inverses, and re-orthonormalisation.
//! - [`wing`]: the wing attitude parameterisation of eqs. (3) and (6),
//!   `Q_R = exp(beta e2^) exp(phi e1^) exp(-psi e3^) exp(theta e2^)` and its left-wing
//!   mirror, the inverse map from an attitude back to the Euler angles, and the angular
//!   velocity maps of eqs. (5) and (8) with their time derivative.
//!
//! Every function works on fixed-size [`nalgebra`] types and never allocates.
//!
//! ```
//! use danaus_lie::{so3, Vec3};
//! let w = Vec3::new(0.1, -0.2, 0.3);
//! let r = so3::exp(&w);
//! assert!((so3::log(&r) - w).norm() < 1e-14);
//! ```

pub mod so3;
pub mod wing;

mod error;

pub use error::LieError;
pub use wing::{WingAngles, WingSide};

/// A 3-vector of `f64` (angular velocities, positions, axes).
pub type Vec3 = nalgebra::Vector3<f64>;
/// A 3x3 matrix of `f64` (rotations, inertias, hat matrices).
pub type Mat3 = nalgebra::Matrix3<f64>;
