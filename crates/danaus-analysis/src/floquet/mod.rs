//! Periodic orbits and Floquet multipliers of the stroke-to-stroke Poincare map
//! (issue 7; the paper's section V.E leaves it as "should be investigated by Floquet
//! theory").
//!
//! - [`analyse`]: the whole analysis of a [`FloquetProblem`] (the Monarch or any insect and
//!   kinematics, model (62) or (63)) with [`FloquetOptions`], returning a
//!   [`FloquetReport`].
//! - [`analyse_map`]: the same on any [`PoincareMap`](crate::shooting::PoincareMap) (used by `analyse`, and by the tests
//!   on linear periodic systems with known monodromy).
//!
//! Method: Newton shooting on `P(p) = p` with a damped step (backtracking line search on
//! the residual norm), the monodromy matrix at the fixed point by the variational
//! equations and checked by central differences of `P` (parallel), its eigenvalues with
//! faer, and the convergence of the Poincare samples of a forward simulation from the
//! initial condition.
//!
//! Modules, by concern: [`problem`] (the problem, its options, [`analyse`]), [`newton`]
//! (shooting and monodromy on any map, [`analyse_map`]), [`report`] (multipliers, verdict,
//! eigen-decomposition) and [`full`] (the full model (57), [`analyse_full`]).

pub mod full;
pub mod newton;
pub mod problem;
pub mod report;

pub use full::*;
pub use newton::*;
pub use problem::*;
pub use report::*;
