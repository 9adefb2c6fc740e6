//! Simulating an insect with several wing pairs: models (62) and (63) on every wing
//! ([`danaus_dynamics::LinkedBody`]: the thorax carrying each pair's two wings and the
//! abdomen as prescribed links), each pair on its own kinematics
//! ([`Resolved::pair_kinematics`]).
//!
//! [`crate::simulate::simulate_streaming`] hands a scenario whose insect has more than one
//! pair to [`simulate_pairs_streaming`]. Model (57) is an error for such an insect
//! ([`full_model_error`]): its state is `R^3 x SO(3)^4` with the fixed 15x15 mass matrix of
//! one pair and the abdomen.
//!
//! What a [`Sample`] of a multi-pair run holds (the trajectory writers take it as it is):
//! the thorax (`position`, `velocity`, `acceleration`, `attitude`, `angular_velocity`) of
//! the whole insect; the vehicle totals `aero_force` (every wing), `coupling_force`
//! (`m x_ddot - aero - m g e3` with `m` the total mass) and `kinetic_energy` (every body);
//! the first pair's wings and the abdomen in the per-body fields (`right_*`, `left_*`,
//! `joint_torques` and `joint_power` `[right, left, abdomen]`, `abdomen_*`). The further
//! pairs' wing angles are their kinematics' laws ([`Resolved::pair_kinematics`]); their
//! loads, torques and powers come with every sample of [`simulate_linked`]
//! ([`LinkedOutputs`], per link in the order of [`LinkedBody::links`]).

use std::time::Instant;

use danaus_dynamics::integrate::{LieOde, State, Stats, integrate_observed};
use danaus_dynamics::{
    DynamicsError, LinkedBody, LinkedEvaluation, LinkedOutputs, LinkedThoraxModel,
    LinkedWingsModel, ModelKind, StartState,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Mat3, Vec3, WingSide};

use crate::error::{Error, Result};
use crate::resolve::Resolved;
use crate::trajectory::{Progress, RunStats, Sample};

mod wake;

pub use wake::{INFLOW_STEPS_PER_WINGBEAT, WAKE_AVERAGING_INSTANTS, Wake};

pub use crate::resolve::{full_model_error, require_one_pair};

/// The linked body of a resolved scenario: every pair on its kinematics, the abdomen on
/// the first pair's, the scenario's dynamics options (the bodies' own loads with
/// `[dynamics.aero.body] enabled`). With `[dynamics.aero.induced] enabled` every pair
/// flies in the start's wake ([`frozen_inflow`]).
///
/// # Errors
/// A bad `[pair_kinematics]` entry, options or a morphology the dynamics reject, or an
/// induced flow that does not converge.
pub fn linked_body(resolved: &Resolved) -> Result<LinkedBody> {
    let body = body_without_wake(resolved)?;
    match start_wake(resolved)? {
        Some(wake) => Ok(body.with_induced_flow(wake.induced())?),
        None => Ok(body),
    }
}

/// The linked body of `resolved` before any induced flow is set: every pair on its
/// kinematics, the scenario's dynamics options.
fn body_without_wake(resolved: &Resolved) -> Result<LinkedBody> {
    Ok(LinkedBody::from_insect(
        &resolved.insect,
        resolved.pair_kinematics()?,
        resolved.scenario.dynamics.clone(),
    )?)
}

/// The wake a free flight starts in ([`Wake::start`]) when the scenario's aerodynamics
/// have the induced flow on; `None` otherwise.
///
/// # Errors
/// As [`Wake::start`].
pub fn start_wake(resolved: &Resolved) -> Result<Option<Wake>> {
    let d = &resolved.scenario.dynamics;
    if !(d.aerodynamics && d.aero.induced.enabled) {
        return Ok(None);
    }
    Ok(Some(Wake::start(resolved)?))
}

