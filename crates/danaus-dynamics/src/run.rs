//! [`run`]: one run of a [`ModelKind`] from an [`InitialCondition`], streaming every
//! output sample to an observer as the integrator reaches it, and [`WingbeatMeans`], the
//! one definition of the wingbeat-averaged flight quantities.
//!
//! [`run_linked`] ([`linked`]) is the same for the linked body of every wing pair, (62) or
//! (63), in the free flight's wake ([`crate::wake::Wake`]); [`run_in_wake`] flies the
//! one-pair [`Multibody`] ((57), (62), (63)) in that wake, wingbeat by wingbeat as the
//! linked runner does (one flight for both, `wingbeats`).

use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use serde::{Deserialize, Serialize};

use crate::error::DynamicsError;
use crate::initial::{InitialCondition, StartState};
use crate::integrate::{
    IntegratorOptions, LieOde, RhsError, State, Stats, Tangent, integrate_observed,
};
use crate::joints::ComputedTorque;
use crate::kind::ModelKind;
use crate::models::{FullModel, Model, PrescribedThoraxModel, PrescribedWingsModel};
use crate::multibody::Multibody;
use crate::simulate::{Sample, sample};
use crate::wake::Wake;
use wingbeats::{InWake, Wingbeats, fly_wingbeats};

pub mod linked;
mod wingbeats;

pub use linked::{LinkedRun, LinkedSample, run_linked};

/// What one run integrates: the model kind, the body, the prescribed kinematics (joints
/// and, for (63) and the default start attitude, the thorax law), the initial condition
/// and the integrator options.
#[derive(Debug, Clone, Copy)]
pub struct Run<'a> {
    /// Which equations of motion.
    pub kind: ModelKind,
    /// The multibody model (mass model, aerodynamics, options).
    pub body: &'a Multibody,
    /// The prescribed kinematics.
    pub kinematics: &'a FlightKinematics,
    /// The start of the run.
    pub initial: &'a InitialCondition,
    /// The integrator.
    pub integrator: &'a IntegratorOptions,
}

/// Integrates `run` and hands the whole vehicle with its derived outputs at each of
/// `output_times` (non-decreasing, `>= initial.time`) to `observer`, in order, as the
/// integrator reaches it: nothing is stored. The full model (57) is driven by the computed
/// torques of (61) ([`ComputedTorque`]) that make the joints follow the kinematics.
///
/// ```
/// use danaus_dynamics::run::{Run, WingbeatAverager, run, wingbeat_times};
/// use danaus_dynamics::integrate::IntegratorOptions;
/// use danaus_dynamics::{DynamicsOptions, InitialCondition, ModelKind, Multibody};
/// use danaus_kinematics::FlightKinematics;
/// use danaus_morphology::Insect;
///
/// let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
/// let k = FlightKinematics::monarch_paper();
/// let initial = InitialCondition::default();
/// let spec = Run { kind: ModelKind::PrescribedThorax, body: &body, kinematics: &k,
///                  initial: &initial, integrator: &IntegratorOptions::default() };
/// let times = wingbeat_times(0.0, k.period(), 2, 16);
/// let mut means = WingbeatAverager::last_wingbeats(0.0, k.period(), 2, 1);
/// run(&spec, &times, &mut |s| means.observe(s))?;
/// let m = means.finish().unwrap();
/// assert!(m.forward_speed > 0.0); // it flies forward (+x, NED)
/// # Ok::<(), danaus_dynamics::DynamicsError>(())
/// ```
///
/// # Errors
/// A bad initial condition, the integration's error (it names the time and the cause), or
/// a failing evaluation at an output time (the first one; later samples are not
/// observed).
pub fn run(
    run: &Run<'_>,
    output_times: &[f64],
    observer: &mut dyn FnMut(&Sample),
) -> Result<Stats, DynamicsError> {
    run.initial.validate()?;
    let k = run.kinematics;
    let body = run.body.clone();
    let t0 = run.initial.time;
    match run.initial.start_state(run.kind, k)? {
        StartState::PrescribedThorax(y0) => {
            let model = PrescribedThoraxModel::new(body, k, k);
            observed(&model, t0, &y0, output_times, run.integrator, observer)
        }
        StartState::PrescribedWings(y0) => {
            let model = PrescribedWingsModel::new(body, k);
            observed(&model, t0, &y0, output_times, run.integrator, observer)
        }
        StartState::Full(y0) => {
            let model = FullModel::new(body.clone(), ComputedTorque::new(body, k));
            observed(&model, t0, &y0, output_times, run.integrator, observer)
        }
    }
}

