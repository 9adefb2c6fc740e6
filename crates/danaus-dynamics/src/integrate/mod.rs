//! Lie-group Runge-Kutta integrators on SO(3)^K x R^M.
//!
//! The state (module [`State`]) is `K` attitudes and an `M`-vector, left-trivialised:
//! `R_k_dot = R_k hat(w_k)` (eq. 1), `v_dot = f`. A model implements [`LieOde`], returning
//! `(w_1 .. w_K, f)` as a [`Tangent`]. The methods work in Munthe-Kaas form
//! (Munthe-Kaas 1999): over one step `R_k(t0 + s) = R_k0 exp(u_k(s))` with
//! `u_k' = J_r(u_k)^{-1} w_k`, an ODE on a vector space that any explicit Runge-Kutta
//! method solves; the attitudes are advanced by `exp`, so they stay on SO(3) to round-off
//! with no projection.
//!
//! - [`rkmk4_step`], [`Method::Rkmk4`]: classical RK4 in Munthe-Kaas form, fixed step;
//! - [`crouch_grossman3_step`], [`Method::CrouchGrossman3`]: Crouch-Grossman order 3;
//! - [`dopri5_step`], [`Method::Dopri5`]: Dormand-Prince 5(4), adaptive, dense output;
//! - [`integrate`] / [`integrate_observed`]: the driver, with [`IntegratorOptions`],
//!   [`Stats`], [`Solution`] and the [`Observer`] callback.
//!
//! See `docs/equations/danaus-dynamics-integrators.md` for tableaux and measured orders.

mod dopri5;
mod driver;
mod error;
mod fixed;
mod options;
mod rk;
mod state;

pub use dopri5::{DP5_A, DP5_B, DP5_B_HAT, DP5_C, DP5_DENSE_D, DP5_E, Dopri5Step, dopri5_step};
pub use driver::{Solution, integrate, integrate_observed};
pub use error::{IntegrationError, RhsError};
pub use fixed::{CG3_A, CG3_B, CG3_C, RK4_A, RK4_B, RK4_C, crouch_grossman3_step, rkmk4_step};
pub use options::{IntegratorOptions, MAX_STEPS_LIMIT, Method, Observer, Stats};
pub use state::{State, Tangent};

/// A right-hand side on SO(3)^K x R^M in left-trivialised form.
///
/// `eval(t, y)` returns the body angular velocities `w_k` (so that
/// `R_k_dot = R_k hat(w_k)`) and the vector derivative `v_dot`. It must not allocate on
/// the heap if the integration is to be allocation-free.
///
/// Any `Fn(f64, &State<K, M>) -> Result<Tangent<K, M>, RhsError>` is a `LieOde`.
pub trait LieOde<const K: usize, const M: usize> {
    /// The left-trivialised vector field `(w_1 .. w_K, v_dot)` at `(t, y)`.
    fn eval(&self, t: f64, y: &State<K, M>) -> Result<Tangent<K, M>, RhsError>;
}

impl<const K: usize, const M: usize, F> LieOde<K, M> for F
where
    F: Fn(f64, &State<K, M>) -> Result<Tangent<K, M>, RhsError>,
{
    fn eval(&self, t: f64, y: &State<K, M>) -> Result<Tangent<K, M>, RhsError> {
        self(t, y)
    }
}
