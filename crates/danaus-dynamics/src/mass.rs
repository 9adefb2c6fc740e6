//! The mass model of the articulated body, re-exported from `danaus-morphology`:
//! [`MassModel`] (thorax mass and inertia, the three hinged [`RigidLink`]s, gravity).

pub use danaus_morphology::{MassModel, RigidLink};
