//! The minimum-power trim: among the trims of a spec (the manifold `r(u) = 0` in the
//! unknowns `u = (z, p_free)`, within the parameter bounds) the one of least mean
//! aerodynamic power `Pbar(u)` ([`crate::sensitivity::power_sensitivities`]).
//!
//! A feasible-point SQP in the coordinates `w = u / D`, `D` one for the state and the
//! bound width for each parameter:
//!
//! 1. At a feasible `u` (`|r| <= tolerance`), the exact `J = dr/du` and `g = dPbar/du`
//!    (one variational integration with the power quadrature, central differences).
//! 2. Active set: a parameter on a bound whose projected descent points outward is held
//!    ([`project_gradient`]); `Z` is an orthonormal basis of the null space of the
//!    remaining columns of `J`, `g_Z = Z^T g` the projected gradient. Converged when
//!    `|g_Z| <= kkt_tolerance |g|`.
//! 3. The quasi-Newton step `d = -Z (Z^T H Z)^-1 g_Z` within a trust radius, `H` a damped
//!    BFGS approximation (Powell) of the Hessian of the Lagrangian `Pbar - lambda^T r`
//!    with least-squares multipliers, starting at a multiple of the identity that makes
//!    the first step 5 % of the bound widths.
//! 4. Restoration: the minimum-change iteration of [`super::trim()`] from `u + d` back to
//!    `|r| <= tolerance` (its minimum-norm steps are orthogonal to the manifold to first
//!    order, so they keep the tangent step). The step (at most half the bound widths) is
//!    accepted when the power does not rise by more than the integration noise
//!    `10 rtol |Pbar|`, else it shrinks by four and is retried.

use danaus_dynamics::integrate::State;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::TrimSpec;
use super::assemble;
use super::change::{restore, step};
use crate::error::{ControlError, Result};
use crate::params::Params;
use crate::plant::Plant;
use crate::sensitivity::{PowerSensitivity, Variational, difference, power_sensitivities};

/// The mean power at a trim and how far it is from a constrained minimum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Optimality {
    /// The mean aerodynamic power over the trimmed wingbeat (W, positive when the wings
    /// work on the air; [`crate::sensitivity::aerodynamic_power`]).
    pub mean_power: f64,
    /// The projected power gradient relative to the gradient, `|Z^T g| / |g|` in the
    /// scaled coordinates ([`project_gradient`]): zero at a constrained stationary point.
    pub projected_gradient: f64,
    /// Outer (SQP) iterations of the power minimisation, zero for the change cost.
    pub outer_iterations: usize,
}

/// The power gradient projected onto the constraint manifold.
#[derive(Debug, Clone)]
pub struct Projection {
    /// `|Z^T g| / |g|` (scaled coordinates; zero for a zero gradient or no null space).
    pub norm: f64,
    /// Per free parameter: held on its bound (the projected descent points outward).
    pub held: Vec<bool>,
    /// `Z`: an orthonormal basis of the null space of the scaled Jacobian without the
    /// held columns, `n x k` (zero rows at the held parameters).
    pub basis: DMatrix<f64>,
    /// `Z^T g` (scaled).
    pub reduced: DVector<f64>,
    /// `D`: one for the state entries, the bound width for each free parameter.
    pub scale: DVector<f64>,
}

/// The scale `D` of the unknowns: one (m/s, rad/s, rad) for the state, the bound width
/// for each free parameter.
fn scale(n: usize, spec: &TrimSpec) -> DVector<f64> {
    let nz = n - spec.free.len();
    DVector::from_fn(n, |i, _| {
        if i < nz {
            1.0
        } else {
            let f = spec.free[i - nz].index();
            spec.bounds.upper[f] - spec.bounds.lower[f]
        }
    })
}

/// An orthonormal basis of the null space of `a` (`m x n`): the right singular vectors
/// of `a` padded to square with zero rows whose singular values are below `1e-9` of the
/// largest.
fn null_space(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.ncols();
    let mut sq = DMatrix::zeros(a.nrows().max(n), n);
    sq.rows_mut(0, a.nrows()).copy_from(a);
    let svd = sq.svd(false, true);
    let vt = svd.v_t.as_ref().expect("computed");
    let top = svd.singular_values.max();
    let rows: Vec<usize> = (0..n)
        .filter(|k| svd.singular_values[*k] <= 1e-9 * top || top == 0.0)
        .collect();
    DMatrix::from_fn(n, rows.len(), |i, c| vt[(rows[c], i)])
}

/// A parameter within this fraction of its bound interval from a bound is on it: the
/// restoration after a step moves a held parameter by about the trim tolerance (1e-8).
pub const AT_BOUND: f64 = 1e-6;