/// [`run`] in the free flight's wake `wake` ([`Wake::start`] of the insect's one pair):
/// with a wake that updates ([`Wake::updates`]) the flight goes wingbeat by wingbeat, each
/// wingbeat with the pair's induced velocity of its start held (`F_B`,
/// [`Multibody::with_induced_flow`] on `run.body`), its mean pair force and free stream
/// gathered and the wake advanced at its end ([`Wake::end_wingbeat`]) exactly as the linked
/// runner ([`run_linked`]) does for (62)/(63): the one way (57) flies the wake. A frozen
/// wake is [`run`] with the start's induced velocity held; `None` is [`run`].
///
/// # Errors
/// As [`run`]; an induced flow the body refuses; [`DynamicsError::InvalidOption`] naming
/// `induced_flow` for a wake of another number of pairs than one.
pub fn run_in_wake(
    run: &Run<'_>,
    wake: Option<&Wake>,
    output_times: &[f64],
    observer: &mut dyn FnMut(&Sample),
) -> Result<Stats, DynamicsError> {
    let Some(wake) = wake else {
        return self::run(run, output_times, observer);
    };
    let one = |induced: Vec<Vec3>| match induced.as_slice() {
        [v] => Ok(*v),
        _ => Err(DynamicsError::InvalidOption {
            field: "induced_flow".into(),
            reason: format!(
                "the one-pair model flies one pair's wake, not {}",
                induced.len()
            ),
        }),
    };
    let held = run.body.clone().with_induced_flow(one(wake.induced())?)?;
    if !wake.updates() {
        return self::run(
            &Run {
                body: &held,
                ..*run
            },
            output_times,
            observer,
        );
    }
    run.initial.validate()?;
    let k = run.kinematics;
    let mut wake = wake.clone();
    let flight = Wingbeats {
        period: k.period(),
        t0: run.initial.time,
        times: output_times,
        options: run.integrator,
        wind: Vec3::from(run.body.options().wind),
    };
    let mut failed = None;
    let body_in = |induced: Vec<Vec3>| run.body.clone().with_induced_flow(one(induced)?);
    let stats = match run.initial.start_state(run.kind, k)? {
        StartState::PrescribedThorax(y0) => fly_wingbeats(
            &flight,
            &mut wake,
            &y0,
            &|v| Ok(OnePair(PrescribedThoraxModel::new(body_in(v)?, k, k))),
            &mut |_, s: Sample| observer(&s),
            &mut failed,
        ),
        StartState::PrescribedWings(y0) => fly_wingbeats(
            &flight,
            &mut wake,
            &y0,
            &|v| Ok(OnePair(PrescribedWingsModel::new(body_in(v)?, k))),
            &mut |_, s: Sample| observer(&s),
            &mut failed,
        ),
        StartState::Full(y0) => fly_wingbeats(
            &flight,
            &mut wake,
            &y0,
            &|v| {
                let body = body_in(v)?;
                Ok(OnePair(FullModel::new(
                    body.clone(),
                    ComputedTorque::new(body, k),
                )))
            },
            &mut |_, s: Sample| observer(&s),
            &mut failed,
        ),
    }?;
    match failed {
        Some(e) => Err(e),
        None => Ok(stats),
    }
}

/// A one-pair model flown in a wake ([`run_in_wake`]).
struct OnePair<O>(O);

impl<const K: usize, const M: usize, O: Model<K, M>> LieOde<K, M> for OnePair<O> {
    fn eval(&self, t: f64, y: &State<K, M>) -> Result<Tangent<K, M>, RhsError> {
        self.0.eval(t, y)
    }
}

impl<const K: usize, const M: usize, O: Model<K, M>> InWake<K, M> for OnePair<O> {
    type Evaluation = Sample;

    fn evaluate_at(&self, t: f64, y: &State<K, M>) -> Result<Sample, DynamicsError> {
        sample(&self.0, t, y)
    }

    fn add_air(&self, s: &Sample, wind: &Vec3, force: &mut [Vec3], free_stream: &mut Vec3) {
        let f = s.outputs.wing_force_body;
        force[0] += f[0] + f[1];
        *free_stream += s.configuration.r.tr_mul(&(wind - s.velocity.x_dot));
    }
}

fn observed<const K: usize, const M: usize, O: Model<K, M>>(
    model: &O,
    t0: f64,
    y0: &State<K, M>,
    times: &[f64],
    options: &IntegratorOptions,
    observer: &mut dyn FnMut(&Sample),
) -> Result<Stats, DynamicsError> {
    let mut failed: Option<DynamicsError> = None;
    let stats = integrate_observed(
        model,
        t0,
        y0,
        times,
        options,
        &mut |t: f64, y: &State<K, M>| {
            if failed.is_none() {
                match sample(model, t, y) {
                    Ok(s) => observer(&s),
                    Err(e) => failed = Some(e),
                }
            }
        },
    )?;
    match failed {
        Some(e) => Err(e),
        None => Ok(stats),
    }
}

