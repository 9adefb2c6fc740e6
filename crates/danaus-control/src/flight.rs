//! Closed-loop free flight of any plant ((62), (57), ...): at each wingbeat start the LQR
//! law `p = sat(p* - K e)` updates the kinematic parameters from the state error
//! `e = z - z*` (left-trivialised: `log(R*^T R)` for the attitude), then one wingbeat is
//! flown open loop ([`fly_plant`], the jump law on the true state, a thin call of the one
//! loop [`crate::estimation::fly_loop`]). Wind (F_I) may change between wingbeats,
//! through the dynamics' wind option; a Monte Carlo over perturbed starts runs in
//! parallel (rayon).

use std::ops::ControlFlow;

use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_dynamics::{DynamicsError, DynamicsOptions, Evaluation, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Vec3, WingAngles, WingSide};
use danaus_morphology::Insect;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::Serialize;

use crate::error::{ControlError, Result};
use crate::estimation::{Feedback, PlantSource, fly_loop};
use crate::params::{Bounds, Modulated, Parameter, Params};
use crate::plant::{Plant, PrescribedWings};
use crate::sensitivity::{difference, flow};
use crate::update::{Blended, BlendedPlant, Schedule, SmoothController, UpdateOptions};

mod report;

pub use report::{
    ClosedLoopReport, DIVERGED_ATTITUDE_DEG, DIVERGED_VELOCITY_MPS, SuccessTolerances,
};

/// What the controller measures of the air.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WindSensing {
    /// Nothing: the error uses the ground velocity, so an unseen wind acts as an airspeed
    /// error until the next update.
    #[default]
    Ground,
    /// The airspeed (as an insect's antennae sense the airflow): the velocity error is
    /// `(x_dot - w) - x_dot*`. A uniform wind enters the dynamics only through
    /// `x_dot - w` (the aerodynamic forces of eq. (17) use the velocity relative to the
    /// air; gravity and inertia do not see it), so the trimmed orbit flown at airspeed
    /// `x_dot*` is an exact orbit in a constant wind and the wind is fed forward exactly;
    /// the ground velocity then drifts by `w`.
    Airspeed,
}

/// The wingbeat-start feedback law `p = sat(p* - K (z - z*))`.
#[derive(Debug, Clone)]
pub struct Controller<const K: usize, const M: usize> {
    /// The trimmed start state `z*` (its position is ignored).
    pub start: State<K, M>,
    /// The trimmed parameters `p*`.
    pub params: Params,
    /// The control parameters (columns of `B`, rows of the gain).
    pub controls: Vec<Parameter>,
    /// The gain `K` (`m x n`).
    pub gain: DMatrix<f64>,
    /// The saturation bounds.
    pub bounds: Bounds,
    /// What the law measures of the air.
    pub sensing: WindSensing,
}

impl<const K: usize, const M: usize> Controller<K, M> {
    /// The state error `e = z - z*` (without the position).
    pub fn error(&self, y: &State<K, M>) -> DVector<f64> {
        let d = difference(&self.start, y);
        d.rows(3, d.len() - 3).into_owned()
    }

    /// The commanded parameters at the wingbeat start `y` and whether the bounds clipped
    /// them.
    pub fn command(&self, y: &State<K, M>) -> (Params, bool) {
        self.command_from_error(&self.error(y))
    }

    /// The commanded parameters at the wingbeat start `y` in the wind `wind` (F_I, m/s):
    /// with [`WindSensing::Airspeed`] the velocity error is taken relative to the air.
    pub fn command_in_wind(&self, y: &State<K, M>, wind: &Vec3) -> (Params, bool) {
        let mut e = self.error(y);
        if self.sensing == WindSensing::Airspeed {
            for a in 0..3 {
                e[a] -= wind[a];
            }
        }
        self.command_from_error(&e)
    }

    /// The command `sat(p* - K e)` for the error `e`.
    pub(crate) fn command_from_error(&self, e: &DVector<f64>) -> (Params, bool) {
        let u = -(&self.gain * e);
        let mut p = self.params;
        for (c, v) in self.controls.iter().zip(u.iter()) {
            p[c.index()] += v;
        }
        self.bounds.clamp(&p)
    }

