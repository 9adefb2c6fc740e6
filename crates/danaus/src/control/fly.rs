//! `danaus fly` as a library: the closed-loop flight of model (62) at a trim, with the
//! LQR of danaus-control (`p = sat(p* - K e)` at each wingbeat start) or without control
//! (`p = p*`), from a perturbed start, optionally in a gust. Each wingbeat is integrated
//! with the law's parameters held; the samples inside it go to a callback (the
//! command line streams them into `trajectory.csv` and `trajectory.mcap`), the wingbeat
//! starts into [`WingbeatRecord`]s, the summary into danaus-control's
//! [`ClosedLoopReport`] (`closed_loop.json`).

use danaus_control::plant::AtParams;
use danaus_control::sensitivity::retract;
use danaus_control::{
    ClosedLoopReport, Controller as Law, Parameter, Plant, PrescribedWings, WindSensing,
    WingbeatLog, linearise, lqr,
};
use danaus_dynamics::integrate::{State, integrate_observed};
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_lie::{Vec3, WingSide};
use nalgebra::DMatrix;
use serde::Serialize;

use crate::control::perturb::{Gust, Perturbation};
use crate::control::trim::{Trimmed, TrimmedState};
use crate::error::{Error, Result};
use crate::resolve::Resolved;
use crate::simulate::{Sample, euler_321};

/// The control parameters of the LQR: the symmetric stroke amplitude, mean stroke and
/// pitch offset and their three left-right differences (`docs/control.md`: controllable,
/// rank 9 of 9, at the (62) forward-flight trim).
pub const FLY_CONTROLS: [Parameter; 6] = [
    Parameter::StrokeAmplitude,
    Parameter::MeanStroke,
    Parameter::PitchOffset,
    Parameter::StrokeAmplitudeDifference,
    Parameter::MeanStrokeDifference,
    Parameter::PitchOffsetDifference,
];

/// A flight whose wingbeat-start velocity error exceeds this (m/s, several times the
/// flight speed) or whose attitude error exceeds [`DIVERGED_ATTITUDE_DEG`] has diverged
/// (tumbled): it is stopped there.
pub const DIVERGED_VELOCITY_MPS: f64 = 5.0;
/// See [`DIVERGED_VELOCITY_MPS`] (deg).
pub const DIVERGED_ATTITUDE_DEG: f64 = 90.0;

/// The feedback of `--controller`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Controller {
    /// The discrete LQR on [`FLY_CONTROLS`] with `Q = I_9`, `R = I_6`.
    Lqr,
    /// None: every wingbeat flies the trimmed parameters `p*` (open loop).
    None,
}

impl Controller {
    /// The command-line name: `lqr` or `none`.
    pub fn name(self) -> &'static str {
        match self {
            Controller::Lqr => "lqr",
            Controller::None => "none",
        }
    }
}

/// A closed-loop flight as the command line asks for it.
#[derive(Debug, Clone, PartialEq)]
pub struct FlyRequest {
    /// The feedback.
    pub controller: Controller,
    /// Wingbeats to fly.
    pub wingbeats: usize,
    /// The start: the trimmed wingbeat start perturbed by this.
    pub perturbation: Perturbation,
    /// A gust on top of the scenario's `[dynamics] wind`.
    pub gust: Option<Gust>,
    /// What the law measures of the air.
    pub sensing: WindSensing,
    /// Success: the RMS velocity error over the last ten wingbeats below this (m/s).
    pub success_velocity_mps: f64,
    /// Samples per wingbeat handed to the sample callback (0: none).
    pub samples_per_wingbeat: usize,
}

/// One wingbeat start of the flight.
#[derive(Debug, Clone)]
pub struct WingbeatRecord {
    /// The wingbeat index.
    pub wingbeat: usize,
    /// Its start time (s).
    pub t: f64,
    /// Thorax velocity `x_dot` at the start (m/s, F_I).
    pub velocity: Vec3,
    /// Thorax 3-2-1 Euler angles `(roll, pitch, yaw)` at the start (rad).
    pub euler: [f64; 3],
    /// Thorax angular velocity at the start (rad/s, F_B).
    pub angular_velocity: Vec3,
    /// danaus-control's log of the wingbeat (errors, parameters flown, wind).
    pub log: WingbeatLog,
}

