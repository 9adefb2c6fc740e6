//! The variational equations of a Lie-group ODE along its own solution: the one engine
//! behind the monodromy matrices of the Floquet analysis, the trims' Jacobians, the power
//! gradients and the closed loop's per-wingbeat linearisation.
//!
//! For `y' = f(t, y, p)` on `SO(3)^K x R^M` (left-trivialised, [`crate::integrate`]) with
//! `P` parameters, and `N` chosen coordinates of the tangent space (each a flat index of
//! [`Tangent::to_flat`]: vector part `0..M`, then attitude `k`'s axis `a` at `M + 3k + a`),
//! the augmented system integrated with the state is
//!
//! ```text
//! Phi' = A(t) Phi,        Phi(t0) = I      (dy(t1)/dy(t0), N x N)
//! Psi' = A(t) Psi + B(t), Psi(t0) = 0      (dy(t1)/dp,     N x P)
//! q'   = s Q,             q(t0)   = 0      (optional quadrature of an integrand Q(t, y, p))
//! g_y' = s (dQ/dy) Phi,   g_p' = s ((dQ/dy) Psi + dQ/dp)
//! ```
//!
//! with `s` a constant scale (`1/T` for a mean over a period). The linearisation
//! `A = df/dy` in the chosen coordinates is formed at every stage by difference quotients
//! of the right-hand side along each coordinate direction (vector components shifted by
//! `h (1 + |y_i|)`, attitudes displaced as `R exp(h e_a)`), plus `-hat(w_k)` on the
//! attitude rows: for `R = R* exp(eta)` the linearised `R_dot = R hat(w)` is
//! `eta_dot = delta w - w x eta`. `B = df/dp` and the integrand's gradients come from the
//! same quotients in each parameter.
//!
//! # What "variational" means here, precisely
//!
//! The equations for `Phi`, `Psi`, `g` are the exact variational equations; the
//! Jacobians `df/dy`, `df/dp` inside them are **central differences** (or forward ones on
//! request), not exact derivatives. With step `h = 1e-6` a central quotient has a
//! truncation error `h^2 |f'''| / 6` and a rounding error `~ eps |f| / h`; for the models
//! of danaus-dynamics the rounding dominates: measured 8.6e-9 relative to the largest
//! entry of the (62) Jacobian at a mid-stroke state. The test
//! `jacobian_error_is_the_central_difference_bound` measures it against a
//! Richardson-extrapolated Jacobian and states the bound it derives (see
//! `docs/equations/danaus-dynamics-integrators.md`). The integrated `Phi`, `Psi` then
//! carry that error times the growth of the flow, plus the integrator's tolerance.
//!
//! ```
//! use danaus_dynamics::integrate::{IntegratorOptions, RhsError, State, Tangent};
//! use danaus_dynamics::variational::{ParametricOde, Spec, integrate_variational};
//! use nalgebra::{SVector, Vector1};
//!
//! // y' = p y on R: Phi(t) = exp(p t), Psi(t) = y0 t exp(p t).
//! struct Growth;
//! impl ParametricOde<0, 1, 1> for Growth {
//!     fn eval(&self, _t: f64, y: &State<0, 1>, p: &SVector<f64, 1>)
//!         -> Result<Tangent<0, 1>, RhsError> {
//!         Ok(Tangent::new([], Vector1::new(p[0] * y.vector[0])))
//!     }
//! }
//! let y0 = State::new([], Vector1::new(2.0));
//! let p = Vector1::new(0.5);
//! let spec = Spec::<1, 1>::all_coordinates(1e-6);
//! let opts = IntegratorOptions::adaptive(1e-11, 1e-13);
//! let v = integrate_variational::<_, 0, 1, 1, 1, 3>(&Growth, 0.0, 1.0, &y0, &p, &spec, &opts)?;
//! assert!((v.phi[(0, 0)] - 0.5f64.exp()).abs() < 1e-8);
//! assert!((v.psi[(0, 0)] - 2.0 * 0.5f64.exp()).abs() < 1e-8);
//! # Ok::<(), danaus_dynamics::integrate::IntegrationError>(())
//! ```

