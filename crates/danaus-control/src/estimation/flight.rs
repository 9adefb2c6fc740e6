//! The one closed-loop flight loop, [`fly_loop`]: the jump or the smooth update
//! ([`crate::UpdateOptions`]), fed the true state or the filter's estimates from delayed,
//! noisy sensors ([`Feedback`]), its samples and wingbeat starts streamed to a
//! [`FlightObserver`]. [`crate::fly_plant`] (jump, true state) and [`fly_smooth`] (any
//! plant along a schedule, no observer) are thin calls of it.

use std::collections::VecDeque;

use danaus_dynamics::integrate::{IntegratorOptions, State, integrate_observed};
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use nalgebra::{DMatrix, DVector};

use crate::error::{ControlError, Result};
use crate::estimation::filter::{Estimator, EstimatorDesign};
use crate::estimation::sensors::{MocapFrame, Noise};
use crate::flight::{
    FlightObserver, FlightSample, Flown, PlantOn, WindBodies, WindSensing, WingbeatLog, log_entry,
};
use crate::params::Params;
use crate::plant::{AtParams, Plant};
use crate::update::plant::AtSchedule;
use crate::update::{BlendedPlant, Schedule, SmoothController, UpdateMode};

/// The plant of a flight on the body of one wind and the kinematics, as a
/// [`BlendedPlant`]: e.g. `&|b, k| Box::new(PrescribedWings::new(b, k))`.
pub type BlendedPlantOn<const K: usize, const M: usize> =
    dyn for<'b> Fn(&'b Multibody, &'b FlightKinematics) -> Box<dyn BlendedPlant<K, M> + 'b> + Sync;

/// The plants a flight flies, built per wind.
#[derive(Clone, Copy)]
pub enum PlantSource<'a, const K: usize, const M: usize> {
    /// Plants at fixed parameters per wingbeat: the jump update only.
    Fixed(&'a PlantOn<K, M>),
    /// Plants that follow a parameter schedule: the jump or the blend. A jump is flown
    /// as the plant at `p_k` ([`Plant::rhs`]), bit for bit the [`PlantSource::Fixed`]
    /// flight.
    Blended(&'a BlendedPlantOn<K, M>),
}

/// A plant built by a [`PlantSource`].
enum Built<'b, const K: usize, const M: usize> {
    Fixed(Box<dyn Plant<K, M> + 'b>),
    Blended(Box<dyn BlendedPlant<K, M> + 'b>),
}

impl<const K: usize, const M: usize> Built<'_, K, M> {
    fn plant(&self) -> &dyn Plant<K, M> {
        match self {
            Built::Fixed(p) => p.as_ref(),
            Built::Blended(p) => p.as_ref(),
        }
    }

    fn blended(&self) -> Option<&dyn BlendedPlant<K, M>> {
        match self {
            Built::Fixed(_) => None,
            Built::Blended(p) => Some(p.as_ref()),
        }
    }
}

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

/// What an output time inside a wingbeat is for.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Event {
    /// A sample for the observer.
    Sample,
    /// The sensors' reading of a fractional delay.
    Measure,
    /// A motion-capture frame at its time (s).
    Frame(f64),
    /// The wingbeat's end (the observer's last sample in the last wingbeat).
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
    let f = fly_loop(
        insect,
        options,
        kinematics,
        PlantSource::Blended(plant),
        controller,
        feedback,
        y0,
        wingbeats,
        wind,
        integrator,
        &mut (),
    )?;
    Ok(SmoothFlight {
        log: f.log,
        errors: f.errors,
        estimates: f.estimates,
        covariances: f.covariances,
        mocap: f.mocap,
        end: f.end,
        time: f.time,
    })
}

