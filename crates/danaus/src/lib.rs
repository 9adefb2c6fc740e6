//! # danaus
//!
//! The facade of the Danaus workspace: flight dynamics of flapping-wing flyers, the Monarch
//! butterfly first. It ties the crates together and owns the `danaus` command line.
//!
//! - [`cli`]: the `danaus` command line (simulate, mocap, morphology, synthetic-trial).
//! - [`error`]: [`Error`], one-line typed errors naming the file, field or time.
//! - [`report`]: text tables (the morphology beside the paper's Table 1).
//! - [`scenario`]: [`Scenario`], one run as a TOML file (unknown keys rejected).
//! - [`simulate`]: [`simulate()`] a scenario into a [`Trajectory`] of [`Sample`]s.
//! - [`mocap`]: motion-capture trial -> processed frames and fitted kinematics.
//! - [`output`]: atomic file writing, the trajectory CSV, MCAP for Foxglove.
//! - [`figures`]: plotters figures (PNG + SVG) like the paper's Figs. 11-13.
//!
//! Re-exports: the workspace crates as [`lie`], [`morphology`], [`kinematics`], [`aero`],
//! [`dynamics`], [`mocap_pipeline`].

pub mod cli;
pub mod error;
pub mod figures;
pub mod mocap;
pub mod output;
pub mod report;
pub mod scenario;
pub mod simulate;

pub use error::{Error, Result};
pub use scenario::{Duration, KinematicsSource, Model, MorphologySource, Scenario};
pub use simulate::{FlightSummary, Sample, Trajectory, simulate};

pub use danaus_aero as aero;
pub use danaus_dynamics as dynamics;
pub use danaus_kinematics as kinematics;
pub use danaus_lie as lie;
pub use danaus_mocap as mocap_pipeline;
pub use danaus_morphology as morphology;
