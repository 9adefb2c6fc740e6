//! # danaus-kinematics
//!
//! Prescribed kinematics of a flapping flyer (paper section II): the wing Euler angles
//! `(phi, theta, psi)` of eqs. (3)-(8), the thorax pitch and the abdomen's relative pitch
//! (eq. 9), each a periodic law of time with exact first and second derivatives.
//!
//! - [`law`]: the angle laws: [`AngleLaw`] (serde, degrees): constant, Fourier series
//!   (the authors' fits), sinusoid, Berman-Wang flapping/pitch/deviation; their exact
//!   means and modifiers; [`CompiledLaw`] evaluates one in radians without allocating.
//! - [`spec`]: the TOML file format: [`KinematicsSpec`], [`WingKinematics`],
//!   [`AbdomenMode`].
//! - [`flight`]: [`FlightKinematics`]: `Q_R(t)`, `Q_L(t)`, `Q_A(t)`, `R(t)` as
//!   [`AttitudeMotion`]s (attitude, angular velocity, angular acceleration) via
//!   [`danaus_lie::wing`], and the study modifiers (`with_abdomen`, `scale_amplitude`,
//!   `shift_phase`).
//! - [`file`](mod@file): bounded reading of kinematics files (regular files of at most
//!   [`file::MAX_FILE_BYTES`]).
//! - [`KinematicsError`]: typed errors naming the bad field.
//!
//! ```
//! use danaus_kinematics::{AbdomenMode, Angle, FlightKinematics};
//! let k = FlightKinematics::monarch_paper();
//! assert!((k.frequency() - 10.2247).abs() < 1e-12);
//! let m = k.right_wing(0.01);
//! assert!((m.attitude.determinant() - 1.0).abs() < 1e-12);
//! // The abdomen study: fixed at its mean, or in opposite phase.
//! let fixed = k.with_abdomen(AbdomenMode::Fixed);
//! assert_eq!(fixed.abdomen(0.03).angular_velocity.norm(), 0.0);
//! assert!((fixed.angle(Angle::AbdomenPitch, 0.0).value - k.mean(Angle::AbdomenPitch)).abs() < 1e-15);
//! ```

#![warn(missing_docs)]

pub mod file;
pub mod flight;
pub mod law;
pub mod spec;

mod error;

pub use error::KinematicsError;
pub use flight::{Angle, AttitudeMotion, FlightKinematics};
pub use law::{AngleLaw, AngleSample, CompiledLaw};
pub use spec::{AbdomenMode, KinematicsSpec, WingKinematics};

pub use danaus_lie::{Mat3, Vec3, WingAngles, WingSide};

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
