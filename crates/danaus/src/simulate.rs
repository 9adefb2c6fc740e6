//! [`simulate`]: run a [`Scenario`] and record a [`Trajectory`] with the derived
//! quantities (aerodynamic loads, inertial coupling, power) at every output time.
//!
//! The three models of danaus-dynamics are integrated with its Lie-group integrators:
//! (63) `PrescribedThoraxModel`, (62) `PrescribedWingsModel`, and (57) `FullModel` driven by
//! the computed joint torques of (61) that make the joints follow the prescribed
//! kinematics, through danaus-dynamics' one run loop `run`.
//!
//! An independent closed-form implementation of (63), the cross-check of the dynamics
//! crate's `PrescribedThoraxModel`, lives in the integration tests (`tests/tests/suite/reference_63.rs`).

use std::time::Instant;

use danaus_dynamics::run::run_in_wake;
use danaus_dynamics::simulate::Sample as DynSample;
use danaus_dynamics::{Configuration, DerivedOutputs, ModelKind, Vec15, Velocity};
use danaus_kinematics::FlightKinematics;
use danaus_lie::euler::pitch_about_e2;
use danaus_lie::{Mat3, Vec3, WingAngles, WingSide, so3};
use danaus_morphology::MassModel;

use crate::error::{Error, Result};
use crate::resolve::Resolved;
use crate::scenario::Scenario;

pub use crate::trajectory::{FlightSummary, Progress, RunStats, Sample, Trajectory, euler_321};

/// Runs `scenario` and records the trajectory.
///
/// ```
/// use danaus::{Duration, Scenario, simulate};
/// // The paper's Fig. 12 run (model (63)), shortened to one wingbeat.
/// let mut s = Scenario::monarch_default();
/// s.duration = Duration::Wingbeats(1.0);
/// let run = simulate(&s)?;
/// let mean = run.summary();
/// assert!(mean.forward_speed > 0.5 && mean.climb_rate > 0.0, "{mean:?}");
/// # Ok::<(), danaus::Error>(())
/// ```
///
/// # Errors
/// A scenario whose files cannot be loaded ([`Scenario::resolve`]), a model that cannot be
/// built, or a failing integration (naming the time and the cause).
pub fn simulate(scenario: &Scenario) -> Result<Trajectory> {
    simulate_with_progress(scenario, &mut |_| {})
}

/// [`simulate`] with a progress callback.
///
/// # Errors
/// As [`simulate`].
pub fn simulate_with_progress(scenario: &Scenario, progress: Progress<'_>) -> Result<Trajectory> {
    simulate_resolved(&scenario.resolve()?, progress)
}

/// [`simulate`] of a resolved scenario (the validation reuses one fit for several runs),
/// collecting the samples of [`simulate_streaming`] into a [`Trajectory`].
///
/// # Errors
/// As [`simulate`].
pub fn simulate_resolved(resolved: &Resolved, progress: Progress<'_>) -> Result<Trajectory> {
    let mut samples = Vec::with_capacity(resolved.output_times().len());
    let run = simulate_streaming(resolved, progress, &mut |s| samples.push(*s))?;
    Ok(Trajectory {
        name: resolved.scenario.display_name().to_string(),
        model: resolved.scenario.model,
        frequency: resolved.frequency(),
        samples,
        stats: run.stats,
        wall_time: run.wall_time,
    })
}

/// The streaming hook: integrates a resolved scenario with danaus-dynamics'
/// [`run()`](danaus_dynamics::run()) and hands each [`Sample`] to `on_sample` as the
/// integrator reaches its output time, in order, storing nothing (a writer can consume
/// them one by one).
///
/// # Errors
/// A model that cannot be built or a failing integration (naming the time and the cause);
/// for (57) a wing attitude without Euler angles ([`Error::Simulation`] at its time; the
/// samples before it were streamed, none after it).
pub fn simulate_streaming(
    resolved: &Resolved,
    progress: Progress<'_>,
    on_sample: &mut dyn FnMut(&Sample),
) -> Result<RunStats> {
    if resolved.insect.wing_pair_count() > 1
        || (resolved.linked_only_terms().is_some() && resolved.scenario.model != ModelKind::Full)
    {
        return crate::pairs::simulate_pairs_streaming(resolved, progress, on_sample);
    }
    let times = resolved.output_times();
    // With the induced flow on (the full model (57) here: (62)/(63) fly the linked body),
    // the wake starts at the tethered momentum solution and is advanced at every wingbeat
    // end as the linked runner does (danaus_dynamics::run::run_in_wake).
    let wake = resolved.start_wake()?;
    let body = match &wake {
        Some(w) => resolved.multibody_in_wake(w.induced().first().copied().unwrap_or_default())?,
        None => resolved.multibody()?,
    };
    let mass = resolved.insect.mass_model();
    let k = &resolved.kinematics;
    let kind = resolved.scenario.model;
    let t0 = resolved.scenario.initial.time;
    let t_end = *times.last().unwrap_or(&t0);
    let start = Instant::now();
    let mut failed = None;
    let stats = run_in_wake(&resolved.run(&body), wake.as_ref(), &times, &mut |d| {
        if failed.is_some() {
            return;
        }
        match convert_sample(d, k, &mass, kind) {
            Ok(s) => on_sample(&s),
            Err(e) => failed = Some(e),
        }
        if t_end > t0 {
            progress((d.t - t0) / (t_end - t0));
        }
    })?;
    if let Some(e) = failed {
        return Err(e);
    }
    Ok(RunStats {
        stats,
        wall_time: start.elapsed().as_secs_f64(),
    })
}

