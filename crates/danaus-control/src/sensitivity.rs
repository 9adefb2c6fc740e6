//! One wingbeat of a free model at parameters `p`, and its sensitivities to the start
//! state and to `p` by variational equations.
//!
//! The equations are integrated by the one variational engine of the workspace,
//! [`danaus_dynamics::variational`] (also behind the Floquet monodromy); this module
//! adds the plant's parameters, the moving end time and the power quadrature.
//!
//! Coordinates. The full left-trivialised tangent of `State<K, M>` is ordered as the
//! vector part (`x`, `x_dot`, ... : indices `0..M`) then the attitude deviations `eta_k`
//! of `R_k exp(eta_k)` (indices `M + 3k + axis`; [`Tangent::to_flat`]); `N = M + 3K`.
//! Along the orbit
//!
//! ```text
//! Phi' = A(t) Phi,        Phi(0) = I       (dy(T)/dy(0))
//! Psi' = A(t) Psi + B(t), Psi(0) = 0       (dy(T)/dp)
//! ```
//!
//! with `A = df/dy` formed by central differences of the right-hand side along the `N`
//! coordinate directions plus `-hat(Omega_k)` on the attitude rows (from
//! `eta_dot = delta Omega - Omega x eta`), and `B = df/dp` by central differences of the
//! right-hand side in each parameter: difference quotients, not exact derivatives
//! (measured 9e-9 relative for (62); `docs/equations/danaus-dynamics-integrators.md`). The
//! wingbeat ends at `T(p) = T / (1 + p_f)`, so the frequency column of `Psi` also gets
//! `f(T, y(T)) dT/dp_f`.
//!
//! The mean aerodynamic power `Pbar = (1/T) int_0^T P dt` of [`aerodynamic_power`] rides
//! along as a quadrature ([`power_sensitivities`]):
//!
//! ```text
//! q' = P / T,            q(0) = 0          (q(T) = Pbar)
//! g_y' = (dP/dy) Phi / T, g_y(0) = 0        (dPbar/dy(0))
//! g_p' = ((dP/dy) Psi + dP/dp) / T, g_p(0) = 0   (dPbar/dp)
//! ```
//!
//! with `dP/dy`, `dP/dp` by the same difference quotients as `A` and `B`; the frequency
//! entry gets `-(P(T) - Pbar) / s` for the moving end time and the `1/T` factor.

// Coordinates are addressed by index arithmetic (vector part, then attitude blocks).
#![allow(clippy::needless_range_loop)]

use danaus_dynamics::forces::aerodynamic_force;
use danaus_dynamics::integrate::{
    IntegrationError, IntegratorOptions, RhsError, State, Tangent, integrate,
};
use danaus_dynamics::variational::{ParametricOde, Spec, integrate_variational};
use danaus_dynamics::{DynamicsError, Evaluation, Multibody};
use nalgebra::{DMatrix, DVector};

/// `(Pbar, dPbar/dy(0), dPbar/dp)` of the power quadrature.
type Quadrature = (f64, DVector<f64>, DVector<f64>);

use crate::error::{ControlError, Result};
use crate::params::{NP, Parameter, Params};
use crate::plant::{AtParams, Plant};

/// The default step of the central differences of the right-hand side (scaled by
/// `1 + |y_i|` for vector components): the square root of the rounding error of a
/// right-hand side that is itself accurate to ~1e-13 relative.
pub const RHS_STEP: f64 = 1e-6;

/// The full tangent vector (vector part, then attitude deviations) of `u`:
/// [`Tangent::to_flat`].
pub fn flatten<const K: usize, const M: usize>(u: &Tangent<K, M>) -> DVector<f64> {
    u.to_flat()
}

/// `y exp(delta)` for a full tangent vector `delta` (see [`flatten`]):
/// [`State::retract`] of [`Tangent::from_flat`]`(delta)`.
///
/// # Panics
/// When `delta` does not have `M + 3K` entries.
pub fn retract<const K: usize, const M: usize>(y: &State<K, M>, delta: &[f64]) -> State<K, M> {
    y.retract(&Tangent::from_flat(delta))
}

/// `q - p` as a full tangent vector: `log(R_p^T R_q)` for attitudes, differences for the
/// vector part (the inverse of [`retract`]): [`State::difference`], flattened.
pub fn difference<const K: usize, const M: usize>(
    p: &State<K, M>,
    q: &State<K, M>,
) -> DVector<f64> {
    p.difference(q).to_flat()
}