    /// One wingbeat of the closed loop from `y` (position reset to zero): the
    /// closed-loop Poincare map.
    ///
    /// # Errors
    /// The integration's error.
    pub fn closed_loop_map<P: Plant<K, M> + ?Sized>(
        &self,
        plant: &P,
        y: &State<K, M>,
        integrator: &IntegratorOptions,
    ) -> Result<State<K, M>> {
        let mut y0 = *y;
        y0.vector[0] = 0.0;
        y0.vector[1] = 0.0;
        y0.vector[2] = 0.0;
        let (p, _) = self.command(&y0);
        let mut out = flow(plant, &y0, &p, integrator)?;
        out.vector[0] = 0.0;
        out.vector[1] = 0.0;
        out.vector[2] = 0.0;
        Ok(out)
    }
}

/// One wingbeat of a closed-loop flight.
#[derive(Debug, Clone, Serialize)]
pub struct WingbeatLog {
    /// `|x_dot - x_dot*|` at the wingbeat start (m/s): the ground-velocity error.
    pub velocity_error: f64,
    /// `|x_dot - w - x_dot*|` at the wingbeat start with this wingbeat's wind `w` (m/s):
    /// the airspeed error.
    pub airspeed_error: f64,
    /// The attitude error `|log(R*^T R)|` at the wingbeat start (deg).
    pub attitude_error_deg: f64,
    /// `|Omega - Omega*|` at the wingbeat start (rad/s).
    pub angular_velocity_error: f64,
    /// The parameters flown in this wingbeat.
    pub params: Vec<f64>,
    /// Whether the bounds clipped the command.
    pub saturated: bool,
    /// The wind (F_I, m/s) in this wingbeat.
    pub wind: [f64; 3],
}

/// A sample inside a closed-loop wingbeat, handed to [`FlightObserver::sample`].
pub struct FlightSample<'a, const K: usize, const M: usize> {
    /// The plant flown in this wingbeat (in this wingbeat's wind).
    pub plant: &'a dyn Plant<K, M>,
    /// The same plant along a schedule, when the loop was given one
    /// ([`crate::estimation::PlantSource::Blended`]).
    pub blended: Option<&'a dyn BlendedPlant<K, M>>,
    /// The parameters flown in this wingbeat (`p_k`; during a blend the parameters at the
    /// local time are `schedule.params(local_time).0`).
    pub params: &'a Params,
    /// The wingbeat's schedule from `p_{k-1}` to `p_k` (a jump: `p_k` from the start).
    pub schedule: &'a Schedule,
    /// The wingbeat index.
    pub wingbeat: usize,
    /// The wingbeat's start time (s).
    pub t0: f64,
    /// The local time within the wingbeat (s, from 0 to `T(p)`).
    pub local_time: f64,
    /// The state at the local time, its position relative to `x0`.
    pub state: &'a State<K, M>,
    /// The position at the wingbeat start (m, F_I).
    pub x0: Vec3,
}

impl<const K: usize, const M: usize> FlightSample<'_, K, M> {
    /// The whole vehicle state at the sample: [`Plant::evaluate`] at `p_k` for a jump,
    /// [`BlendedPlant::evaluate_blended`] along the schedule otherwise.
    ///
    /// # Errors
    /// The dynamics' error; a blend observed without a blended plant.
    pub fn evaluate(&self) -> Result<Evaluation, DynamicsError> {
        match self.blended {
            Some(b) if !self.schedule.is_jump() => {
                b.evaluate_blended(self.local_time, self.state, self.schedule)
            }
            _ => self
                .plant
                .evaluate(self.local_time, self.state, self.params),
        }
    }

    /// One wing's Euler angles with their rates and accelerations and the stroke-plane
    /// angle (rad) at the sample: [`Modulated`] at `p_k` for a jump, [`Blended`] along the
    /// schedule otherwise (the kinematics the wingbeat flies).
    pub fn wing_angles(&self, side: WingSide) -> ([WingAngles; 3], f64) {
        let k = self.plant.kinematics();
        if self.schedule.is_jump() {
            let m = Modulated::new(k, *self.params);
            (m.wing_angles(side, self.local_time), m.stroke_plane_angle())
        } else {
            let (a, beta) = Blended::new(k, *self.schedule).wing_angles(side, self.local_time);
            (a, beta[0])
        }
    }
}

/// What a closed-loop flight tells its observer. Every method has a default that does
/// nothing; `()` observes nothing.
pub trait FlightObserver<const K: usize, const M: usize> {
    /// Samples per wingbeat for [`FlightObserver::sample`] (0: none): local times
    /// `T(p) i / n`, `i = 0..n`; the end time only in the last wingbeat (it is the next
    /// wingbeat's start).
    fn samples_per_wingbeat(&self) -> usize {
        0
    }

