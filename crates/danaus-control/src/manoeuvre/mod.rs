//! Manoeuvres and tracking with the free models (62) and (57): a trim family over
//! forward speed, climb rate and turn rate with the per-wingbeat LQR scheduled over it
//! ([`family`]), an outer loop that turns the position and heading errors into a
//! commanded mean velocity ([`command`]), and the flight of a command profile of
//! velocity legs, coordinated turns and waypoints with its tracking errors ([`track`]).
//!
//! What is regulated: the mean velocity (through the scheduled trim and its LQR), the
//! attitude including the heading (the scheduled trim is turned to the commanded
//! heading, and the LQR regulates the yaw of (62), neutral open loop, like the other
//! attitude errors) and the position (through the commanded velocity). A turn leg flies
//! the coordinated-turn trims of [`crate::trim::turn`] (periodic orbits in the frame
//! rotating at the turn rate), their heading advancing by `r T` per wingbeat; a heading
//! change on a velocity leg or towards a waypoint is a sequence of straight trims
//! turned by at most [`OuterLoop::max_heading_step`] per wingbeat, each a perturbation
//! for the LQR.

pub mod command;
pub mod family;
pub mod track;

pub use command::{Leg, OuterLoop, saturate};
pub use family::{
    FamilyMember, GridPoint, Scheduled, TrimAt, TrimFamily, TrimGrid, turn_state, yaw,
};
pub use track::{LegSummary, TrackRecord, Tracked, fly_profile};
