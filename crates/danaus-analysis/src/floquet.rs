//! Periodic orbits and Floquet multipliers of the stroke-to-stroke Poincare map
//! (issue 7; the paper's section V.E leaves it as "should be investigated by Floquet
//! theory").
//!
//! - [`analyse`]: the whole analysis of a [`FloquetProblem`] (the Monarch or any insect and
//!   kinematics, model (62) or (63)) with [`FloquetOptions`], returning a
//!   [`FloquetReport`].
//! - [`analyse_map`]: the same on any [`PoincareMap`] (used by `analyse`, and by the tests
//!   on linear periodic systems with known monodromy).
//!
//! Method: Newton shooting on `P(p) = p` with a damped step (backtracking line search on
//! the residual norm), the monodromy matrix at the fixed point by the variational
//! equations and checked by central differences of `P` (parallel), its eigenvalues with
//! faer, and the convergence of the Poincare samples of a forward simulation from the
//! initial condition.

use danaus_dynamics::integrate::{IntegratorOptions, LieOde, State};
use danaus_dynamics::{
    DynamicsOptions, FullModel, FullState, InitialCondition, Model, ModelKind, Multibody,
    PrescribedThoraxModel, PrescribedWingsModel, configuration_on_motion,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result};
use crate::shooting::{Coordinate, PoincareMap};
use crate::torques::{FeedbackTorques, JointFeedback, PeriodicTorques};

/// How the Jacobian of the Poincare map (the monodromy matrix at the fixed point) is
/// computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MonodromyMethod {
    /// Variational equations integrated along the orbit (the default).
    #[default]
    Variational,
    /// Central differences of whole periods, `2n + 1` integrations in parallel.
    CentralDifferences,
}

/// What to analyse: an insect, its kinematics, the dynamics options, the model and the
/// initial condition.
#[derive(Debug, Clone)]
pub struct FloquetProblem {
    /// The insect (mass model and wing).
    pub insect: Insect,
    /// The prescribed kinematics (`T = 1 / f`).
    pub kinematics: FlightKinematics,
    /// Options of the equations of motion.
    pub dynamics: DynamicsOptions,
    /// Model (62) or (63).
    pub model: ModelKind,
    /// The starting point of Newton shooting and of the brute-force convergence run.
    pub initial: InitialCondition,
}

impl FloquetProblem {
    /// The embedded Monarch with the paper's kinematics, default dynamics and the paper's
    /// initial condition.
    pub fn monarch(model: ModelKind) -> Self {
        Self {
            insect: Insect::monarch(),
            kinematics: FlightKinematics::monarch_paper(),
            dynamics: DynamicsOptions::default(),
            model,
            initial: InitialCondition::default(),
        }
    }
}

/// The tolerances the analysis needs: Newton's central differences of the Poincare map
/// divide the integration noise (of the order of `rtol`) by the difference step, so the
/// scenario default 1e-8 / 1e-10 would leave a residual floor near 1e-5.
pub const FLOQUET_RTOL: f64 = 1e-10;
/// See [`FLOQUET_RTOL`].
pub const FLOQUET_ATOL: f64 = 1e-12;
/// The largest `convergence_wingbeats` accepted (the forward run stores one Poincare
/// sample per wingbeat; 1e4 wingbeats of (63) take some 20 s).
pub const MAX_CONVERGENCE_WINGBEATS: usize = 10_000;

/// `options` with `rtol` and `atol` tightened to at most [`FLOQUET_RTOL`],
/// [`FLOQUET_ATOL`] (the method and step limits kept).
pub fn tightened_integrator(options: &IntegratorOptions) -> IntegratorOptions {
    IntegratorOptions {
        rtol: options.rtol.min(FLOQUET_RTOL),
        atol: options.atol.min(FLOQUET_ATOL),
        ..*options
    }
}