    /// The start of wingbeat `k` at time `t0` in state `y` (position carried on), with
    /// the law's log, before it is flown; `Break` stops the flight there.
    fn wingbeat(
        &mut self,
        _k: usize,
        _t0: f64,
        _y: &State<K, M>,
        _log: &WingbeatLog,
    ) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }

    /// What the law of wingbeat `k` is fed, before [`FlightObserver::wingbeat`]: the
    /// true `(e_k, b)` (`b` the gyro bias), the estimate the law uses and the filter's
    /// covariance of it (with [`crate::Feedback::State`]: the truth and zero).
    fn feedback(
        &mut self,
        _k: usize,
        _truth: &DVector<f64>,
        _estimate: &DVector<f64>,
        _covariance: &DMatrix<f64>,
    ) {
    }

    /// A sample inside a wingbeat; `Break` stops the flight after this wingbeat.
    fn sample(&mut self, _s: &FlightSample<'_, K, M>) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

impl<const K: usize, const M: usize> FlightObserver<K, M> for () {}

/// A flown closed loop ([`fly_loop`], [`fly_plant`]).
#[derive(Debug, Clone)]
pub struct Flown<const K: usize, const M: usize> {
    /// One log per wingbeat flown.
    pub log: Vec<WingbeatLog>,
    /// The true `(e_k, b)` at each wingbeat start flown (`b`: the gyro bias, zero without
    /// estimation; the velocity relative to the air when the law senses the airspeed).
    pub errors: Vec<DVector<f64>>,
    /// The estimates of `(e_k, b)` the law used (the true ones with [`Feedback::State`]).
    pub estimates: Vec<DVector<f64>>,
    /// The filter's covariances of the estimates (zero with [`Feedback::State`]).
    pub covariances: Vec<DMatrix<f64>>,
    /// The motion-capture frames, if it records.
    pub mocap: Vec<crate::estimation::MocapFrame>,
    /// The state after the last wingbeat flown (position carried on).
    pub end: State<K, M>,
    /// Its time (s).
    pub time: f64,
    /// The wingbeat at which the observer stopped the flight, if it did.
    pub stopped_at: Option<usize>,
}

/// The plant of a flight on the body of one wind and the kinematics: e.g.
/// `&|b, k| Box::new(PrescribedWings::new(b, k))` or `&|b, k| Box::new(FullPlant::new(b, k))`.
pub type PlantOn<const K: usize, const M: usize> =
    dyn for<'b> Fn(&'b Multibody, &'b FlightKinematics) -> Box<dyn Plant<K, M> + 'b> + Sync;

/// The log of the wingbeat start `y` (true state) in the wind `w` with the command `p`.
pub(crate) fn log_entry<const K: usize, const M: usize>(
    controller: &Controller<K, M>,
    y: &State<K, M>,
    w: &Vec3,
    p: &Params,
    saturated: bool,
) -> WingbeatLog {
    let e = controller.error(y);
    // Error layout (see `sensitivity`): the vector part without x, then the attitudes.
    let v = e.fixed_rows::<3>(0).into_owned();
    WingbeatLog {
        velocity_error: v.norm(),
        airspeed_error: (v - w).norm(),
        attitude_error_deg: if K > 0 {
            e.rows(M - 3, 3).norm().to_degrees()
        } else {
            0.0
        },
        angular_velocity_error: if K > 0 { e.rows(3, 3).norm() } else { 0.0 },
        params: p.as_slice().to_vec(),
        saturated,
        wind: [w.x, w.y, w.z],
    }
}

/// The closed loop of the jump law on the true state: flies `wingbeats` wingbeats of the
/// plant that `plant` builds from `kinematics` on the body in the wind `wind(k, t0)` (F_I,
/// m/s, wingbeat `k` starting at `t0`), under `controller` from `y0`. At each wingbeat
/// start the law `p = sat(p* - K e)` is evaluated (seen in the wind as its
/// [`WindSensing`] says), the observer is told, and the wingbeat is integrated with `p`
/// held, its samples streamed to the observer. Works for any [`Plant`]: (62), (57)
/// ([`crate::FullPlant`]), or (63).
///
/// This is [`fly_loop`], the one closed-loop loop, with [`UpdateOptions::JUMP`], no
/// memory of the previous command (`K_u = 0`) and [`Feedback::State`].
///
/// ```
/// use danaus_control::{Bounds, Controller, Parameter, Params, PrescribedThorax, WindSensing};
/// use danaus_control::{flow, fly_plant};
/// use danaus_dynamics::integrate::IntegratorOptions;
/// use danaus_dynamics::{DynamicsOptions, Multibody};
/// use danaus_kinematics::FlightKinematics;
/// use danaus_lie::Vec3;
/// use danaus_morphology::Insect;
/// use nalgebra::DMatrix;
///
/// let (insect, options) = (Insect::monarch(), DynamicsOptions::default());
/// let k = FlightKinematics::monarch_paper();
/// let y0 = PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
/// // The law p = p* - K (z - z*) on the stroke amplitude, with K = 0: the open loop.
/// // (63) has the error z - z* = x_dot - x_dot* (3 rows).
/// let law = Controller {
///     start: y0,
///     params: Params::zeros(),
///     controls: vec![Parameter::StrokeAmplitude],
///     gain: DMatrix::zeros(1, 3),
///     bounds: Bounds::default(),
///     sensing: WindSensing::Ground,
/// };
/// let opts = IntegratorOptions::adaptive(1e-8, 1e-10);
/// let plant: &danaus_control::PlantOn<0, 6> = &|b, k| Box::new(PrescribedThorax::new(b, k));
/// let flown = fly_plant(&insect, &options, &k, plant, &law, &y0, 1, &|_, _| Vec3::zeros(),
///                       &opts, &mut ())?;
/// // One wingbeat at the nominal parameters: the flow of the plant itself.
/// let body = Multibody::new(&insect, options)?;
/// let end = flow(&PrescribedThorax::new(&body, &k), &y0, &Params::zeros(), &opts)?;
/// assert_eq!(flown.log.len(), 1);
/// assert!((flown.end.vector - end.vector).norm() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// A body that cannot be built or a failing integration, naming the wingbeat.
#[allow(clippy::too_many_arguments)]
pub fn fly_plant<const K: usize, const M: usize>(
    insect: &Insect,
    options: &DynamicsOptions,
    kinematics: &FlightKinematics,
    plant: &PlantOn<K, M>,
    controller: &Controller<K, M>,
    y0: &State<K, M>,
    wingbeats: usize,
    wind: &(dyn Fn(usize, f64) -> Vec3 + Sync),
    integrator: &IntegratorOptions,
    observer: &mut dyn FlightObserver<K, M>,
) -> Result<Flown<K, M>> {
    let m = controller.controls.len();
    let law = SmoothController {
        law: controller.clone(),
        previous_gain: DMatrix::zeros(m, m),
        update: UpdateOptions::JUMP,
    };
    fly_loop(
        insect,
        options,
        kinematics,
        PlantSource::Fixed(plant),
        &law,
        Feedback::State,
        y0,
        wingbeats,
        wind,
        integrator,
        observer,
    )
}

/// Flies `wingbeats` wingbeats of (62) under `controller` from `y0`, with the wind
/// `wind(k)` (F_I, m/s) in wingbeat `k` (seen by the law as its [`WindSensing`] says):
/// [`fly_plant`] with [`PrescribedWings`] and no observer.
///
/// # Errors
/// A body that cannot be built or a failing integration (naming the wingbeat).
#[allow(clippy::too_many_arguments)]
pub fn fly(
    insect: &Insect,
    options: &DynamicsOptions,
    kinematics: &FlightKinematics,
    controller: &Controller<1, 9>,
    y0: &State<1, 9>,
    wingbeats: usize,
    wind: &(dyn Fn(usize) -> Vec3 + Sync),
    integrator: &IntegratorOptions,
) -> Result<Vec<WingbeatLog>> {
    let flown = fly_plant(
        insect,
        options,
        kinematics,
        &|b, k| Box::new(PrescribedWings::new(b, k)),
        controller,
        y0,
        wingbeats,
        &|k, _| wind(k),
        integrator,
        &mut (),
    )?;
    Ok(flown.log)
}

/// The outcome of a Monte Carlo over perturbed starts.
#[derive(Debug, Clone, Serialize)]
pub struct MonteCarlo {
    /// Runs.
    pub runs: usize,
    /// Fraction of runs whose final velocity error is below the threshold.
    pub success_rate: f64,
    /// The largest final velocity error (m/s); failed integrations count as infinite.
    pub worst_final_velocity_error: f64,
}

/// A deterministic uniform sample in `[-1, 1]` (SplitMix64 of `seed`): the Monte Carlo
/// perturbations, here and in the facade's sharded Monte Carlo, so that a run's draw
/// depends only on its index (not part of the paper).
pub fn uniform(seed: u64) -> f64 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// The draw of Monte Carlo run `r`: nine uniform samples in `[-1, 1]`,
/// [`uniform`]`(16 r + i)`, in the order of the velocity (F_I), the angular velocity (F_B)
/// and the attitude tangent `eta` (F_B), three axes each. A run's draw depends on its
/// index alone, so the runs can be split into shards and merged.
pub fn monte_carlo_draw(r: usize) -> [f64; 9] {
    std::array::from_fn(|i| uniform(r as u64 * 16 + i as u64))
}

/// The Monte Carlo loop: `fly_one(r, draw)` for each run index of `runs`, with
/// [`monte_carlo_draw`]`(r)`, in parallel (rayon), the results in the order of `runs`;
/// the first error stops it. [`monte_carlo`] and the facade's sharded Monte Carlo both fly
/// their runs through it.
///
/// # Errors
/// The first error of `fly_one`.
pub fn monte_carlo_runs<T: Send, E: Send, F>(
    runs: &[usize],
    fly_one: &F,
) -> std::result::Result<Vec<T>, E>
where
    F: Fn(usize, &[f64; 9]) -> std::result::Result<T, E> + Sync,
{
    runs.par_iter()
        .map(|&r| fly_one(r, &monte_carlo_draw(r)))
        .collect()
}

/// `runs` closed-loop flights of `wingbeats` wingbeats (no wind) from the trim perturbed
/// by uniform errors of up to `dv` (m/s, each velocity axis), `deta` (rad, each attitude
/// axis) and `domega` (rad/s, each angular-velocity axis), in parallel; a run succeeds
/// when its final velocity error is below `threshold`.
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo(
    insect: &Insect,
    options: &DynamicsOptions,
    kinematics: &FlightKinematics,
    controller: &Controller<1, 9>,
    runs: usize,
    wingbeats: usize,
    [dv, deta, domega]: [f64; 3],
    threshold: f64,
    integrator: &IntegratorOptions,
) -> MonteCarlo {
    let all: Vec<usize> = (0..runs).collect();
    let finals = monte_carlo_runs(&all, &|_, u| {
        let mut d = [0.0; 12];
        for a in 0..3 {
            d[3 + a] = dv * u[a];
            d[6 + a] = domega * u[3 + a];
            d[9 + a] = deta * u[6 + a];
        }
        let y0 = crate::sensitivity::retract(&controller.start, &d);
        Ok::<f64, std::convert::Infallible>(
            fly(
                insect,
                options,
                kinematics,
                controller,
                &y0,
                wingbeats,
                &|_| Vec3::zeros(),
                integrator,
            )
            .map(|log| log.last().map_or(0.0, |l| l.velocity_error))
            .unwrap_or(f64::INFINITY),
        )
    });
    let finals = match finals {
        Ok(f) => f,
        Err(never) => match never {},
    };
    let ok = finals.iter().filter(|e| **e < threshold).count();
    MonteCarlo {
        runs,
        success_rate: if runs == 0 {
            0.0
        } else {
            ok as f64 / runs as f64
        },
        worst_final_velocity_error: finals.iter().copied().fold(0.0, f64::max),
    }
}

/// The body of a wingbeat's wind: built once per wind and kept while the wind stays the
/// same (the flight loops' one cache).
pub(crate) struct WindBodies<'a> {
    insect: &'a Insect,
    kinematics: &'a FlightKinematics,
    options: &'a DynamicsOptions,
    current: Option<(Vec3, Multibody)>,
}

impl<'a> WindBodies<'a> {
    /// No body built yet; each is [`Multibody::for_flight`] of `insect` on `kinematics`.
    pub(crate) fn new(
        insect: &'a Insect,
        kinematics: &'a FlightKinematics,
        options: &'a DynamicsOptions,
    ) -> Self {
        Self {
            insect,
            kinematics,
            options,
            current: None,
        }
    }

    /// The body in the wind `w` for wingbeat `k` (rebuilt when `w` changed).
    ///
    /// # Errors
    /// The dynamics' error naming the wingbeat and the wind.
    pub(crate) fn at(&mut self, k: usize, w: Vec3) -> Result<&Multibody> {
        if self.current.as_ref().is_none_or(|(cw, _)| *cw != w) {
            let mut o = self.options.clone();
            o.wind = [w.x, w.y, w.z];
            let body = Multibody::for_flight(self.insect, self.kinematics, o)
                .map_err(|e| ControlError::dynamics(format!("wingbeat {k}: wind {w:?}"), e))?;
            self.current = Some((w, body));
        }
        Ok(&self.current.as_ref().expect("built above").1)
    }
}
