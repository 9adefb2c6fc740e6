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
//! - [`error`](mod@error): the error type [`ControlError`].

#![warn(missing_docs)]

pub mod error;
pub mod params;
pub mod plant;
pub mod sensitivity;

pub use error::{ControlError, Result};
pub use params::{Bounds, Modulated, NP, Parameter, Params};
pub use plant::{FreeModel, Plant, PrescribedThorax, PrescribedWings};
pub use sensitivity::{Sensitivity, flow, sensitivities};
