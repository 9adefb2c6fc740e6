//! Newton shooting on `P(p) = p` with a damped step, the monodromy matrix and its
//! cross-check, and the measured contraction of a forward run: [`analyse_map`].

use danaus_dynamics::integrate::{LieOde, State};
use nalgebra::{DMatrix, DVector};

use crate::error::{AnalysisError, Result};
use crate::shooting::PoincareMap;

use super::report::{normalise_mode, rows};
use super::*;

/// The minimum-norm least-squares solution of `a x = b` by the SVD, singular values below
/// `1e-5` of the largest treated as zero: a symmetry (the heading of model 62) makes
/// `I - DP` singular, and the step must not wander along it. `None` when `a` is zero or
/// the result is not finite.
fn solve(a: DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    let svd = a.svd(true, true);
    let smax = svd.singular_values.max();
    if !(smax > 0.0 && smax.is_finite()) {
        return None;
    }
    svd.solve(b, 1e-5 * smax)
        .ok()
        .filter(|x| x.iter().all(|v| v.is_finite()))
}

/// The whole analysis on a Poincare map: Newton shooting from `p0`, the monodromy matrix
/// (and its cross-check), multipliers, verdict, slowest mode and convergence. `N` is the
/// map's dimension `n` and `MA` the augmented dimension `M + n^2` of the variational
/// equations. `symmetries(p*)` lists the
/// tangent directions of continuous symmetries at the fixed point (their multiplier is 1
/// and is left out of the verdict); pass `&|_| Vec::new()` when there are none.
///
/// # Errors
/// Invalid options, failing integrations, Newton not converging, eigen failure.
pub fn analyse_map<O, const K: usize, const M: usize, const N: usize, const MA: usize>(
    map: &PoincareMap<'_, O, K, M>,
    p0: &State<K, M>,
    options: &FloquetOptions,
    system: &str,
    symmetries: &dyn Fn(&State<K, M>) -> Vec<DVector<f64>>,
) -> Result<FloquetReport>
where
    O: LieOde<K, M> + Sync + ?Sized,
{
    options.validate()?;
    let start = std::time::Instant::now();
    let n = map.dim();
    let jacobian = |p: &State<K, M>, method: MonodromyMethod| match method {
        MonodromyMethod::Variational => map.jacobian_variational::<N, MA>(p),
        MonodromyMethod::CentralDifferences => map.jacobian_central(p, options.difference_step),
    };
    // Newton shooting with backtracking on |P(p) - p|.
    let mut p = map.normalise(p0);
    let (mut e, _) = map.residual(&p)?;
    let mut history = vec![NewtonStep {
        iteration: 0,
        residual: e.norm(),
        step_length: 0.0,
    }];
    let mut iteration = 0;
    let tolerance = |p: &State<K, M>| {
        let origin = State::<K, M>::identity();
        options.newton_tolerance * (1.0 + map.difference(&origin, p).norm())
    };
    while e.norm() >= tolerance(&p) {
        if iteration == options.max_newton_iterations {
            return Err(AnalysisError::NoConvergence {
                iterations: iteration,
                residual: e.norm(),
                tolerance: options.newton_tolerance,
                reason: "iteration limit reached".into(),
            });
        }
        iteration += 1;
        // Central differences here: parallel, and robust far from the orbit.
        let (_, a) = map.jacobian_central(&p, options.newton_difference_step)?;
        let delta =
            solve(DMatrix::identity(n, n) - a, &e).ok_or_else(|| AnalysisError::NoConvergence {
                iterations: iteration,
                residual: e.norm(),
                tolerance: options.newton_tolerance,
                reason: "I - DP is singular (a multiplier equals 1)".into(),
            })?;
        let r0 = e.norm();
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..=options.max_line_search {
            let trial = map.retract(&p, (delta.clone() * lambda).as_slice());
            // A trial step that makes the integration fail is treated as too long.
            if let Ok((et, _)) = map.residual(&trial)
                && et.norm().is_finite()
                && et.norm() < (1.0 - 1e-4 * lambda) * r0
            {
                accepted = Some((trial, et));
                break;
            }
            lambda *= 0.5;
        }
        let Some((trial, et)) = accepted else {
            // At the noise floor of the integration (and the kinks of the quasi-steady
            // loads) no step decreases the residual any more: accept when it is small.
            if r0
                < options.accept_residual
                    * (1.0 + map.difference(&State::<K, M>::identity(), &p).norm())
            {
                break;
            }
            return Err(AnalysisError::NoConvergence {
                iterations: iteration,
                residual: r0,
                tolerance: options.newton_tolerance,
                reason: "the line search found no decrease of the residual".into(),
            });
        };
        p = trial;
        e = et;
        history.push(NewtonStep {
            iteration,
            residual: e.norm(),
            step_length: lambda,
        });
    }
    // Monodromy at the fixed point, and the other method as the check.
    let (_, monodromy) = jacobian(&p, options.method)?;
    let (cross, cross_diff) = if options.cross_check {
        let other = match options.method {
            MonodromyMethod::Variational => MonodromyMethod::CentralDifferences,
            MonodromyMethod::CentralDifferences => MonodromyMethod::Variational,
        };
        let (_, b) = jacobian(&p, other)?;
        let d = (&b - &monodromy).amax();
        (Some(rows(&b)), Some(d))
    } else {
        (None, None)
    };
    let symmetries = symmetries(&p);
    let eig_all = eigen(&monodromy)?;
    let multipliers: Vec<Complex> = eig_all.iter().map(|(l, _)| *l).collect();
    // Multipliers of symmetry directions (e.g. the heading) are 1 and say nothing about
    // stability: drop the eigenvector closest to each symmetry direction.
    let mut trivial = Vec::new();
    for d in symmetries {
        let dn = d.norm();
        if dn == 0.0 {
            continue;
        }
        let best = (0..eig_all.len())
            .filter(|i| !trivial.contains(i))
            .map(|i| {
                let v = &eig_all[i].1;
                let vn = v
                    .iter()
                    .map(|z| z.re * z.re + z.im * z.im)
                    .sum::<f64>()
                    .sqrt();
                let re: f64 = v.iter().zip(d.iter()).map(|(z, x)| z.re * x).sum();
                let im: f64 = v.iter().zip(d.iter()).map(|(z, x)| z.im * x).sum();
                (i, re.hypot(im) / (vn * dn))
            })
            .max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((i, cos)) = best
            && cos > 0.99
            && (eig_all[i].0.modulus() - 1.0).abs() < 1e-3
        {
            trivial.push(i);
        }
    }
    let symmetry_multipliers: Vec<Complex> = trivial.iter().map(|&i| eig_all[i].0).collect();
    let eig: Vec<(Complex, Vec<Complex>)> = eig_all
        .iter()
        .enumerate()
        .filter(|(i, _)| !trivial.contains(i))
        .map(|(_, x)| x.clone())
        .collect();
    let max_modulus = eig.first().map(|m| m.0.modulus()).unwrap_or(0.0);
    let verdict = if max_modulus < 1.0 {
        Verdict::Stable
    } else {
        Verdict::Unstable
    };
    let decay_time_wingbeats = -1.0 / max_modulus.ln();
    let slowest_mode = eig
        .first()
        .map(|(_, v)| {
            map.labels()
                .iter()
                .cloned()
                .zip(normalise_mode(v))
                .collect()
        })
        .unwrap_or_default();
    // Brute force: the Poincare samples of a forward run from the initial condition.
    let mut convergence = Vec::new();
    let mut measured_rate = None;
    let mut notes = Vec::new();
    if options.convergence_wingbeats > 0 {
        match map.iterate(p0, options.convergence_wingbeats) {
            Ok(samples) => {
                let mut prev = f64::NAN;
                for (k, y) in samples.iter().enumerate() {
                    let d = map.difference(&p, y).norm();
                    convergence.push(ConvergenceSample {
                        wingbeat: k,
                        distance: d,
                        ratio: d / prev,
                    });
                    prev = d;
                }
                measured_rate = measured_contraction(&convergence, options.newton_tolerance);
            }
            Err(err) if verdict == Verdict::Unstable => {
                // A diverging forward run may leave the model's domain: the verdict stands,
                // and the report says why there is no measured convergence.
                notes.push(format!(
                    "the forward run of {} wingbeats stopped (the orbit is unstable): {err}",
                    options.convergence_wingbeats
                ));
            }
            Err(err) => return Err(err),
        }
    }
    let origin = State::<K, M>::identity();
    Ok(FloquetReport {
        system: system.to_string(),
        period: map.period(),
        labels: map.labels().to_vec(),
        fixed_point: map.difference(&origin, &p).iter().copied().collect(),
        initial_point: map
            .difference(&origin, &map.normalise(p0))
            .iter()
            .copied()
            .collect(),
        start: "initial condition".to_string(),
        residual: e.norm(),
        newton: history,
        method: options.method,
        monodromy: rows(&monodromy),
        cross_check_difference: cross_diff,
        cross_check_monodromy: cross,
        multipliers,
        symmetry_multipliers,
        max_modulus,
        verdict,
        decay_time_wingbeats,
        slowest_mode,
        convergence,
        measured_rate,
        seconds: start.elapsed().as_secs_f64(),
        notes,
    })
}

/// The geometric-mean contraction per wingbeat over the second half of the samples whose
/// distance is well above the noise floor `noise` (100 times), or over all of them when
/// they grow.
pub fn measured_contraction(samples: &[ConvergenceSample], noise: f64) -> Option<f64> {
    let usable: Vec<&ConvergenceSample> = samples
        .iter()
        .filter(|c| c.distance.is_finite() && c.distance > 100.0 * noise)
        .collect();
    // Only the leading run of usable samples (stop at the first sample in the noise).
    let mut run = Vec::new();
    for (i, c) in usable.iter().enumerate() {
        if i > 0
            && c.wingbeat
                != run
                    .last()
                    .map(|r: &&ConvergenceSample| r.wingbeat + 1)
                    .unwrap_or(0)
        {
            break;
        }
        run.push(*c);
    }
    if run.len() < 3 {
        return None;
    }
    let half = &run[run.len() / 2..];
    let (a, b) = (half.first()?, half.last()?);
    if b.wingbeat == a.wingbeat {
        return None;
    }
    Some((b.distance / a.distance).powf(1.0 / (b.wingbeat - a.wingbeat) as f64))
}
