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

use danaus_aero::WingLoad;
use danaus_dynamics::integrate::Stats;
use danaus_dynamics::simulate::Sample as DynSample;
use danaus_dynamics::{Configuration, DerivedOutputs, ModelKind, Vec15, Velocity, run};
use danaus_kinematics::FlightKinematics;
use danaus_lie::euler::pitch_about_e2;
use danaus_lie::{Mat3, Vec3, WingAngles, WingSide, so3};
use danaus_morphology::MassModel;

use crate::error::{Error, Result};
use crate::resolve::Resolved;
use crate::scenario::Scenario;

/// Everything recorded at one output time. Vectors in F_I unless the name says otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Thorax mass-centre position `x` (m, NED).
    pub position: Vec3,
    /// Thorax velocity `x_dot` (m/s, NED).
    pub velocity: Vec3,
    /// Thorax acceleration `x_ddot` (m/s^2, NED), from eq. (63).
    pub acceleration: Vec3,
    /// Thorax attitude `R` (F_B -> F_I).
    pub attitude: Mat3,
    /// Thorax angular velocity `Omega` (rad/s, F_B).
    pub angular_velocity: Vec3,
    /// Right-wing attitude relative to the thorax `Q_R` (F_R -> F_B), eq. (3).
    pub right_wing_attitude: Mat3,
    /// Left-wing attitude `Q_L` (F_L -> F_B), eq. (6).
    pub left_wing_attitude: Mat3,
    /// Abdomen attitude relative to the thorax `Q_A` (F_A -> F_B).
    pub abdomen_attitude: Mat3,
    /// Right-wing Euler angles `(phi_R, theta_R, psi_R)` (rad), eq. (3).
    pub right_wing: WingAngles,
    /// Left-wing Euler angles (rad), eq. (6).
    pub left_wing: WingAngles,
    /// Right-wing flapping rate `phi_R_dot` (rad/s): positive on the downstroke.
    pub flapping_rate: f64,
    /// Abdomen pitch relative to the thorax `theta_A` (rad).
    pub abdomen_pitch: f64,
    /// Aerodynamic load on the right wing (F_R, moments about its root).
    pub right_load: WingLoad,
    /// Aerodynamic load on the left wing (F_L, moments about its root).
    pub left_load: WingLoad,
    /// Total aerodynamic force `R sum_i Q_i F_i` (N, F_I), the right side of eq. (63).
    pub aero_force: Vec3,
    /// Inertial coupling force of the wings and abdomen on the thorax,
    /// `-sum_i (J_i12 Omega_dot + J_i13 Omega_i_dot + K_i12 Omega + K_i13 Omega_i)` of
    /// eq. (63) (N, F_I).
    pub coupling_force: Vec3,
    /// Joint torques `[tau_R, tau_L, tau_A]` (N m, F_B), eq. (61), from danaus-dynamics
    /// (zero for the embedded cross-check model).
    pub joint_torques: [Vec3; 3],
    /// Power each joint delivers, `tau_i . (Q_i Omega_i)` (W).
    pub joint_power: [f64; 3],
    /// Kinetic energy of the whole vehicle (J; 0 from the cross-check model, which does not
    /// compute it).
    pub kinetic_energy: f64,
    /// Aerodynamic power the right wing spends against the air, `-M_R . Omega_R` (W).
    pub right_aero_power: f64,
    /// Aerodynamic power the left wing spends against the air (W).
    pub left_aero_power: f64,
}

impl Sample {
    /// `true` on a downstroke (the flapping angle increasing toward the ventral side).
    pub fn is_downstroke(&self) -> bool {
        self.flapping_rate > 0.0
    }

    /// Thorax Euler angles `(roll, pitch, yaw)` (rad) of `R` (3-2-1, aerospace).
    pub fn euler_angles(&self) -> [f64; 3] {
        euler_321(&self.attitude)
    }
}

pub use danaus_lie::euler::euler_321;

/// A simulated trajectory: samples at the output times and the run's work statistics.
#[derive(Debug, Clone)]
pub struct Trajectory {
    /// Scenario name.
    pub name: String,
    /// The model integrated.
    pub model: ModelKind,
    /// Wingbeat frequency `f` (Hz).
    pub frequency: f64,
    /// The samples, at increasing times.
    pub samples: Vec<Sample>,
    /// Integrator statistics (RHS evaluations, steps).
    pub stats: Stats,
    /// Wall-clock time of the integration (s).
    pub wall_time: f64,
}

/// Mean forward speed and climb rate of a run, as danaus-dynamics' `WingbeatMeans`
/// defines them: the mean velocity is the displacement over the span divided by its
/// duration, the forward speed its component along the flight line `F_I x`, the climb
/// rate `-z` of it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FlightSummary {
    /// Mean speed along the flight line `F_I x` (m/s).
    pub forward_speed: f64,
    /// Mean climb rate `-dz/dt` (m/s, positive up).
    pub climb_rate: f64,
    /// Simulated span (s).
    pub duration: f64,
}

impl Trajectory {
    /// Mean forward speed and climb rate over the samples with `t >= t_from`: the
    /// displacement between the first and last such sample divided by the time between
    /// (zero when fewer than two samples remain). Over whole wingbeats this is
    /// `WingbeatMeans`' definition.
    pub fn summary_from(&self, t_from: f64) -> FlightSummary {
        let first = self.samples.iter().find(|s| s.t >= t_from - 1e-12);
        let (a, b) = match (first, self.samples.last()) {
            (Some(a), Some(b)) if b.t > a.t => (a, b),
            _ => {
                return FlightSummary {
                    forward_speed: 0.0,
                    climb_rate: 0.0,
                    duration: 0.0,
                };
            }
        };
        let dt = b.t - a.t;
        let d = b.position - a.position;
        FlightSummary {
            forward_speed: d.x / dt,
            climb_rate: -d.z / dt,
            duration: dt,
        }
    }

    /// [`Self::summary_from`] over the whole run.
    pub fn summary(&self) -> FlightSummary {
        self.summary_from(f64::NEG_INFINITY)
    }

    /// Final time (s).
    pub fn end_time(&self) -> f64 {
        self.samples.last().map(|s| s.t).unwrap_or(0.0)
    }
}

/// Progress callback: called with the fraction of the simulated span completed, in [0, 1].
pub type Progress<'a> = &'a mut dyn FnMut(f64);

/// What a streamed run reports besides its samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunStats {
    /// Integrator statistics (RHS evaluations, steps).
    pub stats: Stats,
    /// Wall-clock time of the integration (s).
    pub wall_time: f64,
}

/// Runs `scenario` and records the trajectory.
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
    let body = resolved.multibody()?;
    let mass = resolved.insect.mass_model();
    let k = &resolved.kinematics;
    let kind = resolved.scenario.model;
    let t0 = resolved.scenario.initial.time;
    let t_end = *times.last().unwrap_or(&t0);
    let start = Instant::now();
    let mut failed = None;
    let stats = run(&resolved.run(&body), &times, &mut |d| {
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
