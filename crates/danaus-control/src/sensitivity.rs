//! One wingbeat of a free model at parameters `p`, and its sensitivities to the start
//! state and to `p` by variational equations.
//!
//! Coordinates. The full left-trivialised tangent of `State<K, M>` is ordered as the
//! vector part (`x`, `x_dot`, ... : indices `0..M`) then the attitude deviations `eta_k`
//! of `R_k exp(eta_k)` (indices `M + 3k + axis`); `N = M + 3K`. Along the orbit
//!
//! ```text
//! Phi' = A(t) Phi,        Phi(0) = I       (dy(T)/dy(0))
//! Psi' = A(t) Psi + B(t), Psi(0) = 0       (dy(T)/dp)
//! ```
//!
//! with `A = df/dy` formed by central differences of the right-hand side along the `N`
//! coordinate directions plus `-hat(Omega_k)` on the attitude rows (from
//! `eta_dot = delta Omega - Omega x eta`, as in `danaus_analysis::shooting`), and
//! `B = df/dp` by central differences of the right-hand side in each parameter. The
//! wingbeat ends at `T(p) = T / (1 + p_f)`, so the frequency column of `Psi` also gets
//! `f(T, y(T)) dT/dp_f`.

// Coordinates are addressed by index arithmetic (vector part, then attitude blocks).
#![allow(clippy::needless_range_loop)]

use danaus_dynamics::integrate::{
    IntegrationError, IntegratorOptions, LieOde, RhsError, State, Tangent, integrate,
};
use danaus_lie::so3;
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use crate::error::{ControlError, Result};
use crate::params::{NP, Parameter, Params};
use crate::plant::{AtParams, Plant};

/// The default step of the central differences of the right-hand side (scaled by
/// `1 + |y_i|` for vector components): the square root of the rounding error of a
/// right-hand side that is itself accurate to ~1e-13 relative.
pub const RHS_STEP: f64 = 1e-6;

/// The full tangent vector (vector part, then attitude deviations) of `u`.
pub fn flatten<const K: usize, const M: usize>(u: &Tangent<K, M>) -> DVector<f64> {
    DVector::from_iterator(
        M + 3 * K,
        u.vector
            .iter()
            .copied()
            .chain(u.rotations.iter().flat_map(|r| r.iter().copied())),
    )
}

/// `y exp(delta)` for a full tangent vector `delta` (see [`flatten`]).
pub fn retract<const K: usize, const M: usize>(y: &State<K, M>, delta: &[f64]) -> State<K, M> {
    let mut out = *y;
    for i in 0..M {
        out.vector[i] += delta[i];
    }
    for k in 0..K {
        let eta =
            danaus_lie::Vec3::new(delta[M + 3 * k], delta[M + 3 * k + 1], delta[M + 3 * k + 2]);
        out.rotations[k] = y.rotations[k] * so3::exp(&eta);
    }
    out
}

/// `q - p` as a full tangent vector: `log(R_p^T R_q)` for attitudes, differences for the
/// vector part (the inverse of [`retract`]).
pub fn difference<const K: usize, const M: usize>(
    p: &State<K, M>,
    q: &State<K, M>,
) -> DVector<f64> {
    flatten(&p.local_difference(q))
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

/// How the variational right-hand side `(A, B)` is formed: which columns of `Psi` are
/// integrated and which difference quotient linearises the right-hand side.
///
/// The default ([`Variational::FULL`]) is what [`sensitivities`] uses: every parameter
/// column, central differences (error `O(h^2)`, about 1e-10 relative at `h = 1e-6`).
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

/// The state augmented with `Phi` (column by column) and `Psi`.
struct Augmented<'a, P: ?Sized, const K: usize, const M: usize, const N: usize> {
    plant: &'a P,
    p: Params,
    step: f64,
    how: Variational,
}