/// The gradient `g` (unknowns `u = (z, p_free)`, unscaled) projected onto the null space
/// of the Jacobian `jacobian` of the trim residual at the parameters `p`, with the free
/// parameters on a bound whose projected descent `-Z Z^T g` points outward held (their
/// columns removed): the first-order optimality of the minimum-power trim.
pub fn project_gradient(
    jacobian: &DMatrix<f64>,
    gradient: &DVector<f64>,
    p: &Params,
    spec: &TrimSpec,
) -> Projection {
    let n = jacobian.ncols();
    let nz = n - spec.free.len();
    let d = scale(n, spec);
    let js = jacobian * DMatrix::from_diagonal(&d);
    let gs = gradient.component_mul(&d);
    let mut held = vec![false; spec.free.len()];
    loop {
        let cols: Vec<usize> = (0..n).filter(|c| *c < nz || !held[c - nz]).collect();
        let zf = null_space(&js.select_columns(&cols));
        let mut z = DMatrix::zeros(n, zf.ncols());
        for (r, c) in cols.iter().enumerate() {
            z.row_mut(*c).copy_from(&zf.row(r));
        }
        let descent = -(&z * (z.transpose() * &gs));
        let mut changed = false;
        for (c, f) in spec.free.iter().enumerate() {
            let (i, width) = (f.index(), d[nz + c]);
            let at_upper = p[i] >= spec.bounds.upper[i] - AT_BOUND * width;
            let at_lower = p[i] <= spec.bounds.lower[i] + AT_BOUND * width;
            let out = descent[nz + c];
            if !held[c] && ((at_upper && out > 0.0) || (at_lower && out < 0.0)) {
                held[c] = true;
                changed = true;
            }
        }
        if !changed {
            let reduced = z.transpose() * &gs;
            let g = gs.norm();
            return Projection {
                norm: if g > 0.0 { reduced.norm() / g } else { 0.0 },
                held,
                basis: z,
                reduced,
                scale: d,
            };
        }
    }
}

/// `dPbar/du` for `u = (z, p_free)` (the position entries of the state dropped).
pub(super) fn free_gradient<const K: usize, const M: usize, const N: usize>(
    ps: &PowerSensitivity<K, M>,
    spec: &TrimSpec,
) -> DVector<f64> {
    let nz = N - 3;
    DVector::from_fn(nz + spec.free.len(), |i, _| {
        if i < nz {
            ps.d_power_d_start[3 + i]
        } else {
            ps.d_power_d_params[spec.free[i - nz].index()]
        }
    })
}

/// A feasible point with its Jacobian, power and gradient.
struct Point<const K: usize, const M: usize> {
    y: State<K, M>,
    p: Params,
    residual: f64,
    jacobian: DMatrix<f64>,
    power: f64,
    gradient: DVector<f64>,
}

fn point<
    P: Plant<K, M> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const MQ: usize,
>(
    plant: &P,
    (y, p, residual): (State<K, M>, Params, f64),
    spec: &TrimSpec,
) -> Result<Point<K, M>> {
    let mut how = Variational::forward(&spec.free);
    how.forward = false;
    let ps = power_sensitivities::<P, K, M, N, MQ>(
        plant,
        &y,
        &p,
        &spec.integrator,
        spec.rhs_step,
        &how,
    )?;
    let e = assemble::<K, M, N>(&ps.sensitivity, &y, &p, spec);
    Ok(Point {
        y,
        p,
        residual,
        jacobian: e.jacobian,
        power: ps.mean_power,
        gradient: free_gradient::<K, M, N>(&ps, spec),
    })
}

/// The least-squares multipliers `lambda` of `J^T lambda = g` (scaled), minimum norm.
fn multipliers(js: &DMatrix<f64>, gs: &DVector<f64>) -> DVector<f64> {
    // A relative rank threshold: (63) and (62) have rank-deficient Jacobians (the
    // lateral rows of a symmetric wingbeat), whose null multipliers must stay zero.
    let svd = js.transpose().svd(true, true);
    let eps = 1e-9 * svd.singular_values.max();
    svd.solve(gs, eps)
        .expect("both factors computed and eps non-negative")
}

/// The minimum-power trim.
pub(super) struct Minimum<const K: usize, const M: usize> {
    pub start: State<K, M>,
    pub params: Params,
    pub residual: f64,
    /// Outer plus restoration iterations.
    pub iterations: usize,
    pub outer_iterations: usize,
}

/// The first step's length in the scaled coordinates (5 % of the bound widths) and the
/// largest trust radius (half of them).
const FIRST_STEP: f64 = 0.05;
const MAX_RADIUS: f64 = 0.5;

/// Minimises the mean power from the feasible `(y, p)` (module documentation).
pub(super) fn minimise<
    P: Plant<K, M> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const MA: usize,
    const MQ: usize,