/// The one closed-loop flight loop. Flies `wingbeats` wingbeats of the plants `plant`
/// builds (in the wind `wind(k, t0)`, F_I, m/s, wingbeat `k` starting at `t0`) under
/// `controller` from `y0`: at each wingbeat start the law
/// `p_k = sat(p* - K_e e_k - K_u u_{k-1})` is evaluated on the true error (seen in the
/// wind as the law's [`WindSensing`] says) or on the filter's estimate (`feedback`), the
/// observer is told ([`FlightObserver::wingbeat`], which may stop the flight), and the
/// wingbeat is flown with the parameters scheduled from `p_{k-1}` to `p_k` as the
/// controller's [`crate::UpdateOptions`] say (`p_{-1} = p*`), its samples streamed to
/// the observer. With `K_u = 0` the law is [`crate::Controller`]'s `sat(p* - K e)` bit
/// for bit, and a jump is integrated as the plant at `p_k`. With estimation the sensors
/// are read at the measurement time of the design (the start, or the fraction
/// `1 - delta` of the wingbeat), their noise drawn from the seed of the design's sensor
/// options, and delivered `L` wingbeats later. A new [`Multibody`] is built only when
/// the wind changes.
///
/// # Errors
/// A blend asked of [`PlantSource::Fixed`] plants (`update.mode`), a delay whose lag is
/// not shorter than the flight (`delay_wingbeats`), a body that cannot be built, an
/// invalid schedule, a failing integration (`closed-loop wingbeat k`), a non-finite state
/// or a failing filter on estimates (naming the wingbeat).
#[allow(clippy::too_many_arguments)]
pub fn fly_loop<const K: usize, const M: usize>(
    insect: &Insect,
    options: &DynamicsOptions,
    kinematics: &FlightKinematics,
    plant: PlantSource<'_, K, M>,
    controller: &SmoothController<K, M>,
    feedback: Feedback<'_, K, M>,
    y0: &State<K, M>,
    wingbeats: usize,
    wind: &(dyn Fn(usize, f64) -> Vec3 + Sync),
    integrator: &IntegratorOptions,
    observer: &mut dyn FlightObserver<K, M>,
) -> Result<Flown<K, M>> {
    controller.update.validate()?;
    if controller.update.mode == UpdateMode::Blend && matches!(plant, PlantSource::Fixed(_)) {
        return Err(ControlError::invalid(
            "update.mode",
            "a blend needs plants that follow a schedule (PlantSource::Blended)",
        ));
    }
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
    let mocap_on = design.is_some() && sensors.motion_capture.enabled;
    let mut pending: VecDeque<(usize, DVector<f64>)> = VecDeque::new();
    let mut out = Flown {
        log: Vec::with_capacity(wingbeats),
        errors: Vec::with_capacity(wingbeats),
        estimates: Vec::with_capacity(wingbeats),
        covariances: Vec::with_capacity(wingbeats),
        mocap: Vec::new(),
        end: *y0,
        time: 0.0,
        stopped_at: None,
    };
    let mut y = *y0;
    let mut t0 = 0.0;
    let mut previous: Params = law.params;
    let mut bodies = WindBodies::new(insect, kinematics, options);
    let base_period = kinematics.period();
    let samples = observer.samples_per_wingbeat();
    let mut next_frame = 0u64;
    for k in 0..wingbeats {
        let within = |e: ControlError| e.within(format!("wingbeat {k}"));
        if design.is_some() && y.vector.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::NonFinite {
                what: format!("the state at the start of wingbeat {k}"),
            });
        }
        let w = wind(k, t0);
        let body = bodies.at(k, w)?;
        let built = match plant {
            PlantSource::Fixed(f) => Built::Fixed(f(body, kinematics)),
            PlantSource::Blended(f) => Built::Blended(f(body, kinematics)),
        };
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
        let (p, saturated, estimate, covariance) = match estimator.as_mut() {
            None => {
                let (p, saturated) = controller.command(&e_true, &u_prev);
                (p, saturated, truth.clone(), DMatrix::zeros(n + 3, n + 3))
            }
            Some(f) => {
                let due = pending.front().is_some_and(|(at, _)| *at == k);
                let y_meas = if due {
                    pending.pop_front().map(|(_, y)| y)
                } else {
                    None
                };
                let (x, cov) = f.estimate(y_meas.as_ref()).map_err(within)?;
                let (p, saturated) = controller.command(&x.rows(0, n).into_owned(), &u_prev);
                f.record(controller.deviation(&p));
                (p, saturated, x, cov)
            }
        };
        let entry = log_entry(law, &y, &w, &p, saturated);
        observer.feedback(k, &truth, &estimate, &covariance);
        if observer.wingbeat(k, t0, &y, &entry).is_break() {
            out.stopped_at = Some(k);
            break;
        }
        out.log.push(entry);
        out.errors.push(truth);
        out.estimates.push(estimate);
        out.covariances.push(covariance);
        let schedule =
            Schedule::new(base_period, &previous, &p, &controller.update).map_err(within)?;
        let t_end = schedule.end_time();
        // The output times: the samples (the end the last), the measurement, the
        // motion-capture frames; the end always last.
        let mut events: Vec<(f64, Event)> = if samples == 0 {
            Vec::new()
        } else {
            (0..samples)
                .map(|i| (t_end * i as f64 / samples as f64, Event::Sample))
                .collect()
        };
        let end_time = if samples == 0 {
            t_end
        } else {
            t_end * samples as f64 / samples as f64
        };
        if let Some(d) = design
            && d.measure_fraction > 0.0
        {
            events.push(((d.measure_fraction * t_end).min(end_time), Event::Measure));
        }
        if mocap_on {
            let f = sensors.motion_capture.frame_rate_hz;
            loop {
                let tf = next_frame as f64 / f;
                if tf >= t0 + t_end {
                    break;
                }
                events.push((((tf - t0).max(0.0)).min(end_time), Event::Frame(tf)));
                next_frame += 1;
            }
        }
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        events.push((end_time, Event::End));
        let times: Vec<f64> = events.iter().map(|e| e.0).collect();
        let last_wingbeat = k + 1 == wingbeats;
        let plant_k = built.plant();
        let mut readings: Vec<(Event, State<K, M>)> = Vec::new();
        let mut end = None;
        let mut index = 0usize;
        let mut stop = false;
        let mut on_output = |tl: f64, ys: &State<K, M>| {
            let ev = events[index].1;
            index += 1;
            let sample = match ev {
                Event::Sample => true,
                Event::End => samples > 0 && last_wingbeat,
                Event::Measure | Event::Frame(_) => {
                    readings.push((ev, *ys));
                    false
                }
            };
            if sample && !stop {
                let s = FlightSample {
                    plant: plant_k,
                    blended: built.blended(),
                    params: &p,
                    schedule: &schedule,
                    wingbeat: k,
                    t0,
                    local_time: tl,
                    state: ys,
                    x0,
                };
                stop = observer.sample(&s).is_break();
            }
            if ev == Event::End {
                end = Some(*ys);
            }
        };
        let flown = match (schedule.is_jump(), built.blended()) {
            (false, Some(b)) => integrate_observed(
                &AtSchedule { plant: b, schedule },
                0.0,
                &start,
                &times,
                integrator,
                &mut on_output,
            ),
            _ => integrate_observed(
                &AtParams { plant: plant_k, p },
                0.0,
                &start,
                &times,
                integrator,
                &mut on_output,
            ),
        };
        flown.map_err(|e| ControlError::dynamics(format!("closed-loop wingbeat {k}"), e.into()))?;
        for (ev, ys) in &readings {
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
                Event::Sample | Event::End => {}
            }
        }
        let mut end = end.ok_or_else(|| ControlError::NonFinite {
            what: format!("closed-loop wingbeat {k}: no end state observed"),
        })?;
        end.vector[0] += x0.x;
        end.vector[1] += x0.y;
        end.vector[2] += x0.z;
        y = end;
        previous = p;
        t0 += t_end;
        if stop {
            out.stopped_at = Some(k + 1);
            break;
        }
    }
    out.end = y;
    out.time = t0;
    Ok(out)
}