impl<P: Plant<K, M> + ?Sized, const K: usize, const M: usize, const N: usize>
    Augmented<'_, P, K, M, N>
{
    fn flat(u: &Tangent<K, M>) -> SVector<f64, N> {
        let mut out = SVector::<f64, N>::zeros();
        for i in 0..M {
            out[i] = u.vector[i];
        }
        for k in 0..K {
            for a in 0..3 {
                out[M + 3 * k + a] = u.rotations[k][a];
            }
        }
        out
    }

    fn shifted(y: &State<K, M>, j: usize, h: f64) -> State<K, M> {
        let mut out = *y;
        if j < M {
            out.vector[j] += h;
        } else {
            let (k, a) = ((j - M) / 3, (j - M) % 3);
            let mut eta = danaus_lie::Vec3::zeros();
            eta[a] = h;
            out.rotations[k] = y.rotations[k] * so3::exp(&eta);
        }
        out
    }

    /// `(f, A, B)` at `(t, y)`.
    #[allow(clippy::type_complexity)]
    fn linearise(
        &self,
        t: f64,
        y: &State<K, M>,
    ) -> Result<(Tangent<K, M>, SMatrix<f64, N, N>, SMatrix<f64, N, NP>), RhsError> {
        let f0 = self.plant.rhs(t, y, &self.p)?;
        let flat0 = Self::flat(&f0);
        let mut a = SMatrix::<f64, N, N>::zeros();
        // Columns 0..3 (the position) stay zero: nothing depends on it (see `Plant`).
        for j in 3..N {
            let h = if j < M {
                self.step * (1.0 + y.vector[j].abs())
            } else {
                self.step
            };
            let fp = Self::flat(&self.plant.rhs(t, &Self::shifted(y, j, h), &self.p)?);
            if self.how.forward {
                a.set_column(j, &((fp - flat0) / h));
            } else {
                let fm = self.plant.rhs(t, &Self::shifted(y, j, -h), &self.p)?;
                a.set_column(j, &((fp - Self::flat(&fm)) / (2.0 * h)));
            }
        }
        for k in 0..K {
            let w_hat = so3::hat(&f0.rotations[k]);
            for r in 0..3 {
                for c in 0..3 {
                    a[(M + 3 * k + r, M + 3 * k + c)] -= w_hat[(r, c)];
                }
            }
        }
        let mut b = SMatrix::<f64, N, NP>::zeros();
        for j in (0..NP).filter(|j| self.how.columns[*j]) {
            let mut pp = self.p;
            pp[j] += self.step;
            let fp = Self::flat(&self.plant.rhs(t, y, &pp)?);
            if self.how.forward {
                b.set_column(j, &((fp - flat0) / self.step));
            } else {
                pp[j] = self.p[j] - self.step;
                let fm = self.plant.rhs(t, y, &pp)?;
                b.set_column(j, &((fp - Self::flat(&fm)) / (2.0 * self.step)));
            }
        }
        Ok((f0, a, b))
    }
}

impl<P: Plant<K, M> + ?Sized, const K: usize, const M: usize, const N: usize, const MA: usize>
    LieOde<K, MA> for Augmented<'_, P, K, M, N>
{
    fn eval(&self, t: f64, y: &State<K, MA>) -> Result<Tangent<K, MA>, RhsError> {
        let base = State::<K, M>::new(y.rotations, y.vector.fixed_rows::<M>(0).into_owned());
        let (f0, a, b) = self.linearise(t, &base)?;
        let mut out = Tangent::<K, MA>::zero();
        out.rotations = f0.rotations;
        out.vector.fixed_rows_mut::<M>(0).copy_from(&f0.vector);
        let phi = SMatrix::<f64, N, N>::from_column_slice(&y.vector.as_slice()[M..M + N * N]);
        let psi = SMatrix::<f64, N, NP>::from_column_slice(
            &y.vector.as_slice()[M + N * N..M + N * N + N * NP],
        );
        let dphi = a * phi;
        let dpsi = a * psi + b;
        out.vector.as_mut_slice()[M..M + N * N].copy_from_slice(dphi.as_slice());
        out.vector.as_mut_slice()[M + N * N..].copy_from_slice(dpsi.as_slice());
        Ok(out)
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
    if N != M + 3 * K || MA != M + N * N + N * NP {
        return Err(ControlError::invalid(
            "N, MA",
            format!(
                "need N = M + 3K = {} and MA = M + N^2 + N NP = {}, got {N} and {MA}",
                M + 3 * K,
                M + (M + 3 * K) * (M + 3 * K + NP)
            ),
        ));
    }
    if !(rhs_step > 0.0 && rhs_step.is_finite()) {
        return Err(ControlError::invalid(
            "rhs_step",
            format!("{rhs_step} must be positive"),
        ));
    }
    let mut v0 = SVector::<f64, MA>::zeros();
    v0.fixed_rows_mut::<M>(0).copy_from(&y0.vector);
    for j in 0..N {
        v0[M + j * N + j] = 1.0;
    }
    let ya = State::<K, MA>::new(y0.rotations, v0);
    let aug = Augmented::<P, K, M, N> {
        plant,
        p: *p,
        step: rhs_step,
        how: *how,
    };
    let mut options = *integrator;
    options.atol = options.atol.max(options.rtol);
    let period = plant.period(p);
    let sol = integrate(&aug, 0.0, &ya, &[period], &options)
        .map_err(|e| ControlError::dynamics("variational equations", e.into()))?;
    let yt = sol.states[0];
    let end = State::<K, M>::new(yt.rotations, yt.vector.fixed_rows::<M>(0).into_owned());
    let phi = DMatrix::from_fn(N, N, |i, j| yt.vector[M + j * N + i]);
    let mut psi = DMatrix::from_fn(N, NP, |i, j| yt.vector[M + N * N + j * N + i]);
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
    Ok(Sensitivity {
        start: *y0,
        end,
        period,
        phi,
        psi,
    })
}
