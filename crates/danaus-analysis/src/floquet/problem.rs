//! The problem of a Floquet analysis, its options, and [`analyse`] for the models (62)
//! and (63).

use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_dynamics::{
    DynamicsOptions, InitialCondition, Model, ModelKind, Multibody, PrescribedThoraxModel,
    PrescribedWingsModel,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result};
use crate::shooting::{Coordinate, PoincareMap};
use danaus_dynamics::JointGains;

use super::*;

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
    /// [`JointGains::default`], the one joint driver's 120 Hz and `zeta = 0.7`; a zero
    /// frequency is the open-loop torques).
    pub joint_feedback: JointGains,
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
            joint_feedback: JointGains::default(),
            torque_nodes: 2048,
        }
    }
}

impl FloquetOptions {
    /// Checks the fields, naming the first bad one.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidInput`] naming the field and why it is bad.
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

const VELOCITY_LABELS: [&str; 3] = ["x_dot.x", "x_dot.y", "x_dot.z"];

/// Analyses the periodic orbit of a [`FloquetProblem`]: Newton shooting for the fixed
/// point of the stroke-to-stroke map, the monodromy and its multipliers, the verdict.
/// For (62), when Newton from the initial condition stalls, it retries from the velocity
/// of the (63) orbit (its fixed point, or 15 wingbeats of (63) through
/// [`danaus_dynamics::run()`] when Newton on (63) does not converge either).
///
/// ```
/// use danaus_analysis::floquet::{FloquetOptions, FloquetProblem, analyse};
/// use danaus_dynamics::ModelKind;
/// let options = FloquetOptions { cross_check: false, convergence_wingbeats: 0, ..Default::default() };
/// let r = analyse(&FloquetProblem::monarch(ModelKind::PrescribedThorax), &options)?;
/// // The orbit flies forward and climbs (Fig. 13(c)), and it is stable: every multiplier
/// // of the velocity's monodromy lies inside the unit circle.
/// assert!(r.fixed_point[0] > 1.0 && r.fixed_point[2] < 0.0); // x_dot (m/s), NED: z down
/// assert!(r.multipliers.iter().all(|m| m.modulus() < 1.0));
/// # Ok::<(), danaus_analysis::AnalysisError>(())
/// ```
///
/// # Errors
/// Invalid options or initial condition, a model that cannot be built, failing
/// integrations (those of the (63) pre-run of a (62) retry included), Newton not
/// converging, the eigen-decomposition failing.
pub fn analyse(problem: &FloquetProblem, options: &FloquetOptions) -> Result<FloquetReport> {
    options.validate()?;
    let body = Multibody::for_flight(
        &problem.insect,
        &problem.kinematics,
        problem.dynamics.clone(),
    )
    .map_err(|e| AnalysisError::dynamics("building the model", e))?;
    let k = &problem.kinematics;
    let t0 = problem.initial.time;
    problem
        .initial
        .validate()
        .map_err(|e| AnalysisError::dynamics("the initial condition", e))?;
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
            analyse_map::<_, 0, 6, 3, 15>(&map, &y0, options, &system, &|_| Vec::new())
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
            let first = analyse_map::<_, 1, 9, 9, 90>(&map, &y0, options, &system, &heading);
            match first {
                Err(AnalysisError::NoConvergence { .. })
                    if problem.initial.thorax_pitch.is_none() =>
                {
                    // Newton from the paper's initial condition can stall in a local minimum
                    // of the residual. Retry from the velocity of the (63) orbit (its
                    // Newton fixed point; 15 wingbeats of (63) from the same start if Newton
                    // on (63) does not converge), first with the thorax law's attitude and
                    // rate, then level-ish attitudes at rest. (The 15-wingbeat velocity alone, 1e-9 from the
                    // fixed point, sent Newton at pitch 0 astray after a change of the
                    // aerodynamic coefficients; the fixed point converges.)
                    let mut p63 = problem.clone();
                    p63.model = ModelKind::PrescribedThorax;
                    let o63 = FloquetOptions {
                        cross_check: false,
                        convergence_wingbeats: 0,
                        ..options.clone()
                    };
                    let v63 = match analyse(&p63, &o63) {
                        Ok(r) => Vec3::new(r.fixed_point[0], r.fixed_point[1], r.fixed_point[2]),
                        // Newton on (63) stalling too is no failure of the retry: start from
                        // the velocity after 15 wingbeats of (63) instead. Any other error
                        // (a failing integration, bad options) is the caller's.
                        Err(AnalysisError::NoConvergence { .. }) => {
                            forward_63_velocity(model.multibody(), problem, options, 15)?
                        }
                        Err(e) => return Err(e),
                    };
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
                        last = analyse_map::<_, 1, 9, 9, 90>(&map, &y, options, &system, &heading);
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

/// The thorax velocity `x_dot` after `wingbeats` wingbeats of model (63) from the problem's
/// initial condition, through the one run loop [`danaus_dynamics::run`].
///
/// # Errors
/// The run's error (it names the time and the cause), as [`AnalysisError::Dynamics`].
fn forward_63_velocity(
    body: &Multibody,
    problem: &FloquetProblem,
    options: &FloquetOptions,
    wingbeats: usize,
) -> Result<Vec3> {
    let k = &problem.kinematics;
    let spec = danaus_dynamics::Run {
        kind: ModelKind::PrescribedThorax,
        body,
        kinematics: k,
        initial: &problem.initial,
        integrator: &options.integrator,
    };
    let end = problem.initial.time + wingbeats as f64 * k.period();
    let mut x_dot = None;
    danaus_dynamics::run(&spec, &[end], &mut |s| x_dot = Some(s.velocity.x_dot)).map_err(|e| {
        AnalysisError::dynamics(
            format!("{wingbeats} wingbeats of (63) for the retry start"),
            e,
        )
    })?;
    x_dot.ok_or_else(|| {
        AnalysisError::invalid(
            "the (63) run for the retry start",
            format!("no sample reached at t = {end} s"),
        )
    })
}