/// A flown closed loop.
#[derive(Debug, Clone)]
pub struct Flight {
    /// Every wingbeat start flown.
    pub records: Vec<WingbeatRecord>,
    /// `closed_loop.json`.
    pub report: FlightReport,
    /// The trimmed wingbeat start's velocity (m/s, F_I) and Euler angles (rad).
    pub target_velocity: Vec3,
    /// See [`Self::target_velocity`].
    pub target_euler: [f64; 3],
    /// The trimmed parameters `p*` ([`danaus_control::Parameter::ALL`] order).
    pub trim_params: Vec<f64>,
}

/// `closed_loop.json`: danaus-control's [`ClosedLoopReport`] and the flight's settings.
#[derive(Debug, Clone, Serialize)]
pub struct FlightReport {
    /// danaus-control's summary (`success` is also false for a diverged flight).
    #[serde(flatten)]
    pub closed_loop: ClosedLoopReport,
    /// The feedback flown.
    pub controller: Controller,
    /// What the law measured of the air; with `airspeed` the velocity errors of this
    /// report are the airspeed's `|x_dot - w - x_dot*|`.
    pub wind_sensing: WindSensing,
    /// Wingbeats asked for.
    pub wingbeats: usize,
    /// Wingbeats flown (fewer when the flight diverged).
    pub wingbeats_flown: usize,
    /// Why the flight stopped early, if it did.
    pub diverged: Option<String>,
    /// `|x_dot - x_dot*|` (airspeed sensing: `|x_dot - w - x_dot*|`) after the last
    /// wingbeat flown (m/s).
    pub final_velocity_error_mps: f64,
    /// The success threshold (m/s).
    pub success_velocity_mps: f64,
    /// The target: the trimmed wingbeat start's velocity (m/s, F_I NED).
    pub target_velocity_mps: [f64; 3],
    /// The target's 3-2-1 Euler angles `(roll, pitch, yaw)` (deg).
    pub target_attitude_deg: [f64; 3],
    /// Wall time of the flight (s).
    pub wall_time_s: f64,
}

/// The (62) trim of `trimmed`, or an error naming the model.
fn thorax_trim(trimmed: &Trimmed) -> Result<&danaus_control::Trim<1, 9>> {
    match &trimmed.state {
        TrimmedState::Thorax(t) => Ok(t),
        TrimmedState::Position(_) => Err(Error::Invalid(
            "fly: danaus-control flies the closed loop of model (62) only; use --model thorax \
             (the scenario's model (63) has no attitude to stabilise)"
                .into(),
        )),
    }
}

/// The feedback law at the trim and the moduli of its closed-loop multipliers (for
/// [`Controller::None`], the open-loop ones).
///
/// # Errors
/// A trim of (63); danaus-control's linearisation and Riccati errors.
pub fn design(trimmed: &Trimmed, controller: Controller) -> Result<(Law<1, 9>, Vec<f64>)> {
    let t = thorax_trim(trimmed)?;
    let lin = linearise(&t.sensitivity, &FLY_CONTROLS)?;
    let (gain, moduli) = match controller {
        Controller::Lqr => {
            let d = lqr(
                &lin,
                &DMatrix::identity(9, 9),
                &DMatrix::identity(FLY_CONTROLS.len(), FLY_CONTROLS.len()),
            )?;
            let m = d
                .closed_loop_multipliers
                .iter()
                .map(|m| m.modulus())
                .collect();
            (d.gain, m)
        }
        Controller::None => (
            DMatrix::zeros(FLY_CONTROLS.len(), 9),
            lin.open_loop_multipliers
                .iter()
                .map(|m| m.modulus())
                .collect(),
        ),
    };
    let law = Law {
        start: t.start,
        params: t.params,
        controls: FLY_CONTROLS.to_vec(),
        gain,
        bounds: trimmed.spec.bounds,
        sensing: WindSensing::Ground,
    };
    Ok((law, moduli))
}

