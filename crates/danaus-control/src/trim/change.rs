//! The minimum-change trim iteration ([`super::Cost::Change`]): the residual and its
//! Jacobian from one wingbeat's sensitivities, minimum-norm Levenberg-Marquardt steps with
//! the bounds as an active set inside a trust region, and the integrator tolerance staged
//! with the residual (module documentation of [`super`]). The power trim restores
//! feasibility with the same iteration.

use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_lie::{Mat3, Vec3, so3};
use nalgebra::{DMatrix, DVector};

use super::TrimSpec;
use crate::error::{ControlError, Result};
use crate::params::{Parameter, Params};
use crate::plant::Plant;
use crate::sensitivity::{Sensitivity, Variational, difference, retract, sensitivities_with};

/// `(roll, yaw)` of `R = Rz(yaw) Ry(pitch) Rx(roll)`.
fn roll_yaw(r: &Mat3) -> [f64; 2] {
    let [roll, _, yaw] = danaus_lie::euler::euler_321(r);
    [roll, yaw]
}

pub(super) struct Evaluated {
    pub residual: DVector<f64>,
    pub jacobian: DMatrix<f64>,
}

fn evaluate<
    P: Plant<K, M> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const MA: usize,
>(
    plant: &P,
    y0: &State<K, M>,
    p: &Params,
    spec: &TrimSpec,
    integrator: &IntegratorOptions,
    how: &Variational,
) -> Result<Evaluated> {
    let s = sensitivities_with::<P, K, M, N, MA>(plant, y0, p, integrator, spec.rhs_step, how)?;
    Ok(super::assemble::<K, M, N>(&s, y0, p, spec))
}

/// The straight trim's residual and its Jacobian in `u = (z, p_free)` from one
/// wingbeat's sensitivities ([`super::assemble`] chooses it at a zero turn rate).
pub(super) fn assemble_straight<const K: usize, const M: usize, const N: usize>(
    s: &Sensitivity<K, M>,
    y0: &State<K, M>,
    p: &Params,
    spec: &TrimSpec,
) -> Evaluated {
    let nz = N - 3;
    let nf = spec.free.len();
    let rows = nz + 3 + 2 * K.min(1);
    let mut r = DVector::zeros(rows);
    let mut j = DMatrix::zeros(rows, nz + nf);
    let d = difference(y0, &s.end);
    let t = s.period;
    for i in 0..nz {
        r[i] = d[3 + i];
        for c in 0..nz {
            j[(i, c)] = s.phi[(3 + i, 3 + c)] - if i == c { 1.0 } else { 0.0 };
        }
        for (c, f) in spec.free.iter().enumerate() {
            j[(i, nz + c)] = s.psi[(3 + i, f.index())];
        }
    }
    let x_end = Vec3::new(s.end.vector[0], s.end.vector[1], s.end.vector[2]);
    let base_period = t * (1.0 + p[Parameter::Frequency.index()]);
    for a in 0..3 {
        r[nz + a] = (x_end[a] - y0.vector[a]) / t - spec.velocity[a];
        for c in 0..nz {
            j[(nz + a, c)] = s.phi[(a, 3 + c)] / t;
        }
        for (c, f) in spec.free.iter().enumerate() {
            let mut v = s.psi[(a, f.index())] / t;
            if *f == Parameter::Frequency {
                // d(1/T)/dp_f = 1 / T0.
                v += (x_end[a] - y0.vector[a]) / base_period;
            }
            j[(nz + a, nz + c)] = v;
        }
    }
    if K > 0 {
        let r0 = y0.rotations[0];
        let ry = roll_yaw(&r0);
        let h = 1e-6;
        for (l, v) in ry.iter().enumerate() {
            r[nz + 3 + l] = *v;
        }
        for axis in 0..3 {
            let mut e = Vec3::zeros();
            e[axis] = h;
            let plus = roll_yaw(&(r0 * so3::exp(&e)));
            let minus = roll_yaw(&(r0 * so3::exp(&(-e))));
            for l in 0..2 {
                // The attitude columns follow the vector part without x: M - 3 + axis.
                j[(nz + 3 + l, M - 3 + axis)] = (plus[l] - minus[l]) / (2.0 * h);
            }
        }
    }
    Evaluated {
        residual: r,
        jacobian: j,
    }
}

/// The damped minimum-norm step `-V diag(s / (s^2 + lambda)) U^T r`.
fn lm_step(j: &DMatrix<f64>, r: &DVector<f64>, lambda: f64) -> DVector<f64> {
    let svd = j.clone().svd(true, true);
    let (u, vt) = (
        svd.u.as_ref().expect("computed"),
        svd.v_t.as_ref().expect("computed"),
    );
    let mut out = DVector::zeros(j.ncols());
    for (k, s) in svd.singular_values.iter().enumerate() {
        if *s <= 0.0 {
            continue;
        }
        let c = u.column(k).dot(r) * s / (s * s + lambda);
        out -= vt.row(k).transpose() * c;
    }
    out
}

