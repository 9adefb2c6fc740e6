//! The closed loop with smooth updates, flown on the true state or on the filter's
//! estimates from delayed, noisy sensors: [`fly_smooth`].

use std::collections::VecDeque;

use danaus_dynamics::integrate::{IntegratorOptions, State, integrate};
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use nalgebra::{DMatrix, DVector};

use crate::error::{ControlError, Result};
use crate::estimation::filter::{Estimator, EstimatorDesign};
use crate::estimation::sensors::{MocapFrame, Noise};
use crate::flight::{WindBodies, WindSensing, WingbeatLog, log_entry};
use crate::params::Params;
use crate::update::plant::AtSchedule;
use crate::update::{BlendedPlant, Schedule, SmoothController};

/// The plant of a flight on the body of one wind and the kinematics, as a
/// [`BlendedPlant`]: e.g. `&|b, k| Box::new(PrescribedWings::new(b, k))`.
pub type BlendedPlantOn<const K: usize, const M: usize> =
    dyn for<'b> Fn(&'b Multibody, &'b FlightKinematics) -> Box<dyn BlendedPlant<K, M> + 'b> + Sync;

/// What the law is fed.
#[derive(Debug, Clone, Copy)]
pub enum Feedback<'a, const K: usize, const M: usize> {
    /// The true state at each wingbeat start (no sensors, no delay), seen in the wind as
    /// the law's [`WindSensing`] says.
    State,
    /// The estimates of the filter `design` from its sensors and delay.
    Estimate(&'a EstimatorDesign<K, M>),
}

/// A flight of [`fly_smooth`].
#[derive(Debug, Clone)]
pub struct SmoothFlight<const K: usize, const M: usize> {
    /// One log per wingbeat (the errors of the true state).
    pub log: Vec<WingbeatLog>,
    /// The true `(e_k, b)` at each wingbeat start (`b`: the gyro bias, zero without
    /// estimation; the velocity relative to the air when the law senses the airspeed, as
    /// the filter's is when its velocity sensor is `air`).
    pub errors: Vec<DVector<f64>>,
    /// The estimates of `(e_k, b)` the law used (the true ones with [`Feedback::State`]).
    pub estimates: Vec<DVector<f64>>,
    /// The filter's covariances of the estimates (zero with [`Feedback::State`]).
    pub covariances: Vec<DMatrix<f64>>,
    /// The motion-capture frames, if it records.
    pub mocap: Vec<MocapFrame>,
    /// The state after the last wingbeat (position carried on).
    pub end: State<K, M>,
    /// Its time (s).
    pub time: f64,
}

/// What happens at an output time inside a wingbeat.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Event {
    Measure,
    Frame(f64),
    End,
}

