//! # danaus-dynamics
//!
//! Multibody dynamics of the butterfly on R^3 x SO(3)^4 (paper section IV) and the
//! Lie-group integrators that advance it.

pub mod config;
pub mod forces;
pub mod inertia;
pub mod integrate;
pub mod mass;