/// Options of the analysis. Serde with defaults; unknown keys are rejected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FloquetOptions {
    /// Integrator options (default [`IntegratorOptions::default`] tightened by
    /// [`tightened_integrator`]: Dormand-Prince, `rtol = 1e-10`, `atol = 1e-12`).
    pub integrator: IntegratorOptions,
    /// Newton stops when `|P(p) - p|_2 <` this times `1 + |p|_2` (default `1e-9`).
    pub newton_tolerance: f64,
    /// When the line search can no longer decrease the residual (noise floor), Newton
    /// stops and accepts the point if `|P(p) - p|_2 <` this times `1 + |p|_2` (default
    /// `1e-6`); the report gives the residual reached.
    pub accept_residual: f64,
    /// The largest number of Newton iterations (default 25).
    pub max_newton_iterations: usize,
    /// The largest number of step halvings of the line search (default 30).
    pub max_line_search: usize,
    /// The Jacobian used by Newton and reported as the monodromy matrix (default
    /// variational).
    pub method: MonodromyMethod,
    /// Also compute the other method's monodromy at the fixed point and report the
    /// difference (default `true`).
    pub cross_check: bool,
    /// Step `h` of the central differences of `P` (default `1e-3`: the adaptive
    /// integrator's step-size changes make `P` noisy at the level of `rtol`, amplified by
    /// `1 / h`, while the truncation error `O(h^2)` stays below it; measured in
    /// `docs/equations/danaus-analysis.md`).
    pub difference_step: f64,
    /// Step of the central differences of `P` that give Newton's Jacobian (default
    /// `1e-5`: more noise than `difference_step` but less truncation error far from the
    /// orbit, which is what Newton needs).
    pub newton_difference_step: f64,
    /// Step of the central differences of the right-hand side inside the variational
    /// equations (default `1e-6`).
    pub rhs_step: f64,
    /// Wingbeats of the forward (brute-force) simulation from the initial condition whose
    /// Poincare samples are compared with the fixed point (default 20; 0 skips it).
    /// For the full model (57) the run starts on the (62) orbit lifted to the full state
    /// and shows how the interpolation error of the torques grows or decays.
    pub convergence_wingbeats: usize,
    /// Full model (57) only: joint feedback about the prescribed kinematics (default:
    /// none, open-loop torques).
    pub joint_feedback: JointFeedback,
    /// Full model (57) only: the periodic spline of the (61) torques has `2 n` nodes per
    /// period, `n` this (default 2048; the spline on `n` nodes gives the error estimate).
    pub torque_nodes: usize,
}

impl Default for FloquetOptions {
    fn default() -> Self {
        Self {
            integrator: tightened_integrator(&IntegratorOptions::default()),
            newton_tolerance: 1e-9,
            accept_residual: 1e-6,
            max_newton_iterations: 25,
            max_line_search: 30,
            method: MonodromyMethod::Variational,
            cross_check: true,
            difference_step: 1e-3,
            newton_difference_step: 1e-5,
            rhs_step: 1e-6,
            convergence_wingbeats: 20,
            joint_feedback: JointFeedback::default(),
            torque_nodes: 2048,
        }
    }
}

impl FloquetOptions {
    /// Checks the fields, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(AnalysisError::invalid(
                    name,
                    format!("{v} must be positive and finite"),
                ))
            }
        };
        pos("newton_tolerance", self.newton_tolerance)?;
        pos("difference_step", self.difference_step)?;
        pos("newton_difference_step", self.newton_difference_step)?;
        pos("rhs_step", self.rhs_step)?;
        self.joint_feedback.validate()?;
        if self.convergence_wingbeats > MAX_CONVERGENCE_WINGBEATS {
            return Err(AnalysisError::invalid(
                "convergence_wingbeats",
                format!(
                    "{} is above the limit {MAX_CONVERGENCE_WINGBEATS}",
                    self.convergence_wingbeats
                ),
            ));
        }
        if self.torque_nodes < 4 {
            return Err(AnalysisError::invalid("torque_nodes", "must be at least 4"));
        }
        if self.max_newton_iterations == 0 {
            return Err(AnalysisError::invalid(
                "max_newton_iterations",
                "must be at least 1",
            ));
        }
        self.integrator
            .validate()
            .map_err(|e| AnalysisError::invalid("integrator", e.to_string()))
    }
}

/// A complex number (a Floquet multiplier or an eigenvector entry).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// `re + i im`.
    pub fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }

    /// The modulus `|z|`.
    pub fn modulus(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// The argument in `(-pi, pi]`.
    pub fn argument(self) -> f64 {
        self.im.atan2(self.re)
    }
}

impl std::fmt::Display for Complex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.im >= 0.0 {
            write!(f, "{:.6} + {:.6}i", self.re, self.im)
        } else {
            write!(f, "{:.6} - {:.6}i", self.re, -self.im)
        }
    }
}

