//! Levenberg-Marquardt with bounds on a weighted least-squares problem, and the
//! Gauss-Newton statistics at its end: covariance, correlations, conditioning and the
//! directions the data cannot see.

use nalgebra::{DMatrix, DVector};

/// A residual `r(theta)` (already weighted) and its Jacobian `dr/dtheta`.
pub(super) trait LeastSquares {
    /// The error of an evaluation.
    type Error;
    /// `r(theta)`.
    fn residual(&mut self, theta: &DVector<f64>) -> Result<DVector<f64>, Self::Error>;
    /// `(r(theta), dr/dtheta)`.
    fn jacobian(
        &mut self,
        theta: &DVector<f64>,
    ) -> Result<(DVector<f64>, DMatrix<f64>), Self::Error>;
}

/// The settings of [`levenberg_marquardt`].
#[derive(Debug, Clone, Copy)]
pub(super) struct Settings {
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost by less than this fraction of it.
    pub cost_tolerance: f64,
    /// Stop when every accepted step component is below this fraction of `1 + |theta|`.
    pub step_tolerance: f64,
}

/// The end of a fit.
#[derive(Debug, Clone)]
pub(super) struct Fit {
    pub theta: DVector<f64>,
    pub residual: DVector<f64>,
    pub jacobian: DMatrix<f64>,
    pub iterations: usize,
    pub converged: bool,
    /// Why the iteration stopped.
    pub reason: String,
}

/// `theta` clamped into `[lo, hi]` componentwise.
fn clamp(theta: &DVector<f64>, lo: &DVector<f64>, hi: &DVector<f64>) -> DVector<f64> {
    DVector::from_fn(theta.len(), |i, _| theta[i].clamp(lo[i], hi[i]))
}

/// Projected Levenberg-Marquardt from `theta0` within `[lo, hi]`: at each iterate the
/// damped normal equations `(J^T J + lambda D) delta = -J^T r`, `D` the diagonal of
/// `J^T J` (floored at `1e-12` of its largest entry, so that a column of zeros stays
/// put), the step clamped into the bounds and accepted when the cost `|r|^2` falls
/// (lambda / 3), refused otherwise (lambda x 4, at most 30 refusals in a row). Components
/// at a bound whose gradient pushes outwards are held fixed for the step.
pub(super) fn levenberg_marquardt<L: LeastSquares>(
    problem: &mut L,
    theta0: &DVector<f64>,
    lo: &DVector<f64>,
    hi: &DVector<f64>,
    settings: &Settings,
) -> Result<Fit, L::Error> {
    let q = theta0.len();
    let mut theta = clamp(theta0, lo, hi);
    let (mut r, mut j) = problem.jacobian(&theta)?;
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut converged = false;
    let mut reason = format!("iteration limit {} reached", settings.max_iterations);
    'outer: while iterations < settings.max_iterations {
        iterations += 1;
        let jtj = j.transpose() * &j;
        let g = j.transpose() * &r;
        let top = (0..q).map(|i| jtj[(i, i)]).fold(0.0, f64::max);
        if q == 0 || top == 0.0 {
            converged = true;
            reason = "no parameter moves the residual".into();
            break;
        }
        // Active bounds: held where the descent direction -g points out of the box.
        let active: Vec<bool> = (0..q)
            .map(|i| (theta[i] <= lo[i] && g[i] > 0.0) || (theta[i] >= hi[i] && g[i] < 0.0))
            .collect();
        let mut refusals = 0;
        loop {
            let mut a = jtj.clone();
            let mut b = -g.clone();
            for i in 0..q {
                a[(i, i)] += lambda * jtj[(i, i)].max(1e-12 * top);
                if active[i] {
                    for k in 0..q {
                        a[(i, k)] = 0.0;
                        a[(k, i)] = 0.0;
                    }
                    a[(i, i)] = 1.0;
                    b[i] = 0.0;
                }
            }
            let Some(delta) = a.cholesky().map(|c| c.solve(&b)) else {
                lambda *= 4.0;
                refusals += 1;
                if refusals > 30 {
                    reason = "damped normal equations not positive definite".into();
                    break 'outer;
                }
                continue;
            };
            let trial = clamp(&(&theta + &delta), lo, hi);
            let step = &trial - &theta;
            let r_trial = problem.residual(&trial)?;
            let c_trial = r_trial.norm_squared();
            if c_trial.is_finite() && c_trial < cost {
                let small_step = (0..q)
                    .all(|i| step[i].abs() <= settings.step_tolerance * (1.0 + theta[i].abs()));
                let small_fall = cost - c_trial <= settings.cost_tolerance * cost;
                theta = trial;
                lambda = (lambda / 3.0).max(1e-12);
                let (r_new, j_new) = problem.jacobian(&theta)?;
                r = r_new;
                j = j_new;
                cost = r.norm_squared();
                if small_step || small_fall {
                    converged = true;
                    reason = if small_step {
                        "step below the step tolerance".into()
                    } else {
                        "cost reduction below the cost tolerance".into()
                    };
                    break 'outer;
                }
                break;
            }
            lambda *= 4.0;
            refusals += 1;
            let tiny =
                (0..q).all(|i| step[i].abs() <= settings.step_tolerance * (1.0 + theta[i].abs()));
            if tiny {
                // No step that lowers the cost exists at the resolution asked for: a
                // minimum (within the bounds) to that resolution.
                converged = true;
                reason = "no descent at the step tolerance".into();
                break 'outer;
            }
            if refusals > 30 {
                reason = "no step lowers the cost (30 refusals)".into();
                break 'outer;
            }
        }
    }
    Ok(Fit {
        theta,
        residual: r,
        jacobian: j,
        iterations,
        converged,
        reason,
    })
}

