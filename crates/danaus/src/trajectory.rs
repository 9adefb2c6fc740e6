//! What a run records: the [`Sample`] of every output time, the [`Trajectory`] they make,
//! its [`FlightSummary`], and what a streamed run reports ([`RunStats`], [`Progress`]).
//! Below the runs ([`crate::simulate`](mod@crate::simulate), [`crate::pairs`]) and the writers
//! ([`crate::output`]), which all take these plain types.

use danaus_aero::WingLoad;
use danaus_dynamics::ModelKind;
use danaus_dynamics::integrate::Stats;
use danaus_lie::{Mat3, Vec3, WingAngles};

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
