//! # danaus-control
//!
//! Free flight of the Danaus butterfly: the prescribed kinematics become controls. A
//! parameter vector `p` modulates the wingbeat ([`params`]); the stroke-to-stroke
//! Poincare map of the free models (62) and (63) and its exact sensitivities to the state
//! and to `p` come from variational equations ([`plant`], [`sensitivity`]).
//!
//! - [`params`]: [`Parameter`], [`Params`], [`Bounds`], [`Modulated`] (the kinematics at `p`).
//! - [`plant`]: [`FreeModel`] and the parameterised right-hand sides of (62) and (63)
//!   on a borrowed [`danaus_dynamics::Multibody`].
//! - [`sensitivity`]: `dP/dx` and `dP/dp` by variational equations.
//! - [`trim`]: [`trim()`] for a commanded mean velocity (hover or forward flight).
//! - [`lqr`]: [`linearise`] (A, B, controllability, open-loop multipliers) and [`lqr()`]
//!   (discrete Riccati by structured doubling).
//! - [`flight`]: [`Controller`], [`fly`] (closed loop with wind), [`monte_carlo`], the
//!   [`ClosedLoopReport`].
//! - [`error`](mod@error): the error type [`ControlError`].

#![warn(missing_docs)]

pub mod error;
pub mod flight;
pub mod lqr;
pub mod params;
pub mod plant;
pub mod sensitivity;
pub mod trim;

pub use error::{ControlError, Result};
pub use flight::{ClosedLoopReport, Controller, MonteCarlo, WingbeatLog, fly, monte_carlo};
pub use lqr::{Linearisation, Lqr, linearise, lqr};
pub use params::{Bounds, Modulated, NP, Parameter, Params, apply};
pub use plant::{FreeModel, Plant, PrescribedThorax, PrescribedWings};
pub use sensitivity::{Sensitivity, flow, sensitivities};
pub use trim::{Trim, TrimReport, TrimSpec, trim};