// Coordinates are addressed by index arithmetic (flat indices, columns of `A`).
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use crate::integrate::{
    IntegrationError, IntegratorOptions, LieOde, RhsError, State, Tangent, integrate,
};

/// A right-hand side on `SO(3)^K x R^M` depending on `P` parameters, with an optional
/// scalar integrand (for a quadrature such as the mean power) at the same points.
pub trait ParametricOde<const K: usize, const M: usize, const P: usize> {
    /// The left-trivialised vector field at `(t, y, p)` (as [`LieOde::eval`]).
    ///
    /// # Errors
    /// The model's error.
    fn eval(&self, t: f64, y: &State<K, M>, p: &SVector<f64, P>)
    -> Result<Tangent<K, M>, RhsError>;

    /// The integrand `Q(t, y, p)` of the quadrature ([`Spec::quadrature`]); 0 by default.
    ///
    /// # Errors
    /// The model's error.
    fn integrand(&self, _t: f64, _y: &State<K, M>, _p: &SVector<f64, P>) -> Result<f64, RhsError> {
        Ok(0.0)
    }
}

/// A [`LieOde`] as a [`ParametricOde`] without parameters (the monodromy of a periodic
/// orbit).
pub struct Unparameterised<'a, O: ?Sized>(pub &'a O);

impl<O: LieOde<K, M> + ?Sized, const K: usize, const M: usize> ParametricOde<K, M, 0>
    for Unparameterised<'_, O>
{
    fn eval(
        &self,
        t: f64,
        y: &State<K, M>,
        _p: &SVector<f64, 0>,
    ) -> Result<Tangent<K, M>, RhsError> {
        self.0.eval(t, y)
    }
}

/// From this many differentiated coordinates on, a [`Spec`] with `parallel` set forms the
/// columns of `A(t)` on the rayon pool (below, its overhead per stage exceeds the work).
pub const PARALLEL_COLUMNS: usize = 16;

/// Which variational system is integrated: the coordinates of `Phi`, the parameter
/// columns of `Psi`, the difference quotient, the quadrature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spec<const N: usize, const P: usize> {
    /// The flat tangent index ([`Tangent::to_flat`]) of each row and column of `Phi`.
    pub coordinates: [usize; N],
    /// The first `frozen` coordinates are not differentiated: their columns of `A` are
    /// zero (a component the right-hand side does not depend on, like the position).
    pub frozen: usize,
    /// `parameters[i]`: whether the column of parameter `i` of `Psi` is integrated; the
    /// others stay zero.
    pub parameters: [bool; P],
    /// Forward (`true`, `O(h)`, one evaluation per column) or central (`false`, `O(h^2)`,
    /// two) differences.
    pub forward: bool,
    /// The difference step `h` (scaled by `1 + |y_i|` for vector components).
    pub step: f64,
    /// `Some(s)`: integrate the quadrature of `s Q` and its gradients.
    pub quadrature: Option<f64>,
    /// Form the columns of `A` in parallel when there are at least [`PARALLEL_COLUMNS`]
    /// (the right-hand side must then be `Sync`; see [`integrate_variational_parallel`]).
    pub parallel: bool,
}

impl<const N: usize, const P: usize> Spec<N, P> {
    /// Every flat coordinate `0..N` in order, none frozen, every parameter, central
    /// differences of step `step`, no quadrature, serial.
    pub fn all_coordinates(step: f64) -> Self {
        let mut coordinates = [0; N];
        for (j, c) in coordinates.iter_mut().enumerate() {
            *c = j;
        }
        Self {
            coordinates,
            frozen: 0,
            parameters: [true; P],
            forward: false,
            step,
            quadrature: None,
            parallel: false,
        }
    }

    /// The length of the augmented vector for `M` vector components:
    /// `M + N^2 + N P`, plus `1 + N + P` with the quadrature.
    pub const fn augmented_len(m: usize, quadrature: bool) -> usize {
        m + N * N + N * P + if quadrature { 1 + N + P } else { 0 }
    }
}

