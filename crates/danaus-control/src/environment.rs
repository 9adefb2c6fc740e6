//! A learning environment on the wingbeat map of model (62): a batch of independent
//! flights about a trim, each stepped one wingbeat per action, for reinforcement learning
//! and policy search (the Gymnasium API of the Python package wraps it).
//!
//! - **Action**: the deviation `u = p - p*` of the control parameters from the trimmed
//!   ones, held over the wingbeat (the jump update of [`crate::fly_loop`]), clamped to the
//!   trim's bounds ([`Bounds::clamp`]); [`WingbeatEnvironments::action_bounds`] gives
//!   the box.
//! - **Observation**: the sensors of [`crate::estimation::sensors`] read at each
//!   wingbeat start against the trimmed start `z*` (velocity, body rates with the gyro's
//!   bias, attitude), with their seeded noise.
//! - **Reward**: `-(e^T e + u^T u)`, `e = z - z*` the true wingbeat-start error without
//!   the position (velocity m/s, rates rad/s, attitude rad: the order of
//!   [`crate::Controller::error`]) after the wingbeat and `u` the applied deviation: the
//!   stage cost of the discrete LQR with `Q = I`, `R = I`, so that on the linearised map
//!   the LQR law `u = -K e` is the optimal policy.
//! - **Termination**: a velocity error above [`DIVERGED_VELOCITY_MPS`], an attitude
//!   error above [`DIVERGED_ATTITUDE_RAD`] or an integration that fails (its reward
//!   `-`[`FAILURE_COST`], the state left where it was); **truncation** after
//!   `max_wingbeats`.
//!
//! The batch steps in parallel (rayon) and allocates nothing per wingbeat beyond the
//! integrator's output; a seed fixes a flight's start, its gyro bias and its sensor
//! noise.

use danaus_dynamics::Multibody;
use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use rayon::prelude::*;

use crate::error::{ControlError, Result};
use crate::estimation::sensors::{Layout, Noise, SensorOptions};
use crate::lqr::FLY_CONTROLS;
use crate::params::{Bounds, Parameter, Params};
use crate::plant::PrescribedWings;
use crate::sensitivity::{difference, flow, retract};
use crate::trim::Trim;

pub use crate::flight::{DIVERGED_ATTITUDE_DEG, DIVERGED_VELOCITY_MPS};
/// [`DIVERGED_ATTITUDE_DEG`] in radians.
pub const DIVERGED_ATTITUDE_RAD: f64 = DIVERGED_ATTITUDE_DEG.to_radians();
/// The cost of a wingbeat whose integration fails or leaves a non-finite state (so the
/// reward stays a finite number): that of an error at both divergence limits,
/// `DIVERGED_VELOCITY_MPS^2 + DIVERGED_ATTITUDE_RAD^2`.
pub const FAILURE_COST: f64 =
    DIVERGED_VELOCITY_MPS * DIVERGED_VELOCITY_MPS + DIVERGED_ATTITUDE_RAD * DIVERGED_ATTITUDE_RAD;
/// The most flights of one batch (beyond it a typo, not a batch).
pub const MAX_ENVIRONMENTS: usize = 100_000;

/// The options of a batch of environments. [`Default`] holds every field's default.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentOptions {
    /// The control parameters, one action component each, each once. Default
    /// [`FLY_CONTROLS`] (the controls of `danaus fly`).
    pub controls: Vec<Parameter>,
    /// Wingbeats before a flight is truncated, at least 1. Default 50.
    pub max_wingbeats: usize,
    /// The largest start perturbation per axis, each finite and non-negative: the start
    /// is the trimmed one retracted by a uniform draw in `[-a, a]` per axis, in the order
    /// velocity (m/s, F_I), angular velocity (rad/s, F_B), attitude `eta` (rad, F_B).
    /// Default 0.1 m/s forward, 0.05 m/s down, 1 rad/s pitch rate, 1 deg roll, 2 deg
    /// pitch (the start perturbation of `danaus fly`, as amplitudes).
    pub perturbation: [f64; 9],
    /// The sensors and their noise. Default [`SensorOptions::default`].
    pub sensors: SensorOptions,
}

impl Default for EnvironmentOptions {
    fn default() -> Self {
        Self {
            controls: FLY_CONTROLS.to_vec(),
            max_wingbeats: 50,
            perturbation: [
                0.1,
                0.0,
                0.05,
                0.0,
                1.0,
                0.0,
                1f64.to_radians(),
                2f64.to_radians(),
                0.0,
            ],
            sensors: SensorOptions::default(),
        }
    }
}