/// Flies `wingbeats` wingbeats of the plant `plant` builds (in the wind `wind(k, t0)`,
/// F_I, m/s) under `controller` from `y0`: at each wingbeat start the law
/// `p_k = sat(p* - K_e e_k - K_u u_{k-1})` is evaluated on the true error or on the
/// filter's estimate (`feedback`), and the wingbeat is flown with the parameters
/// scheduled from `p_{k-1}` to `p_k` as the controller's [`crate::UpdateOptions`] say
/// (`p_{-1} = p*`). With estimation the sensors are read at the measurement time of the
/// design (the start, or the fraction `1 - delta` of the wingbeat), their noise drawn from
/// the seed of the design's sensor options, and delivered `L` wingbeats later.
///
/// ```
/// use danaus_control::update::NP2;
/// use danaus_control::{
///     Bounds, EstimationOptions, EstimatorDesign, Feedback, Parameter, Params,
///     PrescribedWings, SmoothController, UpdateOptions, blended_sensitivities, fly_smooth,
///     linearise_blended, lqr_blended,
/// };
/// use danaus_dynamics::integrate::IntegratorOptions;
/// use danaus_dynamics::{DynamicsOptions, Multibody};
/// use danaus_kinematics::FlightKinematics;
/// use danaus_lie::Vec3;
/// use danaus_morphology::Insect;
/// use nalgebra::DMatrix;
///
/// let insect = Insect::monarch();
/// let body = Multibody::new(&insect, DynamicsOptions::default())?;
/// let k = FlightKinematics::monarch_paper();
/// let plant = PrescribedWings::new(&body, &k);
/// // A start and parameters to design on (a trim in practice, `crate::trim`).
/// let th = k.thorax(0.0);
/// let y0 = PrescribedWings::state(&Vec3::zeros(), &th.attitude, &Vec3::new(1.3, 0.0, -0.4),
///                                 &th.angular_velocity);
/// let p = Params::zeros();
/// let controls = [Parameter::StrokeAmplitude, Parameter::MeanStroke, Parameter::PitchOffset];
/// let update = UpdateOptions::default();
/// let opts = IntegratorOptions::adaptive(1e-6, 1e-8);
/// let s = blended_sensitivities::<_, 1, 9, 12, { 9 + 144 + 12 * NP2 }>(
///     &plant, &y0, &p, &p, &update, &controls, 1.0, &opts, 1e-6)?;
/// let lin = linearise_blended(&s, &controls)?;
/// let lqr = lqr_blended(&lin, &DMatrix::identity(9, 9), &DMatrix::identity(3, 3))?;
/// let law = SmoothController::new(y0, p, controls.to_vec(), &lqr.gain, Bounds::default(), update)?;
/// // Default sensors and filter, one wingbeat of delay.
/// let options = EstimationOptions { delay_wingbeats: 1.0, ..EstimationOptions::default() };
/// let filter = EstimatorDesign::new::<_, 12, { 9 + 144 + 12 * NP2 }>(
///     &plant, &y0, &p, &lin, &update, &options, &opts, 1e-6)?;
/// let flight = fly_smooth(&insect, &DynamicsOptions::default(), &k,
///     &|b, k| Box::new(PrescribedWings::new(b, k)), &law, Feedback::Estimate(&filter),
///     &y0, 2, &|_, _| Vec3::zeros(), &opts)?;
/// assert_eq!(flight.estimates.len(), 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// A delay whose lag is not shorter than the flight (`delay_wingbeats`), a body that
/// cannot be built, an invalid schedule, a failing integration or filter (naming the
/// wingbeat).
#[allow(clippy::too_many_arguments)]
pub fn fly_smooth<const K: usize, const M: usize>(
    insect: &Insect,
    options: &DynamicsOptions,
    kinematics: &FlightKinematics,
    plant: &BlendedPlantOn<K, M>,
    controller: &SmoothController<K, M>,
    feedback: Feedback<'_, K, M>,
    y0: &State<K, M>,
    wingbeats: usize,
    wind: &(dyn Fn(usize, f64) -> Vec3 + Sync),
    integrator: &IntegratorOptions,
) -> Result<SmoothFlight<K, M>> {
    controller.update.validate()?;
    let law = &controller.law;
    let n = M + 3 * K - 3;
    let design = match feedback {
        Feedback::State => None,
        Feedback::Estimate(d) => Some(d),
    };
    if let Some(d) = design
        && wingbeats > 0
        && d.lag >= wingbeats
    {
        return Err(ControlError::invalid(
            "delay_wingbeats",
            format!(
                "a delay of {} wingbeats is no shorter than the flight of {wingbeats}: no measurement would arrive",
                d.options.delay_wingbeats
            ),
        ));
    }
    let mut estimator = design.map(Estimator::new);
    let sensors = design.map(|d| d.options.sensors).unwrap_or_default();
    let mut noise = Noise::new(sensors.seed);
    let bias = match design {
        Some(d)
            if d.layout
                .channels
                .contains(&crate::estimation::Channel::Rates) =>
        {
            noise.vec3(sensors.rate_gyro.bias_std)
        }
        _ => Vec3::zeros(),
    };
    let mut pending: VecDeque<(usize, DVector<f64>)> = VecDeque::new();
    let mut out = SmoothFlight {
        log: Vec::with_capacity(wingbeats),
        errors: Vec::with_capacity(wingbeats),
        estimates: Vec::with_capacity(wingbeats),
        covariances: Vec::with_capacity(wingbeats),
        mocap: Vec::new(),
        end: *y0,
        time: 0.0,
    };
    let mut y = *y0;
    let mut t0 = 0.0;
    let mut previous: Params = law.params;
    let mut bodies = WindBodies::new(insect, options);
    let base_period = kinematics.period();
    let mut next_frame = 0u64;
    for k in 0..wingbeats {
        let within = |e: ControlError| e.within(format!("wingbeat {k}"));
        let w = wind(k, t0);
        let body = bodies.at(k, w)?;
        let plant = plant(body, kinematics);
        // The true error, as the law would see it in the wind.
        let mut e_true = law.error(&y);
        if law.sensing == WindSensing::Airspeed {
            for a in 0..3 {
                e_true[a] -= w[a];
            }
        }
        let mut truth = DVector::zeros(n + 3);
        truth.rows_mut(0, n).copy_from(&e_true);
        truth.rows_mut(n, 3).copy_from(&bias);
        let x0 = Vec3::new(y.vector[0], y.vector[1], y.vector[2]);
        let mut start = y;
        start.vector.fixed_rows_mut::<3>(0).fill(0.0);
        // A measurement at the wingbeat start (delivered now when there is no delay).
        if let Some(d) = design
            && d.measure_fraction == 0.0
        {
            let meas = d
                .layout
                .measure(&sensors, &start, &d.reference, &w, &bias, &mut noise);
            pending.push_back((k + d.lag, meas));
        }
        let u_prev = controller.deviation(&previous);
        let (estimate, covariance) = match estimator.as_mut() {
            None => (truth.clone(), DMatrix::zeros(n + 3, n + 3)),
            Some(f) => {
                let due = pending.front().is_some_and(|(at, _)| *at == k);
                let y_meas = if due {
                    pending.pop_front().map(|(_, y)| y)
                } else {
                    None
                };
                f.estimate(y_meas.as_ref()).map_err(within)?
            }
        };
        let (p, saturated) = controller.command(&estimate.rows(0, n).into_owned(), &u_prev);
        if let Some(f) = estimator.as_mut() {
            f.record(controller.deviation(&p));
        }
        out.log.push(log_entry(law, &y, &w, &p, saturated));
        out.errors.push(truth);
        out.estimates.push(estimate);
        out.covariances.push(covariance);
        let schedule =
            Schedule::new(base_period, &previous, &p, &controller.update).map_err(within)?;
        let t_end = schedule.end_time();
        // The output times: the measurement, the motion-capture frames, the end.
        let mut events: Vec<(f64, Event)> = Vec::new();
        if let Some(d) = design
            && d.measure_fraction > 0.0
        {
            events.push((d.measure_fraction * t_end, Event::Measure));
        }
        if sensors.motion_capture.enabled {
            let f = sensors.motion_capture.frame_rate_hz;
            loop {
                let tf = next_frame as f64 / f;
                if tf >= t0 + t_end {
                    break;
                }
                events.push(((tf - t0).max(0.0), Event::Frame(tf)));
                next_frame += 1;
            }
        }
        events.push((t_end, Event::End));
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        let times: Vec<f64> = events.iter().map(|e| e.0).collect();
        let sol = integrate(
            &AtSchedule {
                plant: plant.as_ref(),
                schedule,
            },
            0.0,
            &start,
            &times,
            integrator,
        )
        .map_err(|e| ControlError::dynamics(format!("wingbeat {k}"), e.into()))?;
        for ((_, ev), ys) in events.iter().zip(sol.states.iter()) {
            match ev {
                Event::Measure => {
                    let d = design.expect("measurements only with a design");
                    let meas = d
                        .layout
                        .measure(&sensors, ys, &d.reference, &w, &bias, &mut noise);
                    pending.push_back((k + d.lag, meas));
                }
                Event::Frame(tf) => {
                    let x = Vec3::new(ys.vector[0], ys.vector[1], ys.vector[2])
                        + x0
                        + noise.vec3(sensors.motion_capture.noise_std);
                    out.mocap.push(MocapFrame {
                        t: *tf,
                        position: [x.x, x.y, x.z],
                    });
                }
                Event::End => {
                    let mut end = *ys;
                    end.vector[0] += x0.x;
                    end.vector[1] += x0.y;
                    end.vector[2] += x0.z;
                    y = end;
                }
            }
        }
        if y.vector.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::NonFinite {
                what: format!("the state after wingbeat {k}"),
            });
        }
        previous = p;
        t0 += t_end;
    }
    out.end = y;
    out.time = t0;
    Ok(out)
}