/// The linearisation of the right-hand side at one point (see the module documentation).
#[derive(Debug, Clone, Copy)]
pub struct Linearisation<const K: usize, const M: usize, const N: usize, const P: usize> {
    /// The right-hand side `f(t, y, p)`.
    pub f: Tangent<K, M>,
    /// `A = df/dy` in the chosen coordinates, with the `-hat(w)` correction.
    pub a: SMatrix<f64, N, N>,
    /// `B = df/dp` (zero columns for the parameters not integrated).
    pub b: SMatrix<f64, N, P>,
    /// The integrand `Q` (0 without the quadrature).
    pub q: f64,
    /// `dQ/dy` in the chosen coordinates.
    pub dq_dy: SVector<f64, N>,
    /// `dQ/dp`.
    pub dq_dp: SVector<f64, P>,
}

/// The end of an integration of the variational equations.
#[derive(Debug, Clone)]
pub struct VariationalEnd<const K: usize, const M: usize, const MA: usize> {
    /// `y(t1)`.
    pub end: State<K, M>,
    /// `Phi(t1)`, `N x N`.
    pub phi: DMatrix<f64>,
    /// `Psi(t1)`, `N x P`.
    pub psi: DMatrix<f64>,
    /// `(q, g_y, g_p)` at `t1` with the quadrature.
    pub quadrature: Option<(f64, DVector<f64>, DVector<f64>)>,
    /// The whole augmented state at `t1`.
    pub augmented: State<K, MA>,
}

mod augmented;

use augmented::base_state;
pub use augmented::{Augmented, ParallelAugmented};

/// Checks `MA` against `spec` and the coordinates against the state space.
fn check<const K: usize, const M: usize, const N: usize, const P: usize, const MA: usize>(
    spec: &Spec<N, P>,
) -> Result<(), IntegrationError> {
    let invalid = |field: &str, reason: String| {
        Err(IntegrationError::InvalidInput {
            field: format!("variational equations: {field}"),
            reason,
        })
    };
    let want = Spec::<N, P>::augmented_len(M, spec.quadrature.is_some());
    if MA != want {
        return invalid(
            "MA",
            format!(
                "the augmented length must be M + N^2 + N P{} = {want}, got {MA}",
                if spec.quadrature.is_some() {
                    " + 1 + N + P"
                } else {
                    ""
                }
            ),
        );
    }
    let mut seen = vec![false; M + 3 * K];
    for (i, &c) in spec.coordinates.iter().enumerate() {
        if c >= M + 3 * K || std::mem::replace(&mut seen[c], true) {
            return invalid(
                &format!("coordinates[{i}]"),
                format!("flat index {c} is out of range for K = {K}, M = {M} or listed twice"),
            );
        }
    }
    if !(spec.step > 0.0 && spec.step.is_finite()) || spec.frozen > N {
        return invalid(
            "step",
            format!(
                "step {} must be positive and frozen {} at most N = {N}",
                spec.step, spec.frozen
            ),
        );
    }
    Ok(())
}

/// The augmented start `(y0, Phi = I, Psi = 0, q = 0, g = 0)`.
fn start<const K: usize, const M: usize, const N: usize, const MA: usize>(
    y0: &State<K, M>,
) -> State<K, MA> {
    let mut v0 = SVector::<f64, MA>::zeros();
    v0.fixed_rows_mut::<M>(0).copy_from(&y0.vector);
    for j in 0..N {
        v0[M + j * N + j] = 1.0;
    }
    State::<K, MA>::new(y0.rotations, v0)
}

