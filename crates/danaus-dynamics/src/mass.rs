//! Temporary local copy of the danaus-morphology mass contract (removed when it lands).
#![allow(missing_docs)]
use danaus_lie::{Mat3, Vec3};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidLink {
    pub mass: f64,
    pub joint: Vec3,
    pub centre_of_mass: Vec3,
    pub inertia: Mat3,
}

#[derive(Debug, Clone, PartialEq)]
pub struct MassModel {
    pub thorax_mass: f64,
    pub thorax_inertia: Mat3,
    pub right_wing: RigidLink,
    pub left_wing: RigidLink,
    pub abdomen: RigidLink,
    pub gravity: f64,
}

impl MassModel {
    pub fn total_mass(&self) -> f64 {
        self.thorax_mass + self.right_wing.mass + self.left_wing.mass + self.abdomen.mass
    }
}