/// The largest change of one free parameter in one step, as a fraction of its bound
/// interval: a trust region on the parameters (the wingbeat map is strongly nonlinear in
/// the pitch phase, the stroke plane and the amplitude, and a full Gauss-Newton step from
/// a poor start overshoots by tens of degrees).
pub const MAX_STEP_FRACTION: f64 = 0.25;

/// The LM step with the bounds as an active set: a free parameter at a bound whose step
/// points outward is held (its Jacobian column removed) and the step recomputed, so the
/// iteration slides along the bound instead of stalling on the clamp; the parameter part
/// is then scaled into the trust region [`MAX_STEP_FRACTION`].
fn bounded_step(
    j: &DMatrix<f64>,
    r: &DVector<f64>,
    lambda: f64,
    nz: usize,
    p: &Params,
    spec: &TrimSpec,
) -> DVector<f64> {
    let mut held = vec![false; spec.free.len()];
    let mut jj = j.clone();
    loop {
        let du = lm_step(&jj, r, lambda);
        let mut changed = false;
        for (c, f) in spec.free.iter().enumerate() {
            let (i, d) = (f.index(), du[nz + c]);
            let width = spec.bounds.upper[i] - spec.bounds.lower[i];
            let at_upper = p[i] >= spec.bounds.upper[i] - 1e-12 * width;
            let at_lower = p[i] <= spec.bounds.lower[i] + 1e-12 * width;
            if !held[c] && ((at_upper && d > 0.0) || (at_lower && d < 0.0)) {
                held[c] = true;
                jj.column_mut(nz + c).fill(0.0);
                changed = true;
            }
        }
        if !changed {
            let mut scale: f64 = 1.0;
            for (c, f) in spec.free.iter().enumerate() {
                let width = spec.bounds.upper[f.index()] - spec.bounds.lower[f.index()];
                let d = du[nz + c].abs();
                if d > MAX_STEP_FRACTION * width {
                    scale = scale.min(MAX_STEP_FRACTION * width / d);
                }
            }
            return du * scale;
        }
    }
}

/// The loosest relative tolerance of the early trim iterations.
pub const LOOSEST_STAGE_RTOL: f64 = 1e-6;

/// The integrator of a trim iteration at residual norm `norm`: the relative tolerance
/// `1e-4 norm` rounded down to a power of ten, within `[target.rtol, 1e-6]` (the
/// absolute tolerance scaled alike), and the target itself once `norm` is within the
/// trim tolerance. The integration error of the residual (a few hundred `rtol` at most,
/// see `docs/control.md`) then stays well below the residual being reduced, and an early
/// wingbeat takes `(1e-6 / rtol)^(1/5)` times fewer Dormand-Prince steps.
fn stage_integrator(target: &IntegratorOptions, norm: f64, tolerance: f64) -> IntegratorOptions {
    if norm <= tolerance || target.rtol >= LOOSEST_STAGE_RTOL || target.method.is_fixed_step() {
        return *target;
    }
    let wanted = (1e-4 * norm).min(LOOSEST_STAGE_RTOL);
    let decade = 10f64.powf(wanted.log10().floor());
    if decade <= target.rtol {
        return *target;
    }
    let mut out = *target;
    out.rtol = decade;
    out.atol = target.atol * decade / target.rtol;
    out
}

/// The minimum-change iteration from `(y, p)` to a residual within the tolerance at the
/// spec's integrator: `(y, p, |r|, iterations)`. The power trim restores feasibility
/// with it after each step along the constraint manifold.
pub(super) fn restore<
    P: Plant<K, M> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const MA: usize,