/// The Gauss-Newton statistics at a fit.
#[derive(Debug, Clone)]
pub(super) struct Statistics {
    /// Whether each parameter is identifiable.
    pub identifiable: Vec<bool>,
    /// The covariance `s^2 (J^T J)^-1` over the identifiable parameters (rows and columns
    /// of the others `NaN`).
    pub covariance: DMatrix<f64>,
    /// `s^2 = |r|^2 / (n - q)`.
    pub residual_variance: f64,
    /// The 2-norm condition number of the column-scaled Jacobian of all parameters
    /// (infinite with a column of zeros).
    pub condition: f64,
    /// The same over the identifiable parameters.
    pub condition_identifiable: f64,
}

/// The statistics of a Jacobian `j` with residual `r`. The columns are scaled to unit
/// norm (the condition number then does not depend on the units of the parameters); a
/// parameter is not identifiable when its column is zero, or when it takes part (a
/// component above 0.1 in magnitude) in a right singular vector whose singular value is
/// below `threshold` times the largest.
pub(super) fn statistics(j: &DMatrix<f64>, r: &DVector<f64>, threshold: f64) -> Statistics {
    let (n, q) = j.shape();
    let norms: Vec<f64> = (0..q).map(|c| j.column(c).norm()).collect();
    let mut identifiable: Vec<bool> = norms.iter().map(|&s| s > 0.0 && s.is_finite()).collect();
    let cond_of = |cols: &[usize]| -> (
        f64,
        Option<nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    ) {
        if cols.is_empty() {
            return (f64::NAN, None);
        }
        let s = DMatrix::from_fn(n, cols.len(), |i, k| j[(i, cols[k])] / norms[cols[k]]);
        let svd = s.svd(false, true);
        let sv = &svd.singular_values;
        let max = sv.iter().cloned().fold(0.0, f64::max);
        let min = sv.iter().cloned().fold(f64::INFINITY, f64::min);
        (if min > 0.0 { max / min } else { f64::INFINITY }, Some(svd))
    };
    let condition = if identifiable.iter().all(|x| *x) {
        cond_of(&(0..q).collect::<Vec<_>>()).0
    } else {
        f64::INFINITY
    };
    let nonzero: Vec<usize> = (0..q).filter(|&c| identifiable[c]).collect();
    if let (_, Some(svd)) = cond_of(&nonzero) {
        let sv = &svd.singular_values;
        let max = sv.iter().cloned().fold(0.0, f64::max);
        let v_t = svd.v_t.as_ref().expect("v_t was requested");
        for (k, &s) in sv.iter().enumerate() {
            if s < threshold * max {
                for (m, &c) in nonzero.iter().enumerate() {
                    if v_t[(k, m)].abs() > 0.1 {
                        identifiable[c] = false;
                    }
                }
            }
        }
    }
    let kept: Vec<usize> = (0..q).filter(|&c| identifiable[c]).collect();
    let condition_identifiable = cond_of(&kept).0;
    let dof = n.saturating_sub(kept.len()).max(1);
    let residual_variance = r.norm_squared() / dof as f64;
    let mut covariance = DMatrix::from_element(q, q, f64::NAN);
    if !kept.is_empty() {
        let jk = DMatrix::from_fn(n, kept.len(), |i, k| j[(i, kept[k])]);
        if let Some(inv) = (jk.transpose() * &jk).try_inverse() {
            for (a, &ca) in kept.iter().enumerate() {
                for (b, &cb) in kept.iter().enumerate() {
                    covariance[(ca, cb)] = residual_variance * inv[(a, b)];
                }
            }
        }
    }
    Statistics {
        identifiable,
        covariance,
        residual_variance,
        condition,
        condition_identifiable,
    }
}