/// Flies `request` at the trim `trimmed` of the resolved scenario: the law of [`design`],
/// `request.samples_per_wingbeat` samples per wingbeat to `on_sample` (the last wingbeat
/// also its end), `progress` with the fraction of wingbeats done. A flight that diverges
/// ([`DIVERGED_VELOCITY_MPS`], [`DIVERGED_ATTITUDE_DEG`], a failing integration) stops
/// there and is reported, not an error.
///
/// # Errors
/// A trim of (63), the design's errors, a body that cannot be built in the wind, a
/// sample that cannot be evaluated.
pub fn fly_trimmed(
    resolved: &Resolved,
    trimmed: &Trimmed,
    request: &FlyRequest,
    on_sample: &mut dyn FnMut(&Sample),
    progress: &mut dyn FnMut(f64),
) -> Result<Flight> {
    let clock = std::time::Instant::now();
    let t = thorax_trim(trimmed)?;
    let (mut law, moduli) = design(trimmed, request.controller)?;
    law.sensing = request.sensing;
    let integrator = trimmed.spec.integrator;
    let base_wind = Vec3::from(resolved.dynamics().wind);
    let mass = resolved.insect.mass_model();
    let mut y = retract(&t.start, &request.perturbation.tangent());
    let mut current: Option<(Vec3, Multibody)> = None;
    let mut records = Vec::with_capacity(request.wingbeats);
    let mut diverged = None;
    let mut t0 = 0.0;
    let mut sample_error = None;
    for k in 0..request.wingbeats {
        let gust = request.gust.map_or(Vec3::zeros(), |g| g.wind(t0));
        let w = base_wind + gust;
        if current.as_ref().is_none_or(|(cw, _)| *cw != w) {
            let options = DynamicsOptions {
                wind: [w.x, w.y, w.z],
                ..resolved.dynamics().clone()
            };
            current = Some((w, Multibody::new(&resolved.insect, options)?));
        }
        let Some((_, body)) = current.as_ref() else {
            unreachable!("built above")
        };
        let plant = PrescribedWings::new(body, &resolved.kinematics);
        let e = law.error(&y);
        let (p, saturated) = law.command_in_wind(&y, &w);
        let log = WingbeatLog {
            velocity_error: e.rows(0, 3).norm(),
            airspeed_error: (e.fixed_rows::<3>(0) - w).norm(),
            attitude_error_deg: e.rows(6, 3).norm().to_degrees(),
            angular_velocity_error: e.rows(3, 3).norm(),
            params: p.as_slice().to_vec(),
            saturated,
            wind: [w.x, w.y, w.z],
        };
        if !(log.velocity_error <= DIVERGED_VELOCITY_MPS
            && log.attitude_error_deg <= DIVERGED_ATTITUDE_DEG)
        {
            diverged = Some(format!(
                "wingbeat {k}: velocity error {:.3e} m/s, attitude error {:.1} deg",
                log.velocity_error, log.attitude_error_deg
            ));
            break;
        }
        records.push(WingbeatRecord {
            wingbeat: k,
            t: t0,
            velocity: Vec3::new(y.vector[3], y.vector[4], y.vector[5]),
            euler: euler_321(&y.rotations[0]),
            angular_velocity: Vec3::new(y.vector[6], y.vector[7], y.vector[8]),
            log,
        });
        let x = Vec3::new(y.vector[0], y.vector[1], y.vector[2]);
        let mut start = y;
        start.vector.fixed_rows_mut::<3>(0).fill(0.0);
        let period = plant.period(&p);
        let n = request.samples_per_wingbeat;
        let times: Vec<f64> = if n == 0 {
            vec![period]
        } else {
            (0..=n).map(|i| period * i as f64 / n as f64).collect()
        };
        let last_wingbeat = k + 1 == request.wingbeats;
        let mut end = None;
        let mut index = 0usize;
        let ode = AtParams { plant: &plant, p };
        let flown =
            integrate_observed(&ode, 0.0, &start, &times, &integrator, &mut |tl: f64,
                                                                             ys: &State<
                1,
                9,
            >| {
                let is_end = index + 1 == times.len();
                if n > 0 && (!is_end || last_wingbeat) && sample_error.is_none() {
                    match sample_at(&plant, &mass, tl, ys, &p, t0, &x) {
                        Ok(s) => on_sample(&s),
                        Err(e) => sample_error = Some(e),
                    }
                }
                if is_end {
                    end = Some(*ys);
                }
                index += 1;
            });
        if let Some(e) = sample_error.take() {
            return Err(e);
        }
        match (flown, end) {
            (Ok(_), Some(mut end)) => {
                end.vector[0] += x.x;
                end.vector[1] += x.y;
                end.vector[2] += x.z;
                y = end;
            }
            (Err(e), _) => {
                diverged = Some(format!("wingbeat {k}: {e}"));
                break;
            }
            (Ok(_), None) => unreachable!("the integrator observes every output time"),
        }
        t0 += period;
        progress((k + 1) as f64 / request.wingbeats as f64);
    }
    // The velocity error the law regulates: the ground velocity's, or with airspeed
    // sensing the airspeed's (the ground velocity then drifts with the wind).
    let airspeed = request.sensing == WindSensing::Airspeed;
    let regulated = |l: &WingbeatLog| {
        if airspeed {
            l.airspeed_error
        } else {
            l.velocity_error
        }
    };
    let final_velocity_error = match (&diverged, records.last()) {
        (Some(_), last) => last.map_or(f64::NAN, |r| regulated(&r.log)),
        (None, last) => {
            let e = law.error(&y).fixed_rows::<3>(0).into_owned();
            let w = last.map_or(Vec3::zeros(), |r| Vec3::from(r.log.wind));
            if airspeed { (e - w).norm() } else { e.norm() }
        }
    };
    let logs: Vec<WingbeatLog> = records
        .iter()
        .map(|r| WingbeatLog {
            velocity_error: regulated(&r.log),
            ..r.log.clone()
        })
        .collect();
    let mut closed_loop = ClosedLoopReport::new(moduli, &logs, request.success_velocity_mps);
    closed_loop.success &= diverged.is_none() && final_velocity_error.is_finite();
    let target_velocity = Vec3::new(t.start.vector[3], t.start.vector[4], t.start.vector[5]);
    let target_euler = euler_321(&t.start.rotations[0]);
    Ok(Flight {
        report: FlightReport {
            closed_loop,
            controller: request.controller,
            wind_sensing: request.sensing,
            wingbeats: request.wingbeats,
            wingbeats_flown: records.len(),
            diverged,
            final_velocity_error_mps: final_velocity_error,
            success_velocity_mps: request.success_velocity_mps,
            target_velocity_mps: [target_velocity.x, target_velocity.y, target_velocity.z],
            target_attitude_deg: target_euler.map(f64::to_degrees),
            wall_time_s: clock.elapsed().as_secs_f64(),
        },
        records,
        target_velocity,
        target_euler,
        trim_params: t.params.as_slice().to_vec(),
    })
}