>(
    plant: &P,
    y: &State<K, M>,
    p: &Params,
    spec: &TrimSpec,
) -> Result<(State<K, M>, Params, f64, usize)> {
    let (mut y, mut p) = (*y, *p);
    let how = Variational::forward(&spec.free);
    let mut stage = stage_integrator(&spec.integrator, f64::INFINITY, spec.tolerance);
    let mut current = evaluate::<P, K, M, N, MA>(plant, &y, &p, spec, &stage, &how)?;
    let mut norm = current.residual.norm();
    let mut lambda = 1e-8;
    let mut iterations = 0;
    let nz = N - 3;
    loop {
        // Tighten the integrator as the residual falls (re-evaluating the current point,
        // so that accepted and trial residuals are compared at one tolerance); the
        // convergence test is made at the spec's integrator only.
        let wanted = stage_integrator(&spec.integrator, norm, spec.tolerance);
        if wanted.rtol < stage.rtol {
            stage = wanted;
            current = evaluate::<P, K, M, N, MA>(plant, &y, &p, spec, &stage, &how)?;
            norm = current.residual.norm();
            continue;
        }
        if norm <= spec.tolerance && stage == spec.integrator {
            return Ok((y, p, norm, iterations));
        }
        if iterations >= spec.max_iterations {
            return Err(ControlError::NoConvergence {
                iterations,
                residual: norm,
                tolerance: spec.tolerance,
                reason: "iteration limit".into(),
            });
        }
        iterations += 1;
        let du = bounded_step(&current.jacobian, &current.residual, lambda, nz, &p, spec);
        let (y_try, p_try) = step(&y, &p, &du, nz, spec);
        let trial = evaluate::<P, K, M, N, MA>(plant, &y_try, &p_try, spec, &stage, &how);
        match trial {
            Ok(t) if t.residual.norm() < norm => {
                y = y_try;
                p = p_try;
                norm = t.residual.norm();
                current = t;
                lambda = (lambda * 0.1).max(1e-12);
            }
            // A worse point or a failing integration (a step too far): damp harder.
            _ => {
                lambda *= 10.0;
                if lambda > 1e8 {
                    return Err(ControlError::NoConvergence {
                        iterations,
                        residual: norm,
                        tolerance: spec.tolerance,
                        reason: "no descent step (bounds active or a local minimum)".into(),
                    });
                }
            }
        }
    }
}

/// `(y, p)` moved by `du = (dz, dp_free)` (the parameters clamped into the bounds).
pub(super) fn step<const K: usize, const M: usize>(
    y: &State<K, M>,
    p: &Params,
    du: &DVector<f64>,
    nz: usize,
    spec: &TrimSpec,
) -> (State<K, M>, Params) {
    let mut delta = vec![0.0; M + 3 * K];
    delta[3..].copy_from_slice(&du.as_slice()[..nz]);
    let mut p_try = *p;
    for (c, f) in spec.free.iter().enumerate() {
        p_try[f.index()] += du[nz + c];
    }
    (retract(y, &delta), spec.bounds.clamp(&p_try).0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The staged tolerance is `1e-4 |r|` rounded down to a decade within
    /// `[rtol_spec, 1e-6]`, the spec's own once the residual is within the tolerance, and
    /// never looser than the spec's; the absolute tolerance scales alike.
    #[test]
    fn the_stage_tolerance_follows_the_residual_by_decades() {
        let target = IntegratorOptions::adaptive(1e-9, 1e-11);
        let rtol = |norm: f64| stage_integrator(&target, norm, 1e-7).rtol;
        assert_eq!(rtol(f64::INFINITY), LOOSEST_STAGE_RTOL);
        assert_eq!(rtol(1.0), 1e-6);
        assert!((rtol(5e-3) - 1e-7).abs() < 1e-22);
        assert!((rtol(2e-5) - 1e-9).abs() < 1e-24);
        assert_eq!(rtol(1e-6), 1e-9);
        assert_eq!(stage_integrator(&target, 5e-8, 1e-7), target);
        let s = stage_integrator(&target, 1.0, 1e-7);
        assert!((s.atol / s.rtol - target.atol / target.rtol).abs() < 1e-15);
        let loose = IntegratorOptions::adaptive(1e-5, 1e-7);
        assert_eq!(stage_integrator(&loose, 1.0, 1e-7), loose);
    }

    /// A parameter at its upper bound whose Gauss-Newton step points outward is held; the
    /// other takes the whole step, scaled into the trust region.
    #[test]
    fn the_step_holds_an_outward_parameter_at_its_bound_and_stays_in_the_trust_region() {
        let spec = TrimSpec::new(
            vec![Parameter::StrokeAmplitude, Parameter::MeanStroke],
            Vec3::zeros(),
        );
        let j = DMatrix::identity(2, 2);
        let r = DVector::from_vec(vec![-1.0, -1.0]);
        let mut p = Params::zeros();
        p[Parameter::StrokeAmplitude.index()] = spec.bounds.upper[0];
        let du = bounded_step(&j, &r, 0.0, 0, &p, &spec);
        assert_eq!(du[0], 0.0);
        let width = spec.bounds.upper[1] - spec.bounds.lower[1];
        assert!((du[1] - MAX_STEP_FRACTION * width).abs() < 1e-15);
        // Away from the bound both move, by the same scale (the direction is kept).
        let du = bounded_step(&j, &r, 0.0, 0, &Params::zeros(), &spec);
        assert!((du[0] - du[1]).abs() < 1e-15 && du[0] > 0.0);
    }
}
