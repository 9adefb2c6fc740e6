//! The augmented right-hand side of the variational equations: the state, `Phi`, `Psi`
//! and the quadrature integrated together ([`Augmented`], and [`ParallelAugmented`] with
//! the columns of `A` on the rayon pool). The difference quotients that form
//! `A = df/dy` and `B = df/dp` are here (see the parent module's documentation).

// Coordinates are addressed by index arithmetic (flat indices, columns of `A`).
#![allow(clippy::needless_range_loop)]

use danaus_lie::so3;
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use super::{Linearisation, PARALLEL_COLUMNS, ParametricOde, Spec};
use crate::integrate::{LieOde, RhsError, State, Tangent};

/// `y` displaced along flat coordinate `j` by `h`: `v_j + h` or `R_k exp(h e_a)`, by the
/// one retraction [`State::retract`].
#[inline]
fn shifted<const K: usize, const M: usize>(y: &State<K, M>, j: usize, h: f64) -> State<K, M> {
    let mut u = Tangent::<K, M>::zero();
    *u.flat_mut(j) = h;
    y.retract(&u)
}

/// The chosen coordinates of a tangent vector.
#[inline]
fn pick<const K: usize, const M: usize, const N: usize>(
    u: &Tangent<K, M>,
    coords: &[usize; N],
) -> SVector<f64, N> {
    SVector::<f64, N>::from_fn(|i, _| u.flat(coords[i]))
}

/// The augmented right-hand side on `SO(3)^K x R^MA`.
pub struct Augmented<'a, O: ?Sized, const K: usize, const M: usize, const N: usize, const P: usize>
{
    ode: &'a O,
    p: SVector<f64, P>,
    spec: Spec<N, P>,
}

impl<
    'a,
    O: ParametricOde<K, M, P> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const P: usize,
> Augmented<'a, O, K, M, N, P>
{
    /// The augmented system of `ode` at parameters `p`.
    pub fn new(ode: &'a O, p: SVector<f64, P>, spec: Spec<N, P>) -> Self {
        Self { ode, p, spec }
    }

    fn integrand(&self, t: f64, y: &State<K, M>, p: &SVector<f64, P>) -> Result<f64, RhsError> {
        if self.spec.quadrature.is_some() {
            self.ode.integrand(t, y, p)
        } else {
            Ok(0.0)
        }
    }

    /// The step along coordinate `j` at `y`.
    #[inline]
    fn step_at(&self, y: &State<K, M>, j: usize) -> f64 {
        let c = self.spec.coordinates[j];
        if c < M {
            self.spec.step * (1.0 + y.vector[c].abs())
        } else {
            self.spec.step
        }
    }

    /// Column `j` of `A` and entry `j` of `dQ/dy`.
    fn column(
        &self,
        t: f64,
        y: &State<K, M>,
        j: usize,
        base: &(SVector<f64, N>, f64),
    ) -> Result<(SVector<f64, N>, f64), RhsError> {
        let coords = &self.spec.coordinates;
        let c = coords[j];
        let h = self.step_at(y, j);
        let yp = shifted(y, c, h);
        let fp = pick(&self.ode.eval(t, &yp, &self.p)?, coords);
        let qp = self.integrand(t, &yp, &self.p)?;
        if self.spec.forward {
            Ok(((fp - base.0) / h, (qp - base.1) / h))
        } else {
            let ym = shifted(y, c, -h);
            let fm = self.ode.eval(t, &ym, &self.p)?;
            Ok((
                (fp - pick(&fm, coords)) / (2.0 * h),
                (qp - self.integrand(t, &ym, &self.p)?) / (2.0 * h),
            ))
        }
    }

    /// The linearisation at `(t, y)` with the columns of `A` formed by `columns`.
    fn linearise_by(
        &self,
        t: f64,
        y: &State<K, M>,
        columns: impl FnOnce(
            &(SVector<f64, N>, f64),
            &mut SMatrix<f64, N, N>,
            &mut SVector<f64, N>,
        ) -> Result<(), RhsError>,
    ) -> Result<Linearisation<K, M, N, P>, RhsError> {
        let coords = &self.spec.coordinates;
        let f0 = self.ode.eval(t, y, &self.p)?;
        let base = (pick(&f0, coords), self.integrand(t, y, &self.p)?);
        let mut a = SMatrix::<f64, N, N>::zeros();
        let mut dq_dy = SVector::<f64, N>::zeros();
        columns(&base, &mut a, &mut dq_dy)?;
        // eta_dot = delta w - w x eta on the attitude rows.
        for (r, &cr) in coords.iter().enumerate() {
            if cr < M {
                continue;
            }
            let (k, ar) = ((cr - M) / 3, (cr - M) % 3);
            let w_hat = so3::hat(&f0.rotations[k]);
            for (c, &cc) in coords.iter().enumerate() {
                if cc >= M && (cc - M) / 3 == k {
                    a[(r, c)] -= w_hat[(ar, (cc - M) % 3)];
                }
            }
        }
        let mut b = SMatrix::<f64, N, P>::zeros();
        let mut dq_dp = SVector::<f64, P>::zeros();
        let h = self.spec.step;
        for j in (0..P).filter(|j| self.spec.parameters[*j]) {
            let mut pp = self.p;
            pp[j] += h;
            let fp = pick(&self.ode.eval(t, y, &pp)?, coords);
            let qp = self.integrand(t, y, &pp)?;
            if self.spec.forward {
                b.set_column(j, &((fp - base.0) / h));
                dq_dp[j] = (qp - base.1) / h;
            } else {
                pp[j] = self.p[j] - h;
                let fm = self.ode.eval(t, y, &pp)?;
                b.set_column(j, &((fp - pick(&fm, coords)) / (2.0 * h)));
                dq_dp[j] = (qp - self.integrand(t, y, &pp)?) / (2.0 * h);
            }
        }
        Ok(Linearisation {
            f: f0,
            a,
            b,
            q: base.1,
            dq_dy,
            dq_dp,
        })
    }

    /// The linearisation at `(t, y)`, the columns of `A` formed one after the other.
    ///
    /// # Errors
    /// The right-hand side's error.
    pub fn linearise(
        &self,
        t: f64,
        y: &State<K, M>,
    ) -> Result<Linearisation<K, M, N, P>, RhsError> {
        self.linearise_by(t, y, |base, a, dq| {
            for j in self.spec.frozen..N {
                let (col, d) = self.column(t, y, j, base)?;
                a.set_column(j, &col);
                dq[j] = d;
            }
            Ok(())
        })
    }

    /// The augmented derivative from a linearisation at the base point of `y`.
    fn assemble<const MA: usize>(
        &self,
        lin: &Linearisation<K, M, N, P>,
        y: &State<K, MA>,
    ) -> Tangent<K, MA> {
        let mut out = Tangent::<K, MA>::zero();
        out.rotations = lin.f.rotations;
        out.vector.fixed_rows_mut::<M>(0).copy_from(&lin.f.vector);
        let v = y.vector.as_slice();
        let phi = SMatrix::<f64, N, N>::from_column_slice(&v[M..M + N * N]);
        let psi = SMatrix::<f64, N, P>::from_column_slice(&v[M + N * N..M + N * N + N * P]);
        let dphi = lin.a * phi;
        let dpsi = lin.a * psi + lin.b;
        let end = M + N * N + N * P;
        let o = out.vector.as_mut_slice();
        o[M..M + N * N].copy_from_slice(dphi.as_slice());
        o[M + N * N..end].copy_from_slice(dpsi.as_slice());
        if let Some(s) = self.spec.quadrature {
            o[end] = lin.q * s;
            let g_y = lin.dq_dy.transpose() * phi * s;
            let g_p = (lin.dq_dy.transpose() * psi + lin.dq_dp.transpose()) * s;
            o[end + 1..end + 1 + N].copy_from_slice(g_y.as_slice());
            o[end + 1 + N..end + 1 + N + P].copy_from_slice(g_p.as_slice());
        }
        out
    }
}