/// The induced flow a free flight starts in (`docs/aerodynamics.md`, "The wake in free
/// flight"): per wing pair, the momentum solution of the tethered wingbeat at the
/// scenario's start ([`crate::loads::tethered_loads`] at the `[initial]` velocity and
/// attitude, the fore wake included for a hind pair), turned into `F_B` with the start
/// attitude `R_0`, `v_b = R_0^T (v_i + v_wake)` ([`Wake::induced`] of [`Wake::start`]).
///
/// # Errors
/// As [`crate::loads::tethered_loads`].
pub fn frozen_inflow(resolved: &Resolved) -> Result<Vec<Vec3>> {
    Ok(Wake::start(resolved)?.induced())
}

/// Integrates a resolved scenario on every wing pair with model (62) or (63) and hands each
/// output time's [`Sample`] and the [`LinkedOutputs`] of every link to `on_sample`, in
/// order, as the integrator reaches it.
///
/// ```
/// use danaus::{Duration, ModelKind, Scenario};
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/scenarios/dragonfly_like_hover.toml");
/// let mut scenario = Scenario::load(std::path::Path::new(path))?;
/// scenario.duration = Duration::Wingbeats(0.25);
/// let resolved = scenario.resolve()?;
/// let mut wings = 0;
/// danaus::pairs::simulate_linked(&resolved, &mut |_| {}, &mut |_, o| wings = o.link_loads.len())?;
/// assert_eq!(wings, 5); // four wings and the abdomen
/// # Ok::<(), danaus::Error>(())
/// ```
///
/// # Errors
/// Model (57) ([`full_model_error`]), the errors of [`linked_body`], a bad initial
/// condition, or a failing integration or evaluation (naming the time and the cause).
pub fn simulate_linked(
    resolved: &Resolved,
    progress: Progress<'_>,
    on_sample: &mut dyn FnMut(&Sample, &LinkedOutputs),
) -> Result<RunStats> {
    let kind = resolved.scenario.model;
    if kind == ModelKind::Full {
        return Err(full_model_error(resolved));
    }
    let body = body_without_wake(resolved)?;
    let wake = start_wake(resolved)?;
    let initial = &resolved.scenario.initial;
    initial.validate()?;
    let k = &resolved.kinematics;
    let times = resolved.output_times();
    let t0 = initial.time;
    let t_end = *times.last().unwrap_or(&t0);
    let start = Instant::now();
    let mut failed: Option<Error> = None;
    let mut emit = |body: &LinkedBody, e: LinkedEvaluation| {
        let o = body.outputs(&e);
        on_sample(&sample(&e, &o, k, body), &o);
        if t_end > t0 {
            progress((e.t - t0) / (t_end - t0));
        }
    };
    let flight = Flight {
        body,
        wake,
        wind: Vec3::from(resolved.scenario.dynamics.wind),
        period: k.period(),
        t0,
        times: &times,
        options: resolved.integrator(),
    };
    let stats = match initial.start_state(kind, k)? {
        StartState::PrescribedThorax(y0) => flight.fly(
            &|b| LinkedThoraxModel::new(b, k),
            &y0,
            &mut emit,
            &mut failed,
        ),
        StartState::PrescribedWings(y0) => {
            flight.fly(&LinkedWingsModel::new, &y0, &mut emit, &mut failed)
        }
        StartState::Full(_) => return Err(full_model_error(resolved)),
    }?;
    if let Some(e) = failed {
        return Err(e);
    }
    Ok(RunStats {
        stats,
        wall_time: start.elapsed().as_secs_f64(),
    })
}

/// A linked right-hand side (62) or (63) and its evaluation at a state.
trait LinkedRhs<const K: usize, const M: usize>: LieOde<K, M> {
    fn evaluate_at(
        &self,
        t: f64,
        y: &State<K, M>,
    ) -> std::result::Result<LinkedEvaluation, DynamicsError>;
}