impl EnvironmentOptions {
    /// Checks the options: a non-empty control list without repeats, at least one
    /// wingbeat, finite non-negative amplitudes, the sensors' own checks.
    ///
    /// # Errors
    /// [`ControlError::InvalidInput`] naming the field.
    pub fn validate(&self) -> Result<()> {
        if self.controls.is_empty() {
            return Err(ControlError::invalid("controls", "no control parameter"));
        }
        for (i, c) in self.controls.iter().enumerate() {
            if self.controls[..i].contains(c) {
                return Err(ControlError::invalid(
                    "controls",
                    format!("{c} is listed twice"),
                ));
            }
        }
        if self.max_wingbeats == 0 {
            return Err(ControlError::invalid("max_wingbeats", "must be at least 1"));
        }
        if let Some(a) = self
            .perturbation
            .iter()
            .find(|a| !(a.is_finite() && **a >= 0.0))
        {
            return Err(ControlError::invalid(
                "perturbation",
                format!("{a} must be finite and non-negative"),
            ));
        }
        self.sensors.validate()
    }
}

/// One flight of the batch.
#[derive(Debug, Clone)]
struct Flight {
    y: State<1, 9>,
    noise: Noise,
    bias: Vec3,
    wingbeat: usize,
}

/// What a batch shares: the body, the trim, the bounds, the sensors.
struct Shared {
    body: Multibody,
    kinematics: FlightKinematics,
    start: State<1, 9>,
    params: Params,
    bounds: Bounds,
    integrator: IntegratorOptions,
    options: EnvironmentOptions,
    layout: Layout,
}

/// The outcome of one step of every flight, flight by flight (`observations` row-major,
/// [`WingbeatEnvironments::observation_size`] per flight).
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The observations at the new wingbeat starts.
    pub observations: Vec<f64>,
    /// `-(e^T e + u^T u)` per flight.
    pub rewards: Vec<f64>,
    /// Diverged (or its integration failed).
    pub terminated: Vec<bool>,
    /// Reached `max_wingbeats` without diverging.
    pub truncated: Vec<bool>,
}

/// A batch of model-(62) flights about a trim, stepped a wingbeat at a time (module
/// documentation).
pub struct WingbeatEnvironments {
    shared: Shared,
    flights: Vec<Flight>,
}

impl WingbeatEnvironments {
    /// `count` flights of `body` on `kinematics` about the (62) trim `trim` (its bounds
    /// `bounds`, its integrator `integrator`), each reset with seed `i` (call
    /// [`Self::reset`] to reseed).
    ///
    /// # Errors
    /// Invalid `options` or `bounds`; `count` outside `1..=`[`MAX_ENVIRONMENTS`]; sensors
    /// the model cannot carry.
    pub fn new(
        body: Multibody,
        kinematics: FlightKinematics,
        trim: &Trim<1, 9>,
        bounds: &Bounds,
        integrator: IntegratorOptions,
        options: EnvironmentOptions,
        count: usize,
    ) -> Result<Self> {
        options.validate()?;
        bounds.validate()?;
        if !(1..=MAX_ENVIRONMENTS).contains(&count) {
            return Err(ControlError::invalid(
                "num_envs",
                format!("{count} is not in [1, {MAX_ENVIRONMENTS}]"),
            ));
        }
        let layout = Layout::new::<1, 9>(&options.sensors)?;
        let shared = Shared {
            body,
            kinematics,
            start: trim.start,
            params: trim.params,
            bounds: *bounds,
            integrator,
            options,
            layout,
        };
        let flights = (0..count)
            .map(|i| shared.flight(i as u64))
            .collect::<Vec<_>>();
        Ok(Self { shared, flights })
    }

    /// The number of flights.
    pub fn len(&self) -> usize {
        self.flights.len()
    }

    /// Never: a batch holds at least one flight.
    pub fn is_empty(&self) -> bool {
        self.flights.is_empty()
    }

    /// The control parameters, one per action component.
    pub fn controls(&self) -> &[Parameter] {
        &self.shared.options.controls
    }

    /// Entries of one observation (three per sensor channel).
    pub fn observation_size(&self) -> usize {
        self.shared.layout.rows()
    }

