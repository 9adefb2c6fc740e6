//! # danaus-analysis
//!
//! Analyses on top of the Danaus flight dynamics : the periodic orbit of the
//! stroke-to-stroke Poincare map and its Floquet multipliers, the abdomen study of the
//! paper's Fig. 13, and parameter sweeps that shard across machines.
//!
//! - [`shooting`]: [`PoincareMap`] on `SO(3)^K x R^M` (attitudes deviating as `R exp(eta)`),
//!   its Jacobian by variational equations and by parallel central differences.
//! - [`floquet`]: Newton shooting, monodromy, multipliers (faer), verdict, slowest mode,
//!   convergence; [`floquet::analyse`] for models (62), (63) and the full model (57)
//!   ([`floquet::analyse_full`]).
//! - [`torques`]: the periodic (61) torques of a (62) orbit ([`torques::PeriodicTorques`])
//!   and PD joint feedback ([`danaus_dynamics::JointGains`], [`torques::FeedbackTorques`]).
//! - [`abdomen`]: [`abdomen::study`], measured / fixed / opposite abdomen for (63) and (62).
//! - [`identify`](mod@identify): [`identify::identify`], the parameters of model (63)
//!   (coefficient scales, start state) that fit a recorded flight, by Levenberg-Marquardt
//!   on the variational sensitivities, with standard errors, correlations and the
//!   parameters the data cannot see.
//! - [`sweep`]: [`sweep::SweepSpec`] (TOML), grid and Latin hypercube,
//!   [`sweep::run_sweep`] with shards, [`sweep::merge_shards`], [`sweep::BuiltinEvaluator`].
//! - [`error`](mod@error): the error type [`AnalysisError`].
//!
//! ```
//! use danaus_analysis::floquet::{analyse, FloquetOptions, FloquetProblem, Verdict};
//! use danaus_dynamics::ModelKind;
//! let mut options = FloquetOptions::default();
//! options.cross_check = false;
//! options.convergence_wingbeats = 0;
//! let report = analyse(&FloquetProblem::monarch(ModelKind::PrescribedThorax), &options)?;
//! assert_eq!(report.verdict, Verdict::Stable); // the velocity of Fig. 13(c) converges
//! # Ok::<(), danaus_analysis::AnalysisError>(())
//! ```

#![warn(missing_docs)]

pub mod abdomen;
pub mod error;
pub mod floquet;
pub mod identify;
pub mod shooting;
pub mod sweep;
pub mod torques;

pub use error::{AnalysisError, Result};
pub use floquet::{FloquetOptions, FloquetProblem, FloquetReport, Verdict, analyse};
pub use shooting::{Coordinate, PoincareMap};
pub use sweep::{SweepEvaluator, SweepSpec, merge_shards, run_sweep};

/// The README's examples, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