/// The power the wings deliver to the air at one instant, `P = -xi . f_a` (W): `f_a` the
/// aerodynamic generalised force of eq. (52) at the evaluated `(g, xi, xi_dot)`, `xi` the
/// velocity of eq. (40). Positive when the wings work on the air; it is danaus-dynamics'
/// `DerivedOutputs::aerodynamic_power` with its sign flipped (the wings' aerodynamic
/// moments about their roots times their angular velocities, plus the thorax's share
/// through `x_dot` and `Omega`). Zero without aerodynamics.
pub fn power_of(body: &Multibody, e: &Evaluation) -> f64 {
    if !body.has_aerodynamics() {
        return 0.0;
    }
    let g = &e.configuration;
    let loads = body.loads(g, &e.velocity, &e.acceleration);
    -e.velocity
        .to_vector()
        .dot(&aerodynamic_force(body.mass_model(), g, &loads.bodies))
}

/// [`power_of`] the plant's evaluation at `(t, y, p)`.
///
/// # Errors
/// The evaluation's error.
pub fn aerodynamic_power<P: Plant<K, M> + ?Sized, const K: usize, const M: usize>(
    plant: &P,
    t: f64,
    y: &State<K, M>,
    p: &Params,
) -> Result<f64, DynamicsError> {
    Ok(power_of(plant.multibody(), &plant.evaluate(t, y, p)?))
}

/// One wingbeat `y(0) -> y(T(p))` of `plant` at `p`.
///
/// # Errors
/// The integration's error.
pub fn flow<P: Plant<K, M> + ?Sized, const K: usize, const M: usize>(
    plant: &P,
    y0: &State<K, M>,
    p: &Params,
    integrator: &IntegratorOptions,
) -> Result<State<K, M>> {
    let ode = AtParams { plant, p: *p };
    let t1 = plant.period(p);
    let sol = integrate(&ode, 0.0, y0, &[t1], integrator)
        .map_err(|e| ControlError::dynamics("one wingbeat", e.into()))?;
    Ok(sol.states[0])
}

/// One wingbeat with its sensitivities.
#[derive(Debug, Clone)]
pub struct Sensitivity<const K: usize, const M: usize> {
    /// `y(0)`.
    pub start: State<K, M>,
    /// `y(T(p))`.
    pub end: State<K, M>,
    /// `T(p)` (s).
    pub period: f64,
    /// `Phi = dy(T)/dy(0)`, `N x N` in the full coordinates.
    pub phi: DMatrix<f64>,
    /// `Psi = dy(T)/dp`, `N x NP`.
    pub psi: DMatrix<f64>,
}

impl<const K: usize, const M: usize> Sensitivity<K, M> {
    /// The mean velocity over the wingbeat, `(x(T) - x(0)) / T` (m/s, F_I).
    pub fn mean_velocity(&self) -> danaus_lie::Vec3 {
        let dx = |a: usize| self.end.vector[a] - self.start.vector[a];
        danaus_lie::Vec3::new(dx(0), dx(1), dx(2)) / self.period
    }
}

/// How the variational right-hand side `(A, B)` is formed: which columns of `Psi` are
/// integrated and which difference quotient linearises the right-hand side.
///
/// The default ([`Variational::FULL`]) is what [`sensitivities`] uses: every parameter
/// column, central differences (error `O(h^2)` plus rounding, measured 9e-9 relative for (62)
/// at `h = 1e-6`).
/// The trim iterates with [`Variational::forward`] on its free parameters only: a Newton
/// step needs the Jacobian to a few digits (an error `e` of the Jacobian makes the
/// convergence linear with ratio about `e`), and forward differences (`O(h)`, about 1e-6
/// relative at `h = 1e-6`) halve the right-hand-side evaluations of `A`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variational {
    /// `columns[i]`: whether the column of parameter `i` of `Psi` is integrated; the
    /// others stay zero.
    pub columns: [bool; NP],
    /// Forward (`true`) or central (`false`) differences.
    pub forward: bool,
}

impl Variational {
    /// Every parameter column, central differences.
    pub const FULL: Variational = Variational {
        columns: [true; NP],
        forward: false,
    };

    /// The columns of `free` only, forward differences.
    pub fn forward(free: &[Parameter]) -> Self {
        let mut columns = [false; NP];
        for f in free {
            columns[f.index()] = true;
        }
        Self {
            columns,
            forward: true,
        }
    }

    /// The number of right-hand-side evaluations per evaluation of the augmented
    /// right-hand side for a state of `M` vector components (the first three, the
    /// position, need none: nothing depends on it) and `K` attitudes.
    pub fn evaluations(&self, k: usize, m: usize) -> usize {
        let per = if self.forward { 1 } else { 2 };
        let params = self.columns.iter().filter(|c| **c).count();
        1 + per * (m - 3 + 3 * k) + per * params
    }
}