/// The wing Euler angles `[right, left]` of a state: for the free wings of (57) the
/// angles of the integrated attitudes (the inverse of eqs. (3), (6) with the stroke-plane
/// angle `beta`), for the prescribed models the laws' `prescribed`.
///
/// # Errors
/// [`Error::Simulation`] at `t` when an integrated wing attitude has no Euler angles (it
/// left the chart of eqs. (3), (6)).
pub(crate) fn wing_angles(
    model: ModelKind,
    t: f64,
    beta: f64,
    g: &Configuration,
    prescribed: [WingAngles; 2],
) -> Result<[WingAngles; 2]> {
    if model != ModelKind::Full {
        return Ok(prescribed);
    }
    let angles = |side: WingSide, q: &Mat3| {
        danaus_lie::wing::angles_from_attitude(side, beta, q).map_err(|e| Error::Simulation {
            t,
            message: format!("{side:?} wing angles of the integrated attitude (57): {e}"),
        })
    };
    Ok([
        angles(WingSide::Right, &g.q[0])?,
        angles(WingSide::Left, &g.q[1])?,
    ])
}

/// The facade's [`Sample`] at time `t` of the vehicle state `(g, xi)` with its
/// acceleration and derived outputs, the position offset by `x0` (a closed-loop wingbeat
/// integrates from `x = 0`), the wing angles `[right, left]` and the right wing's
/// flapping rate: the one conversion of [`simulate_streaming`] and the closed-loop
/// flights of `control::fly`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sample_of(
    t: f64,
    g: &Configuration,
    xi: &Velocity,
    acceleration: &Vec15,
    o: &DerivedOutputs,
    [right_wing, left_wing]: [WingAngles; 2],
    flapping_rate: f64,
    mass: &MassModel,
    x0: &Vec3,
) -> Sample {
    let acceleration = Vec3::new(acceleration[0], acceleration[1], acceleration[2]);
    let m = mass.total_mass();
    let aero_force = o.wing_force_inertial[0] + o.wing_force_inertial[1];
    let gravity = Vec3::new(0.0, 0.0, m * mass.gravity);
    Sample {
        t,
        position: g.x + x0,
        velocity: xi.x_dot,
        acceleration,
        attitude: g.r,
        angular_velocity: xi.omega,
        right_wing_attitude: g.q[0],
        left_wing_attitude: g.q[1],
        abdomen_attitude: g.q[2],
        right_wing,
        left_wing,
        flapping_rate,
        abdomen_pitch: pitch_about_e2(&g.q[2]),
        right_load: o.wing_loads[0],
        left_load: o.wing_loads[1],
        aero_force,
        coupling_force: m * acceleration - aero_force - gravity,
        joint_torques: o.joint_torques,
        joint_power: o.joint_power,
        kinetic_energy: o.kinetic_energy,
        right_aero_power: -o.wing_loads[0].moment.dot(&xi.omega_links[0]),
        left_aero_power: -o.wing_loads[1].moment.dot(&xi.omega_links[1]),
    }
}

fn convert_sample(
    d: &DynSample,
    k: &FlightKinematics,
    mass: &MassModel,
    model: ModelKind,
) -> Result<Sample> {
    let t = d.t;
    let [ra, rr, _] = k.wing_angles(WingSide::Right, t);
    let [la, _, _] = k.wing_angles(WingSide::Left, t);
    let wings = wing_angles(model, t, k.stroke_plane_angle(), &d.configuration, [ra, la])?;
    Ok(sample_of(
        t,
        &d.configuration,
        &d.velocity,
        &d.acceleration,
        &d.outputs,
        wings,
        rr.phi,
        mass,
        &Vec3::zeros(),
    ))
}

/// `true` when `r` is a rotation to `tol` (used by tests of recorded attitudes).
pub fn is_rotation(r: &Mat3, tol: f64) -> bool {
    so3::check_rotation(r, tol).is_ok()
}

/// The facade's [`Sample`] of a closed-loop sample of danaus-control's flight loop (the
/// same quantities as [`simulate`], one conversion [`sample_of`]): the wing angles of the modulated
/// kinematics, for (57) those of the integrated wing attitudes.
pub(crate) fn closed_loop_sample<const K: usize, const M: usize>(
    model: ModelKind,
    mass: &danaus_morphology::MassModel,
    s: &danaus_control::FlightSample<'_, K, M>,
) -> Result<Sample> {
    let tl = s.local_time;
    let e = s.evaluate()?;
    let o = s.plant.multibody().outputs(&e);
    let ([ra, rr, _], beta) = s.wing_angles(danaus_lie::WingSide::Right);
    let ([la, _, _], _) = s.wing_angles(danaus_lie::WingSide::Left);
    let g = &e.configuration;
    let t = s.t0 + tl;
    let wings = wing_angles(model, t, beta, g, [ra, la])?;
    Ok(sample_of(
        t,
        g,
        &e.velocity,
        &e.acceleration,
        &o,
        wings,
        rr.phi,
        mass,
        &s.x0,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_angles_invert_the_321_rotation() {
        let (roll, pitch, yaw) = (0.3, -0.4, 1.1);
        let r = so3::exp_axis(danaus_lie::Axis::Z, yaw)
            * so3::exp_axis(danaus_lie::Axis::Y, pitch)
            * so3::exp_axis(danaus_lie::Axis::X, roll);
        let e = euler_321(&r);
        assert!(
            (e[0] - roll).abs() < 1e-14
                && (e[1] - pitch).abs() < 1e-14
                && (e[2] - yaw).abs() < 1e-14
        );
    }
}
