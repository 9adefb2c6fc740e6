//! # danaus
//!
//! The facade of the Danaus workspace: flight dynamics of flapping-wing flyers, the Monarch
//! butterfly first. It ties the crates together and owns the `danaus` command line.
//!
//! - `cli` (feature `cli`, default on, implies `figures` and `mcap`): the `danaus` command
//!   line (simulate, mocap, morphology, synthetic-trial, floquet, abdomen-study, sweep,
//!   sweep-merge, loads, trim, fly, fly-merge, completions).
//! - [`analysis`]: the analysis commands (danaus-analysis on scenarios and files).
//! - [`control`]: free flight on scenarios: trim, closed-loop flight, Monte Carlo
//!   (danaus-control).
//! - [`error`]: [`Error`], one-line typed errors naming the file, field or time.
//! - [`files`]: bounded reading of input files (regular files within a documented size).
//! - [`report`]: text tables (the morphology beside the paper's Table 1).
//! - [`scenario`]: [`Scenario`], one run as a TOML file (unknown keys rejected): data only.
//! - [`resolve`]: [`Scenario::resolve`] loads its files once into a [`Resolved`] (insect,
//!   kinematics, the measured trial, options) that every command runs on.
//! - [`species`]: a species file's `[aero]` table merged with a scenario's `[dynamics.aero]`.
//! - [`mod@simulate`]: [`simulate()`] a scenario into a [`Trajectory`] of [`Sample`]s.
//! - [`trajectory`]: [`Sample`], [`Trajectory`], [`simulate::FlightSummary`] and what a
//!   streamed run reports: the plain data below the runs and the writers.
//! - [`loads`]: [`loads::tethered_loads`], the cycle-mean loads of a held body.
//! - [`identify`](mod@identify): `danaus identify`, the coefficient scales of model (63)
//!   fitted to a recorded trial ([`identify::identify_resolved`]).
//! - [`pairs`]: models (62) and (63) on every wing pair of an insect with several.
//! - [`validity`]: a scenario's start against the quasi-steady model's validity range
//!   ([`danaus_aero::validity`]), the warnings the command line and Python issue.
//! - [`mocap`]: motion-capture trial -> processed frames and fitted kinematics.
//! - [`output`]: atomic file writing, the trajectory CSV, MCAP for Foxglove (feature `mcap`).
//! - [`figures`] (feature `figures`): plotters figures (PNG + SVG) like the paper's Figs. 11-13.
//!
//! ```
//! use danaus::{Duration, Scenario, simulate};
//! let mut scenario = Scenario::monarch_default(); // paper Fig. 12: model (63)
//! scenario.duration = Duration::Wingbeats(0.5);
//! let trajectory = simulate(&scenario)?;
//! let last = trajectory.samples.last().unwrap();
//! assert!(last.position.x > 0.0); // it flies forward (+x, NED)
//! assert!(trajectory.stats.rhs_evaluations > 0);
//! # Ok::<(), danaus::Error>(())
//! ```
//!
//! Re-exports: the workspace crates as [`lie`], [`morphology`], [`kinematics`], [`aero`],
//! [`dynamics`], [`mocap_pipeline`].

#![warn(missing_docs)]

pub mod analysis;
#[cfg(feature = "cli")]
pub mod cli;
pub mod control;
pub mod error;
#[cfg(feature = "figures")]
pub mod figures;
pub mod files;
pub mod identify;
pub mod loads;
pub mod mocap;
pub mod output;
pub mod pairs;
pub mod report;
pub mod resolve;
pub mod scenario;
pub mod simulate;
pub mod species;
pub mod trajectory;
pub mod validity;

pub use danaus_dynamics::{InitialCondition, ModelKind};
pub use error::{Error, Result};
pub use resolve::Resolved;
pub use scenario::{Duration, KinematicsSource, MorphologySource, Scenario};
pub use simulate::{FlightSummary, Sample, Trajectory, simulate};

/// Quasi-steady aerodynamics (paper section III).
pub use danaus_aero as aero;
/// Periodic orbits, Floquet multipliers, abdomen study, sweeps (issue 7).
pub use danaus_analysis as analysis_core;
/// Trim, linearisation, LQR and closed-loop free flight.
pub use danaus_control as control_core;
/// Multibody models (57), (62), (63) and Lie-group integrators (section IV).
pub use danaus_dynamics as dynamics;
/// Prescribed kinematics (section II).
pub use danaus_kinematics as kinematics;
/// SO(3) and the wing attitude maps (section II).
pub use danaus_lie as lie;
/// Motion-capture processing (section V.B).
pub use danaus_mocap as mocap_pipeline;
/// Morphology: planform, masses, inertias (section V.A, Table 1).
pub use danaus_morphology as morphology;