>(
    plant: &P,
    y: &State<K, M>,
    p: &Params,
    residual: f64,
    spec: &TrimSpec,
) -> Result<Minimum<K, M>> {
    let mut cur = point::<P, K, M, N, MQ>(plant, (*y, *p, residual), spec)?;
    let n = cur.gradient.len();
    let nz = N - 3;
    let mut hessian: Option<DMatrix<f64>> = None;
    let mut fresh = true;
    let (mut iterations, mut outer) = (0, 0);
    loop {
        let proj = project_gradient(&cur.jacobian, &cur.gradient, &cur.p, spec);
        if proj.norm <= spec.kkt_tolerance || proj.basis.ncols() == 0 {
            return Ok(Minimum {
                start: cur.y,
                params: cur.p,
                residual: cur.residual,
                iterations,
                outer_iterations: outer,
            });
        }
        if outer >= spec.max_iterations {
            return Err(no_convergence(outer, &cur, &proj, spec, "iteration limit"));
        }
        outer += 1;
        let z = &proj.basis;
        let h = hessian
            .get_or_insert_with(|| DMatrix::identity(n, n) * (proj.reduced.norm() / FIRST_STEP));
        let bz = z.transpose() * &*h * z;
        let dz = match bz.cholesky() {
            Some(c) => -c.solve(&proj.reduced),
            None => -&proj.reduced * (FIRST_STEP / proj.reduced.norm()),
        };
        let mut d = z * dz;
        let mut radius = MAX_RADIUS;
        if d.norm() > radius {
            d *= radius / d.norm();
        }
        let noise = 10.0 * spec.integrator.rtol * cur.power.abs();
        let next = loop {
            let du = d.component_mul(&proj.scale);
            let (y_t, p_t) = step(&cur.y, &cur.p, &du, nz, spec);
            let trial =
                restore::<P, K, M, N, MA>(plant, &y_t, &p_t, spec).and_then(|(y, p, r, i)| {
                    iterations += i;
                    point::<P, K, M, N, MQ>(plant, (y, p, r), spec)
                });
            match trial {
                Ok(t) if t.power <= cur.power + noise => break t,
                _ => {
                    radius = d.norm() / 4.0;
                    if radius < 1e-9 {
                        return Err(no_convergence(
                            outer,
                            &cur,
                            &proj,
                            spec,
                            "no power decrease along the constraint manifold",
                        ));
                    }
                    d *= 0.25;
                }
            }
        };
        // BFGS on the Lagrangian's Hessian with the new point's multipliers.
        let mut s = DVector::zeros(n);
        let dy = difference(&cur.y, &next.y);
        for i in 0..nz {
            s[i] = dy[3 + i];
        }
        for (c, f) in spec.free.iter().enumerate() {
            s[nz + c] = (next.p[f.index()] - cur.p[f.index()]) / proj.scale[nz + c];
        }
        let dm = DMatrix::from_diagonal(&proj.scale);
        let (js_new, js_old) = (&next.jacobian * &dm, &cur.jacobian * &dm);
        let gs_new = next.gradient.component_mul(&proj.scale);
        let gs_old = cur.gradient.component_mul(&proj.scale);
        let lambda = multipliers(&js_new, &gs_new);
        let yv =
            (&gs_new - js_new.transpose() * &lambda) - (&gs_old - js_old.transpose() * &lambda);
        let h = hessian.as_mut().expect("set above");
        if fresh && s.dot(&yv) > 0.0 {
            // Shanno-Phua scaling of the first Hessian.
            *h = DMatrix::identity(n, n) * (yv.norm_squared() / s.dot(&yv));
            fresh = false;
        }
        bfgs_update(h, &s, &yv);
        cur = next;
    }
}

/// The damped BFGS update (Powell): `y` is blended with `H s` so that `s^T y >= 0.2
/// s^T H s`, which keeps `H` positive definite.
fn bfgs_update(h: &mut DMatrix<f64>, s: &DVector<f64>, y: &DVector<f64>) {
    let hs = &*h * s;
    let shs = s.dot(&hs);
    if shs <= 0.0 {
        return;
    }
    let sy = s.dot(y);
    let y = if sy < 0.2 * shs {
        let theta = 0.8 * shs / (shs - sy);
        y * theta + &hs * (1.0 - theta)
    } else {
        y.clone()
    };
    let sy = s.dot(&y);
    *h += &y * y.transpose() / sy - &hs * hs.transpose() / shs;
}

fn no_convergence<const K: usize, const M: usize>(
    outer: usize,
    cur: &Point<K, M>,
    proj: &Projection,
    spec: &TrimSpec,
    why: &str,
) -> ControlError {
    ControlError::NoConvergence {
        iterations: outer,
        residual: cur.residual,
        tolerance: spec.tolerance,
        reason: format!(
            "minimum-power trim: {why}; projected power gradient {:.2e} (tolerance {:.1e}), \
             mean power {:.6e} W",
            proj.norm, spec.kkt_tolerance, cur.power
        ),
    }
}