/// Unpacks the augmented end state.
fn finish<const K: usize, const M: usize, const N: usize, const P: usize, const MA: usize>(
    yt: State<K, MA>,
    quadrature: bool,
) -> VariationalEnd<K, M, MA> {
    let end = base_state::<K, M, MA>(&yt);
    let phi = DMatrix::from_fn(N, N, |i, j| yt.vector[M + j * N + i]);
    let psi = DMatrix::from_fn(N, P, |i, j| yt.vector[M + N * N + j * N + i]);
    let base = M + N * N + N * P;
    let quadrature = quadrature.then(|| {
        let v = yt.vector.as_slice();
        (
            v[base],
            DVector::from_column_slice(&v[base + 1..base + 1 + N]),
            DVector::from_column_slice(&v[base + 1 + N..base + 1 + N + P]),
        )
    });
    VariationalEnd {
        end,
        phi,
        psi,
        quadrature,
        augmented: yt,
    }
}

/// The integrator options of the augmented system: the absolute tolerance raised to the
/// relative one. The entries of `Phi` are O(1) (`Phi(t0) = I`) and carry the noise of the
/// difference-quotient linearisation, `~ eps / h`: an absolute tolerance below the
/// relative one is unattainable on them and only makes the step control shrink the steps.
pub fn augmented_options(integrator: &IntegratorOptions) -> IntegratorOptions {
    let mut options = *integrator;
    options.atol = options.atol.max(options.rtol);
    options
}

/// Integrates the variational equations of `ode` at `p` from `(t0, y0)` to `t1` (module
/// documentation) with [`augmented_options`]. `MA` must be
/// [`Spec::augmented_len`]`(M, quadrature)`.
///
/// # Errors
/// A wrong `MA`, step or coordinate list ([`IntegrationError::InvalidInput`]), or the
/// integration's error.
#[allow(clippy::too_many_arguments)]
pub fn integrate_variational<
    O: ParametricOde<K, M, P> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const P: usize,
    const MA: usize,
>(
    ode: &O,
    t0: f64,
    t1: f64,
    y0: &State<K, M>,
    p: &SVector<f64, P>,
    spec: &Spec<N, P>,
    integrator: &IntegratorOptions,
) -> Result<VariationalEnd<K, M, MA>, IntegrationError> {
    check::<K, M, N, P, MA>(spec)?;
    run::<_, K, M, N, P, MA>(
        &Augmented::new(ode, *p, *spec),
        t0,
        t1,
        y0,
        spec,
        integrator,
    )
}

/// [`integrate_variational`] with the columns of `A` formed in parallel when `spec.parallel`
/// is set and there are at least [`PARALLEL_COLUMNS`] of them (same values).
///
/// # Errors
/// As [`integrate_variational`].
#[allow(clippy::too_many_arguments)]
pub fn integrate_variational_parallel<
    O: ParametricOde<K, M, P> + Sync + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const P: usize,
    const MA: usize,
>(
    ode: &O,
    t0: f64,
    t1: f64,
    y0: &State<K, M>,
    p: &SVector<f64, P>,
    spec: &Spec<N, P>,
    integrator: &IntegratorOptions,
) -> Result<VariationalEnd<K, M, MA>, IntegrationError> {
    if !spec.parallel {
        return integrate_variational(ode, t0, t1, y0, p, spec, integrator);
    }
    check::<K, M, N, P, MA>(spec)?;
    let aug = ParallelAugmented(Augmented::new(ode, *p, *spec));
    run::<_, K, M, N, P, MA>(&aug, t0, t1, y0, spec, integrator)
}

/// Integrates the augmented system `aug` (serial or parallel) from `(t0, y0)` to `t1`.
fn run<
    A: LieOde<K, MA>,
    const K: usize,
    const M: usize,
    const N: usize,
    const P: usize,
    const MA: usize,
>(
    aug: &A,
    t0: f64,
    t1: f64,
    y0: &State<K, M>,
    spec: &Spec<N, P>,
    integrator: &IntegratorOptions,
) -> Result<VariationalEnd<K, M, MA>, IntegrationError> {
    let sol = integrate(
        aug,
        t0,
        &start::<K, M, N, MA>(y0),
        &[t1],
        &augmented_options(integrator),
    )?;
    Ok(finish::<K, M, N, P, MA>(
        sol.states[0],
        spec.quadrature.is_some(),
    ))
}