#[inline]
pub(super) fn base_state<const K: usize, const M: usize, const MA: usize>(
    y: &State<K, MA>,
) -> State<K, M> {
    State::<K, M>::new(y.rotations, y.vector.fixed_rows::<M>(0).into_owned())
}

impl<
    O: ParametricOde<K, M, P> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const P: usize,
    const MA: usize,
> LieOde<K, MA> for Augmented<'_, O, K, M, N, P>
{
    fn eval(&self, t: f64, y: &State<K, MA>) -> Result<Tangent<K, MA>, RhsError> {
        let lin = self.linearise(t, &base_state::<K, M, MA>(y))?;
        Ok(self.assemble(&lin, y))
    }
}

/// [`Augmented`] with the columns of `A` on the rayon pool (for `N - frozen >=`
/// [`PARALLEL_COLUMNS`]; the values are those of the serial form, only the work is
/// spread).
pub struct ParallelAugmented<
    'a,
    O: ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const P: usize,
>(pub Augmented<'a, O, K, M, N, P>);

impl<
    O: ParametricOde<K, M, P> + Sync + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const P: usize,
> ParallelAugmented<'_, O, K, M, N, P>
{
    /// The linearisation at `(t, y)`, the columns of `A` formed in parallel.
    ///
    /// # Errors
    /// The right-hand side's error.
    pub fn linearise(
        &self,
        t: f64,
        y: &State<K, M>,
    ) -> Result<Linearisation<K, M, N, P>, RhsError> {
        let aug = &self.0;
        if N - aug.spec.frozen.min(N) < PARALLEL_COLUMNS {
            return aug.linearise(t, y);
        }
        aug.linearise_by(t, y, |base, a, dq| {
            let cols: Vec<(SVector<f64, N>, f64)> = (aug.spec.frozen..N)
                .into_par_iter()
                .map(|j| aug.column(t, y, j, base))
                .collect::<Result<_, RhsError>>()?;
            for (i, (col, d)) in cols.iter().enumerate() {
                a.set_column(aug.spec.frozen + i, col);
                dq[aug.spec.frozen + i] = *d;
            }
            Ok(())
        })
    }
}

impl<
    O: ParametricOde<K, M, P> + Sync + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const P: usize,
    const MA: usize,
> LieOde<K, MA> for ParallelAugmented<'_, O, K, M, N, P>
{
    fn eval(&self, t: f64, y: &State<K, MA>) -> Result<Tangent<K, MA>, RhsError> {
        let lin = self.linearise(t, &base_state::<K, M, MA>(y))?;
        Ok(self.0.assemble(&lin, y))
    }
}
