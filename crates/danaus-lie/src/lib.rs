//! # danaus-lie
//!
//! The Lie-group mathematics of the Danaus butterfly model (paper section II, eqs. 1-9).
//!
//! - [`so3`]: the rotation group SO(3) of eq. (1): the hat and vee maps (eq. 2), the
//!   exponential (Rodrigues) and logarithm, accurate to a few ulp at every angle
//!   including tiny ones and half turns; the left and right Jacobians of the
//!   exponential and their inverses; the nearest rotation ([`so3::orthonormalize`]) and
//!   rotation checks.
//! - [`wing`]: the wing attitude parameterisation of eqs. (3) and (6),
//!   `Q_R = exp(beta e2^) exp(phi e1^) exp(-psi e3^) exp(theta e2^)` and its left-wing
//!   mirror ([`wing::attitude`]), the inverse map from an attitude back to the Euler
//!   angles ([`wing::angles_from_attitude`]), the angular velocity maps of eqs. (5) and
//!   (8) ([`wing::angular_velocity`]) with their inverse ([`wing::angle_rates`]) and time
//!   derivative ([`wing::angular_acceleration`]).
//! - [`euler`]: the 3-2-1 Euler angles of a thorax attitude ([`euler::euler_321`]) and
//!   the angle of a rotation about `e2` ([`euler::pitch_about_e2`]).
//! - [`LieError`]: the typed errors (the `psi = +-pi/2` singularity, non-rotations,
//!   non-finite inputs).
//!
//! Conventions: a rotation maps a vector's representation from the moving frame to the
//! fixed one, kinematics are left-trivialised (`R_dot = R hat(Omega)`, eq. 1), and the
//! right Jacobian satisfies `exp(w + d) ~ exp(w) exp(J_r(w) d)`, so that `R = R0 exp(u)`
//! has body angular velocity `Omega = J_r(u) u_dot`. Every map works on fixed-size
//! [`nalgebra`] types and does not allocate.
//!
//! ```
//! use danaus_lie::{so3, wing, Vec3, WingAngles, WingSide};
//!
//! let w = Vec3::new(0.1, -0.2, 0.3);
//! let r = so3::exp(&w);
//! assert!((so3::log(&r) - w).norm() < 1e-15);
//!
//! // The right wing at the top of the stroke, stroke plane tilted by 25 degrees.
//! let beta = 25f64.to_radians();
//! let angles = WingAngles::new(1.0, 0.4, -0.05);
//! let rates = WingAngles::new(-6.0, 30.0, 2.0); // rad/s
//! let q_r = wing::attitude(WingSide::Right, beta, &angles); // eq. (3)
//! let omega_r = wing::angular_velocity(WingSide::Right, &angles, &rates); // eq. (5)
//! let back = wing::angles_from_attitude(WingSide::Right, beta, &q_r).unwrap();
//! assert!((back.to_vector() - angles.to_vector()).norm() < 1e-14);
//! let rates_back = wing::angle_rates(WingSide::Right, &angles, &omega_r).unwrap();
//! assert!((rates_back.to_vector() - rates.to_vector()).norm() < 1e-12);
//! // The left wing (eq. 6) is the mirror image in the b_x-b_z plane.
//! let q_l = wing::attitude(WingSide::Left, beta, &angles); // eq. (6)
//! assert!((q_l - wing::mirror(&q_r)).norm() < 1e-15);
//! ```

#![warn(missing_docs)]

pub mod euler;
pub mod so3;
pub mod wing;

mod error;

pub use error::LieError;
pub use so3::Axis;
pub use wing::{WingAngles, WingSide};

/// A 3-vector of `f64` (angular velocities, positions, axes; `x` of eq. 2).
pub type Vec3 = nalgebra::Vector3<f64>;
/// A 3x3 matrix of `f64` (rotations `R`, `Q_i` of eqs. 1-9, inertias, hat matrices).
pub type Mat3 = nalgebra::Matrix3<f64>;
