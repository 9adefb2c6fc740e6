//! Simulating an insect with several wing pairs: models (62) and (63) on every wing
//! ([`danaus_dynamics::LinkedBody`]: the thorax carrying each pair's two wings and the
//! abdomen as prescribed links), each pair on its own kinematics
//! ([`Resolved::pair_kinematics`]). The run and the free flight's wake are danaus-dynamics'
//! ([`danaus_dynamics::run::run_linked`], [`danaus_dynamics::wake::Wake`]); this module is
//! their adapter from a [`Resolved`] scenario and the one conversion of the dynamics'
//! [`LinkedSample`] to the output row [`Sample`].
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

use danaus_dynamics::run::{LinkedRun, LinkedSample, run_linked};
use danaus_dynamics::{LinkedBody, LinkedOutputs, ModelKind};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Mat3, Vec3, WingSide};

use crate::error::Result;
use crate::resolve::Resolved;
use crate::trajectory::{Progress, RunStats, Sample};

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
    match resolved.start_wake()? {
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

/// The induced flow a free flight starts in (`docs/aerodynamics.md`, "The wake in free
/// flight"): per wing pair, the momentum solution of the tethered wingbeat at the
/// scenario's start ([`crate::loads::tethered_loads`] at the `[initial]` velocity and
/// attitude, the fore wake included for a hind pair), turned into `F_B` with the start
/// attitude `R_0`, `v_b = R_0^T (v_i + v_wake)` ([`danaus_dynamics::wake::Wake::induced`] of the start's wake,
/// [`Resolved::start_wake`]).
///
/// # Errors
/// As [`Resolved::start_wake`]; [`Error::Invalid`](crate::Error::Invalid) for a scenario without aerodynamics.
pub fn frozen_inflow(resolved: &Resolved) -> Result<Vec<Vec3>> {
    if !resolved.scenario.dynamics.aerodynamics {
        // Its error: a held body without air has no loads, so no wake.
        let options = crate::loads::LoadsOptions::for_scenario(&resolved.scenario, 1, false)?;
        crate::loads::tethered_loads(resolved, &options)?;
    }
    Ok(resolved.tethered_wake()?.induced())
}

/// Integrates a resolved scenario on every wing pair with model (62) or (63)
/// ([`run_linked`], in the start's wake with the induced flow on) and hands each output
/// time's [`Sample`] and the [`LinkedOutputs`] of every link to `on_sample`, in order, as
/// the integrator reaches it.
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
    let wake = resolved.start_wake()?;
    let initial = &resolved.scenario.initial;
    let k = &resolved.kinematics;
    let times = resolved.output_times();
    let t0 = initial.time;
    let t_end = *times.last().unwrap_or(&t0);
    let start = Instant::now();
    let run = LinkedRun {
        kind,
        body: &body,
        kinematics: k,
        wake: wake.as_ref(),
        initial,
        integrator: resolved.integrator(),
    };
    let stats = run_linked(&run, &times, &mut |s| {
        on_sample(&sample(s, k), s.outputs);
        if t_end > t0 {
            progress((s.evaluation.t - t0) / (t_end - t0));
        }
    })?;
    Ok(RunStats {
        stats,
        wall_time: start.elapsed().as_secs_f64(),
    })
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

/// The [`Sample`] of a linked sample (the subset of the module documentation): links 0
/// and 1 are the first pair's right and left wing, the last the abdomen.
fn sample(x: &LinkedSample<'_>, k: &FlightKinematics) -> Sample {
    let (e, o, body) = (x.evaluation, x.outputs, x.body);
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