    /// The box of an action: the trim's bounds minus `p*` on each control.
    pub fn action_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let s = &self.shared;
        let i = |c: &Parameter| c.index();
        let low = s
            .options
            .controls
            .iter()
            .map(|c| s.bounds.lower[i(c)] - s.params[i(c)]);
        let high = s
            .options
            .controls
            .iter()
            .map(|c| s.bounds.upper[i(c)] - s.params[i(c)]);
        (low.collect(), high.collect())
    }

    /// Restarts flight `i` from a start drawn with `seed` (the start, the gyro bias and
    /// the noise stream all follow from it) and returns its first observation.
    ///
    /// # Errors
    /// `i` out of range.
    pub fn reset(&mut self, i: usize, seed: u64) -> Result<Vec<f64>> {
        if i >= self.flights.len() {
            return Err(ControlError::invalid(
                "index",
                format!("{i} is not below {}", self.flights.len()),
            ));
        }
        self.flights[i] = self.shared.flight(seed);
        let f = &mut self.flights[i];
        Ok(self.shared.observe(f))
    }

    /// The true error `e = z - z*` of flight `i` (velocity, rates, attitude), what the
    /// reward weighs.
    ///
    /// # Panics
    /// `i` out of range.
    pub fn error(&self, i: usize) -> [f64; 9] {
        self.shared.error(&self.flights[i].y)
    }

    /// Steps every flight by one wingbeat with its action (`actions` row-major, one row
    /// of [`Self::controls`]`.len()` per flight), in parallel. A flight that terminated
    /// or was truncated steps on from where it is (reset it first to start over).
    ///
    /// # Errors
    /// An action array of the wrong length or with a non-finite entry (naming it).
    pub fn step(&mut self, actions: &[f64]) -> Result<Step> {
        let nc = self.shared.options.controls.len();
        if actions.len() != nc * self.flights.len() {
            return Err(ControlError::invalid(
                "actions",
                format!(
                    "{} entries, expected {} flights x {nc} controls",
                    actions.len(),
                    self.flights.len()
                ),
            ));
        }
        if let Some(k) = actions.iter().position(|a| !a.is_finite()) {
            return Err(ControlError::invalid(
                "actions",
                format!("entry {k} (flight {}) is not finite", k / nc),
            ));
        }
        let shared = &self.shared;
        let outcomes: Vec<(Vec<f64>, f64, bool, bool)> = self
            .flights
            .par_iter_mut()
            .zip(actions.par_chunks(nc))
            .map(|(f, a)| shared.step(f, a))
            .collect();
        let n = outcomes.len();
        let mut step = Step {
            observations: Vec::with_capacity(n * self.observation_size()),
            rewards: Vec::with_capacity(n),
            terminated: Vec::with_capacity(n),
            truncated: Vec::with_capacity(n),
        };
        for (obs, r, term, trunc) in outcomes {
            step.observations.extend(obs);
            step.rewards.push(r);
            step.terminated.push(term);
            step.truncated.push(trunc);
        }
        Ok(step)
    }
}

impl Shared {
    /// A flight from the trimmed start retracted by the draw of `seed`.
    fn flight(&self, seed: u64) -> Flight {
        let mut noise = Noise::new(seed);
        let a = &self.options.perturbation;
        let mut delta = [0.0; 12];
        for k in 0..9 {
            delta[3 + k] = a[k] * (2.0 * noise.uniform() - 1.0);
        }
        let bias = noise.vec3(self.options.sensors.rate_gyro.bias_std);
        let mut y = retract(&self.start, &delta);
        y.vector[0] = 0.0;
        y.vector[1] = 0.0;
        y.vector[2] = 0.0;
        Flight {
            y,
            noise,
            bias,
            wingbeat: 0,
        }
    }

    /// The sensors' reading of flight `f` now.
    fn observe(&self, f: &mut Flight) -> Vec<f64> {
        let m = self.layout.measure(
            &self.options.sensors,
            &f.y,
            &self.start,
            &Vec3::zeros(),
            &f.bias,
            &mut f.noise,
        );
        m.as_slice().to_vec()
    }

    /// `e = z - z*` without the position.
    fn error(&self, y: &State<1, 9>) -> [f64; 9] {
        let d = difference(&self.start, y);
        std::array::from_fn(|k| d[3 + k])
    }

    /// One wingbeat of flight `f` with the action `a`.
    fn step(&self, f: &mut Flight, a: &[f64]) -> (Vec<f64>, f64, bool, bool) {
        let mut p = self.params;
        for (c, u) in self.options.controls.iter().zip(a) {
            p[c.index()] += u;
        }
        let (p, _) = self.bounds.clamp(&p);
        let applied: f64 = self
            .options
            .controls
            .iter()
            .map(|c| (p[c.index()] - self.params[c.index()]).powi(2))
            .sum();
        let plant = PrescribedWings::new(&self.body, &self.kinematics);
        f.wingbeat += 1;
        let next = flow(&plant, &f.y, &p, &self.integrator);
        let mut terminated = true;
        let mut reward = -FAILURE_COST;
        if let Ok(mut y) = next {
            y.vector[0] = 0.0;
            y.vector[1] = 0.0;
            y.vector[2] = 0.0;
            let e = self.error(&y);
            let finite = e.iter().all(|x| x.is_finite());
            if finite {
                f.y = y;
                // `e` is (velocity, rates, attitude `log(R*^T R)`): the divergence test
                // reads its first and last three entries.
                let norm = |a: &[f64]| a.iter().map(|x| x * x).sum::<f64>().sqrt();
                terminated = !(norm(&e[..3]) <= DIVERGED_VELOCITY_MPS
                    && norm(&e[6..]).to_degrees() <= DIVERGED_ATTITUDE_DEG);
                reward = -(e.iter().map(|x| x * x).sum::<f64>() + applied);
            }
        }
        let truncated = !terminated && f.wingbeat >= self.options.max_wingbeats;
        let obs = self.observe(f);
        (obs, reward, terminated, truncated)
    }
}