impl LinkedRhs<0, 6> for LinkedThoraxModel<&FlightKinematics> {
    fn evaluate_at(
        &self,
        t: f64,
        y: &State<0, 6>,
    ) -> std::result::Result<LinkedEvaluation, DynamicsError> {
        self.evaluate(t, y)
    }
}

impl LinkedRhs<1, 9> for LinkedWingsModel {
    fn evaluate_at(
        &self,
        t: f64,
        y: &State<1, 9>,
    ) -> std::result::Result<LinkedEvaluation, DynamicsError> {
        self.evaluate(t, y)
    }
}

/// The evaluation at `(t, y)`, or `None` with the first error kept in `failed` (the
/// integration's observer cannot return one).
fn evaluated<const K: usize, const M: usize, O: LinkedRhs<K, M>>(
    model: &O,
    t: f64,
    y: &State<K, M>,
    failed: &mut Option<Error>,
) -> Option<LinkedEvaluation> {
    if failed.is_some() {
        return None;
    }
    match model.evaluate_at(t, y) {
        Ok(e) => Some(e),
        Err(err) => {
            *failed = Some(err.into());
            None
        }
    }
}

/// What is emitted or gathered at an instant of a wingbeat segment.
#[derive(Clone, Copy, PartialEq)]
enum Gathered {
    Output,
    Average,
    End,
}

/// A free flight of the linked body, in one integration, or wingbeat by wingbeat when the
/// wake follows the flight ([`Wake::updates`]).
struct Flight<'a> {
    body: LinkedBody,
    wake: Option<Wake>,
    wind: Vec3,
    period: f64,
    t0: f64,
    times: &'a [f64],
    options: &'a danaus_dynamics::integrate::IntegratorOptions,
}

impl Flight<'_> {
    fn fly<const K: usize, const M: usize, O: LinkedRhs<K, M>>(
        mut self,
        model_of: &dyn Fn(LinkedBody) -> O,
        y0: &State<K, M>,
        emit: &mut dyn FnMut(&LinkedBody, LinkedEvaluation),
        failed: &mut Option<Error>,
    ) -> Result<Stats> {
        let Some(mut wake) = self.wake.take_if(|w| w.updates()) else {
            let body = match &self.wake {
                Some(w) => self.body.clone().with_induced_flow(w.induced())?,
                None => self.body.clone(),
            };
            let model = model_of(body.clone());
            let stats = integrate_observed(
                &model,
                self.t0,
                y0,
                self.times,
                self.options,
                &mut |t, y: &State<K, M>| {
                    if let Some(e) = evaluated(&model, t, y, failed) {
                        emit(&body, e);
                    }
                },
            )
            .map_err(DynamicsError::from)?;
            return Ok(stats);
        };
        let t_end = *self.times.last().unwrap_or(&self.t0);
        let pairs = wake.own().len();
        let mut stats = Stats::default();
        let (mut t_k, mut y, mut next) = (self.t0, *y0, 0);
        while next < self.times.len() {
            let body = self.body.clone().with_induced_flow(wake.induced())?;
            let model = model_of(body.clone());
            let t_next = (t_k + self.period).min(t_end);
            let whole = t_k + self.period <= t_end;
            let mut instants: Vec<(f64, Gathered)> = Vec::new();
            while next < self.times.len() && self.times[next] <= t_next {
                instants.push((self.times[next], Gathered::Output));
                next += 1;
            }
            if whole {
                let n = WAKE_AVERAGING_INSTANTS;
                instants.extend(
                    (1..=n).map(|j| (t_k + self.period * j as f64 / n as f64, Gathered::Average)),
                );
            }
            instants.push((t_next, Gathered::End));
            instants.sort_by(|a, b| a.0.total_cmp(&b.0));
            let at: Vec<f64> = instants.iter().map(|i| i.0).collect();
            let (mut force, mut free_stream) = (vec![Vec3::zeros(); pairs], Vec3::zeros());
            let mut y_end = y;
            let mut i = 0;
            let s = integrate_observed(&model, t_k, &y, &at, self.options, &mut |t,
                                                                                 state: &State<
                K,
                M,
            >| {
                let what = instants[i].1;
                i += 1;
                if what == Gathered::End {
                    y_end = *state;
                    return;
                }
                let Some(e) = evaluated(&model, t, state, failed) else {
                    return;
                };
                match what {
                    Gathered::Output => emit(&body, e),
                    _ => {
                        let o = body.outputs(&e);
                        for (p, f) in force.iter_mut().enumerate() {
                            *f += o.link_force_body[2 * p] + o.link_force_body[2 * p + 1];
                        }
                        free_stream += e.thorax.r.tr_mul(&(self.wind - e.thorax.x_dot));
                    }
                }
            })
            .map_err(DynamicsError::from)?;
            stats.accepted_steps += s.accepted_steps;
            stats.rejected_steps += s.rejected_steps;
            stats.rhs_evaluations += s.rhs_evaluations;
            if failed.is_some() {
                break;
            }
            if whole {
                let n = WAKE_AVERAGING_INSTANTS as f64;
                let mean: Vec<Vec3> = force.iter().map(|f| f / n).collect();
                wake.end_wingbeat(&mean, &(free_stream / n));
            }
            t_k = t_next;
            y = y_end;
        }
        Ok(stats)
    }
}