/// The facade's [`Sample`] of the (62) plant at local time `tl` of a wingbeat flown at
/// `p` that started at `t0` from the position `x0` (the same quantities as
/// `danaus::simulate`, with the wing angles of the modulated kinematics).
fn sample_at(
    plant: &PrescribedWings<'_>,
    mass: &danaus_morphology::MassModel,
    tl: f64,
    y: &State<1, 9>,
    p: &danaus_control::Params,
    t0: f64,
    x0: &Vec3,
) -> Result<Sample> {
    let e = plant.evaluate(tl, y, p)?;
    let o = plant.multibody().outputs(&e);
    let g = &e.configuration;
    let xi = &e.velocity;
    let k = danaus_control::Modulated::new(plant.kinematics(), *p);
    let [ra, rr, _] = k.wing_angles(WingSide::Right, tl);
    let [la, _, _] = k.wing_angles(WingSide::Left, tl);
    let acceleration = Vec3::new(e.acceleration[0], e.acceleration[1], e.acceleration[2]);
    let m = mass.total_mass();
    let aero_force = o.wing_force_inertial[0] + o.wing_force_inertial[1];
    let gravity = Vec3::new(0.0, 0.0, m * mass.gravity);
    let qa = g.q[2];
    Ok(Sample {
        t: t0 + tl,
        position: g.x + x0,
        velocity: xi.x_dot,
        acceleration,
        attitude: g.r,
        angular_velocity: xi.omega,
        right_wing_attitude: g.q[0],
        left_wing_attitude: g.q[1],
        abdomen_attitude: qa,
        right_wing: ra,
        left_wing: la,
        flapping_rate: rr.phi,
        abdomen_pitch: qa[(0, 2)].atan2(qa[(0, 0)]),
        right_load: o.wing_loads[0],
        left_load: o.wing_loads[1],
        aero_force,
        coupling_force: m * acceleration - aero_force - gravity,
        joint_torques: o.joint_torques,
        joint_power: o.joint_power,
        kinetic_energy: o.kinetic_energy,
        right_aero_power: -o.wing_loads[0].moment.dot(&xi.omega_links[0]),
        left_aero_power: -o.wing_loads[1].moment.dot(&xi.omega_links[1]),
    })
}