impl Default for Variational {
    fn default() -> Self {
        Self::FULL
    }
}

/// The plant at `p` as the variational engine's [`ParametricOde`], with the
/// aerodynamic power as the quadrature's integrand.
struct PlantOde<'a, P: ?Sized> {
    plant: &'a P,
}

impl<P: Plant<K, M> + ?Sized, const K: usize, const M: usize> ParametricOde<K, M, NP>
    for PlantOde<'_, P>
{
    fn eval(&self, t: f64, y: &State<K, M>, p: &Params) -> Result<Tangent<K, M>, RhsError> {
        self.plant.rhs(t, y, p)
    }

    fn integrand(&self, t: f64, y: &State<K, M>, p: &Params) -> Result<f64, RhsError> {
        Ok(aerodynamic_power(self.plant, t, y, p)?)
    }
}

/// One wingbeat from `y0` at `p` with `Phi = dy(T)/dy(0)` and `Psi = dy(T)/dp` by the
/// variational equations (module documentation). `N` must be `M + 3K` and `MA` must be
/// `M + N^2 + N NP`. The absolute tolerance is raised to the relative one for the
/// augmented integration (the entries of `Phi` are O(1) and carry the noise of the
/// central-difference linearisation, as in `danaus_analysis::shooting`).
///
/// # Errors
/// Wrong `N` or `MA`, or the integration's error.
pub fn sensitivities<
    P: Plant<K, M> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const MA: usize,
>(
    plant: &P,
    y0: &State<K, M>,
    p: &Params,
    integrator: &IntegratorOptions,
    rhs_step: f64,
) -> Result<Sensitivity<K, M>> {
    sensitivities_with::<P, K, M, N, MA>(plant, y0, p, integrator, rhs_step, &Variational::FULL)
}

/// [`sensitivities`] with the columns and difference quotient of `how`: the columns of
/// `Psi` not in `how.columns` are zero.
///
/// # Errors
/// As [`sensitivities`].
pub fn sensitivities_with<
    P: Plant<K, M> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const MA: usize,
>(
    plant: &P,
    y0: &State<K, M>,
    p: &Params,
    integrator: &IntegratorOptions,
    rhs_step: f64,
    how: &Variational,
) -> Result<Sensitivity<K, M>> {
    check_sizes::<K, M, N, MA>(MA == M + N * N + N * NP, "MA = M + N^2 + N NP", 0)?;
    Ok(integrate_augmented::<P, K, M, N, MA>(plant, y0, p, integrator, rhs_step, how, false)?.0)
}

/// The length of the state augmented with `Phi`, `Psi` and the power quadrature, for `M`
/// vector components and `N = M + 3K` tangent coordinates: `M + N^2 + N NP + 1 + N + NP`
/// (the `MQ` of [`power_sensitivities`]).
pub const fn power_augmented_len(m: usize, n: usize) -> usize {
    m + n * n + n * NP + 1 + n + NP
}

/// One wingbeat with its sensitivities and the mean aerodynamic power with its gradient.
#[derive(Debug, Clone)]
pub struct PowerSensitivity<const K: usize, const M: usize> {
    /// The wingbeat and `Phi`, `Psi`.
    pub sensitivity: Sensitivity<K, M>,
    /// `Pbar = (1/T) int_0^T P dt` (W), `P` of [`aerodynamic_power`].
    pub mean_power: f64,
    /// `dPbar/dy(0)`, `N` entries in the full coordinates (position entries zero).
    pub d_power_d_start: DVector<f64>,
    /// `dPbar/dp`, `NP` entries (zero outside `how.columns`).
    pub d_power_d_params: DVector<f64>,
}

/// [`sensitivities_with`] plus the mean aerodynamic power over the wingbeat and its
/// gradient with respect to `y(0)` and `p`, integrated as a quadrature alongside the
/// variational equations (module documentation). `MQ` must be
/// [`power_augmented_len`]`(M, N)`. Every right-hand-side evaluation of the augmented
/// system also evaluates the power at the same points (about twice the work of
/// [`sensitivities_with`]).
///
/// # Errors
/// Wrong `N` or `MQ`, or the integration's error.
pub fn power_sensitivities<
    P: Plant<K, M> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const MQ: usize,