/// [`simulate_linked`] streaming the [`Sample`]s alone: what
/// [`crate::simulate::simulate_streaming`] runs for an insect with several wing pairs.
///
/// # Errors
/// As [`simulate_linked`].
pub fn simulate_pairs_streaming(
    resolved: &Resolved,
    progress: Progress<'_>,
    on_sample: &mut dyn FnMut(&Sample),
) -> Result<RunStats> {
    simulate_linked(resolved, progress, &mut |s, _| on_sample(s))
}

/// The [`Sample`] of a linked evaluation (the subset of the module documentation): links
/// 0 and 1 are the first pair's right and left wing, the last the abdomen.
fn sample(
    e: &LinkedEvaluation,
    o: &LinkedOutputs,
    k: &FlightKinematics,
    body: &LinkedBody,
) -> Sample {
    let t = e.t;
    let s = &e.thorax;
    let abdomen = body.links().len() - 1;
    let q = |i: usize| body.link_motion(i, t);
    let (right, left, abd) = (q(0), q(1), q(abdomen));
    let [ra, rr, _] = k.wing_angles(WingSide::Right, t);
    let [la, _, _] = k.wing_angles(WingSide::Left, t);
    let m = body.total_mass();
    let gravity = Vec3::new(0.0, 0.0, m * body.gravity());
    let qa: Mat3 = abd.attitude;
    Sample {
        t,
        position: s.x,
        velocity: s.x_dot,
        acceleration: e.x_ddot,
        attitude: s.r,
        angular_velocity: s.omega,
        right_wing_attitude: right.attitude,
        left_wing_attitude: left.attitude,
        abdomen_attitude: qa,
        right_wing: ra,
        left_wing: la,
        flapping_rate: rr.phi,
        // The relative pitch of Q_A = exp(theta_A e2^).
        abdomen_pitch: danaus_lie::euler::pitch_about_e2(&qa),
        right_load: o.link_loads[0],
        left_load: o.link_loads[1],
        aero_force: o.aero_force_inertial,
        coupling_force: m * e.x_ddot - o.aero_force_inertial - gravity,
        joint_torques: [
            o.joint_torques[0],
            o.joint_torques[1],
            o.joint_torques[abdomen],
        ],
        joint_power: [o.joint_power[0], o.joint_power[1], o.joint_power[abdomen]],
        kinetic_energy: o.kinetic_energy,
        right_aero_power: -o.link_loads[0].moment.dot(&right.angular_velocity),
        left_aero_power: -o.link_loads[1].moment.dot(&left.angular_velocity),
    }
}