/// One Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NewtonStep {
    /// Iteration number (0: the initial condition).
    pub iteration: usize,
    /// `|P(p) - p|_2` at the iterate.
    pub residual: f64,
    /// The damping `lambda` of the step that led here (1: a full Newton step; 0 for the
    /// initial condition).
    pub step_length: f64,
}

/// One Poincare sample of the forward simulation from the initial condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceSample {
    /// The wingbeat `k` (the sample at `t0 + k T`).
    pub wingbeat: usize,
    /// `|P^k(p0) - p*|_2` (reduced coordinates).
    pub distance: f64,
    /// `distance_k / distance_(k-1)` (NaN for `k = 0`).
    pub ratio: f64,
}

/// The stability verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every multiplier strictly inside the unit circle: the orbit is asymptotically
    /// stable.
    Stable,
    /// Some multiplier outside the unit circle (or on it).
    Unstable,
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Verdict::Stable => "stable",
            Verdict::Unstable => "unstable",
        })
    }
}

/// The result of a Floquet analysis. Everything a command line prints or plots.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FloquetReport {
    /// A short description of the system (e.g. "Monarch, position model (63)").
    pub system: String,
    /// The period `T` (s).
    pub period: f64,
    /// The coordinate labels of the reduced state (length `n`).
    pub labels: Vec<String>,
    /// The reduced coordinates of the fixed point relative to the identity attitude:
    /// vector components as they are, attitudes as `log(R*)` (rad).
    pub fixed_point: Vec<f64>,
    /// The reduced coordinates of Newton's starting point, likewise.
    pub initial_point: Vec<f64>,
    /// Where Newton started (`"initial condition"` or the retry used).
    pub start: String,
    /// Newton's history.
    pub newton: Vec<NewtonStep>,
    /// The final residual `|P(p*) - p*|_2`.
    pub residual: f64,
    /// The method of [`Self::monodromy`].
    pub method: MonodromyMethod,
    /// The monodromy matrix `n x n`, row-major.
    pub monodromy: Vec<Vec<f64>>,
    /// The largest absolute entry of the difference to the other method's monodromy, when
    /// computed.
    pub cross_check_difference: Option<f64>,
    /// The other method's monodromy matrix, when computed (row-major).
    pub cross_check_monodromy: Option<Vec<Vec<f64>>>,
    /// The Floquet multipliers, by decreasing modulus (all `n`, symmetry ones included).
    pub multipliers: Vec<Complex>,
    /// The multipliers of symmetry directions (the heading of model (62): yawing the whole
    /// orbit about the vertical gives another orbit), equal to 1 up to the numerics; they
    /// are left out of the verdict.
    pub symmetry_multipliers: Vec<Complex>,
    /// Largest modulus.
    pub max_modulus: f64,
    /// The verdict: stable iff `max |mu| < 1`.
    pub verdict: Verdict,
    /// `-1 / ln |mu_max|` in wingbeats: the e-folding time of the slowest mode (positive:
    /// decay, negative: growth).
    pub decay_time_wingbeats: f64,
    /// The eigenvector of the largest multiplier, labelled by coordinate, scaled so its
    /// largest entry is 1.
    pub slowest_mode: Vec<(String, Complex)>,
    /// The forward simulation from the initial condition sampled once per wingbeat.
    pub convergence: Vec<ConvergenceSample>,
    /// `(distance_last / distance_first)^(1 / span)` over the second half of the
    /// convergence samples whose distance is above the integration noise: the measured
    /// contraction per wingbeat, to compare with [`Self::max_modulus`].
    pub measured_rate: Option<f64>,
    /// Wall time of the analysis (s).
    pub seconds: f64,
    /// Notes on how the system was set up, printed under the title (for the full model
    /// (57): the torque spline and its estimated error).
    #[serde(default)]
    pub notes: Vec<String>,
}