/// `wingbeats * samples_per_wingbeat + 1` equally spaced output times over whole
/// wingbeats of period `period` from `t0`, both ends included, each computed directly
/// from its index (no accumulated round-off), so that `t0 + j T` is hit exactly.
pub fn wingbeat_times(
    t0: f64,
    period: f64,
    wingbeats: usize,
    samples_per_wingbeat: usize,
) -> Vec<f64> {
    let n = (wingbeats * samples_per_wingbeat).max(1);
    let span = wingbeats as f64 * period;
    (0..=n).map(|k| t0 + span * k as f64 / n as f64).collect()
}

/// The wingbeat-averaged flight quantities over whole wingbeats `[t_a, t_b]`, `t_b - t_a =
/// n T`. The one definition used by the facade, the abdomen study, the sweeps and the
/// Floquet forward run:
///
/// - mean velocity `v = (x(t_b) - x(t_a)) / (t_b - t_a)` (F_I, m/s): the displacement over
///   whole wingbeats, so the flapping oscillation cancels;
/// - forward speed `v_x`, along the flight line `F_I x` (the x axis of the NED frame, the
///   direction the recorded trial is aligned with);
/// - climb rate `-v_z` (NED: up is `-z`);
/// - mean joint powers `tau_i . (Q_i Omega_i)` (eq. 61) and mean aerodynamic powers
///   `-M_i . Omega_i` of each wing, the periodic-trapezoid mean of the uniform samples in
///   `[t_a, t_b)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WingbeatMeans {
    /// Start of the window `t_a` (s).
    pub from: f64,
    /// Its length `t_b - t_a` (s).
    pub duration: f64,
    /// Mean velocity (m/s, F_I, NED).
    pub mean_velocity: [f64; 3],
    /// Mean forward speed `v_x` (m/s).
    pub forward_speed: f64,
    /// Mean climb rate `-v_z` (m/s, positive up).
    pub climb_rate: f64,
    /// Mean joint powers `[right wing, left wing, abdomen]` (W).
    pub joint_power: [f64; 3],
    /// Mean aerodynamic power of `[right wing, left wing]` spent against the air (W).
    pub aero_power: [f64; 2],
}

impl WingbeatMeans {
    /// The total mean joint power (W).
    pub fn total_joint_power(&self) -> f64 {
        self.joint_power.iter().sum()
    }
}

/// Accumulates [`WingbeatMeans`] from samples as they stream out of [`run`]: samples before
/// `t_a` or after `t_b` are ignored, so it can observe a whole run.
#[derive(Debug, Clone)]
pub struct WingbeatAverager {
    t_a: f64,
    t_b: f64,
    tol: f64,
    x_a: Option<Vec3>,
    x_b: Option<Vec3>,
    joint: [f64; 3],
    aero: [f64; 2],
    count: usize,
}

impl WingbeatAverager {
    /// Averages over `[t_a, t_b]`; times within `1e-9 (t_b - t_a)` of an end count as on
    /// it.
    pub fn new(t_a: f64, t_b: f64) -> Self {
        Self {
            t_a,
            t_b,
            tol: 1e-9 * (t_b - t_a).abs(),
            x_a: None,
            x_b: None,
            joint: [0.0; 3],
            aero: [0.0; 2],
            count: 0,
        }
    }

    /// The last `average` of `wingbeats` whole wingbeats of period `period` from `t0`.
    pub fn last_wingbeats(t0: f64, period: f64, wingbeats: usize, average: usize) -> Self {
        let t_b = t0 + wingbeats as f64 * period;
        Self::new(t_b - average.min(wingbeats) as f64 * period, t_b)
    }

    /// Takes one sample (in increasing time).
    pub fn observe(&mut self, s: &Sample) {
        if s.t < self.t_a - self.tol || s.t > self.t_b + self.tol {
            return;
        }
        if self.x_a.is_none() {
            self.x_a = Some(s.configuration.x);
        }
        if s.t >= self.t_b - self.tol {
            self.x_b = Some(s.configuration.x);
            return;
        }
        for (p, q) in self.joint.iter_mut().zip(s.outputs.joint_power) {
            *p += q;
        }
        for (i, p) in self.aero.iter_mut().enumerate() {
            *p += -s.outputs.wing_loads[i]
                .moment
                .dot(&s.velocity.omega_links[i]);
        }
        self.count += 1;
    }

    /// The means, or `None` when the samples did not cover the window (no sample at
    /// `t_a`, none at `t_b`, or none in between).
    pub fn finish(&self) -> Option<WingbeatMeans> {
        let (a, b) = (self.x_a?, self.x_b?);
        let duration = self.t_b - self.t_a;
        if self.count == 0 || duration <= 0.0 {
            return None;
        }
        let v = (b - a) / duration;
        let n = self.count as f64;
        Some(WingbeatMeans {
            from: self.t_a,
            duration,
            mean_velocity: v.into(),
            forward_speed: v.x,
            climb_rate: -v.z,
            joint_power: self.joint.map(|p| p / n),
            aero_power: self.aero.map(|p| p / n),
        })
    }
}