>(
    plant: &P,
    y0: &State<K, M>,
    p: &Params,
    integrator: &IntegratorOptions,
    rhs_step: f64,
    how: &Variational,
) -> Result<PowerSensitivity<K, M>> {
    check_sizes::<K, M, N, MQ>(
        MQ == power_augmented_len(M, N),
        "MQ = M + N^2 + N NP + 1 + N + NP",
        1 + N + NP,
    )?;
    let (sensitivity, quadrature) =
        integrate_augmented::<P, K, M, N, MQ>(plant, y0, p, integrator, rhs_step, how, true)?;
    let (mean_power, d_power_d_start, mut d_power_d_params) =
        quadrature.expect("the power quadrature was integrated");
    let col = Parameter::Frequency.index();
    if how.columns[col] {
        // Pbar = (1/T) int_0^T P: the end moves by dT/dp_f = -T / s and 1/T with it.
        let s = 1.0 + p[col];
        let t = sensitivity.period;
        let p_end = aerodynamic_power(plant, t, &sensitivity.end, p)
            .map_err(|e| ControlError::dynamics("aerodynamic power at the wingbeat end", e))?;
        d_power_d_params[col] -= (p_end - mean_power) / s;
    }
    if !mean_power.is_finite()
        || d_power_d_start
            .iter()
            .chain(d_power_d_params.iter())
            .any(|x| !x.is_finite())
    {
        return Err(ControlError::NonFinite {
            what: "mean power gradient".into(),
        });
    }
    Ok(PowerSensitivity {
        sensitivity,
        mean_power,
        d_power_d_start,
        d_power_d_params,
    })
}

fn check_sizes<const K: usize, const M: usize, const N: usize, const A: usize>(
    ok: bool,
    what: &str,
    extra: usize,
) -> Result<()> {
    if N != M + 3 * K || !ok {
        let n = M + 3 * K;
        return Err(ControlError::invalid(
            "N, MA",
            format!(
                "need N = M + 3K = {n} and {what} = {}, got {N} and {A}",
                M + n * (n + NP) + extra
            ),
        ));
    }
    Ok(())
}

/// Integrates the augmented system of length `A` (with the power quadrature when
/// `power`) over one wingbeat by the variational engine
/// ([`danaus_dynamics::variational`]): the sensitivities and the quadrature
/// `(Pbar, dPbar/dy(0), dPbar/dp)` before the end-time correction.
fn integrate_augmented<
    P: Plant<K, M> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const A: usize,
>(
    plant: &P,
    y0: &State<K, M>,
    p: &Params,
    integrator: &IntegratorOptions,
    rhs_step: f64,
    how: &Variational,
    power: bool,
) -> Result<(Sensitivity<K, M>, Option<Quadrature>)> {
    if !(rhs_step > 0.0 && rhs_step.is_finite()) {
        return Err(ControlError::invalid(
            "rhs_step",
            format!("{rhs_step} must be positive"),
        ));
    }
    let mut coordinates = [0; N];
    for (j, c) in coordinates.iter_mut().enumerate() {
        *c = j;
    }
    let period = plant.period(p);
    let spec = Spec::<N, NP> {
        coordinates,
        // Columns 0..3 (the position) stay zero: nothing depends on it (see `Plant`).
        frozen: 3,
        parameters: how.columns,
        forward: how.forward,
        step: rhs_step,
        // The quadrature of the mean: the integrands over the fixed wingbeat length.
        quadrature: power.then(|| 1.0 / period),
        parallel: false,
    };
    let v = integrate_variational::<_, K, M, N, NP, A>(
        &PlantOde { plant },
        0.0,
        period,
        y0,
        p,
        &spec,
        integrator,
    )
    .map_err(|e| ControlError::dynamics("variational equations", e.into()))?;
    let end = v.end;
    let phi = v.phi;
    let mut psi = v.psi;
    // The end time T(p) = T0 / s moves with the frequency: dT/dp_f = -T / s.
    let f_end = plant.rhs(period, &end, p).map_err(|source| {
        ControlError::dynamics(
            "right-hand side at the wingbeat end",
            IntegrationError::Rhs { t: period, source }.into(),
        )
    })?;
    let s = 1.0 + p[Parameter::Frequency.index()];
    let col = Parameter::Frequency.index();
    if how.columns[col] {
        let shift = flatten(&f_end) * (-period / s);
        for i in 0..N {
            psi[(i, col)] += shift[i];
        }
    }
    if phi.iter().chain(psi.iter()).any(|x| !x.is_finite()) {
        return Err(ControlError::NonFinite {
            what: "variational matrices".into(),
        });
    }
    Ok((
        Sensitivity {
            start: *y0,
            end,
            period,
            phi,
            psi,
        },
        v.quadrature,
    ))
}