impl FloquetReport {
    /// A plain-text table: fixed point, Newton history, multipliers, verdict, slowest mode
    /// and convergence.
    pub fn render_table(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(s, "Floquet analysis: {}", self.system);
        for n in &self.notes {
            let _ = writeln!(s, "  {n}");
        }
        let _ = writeln!(
            s,
            "period T = {:.6} s, dimension n = {}",
            self.period,
            self.labels.len()
        );
        let _ = writeln!(s, "\nfixed point (Newton's start: {}):", self.start);
        for (i, l) in self.labels.iter().enumerate() {
            let _ = writeln!(
                s,
                "  {:<10} {:>14.8} ({:>10.5})",
                l, self.fixed_point[i], self.initial_point[i]
            );
        }
        let _ = writeln!(s, "\nNewton shooting:");
        let _ = writeln!(s, "  {:>4} {:>14} {:>8}", "iter", "|P(p) - p|", "step");
        for n in &self.newton {
            let _ = writeln!(
                s,
                "  {:>4} {:>14.4e} {:>8.4}",
                n.iteration, n.residual, n.step_length
            );
        }
        let _ = writeln!(s, "\nFloquet multipliers ({:?} monodromy):", self.method);
        let _ = writeln!(
            s,
            "  {:>3} {:>12} {:>12} {:>10} {:>10}",
            "#", "re", "im", "|mu|", "arg deg"
        );
        for (i, m) in self.multipliers.iter().enumerate() {
            let _ = writeln!(
                s,
                "  {:>3} {:>12.6} {:>12.6} {:>10.6} {:>10.3}",
                i + 1,
                m.re,
                m.im,
                m.modulus(),
                m.argument().to_degrees()
            );
        }
        for m in &self.symmetry_multipliers {
            let _ = writeln!(
                s,
                "  symmetry (heading) multiplier {m}: left out of the verdict"
            );
        }
        if let Some(d) = self.cross_check_difference {
            let _ = writeln!(s, "  monodromy cross-check: max |difference| = {d:.3e}");
        }
        let _ = writeln!(
            s,
            "\nverdict: {} (max |mu| = {:.6}); e-folding time of the slowest mode: {:.3} wingbeats{}",
            self.verdict,
            self.max_modulus,
            self.decay_time_wingbeats.abs(),
            if self.decay_time_wingbeats > 0.0 {
                " (decay)"
            } else {
                " (growth)"
            }
        );
        let _ = writeln!(s, "slowest mode shape:");
        for (l, c) in &self.slowest_mode {
            let _ = writeln!(s, "  {l:<10} {c}");
        }
        if !self.convergence.is_empty() {
            let _ = writeln!(s, "\nforward simulation from the initial condition:");
            let _ = writeln!(
                s,
                "  {:>8} {:>14} {:>10}",
                "wingbeat", "|p_k - p*|", "ratio"
            );
            for c in &self.convergence {
                let _ = writeln!(
                    s,
                    "  {:>8} {:>14.4e} {:>10.5}",
                    c.wingbeat, c.distance, c.ratio
                );
            }
            if let Some(r) = self.measured_rate {
                let _ = writeln!(
                    s,
                    "  measured contraction per wingbeat: {r:.5} (max |mu| = {:.5})",
                    self.max_modulus
                );
            }
        }
        let _ = writeln!(s, "\nwall time {:.2} s", self.seconds);
        s
    }
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

/// The eigenvalues and eigenvectors of a real square matrix (faer), by decreasing modulus.
///
/// # Errors
/// faer's failure, or a non-finite entry.
pub fn eigen(a: &DMatrix<f64>) -> Result<Vec<(Complex, Vec<Complex>)>> {
    let n = a.nrows();
    if a.iter().any(|x| !x.is_finite()) {
        return Err(AnalysisError::NonFinite {
            what: "monodromy matrix".into(),
        });
    }
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let e = faer::linalg::solvers::Eigen::new_from_real(m.as_ref()).map_err(|e| {
        AnalysisError::Eigen {
            n,
            reason: format!("{e:?}"),
        }
    })?;
    let s = e.S();
    let u = e.U();
    let mut out: Vec<(Complex, Vec<Complex>)> = (0..n)
        .map(|j| {
            let l = s.column_vector()[j];
            let v = (0..n)
                .map(|i| Complex::new(u[(i, j)].re, u[(i, j)].im))
                .collect();
            (Complex::new(l.re, l.im), v)
        })
        .collect();
    out.sort_by(|x, y| {
        y.0.modulus()
            .total_cmp(&x.0.modulus())
            .then(y.0.im.total_cmp(&x.0.im))
    });
    Ok(out)
}

/// Scales a complex vector so that its largest entry is `1 + 0i`.
fn normalise_mode(v: &[Complex]) -> Vec<Complex> {
    let k = (0..v.len())
        .max_by(|&a, &b| v[a].modulus().total_cmp(&v[b].modulus()))
        .unwrap_or(0);
    let p = v.get(k).copied().unwrap_or(Complex::new(1.0, 0.0));
    let d = p.re * p.re + p.im * p.im;
    if d == 0.0 {
        return v.to_vec();
    }
    v.iter()
        .map(|z| {
            Complex::new(
                (z.re * p.re + z.im * p.im) / d,
                (z.im * p.re - z.re * p.im) / d,
            )
        })
        .collect()
}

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
/// (and its cross-check), multipliers, verdict, slowest mode and convergence. `MA` is the
/// augmented dimension `M + n^2` of the variational equations. `symmetries(p*)` lists the
/// tangent directions of continuous symmetries at the fixed point (their multiplier is 1
/// and is left out of the verdict); pass `&|_| Vec::new()` when there are none.
///
/// # Errors
/// Invalid options, failing integrations, Newton not converging, eigen failure.
pub fn analyse_map<O, const K: usize, const M: usize, const MA: usize>(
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
        MonodromyMethod::Variational => map.jacobian_variational::<MA>(p),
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
            Err(_) if verdict == Verdict::Unstable => {
                // A diverging forward run may leave the model's domain: keep what we have.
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
        notes: Vec::new(),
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

const VELOCITY_LABELS: [&str; 3] = ["x_dot.x", "x_dot.y", "x_dot.z"];

/// Analyses the periodic orbit of a [`FloquetProblem`].
///
/// # Errors
/// A model that cannot be built, failing integrations, Newton not converging.
pub fn analyse(problem: &FloquetProblem, options: &FloquetOptions) -> Result<FloquetReport> {
    options.validate()?;
    let body = Multibody::new(&problem.insect, problem.dynamics.clone())
        .map_err(|e| AnalysisError::dynamics("building the model", e))?;
    let k = &problem.kinematics;
    let t0 = problem.initial.time;
    problem
        .initial
        .validate()
        .map_err(|e| AnalysisError::dynamics("the initial condition", e))?;
    let v0 = Vec3::from(problem.initial.velocity);
    let system = format!(
        "{}, {} model {}",
        problem.insect.name,
        problem.model.name(),
        problem.model.equation()
    );
    match problem.model {
        ModelKind::Full => Ok(analyse_full(problem, options)?.full),
        ModelKind::PrescribedThorax => {
            let model = PrescribedThoraxModel::new(body, k.clone(), k.clone());
            let coords = (3..6).map(Coordinate::Vector).collect();
            let labels = VELOCITY_LABELS.iter().map(|s| s.to_string()).collect();
            let template = State::<0, 6>::identity();
            let map = PoincareMap::new(
                &model,
                t0,
                k.period(),
                coords,
                labels,
                template,
                options.integrator,
            )?
            .with_rhs_step(options.rhs_step);
            let y0 = problem.initial.prescribed_thorax_state();
            analyse_map::<_, 0, 6, 15>(&map, &y0, options, &system, &|_| Vec::new())
        }
        ModelKind::PrescribedWings => {
            let model = PrescribedWingsModel::new(body, k.clone());
            let mut coords: Vec<Coordinate> = (3..6).map(Coordinate::Vector).collect();
            coords.extend((0..3).map(|axis| Coordinate::Rotation { k: 0, axis }));
            coords.extend((6..9).map(Coordinate::Vector));
            let labels = VELOCITY_LABELS
                .iter()
                .chain(["eta.x", "eta.y", "eta.z", "Omega.x", "Omega.y", "Omega.z"].iter())
                .map(|s| s.to_string())
                .collect();
            let template = State::<1, 9>::identity();
            let map = PoincareMap::new(
                &model,
                t0,
                k.period(),
                coords,
                labels,
                template,
                options.integrator,
            )?
            .with_rhs_step(options.rhs_step);
            let th = k.thorax(t0);
            let y0 = problem
                .initial
                .prescribed_wings_state(k)
                .map_err(|e| AnalysisError::dynamics("the initial condition", e))?;
            // Heading: R -> exp(psi e3^) R, x_dot -> exp(psi e3^) x_dot, Omega unchanged;
            // in the coordinates (x_dot, eta, Omega): (e3 x x_dot, R^T e3, 0).
            let heading = |p: &State<1, 9>| {
                let v = Vec3::new(p.vector[3], p.vector[4], p.vector[5]);
                let dv = Vec3::z().cross(&v);
                let eta = p.rotations[0].transpose() * Vec3::z();
                vec![DVector::from_vec(vec![
                    dv.x, dv.y, dv.z, eta.x, eta.y, eta.z, 0.0, 0.0, 0.0,
                ])]
            };
            let first = analyse_map::<_, 1, 9, 90>(&map, &y0, options, &system, &heading);
            match first {
                Err(AnalysisError::NoConvergence { .. })
                    if problem.initial.thorax_pitch.is_none() =>
                {
                    // Newton from the paper's initial condition can stall in a local minimum
                    // of the residual. Retry from the velocity of the (63) orbit (its
                    // Newton fixed point; 15 wingbeats of (63) from the same start if that
                    // fails), first with the thorax law's attitude and rate, then level-ish
                    // attitudes at rest. (The 15-wingbeat velocity alone, 1e-9 from the
                    // fixed point, sent Newton at pitch 0 astray after a change of the
                    // aerodynamic coefficients; the fixed point converges.)
                    let mut p63 = problem.clone();
                    p63.model = ModelKind::PrescribedThorax;
                    let o63 = FloquetOptions {
                        cross_check: false,
                        convergence_wingbeats: 0,
                        ..options.clone()
                    };
                    let fixed63 = analyse(&p63, &o63)
                        .ok()
                        .map(|r| Vec3::new(r.fixed_point[0], r.fixed_point[1], r.fixed_point[2]));
                    let m63 =
                        PrescribedThoraxModel::new(model.multibody().clone(), k.clone(), k.clone());
                    let y63 = PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(
                        &Vec3::zeros(),
                        &v0,
                    );
                    let times: Vec<f64> = (1..=15).map(|i| t0 + i as f64 * k.period()).collect();
                    let v63 = danaus_dynamics::integrate::integrate(
                        &m63,
                        t0,
                        &y63,
                        &times,
                        &options.integrator,
                    )
                    .ok()
                    .and_then(|s| {
                        s.states
                            .last()
                            .map(|y| Vec3::new(y.vector[3], y.vector[4], y.vector[5]))
                    })
                    .unwrap_or(v0);
                    let v63 = fixed63.unwrap_or(v63);
                    let mut last = first;
                    let starts = [
                        (
                            None,
                            "the (63) orbit's velocity with the thorax law's attitude and rate"
                                .to_string(),
                        ),
                        (
                            Some(0.0_f64),
                            "the (63) orbit's velocity, pitch 0 deg, Omega = 0".to_string(),
                        ),
                        (
                            Some(40.0),
                            "the (63) orbit's velocity, pitch 40 deg, Omega = 0".to_string(),
                        ),
                    ];
                    for (pitch_deg, note) in starts {
                        let (r, w) = match pitch_deg {
                            None => (th.attitude, th.angular_velocity),
                            Some(p) => (
                                danaus_lie::so3::exp_axis(danaus_lie::Axis::Y, p.to_radians()),
                                Vec3::zeros(),
                            ),
                        };
                        let y = PrescribedWingsModel::<FlightKinematics>::state(
                            &Vec3::zeros(),
                            &r,
                            &v63,
                            &w,
                        );
                        last = analyse_map::<_, 1, 9, 90>(&map, &y, options, &system, &heading);
                        if let Ok(rep) = last.as_mut() {
                            rep.start = format!(
                                "retry from {note} (Newton from the initial condition stalled)"
                            );
                            break;
                        }
                    }
                    last
                }
                other => other,
            }
        }
    }
}

/// The labels of the full model's reduced coordinates (27).
const FULL_LABELS: [&str; 27] = [
    "x_dot.x",
    "x_dot.y",
    "x_dot.z",
    "eta.x",
    "eta.y",
    "eta.z",
    "Omega.x",
    "Omega.y",
    "Omega.z",
    "eta_R.x",
    "eta_R.y",
    "eta_R.z",
    "Omega_R.x",
    "Omega_R.y",
    "Omega_R.z",
    "eta_L.x",
    "eta_L.y",
    "eta_L.z",
    "Omega_L.x",
    "Omega_L.y",
    "Omega_L.z",
    "eta_A.x",
    "eta_A.y",
    "eta_A.z",
    "Omega_A.x",
    "Omega_A.y",
    "Omega_A.z",
];

/// The full model (57) as the Floquet analysis drives it: the periodic (61) torques plus
/// the joint feedback about the prescribed kinematics.
pub type DrivenFullModel = FullModel<FeedbackTorques<PeriodicTorques, FlightKinematics>>;

/// The reduced coordinates of the full model's Poincare map and their labels: `x_dot`,
/// then for the thorax and each link (right wing, left wing, abdomen) its attitude
/// deviation `eta` (`R exp(eta)`) and angular velocity (27 in all; the position is left
/// out).
pub fn full_coordinates() -> (Vec<Coordinate>, Vec<String>) {
    let mut coords: Vec<Coordinate> = (3..6).map(Coordinate::Vector).collect();
    for k in 0..4 {
        coords.extend((0..3).map(|axis| Coordinate::Rotation { k, axis }));
        coords.extend((6 + 3 * k..9 + 3 * k).map(Coordinate::Vector));
    }
    (coords, FULL_LABELS.iter().map(|s| s.to_string()).collect())
}

/// The (62) state `(R*, x_dot*, Omega*)` (position 0) of a (62) report's fixed point.
///
/// # Errors
/// A report that is not of model (62) (not 9 coordinates) or has non-finite entries.
pub fn thorax_fixed_point(report: &FloquetReport) -> Result<State<1, 9>> {
    let fp = &report.fixed_point;
    if fp.len() != 9 || fp.iter().any(|x| !x.is_finite()) {
        return Err(AnalysisError::invalid(
            "fixed_point",
            format!(
                "a finite model (62) fixed point has 9 coordinates, got {}",
                fp.len()
            ),
        ));
    }
    Ok(PrescribedWingsModel::<FlightKinematics>::state(
        &Vec3::zeros(),
        &danaus_lie::so3::exp(&Vec3::new(fp[3], fp[4], fp[5])),
        &Vec3::new(fp[0], fp[1], fp[2]),
        &Vec3::new(fp[6], fp[7], fp[8]),
    ))
}

/// A (62) state at `t` lifted to the full model (57): the joints on their prescribed
/// kinematics (attitudes and rates at `t`).
pub fn lift_thorax_state(kinematics: &FlightKinematics, t: f64, y: &State<1, 9>) -> FullState {
    let v = &y.vector;
    let (g, xi) = configuration_on_motion(
        kinematics,
        t,
        &Vec3::new(v[0], v[1], v[2]),
        &y.rotations[0],
        &Vec3::new(v[3], v[4], v[5]),
        &Vec3::new(v[6], v[7], v[8]),
    );
    DrivenFullModel::state(&g, &xi)
}

/// The torques of eq. (61) along the (62) orbit of `thorax` (a model-62 report of the same
/// problem), tabulated and splined over one period with `options.torque_nodes`.
///
/// # Errors
/// A bad report, failing model construction or integration.
pub fn orbit_torques(
    problem: &FloquetProblem,
    options: &FloquetOptions,
    thorax: &FloquetReport,
) -> Result<PeriodicTorques> {
    options.validate()?;
    let body = Multibody::new(&problem.insect, problem.dynamics.clone())
        .map_err(|e| AnalysisError::dynamics("building the model", e))?;
    let model = PrescribedWingsModel::new(body, problem.kinematics.clone());
    PeriodicTorques::tabulate(
        &model,
        &thorax_fixed_point(thorax)?,
        problem.initial.time,
        problem.kinematics.period(),
        options.torque_nodes,
        &options.integrator,
    )
}

/// The full model (57) of `problem` driven by `torques` and `options.joint_feedback`.
///
/// # Errors
/// A model that cannot be built, bad feedback gains.
pub fn driven_full_model(
    problem: &FloquetProblem,
    options: &FloquetOptions,
    torques: &PeriodicTorques,
) -> Result<DrivenFullModel> {
    options.joint_feedback.validate()?;
    let body = Multibody::new(&problem.insect, problem.dynamics.clone())
        .map_err(|e| AnalysisError::dynamics("building the model", e))?;
    let drive = FeedbackTorques::new(
        torques.clone(),
        problem.kinematics.clone(),
        &options.joint_feedback,
        body.mass_model(),
    );
    Ok(FullModel::new(body, drive))
}

/// Both analyses behind [`ModelKind::Full`]: the (62) orbit, the torques recovered along
/// it, and the full model's report.
#[derive(Debug, Clone)]
pub struct FullAnalysis {
    /// The model (62) analysis whose orbit the torques come from (its cross-check and
    /// convergence run skipped).
    pub thorax: FloquetReport,
    /// The (61) torques along that orbit.
    pub torques: PeriodicTorques,
    /// The full model's analysis.
    pub full: FloquetReport,
}

/// The Floquet analysis of the full model (57) (issue 7): analyses the (62) orbit of
/// `problem` (as [`analyse`] does, with its retries), tabulates the (61) torques along it
/// ([`orbit_torques`]) and analyses the full model driven by them (and the feedback of
/// `options`) from the (62) fixed point lifted to the full state ([`analyse_full_with`]).
///
/// # Errors
/// As [`analyse`], for either model.
pub fn analyse_full(problem: &FloquetProblem, options: &FloquetOptions) -> Result<FullAnalysis> {
    options.validate()?;
    let mut p62 = problem.clone();
    p62.model = ModelKind::PrescribedWings;
    let o62 = FloquetOptions {
        cross_check: false,
        convergence_wingbeats: 0,
        ..options.clone()
    };
    let thorax = analyse(&p62, &o62)?;
    let torques = orbit_torques(problem, options, &thorax)?;
    let full = analyse_full_with(problem, options, &thorax, &torques)?;
    Ok(FullAnalysis {
        thorax,
        torques,
        full,
    })
}

/// The Floquet analysis of the full model (57) driven by `torques` (recovered along the
/// orbit of the (62) report `thorax`) and `options.joint_feedback`, Newton starting from
/// the (62) fixed point lifted to the full state. The heading symmetry (yawing the whole
/// orbit; joint states are relative to the thorax and the torques are in F_B, so they do
/// not change) is handled as for (62).
///
/// # Errors
/// As [`analyse_map`].
pub fn analyse_full_with(
    problem: &FloquetProblem,
    options: &FloquetOptions,
    thorax: &FloquetReport,
    torques: &PeriodicTorques,
) -> Result<FloquetReport> {
    let model = driven_full_model(problem, options, torques)?;
    let k = &problem.kinematics;
    let t0 = problem.initial.time;
    let (coords, labels) = full_coordinates();
    let map = PoincareMap::new(
        &model,
        t0,
        k.period(),
        coords,
        labels,
        State::<4, 18>::identity(),
        options.integrator,
    )?
    .with_rhs_step(options.rhs_step);
    let y0 = lift_thorax_state(k, t0, &thorax_fixed_point(thorax)?);
    let fb = &options.joint_feedback;
    let system = format!(
        "{}, full model (57), {}",
        problem.insect.name,
        if fb.is_open_loop() {
            "open-loop joint torques".to_string()
        } else {
            format!("joints {} Hz, zeta {}", fb.frequency_hz, fb.damping_ratio)
        }
    );
    let notes = vec![
        format!(
            "joint torques: eq. (61) along the (62) orbit with multipliers up to {:.4}, \
             periodic cubic spline on {} nodes, estimated error {:.1e} of {:.1e} N m",
            thorax.max_modulus,
            torques.nodes(),
            torques.interpolation_error(),
            torques.scale()
        ),
        if fb.is_open_loop() {
            "no joint feedback".to_string()
        } else {
            format!(
                "PD joint feedback about the kinematics: K_i = w^2 J_i, C_i = 2 zeta w J_i, \
                 w = 2 pi {} Hz, zeta = {}",
                fb.frequency_hz, fb.damping_ratio
            )
        },
    ];
    let heading = |p: &State<4, 18>| {
        let v = Vec3::new(p.vector[3], p.vector[4], p.vector[5]);
        let dv = Vec3::z().cross(&v);
        let eta = p.rotations[0].transpose() * Vec3::z();
        let mut d = DVector::zeros(27);
        d.as_mut_slice()[..6].copy_from_slice(&[dv.x, dv.y, dv.z, eta.x, eta.y, eta.z]);
        vec![d]
    };
    let mut report = analyse_map::<_, 4, 18, 747>(&map, &y0, options, &system, &heading)?;
    report.notes = notes;
    Ok(report)
}
