//! [`identify`]: the fit and its report.

use danaus_dynamics::ThoraxAttitude;
use nalgebra::{DVector, SVector};

use super::flight::{ODE_PARAMETERS, WingKinematics};
use super::parameters::FULL_PARAMETERS;
use super::report::{Agreement, BeforeAfter, WingbeatError};
use super::solver::{Settings, levenberg_marquardt, statistics};
use super::{
    Estimate, Identification, IdentifyError, IdentifyOptions, NoiseModel, Parameter, Problem,
    Recording, ScaledThorax, WingbeatRange,
};

/// Identifies the free parameters of `options` from `recording`, the flight being
/// `flight` (model (63) under the prescribed kinematics) with wingbeat period `period`
/// (see the [module documentation](super)). A fit that does not converge is returned with
/// `converged: false`, its numbers those of the last iterate.
///
/// ```
/// use danaus_analysis::identify::{
///     IdentifyOptions, NoiseModel, ODE_NEUTRAL, ODE_PARAMETERS, Parameter, Recording,
///     ScaledThorax, identify,
/// };
/// use danaus_dynamics::{DynamicsOptions, Multibody};
/// use danaus_kinematics::FlightKinematics;
/// use danaus_lie::Vec3;
/// use danaus_morphology::Insect;
/// use nalgebra::SVector;
///
/// let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
/// let k = FlightKinematics::monarch_paper();
/// let flight = ScaledThorax { body: &body, joints: &k, attitude: &k, variants: None };
/// // A "recording" simulated with the lift coefficient at 0.9 of the model's.
/// let times: Vec<f64> = (0..=20).map(|i| i as f64 * k.period() / 20.0).collect();
/// let y0 = SVector::<f64, 6>::from_column_slice(&[0.0, 0.0, 0.0, 1.0, 0.0, -0.3]);
/// let opts = IdentifyOptions {
///     free: Parameter::parse_list("lift")?,
///     noise: Some(NoiseModel {
///         position: [1e-4; 3],
///         velocity: [1e-2; 3],
///         acceleration: None,
///         source: "given",
///     }),
///     ..IdentifyOptions::default()
/// };
/// let mut p = SVector::<f64, { ODE_PARAMETERS }>::from(ODE_NEUTRAL);
/// p[0] = 0.9;
/// let states = flight.states(0.0, &y0, &p, &times, &opts.integrator)?;
/// let recording = Recording {
///     times,
///     position: states.iter().map(|s| Vec3::new(s[0], s[1], s[2])).collect(),
///     velocity: states.iter().map(|s| Vec3::new(s[3], s[4], s[5])).collect(),
///     acceleration: None,
/// };
/// let id = identify(&flight, k.period(), &recording, &opts)?;
/// assert!(id.converged);
/// let lift = id.estimate("lift").unwrap();
/// assert!((lift.value.unwrap() - 0.9).abs() < 1e-5);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// An invalid recording, an empty free list, a training window beyond the recording, a
/// noise model that cannot be estimated or is not positive, a simulation that fails
/// ([`IdentifyError`], each naming the item).
pub fn identify<P: WingKinematics, A: ThoraxAttitude>(
    flight: &ScaledThorax<'_, P, A>,
    period: f64,
    recording: &Recording,
    options: &IdentifyOptions,
) -> Result<Identification, IdentifyError> {
    recording.validate()?;
    if !(period.is_finite() && period > 0.0) {
        return Err(IdentifyError::Option {
            field: "period",
            reason: format!("{period} s is not a positive wingbeat period"),
        });
    }
    if options.free.is_empty() {
        return Err(IdentifyError::Option {
            field: "free",
            reason: format!("no free parameter (known: {})", Parameter::known_names()),
        });
    }
    check_available(flight.body, flight.variants, &options.free)?;
    let available = recording.wingbeats(period);
    if available == 0 {
        return Err(IdentifyError::TrainingWindow {
            window: options.train.map_or("all".into(), |w| w.to_string()),
            reason: format!(
                "the recording ({:.4} s) is shorter than one wingbeat ({period:.4} s)",
                recording.times.last().unwrap_or(&0.0) - recording.times[0]
            ),
        });
    }
    let train = options.train.unwrap_or(WingbeatRange {
        first: 1,
        last: available,
    });
    train.check(available)?;
    let noise = checked_noise(recording, options)?;
    let sigmas = noise.sigmas();
    let mass = flight.body.mass_model().total_mass();
    let force_sigmas = noise.force_sigmas(mass);
    if options.fit.force() && (recording.acceleration.is_none() || force_sigmas.is_none()) {
        return Err(IdentifyError::Option {
            field: "fit",
            reason: format!(
                "`{}` needs the recorded acceleration and its noise",
                options.fit.name()
            ),
        });
    }
    let n = recording.times.len();
    let wingbeat: Vec<Option<usize>> = (0..n)
        .map(|i| recording.wingbeat_of(i, period, available))
        .collect();
    let training: Vec<usize> = (0..n)
        .filter(|&i| wingbeat[i].is_some_and(|k| train.contains(k)))
        .collect();
    let prediction: Vec<usize> = (0..n)
        .filter(|&i| wingbeat[i].is_some_and(|k| !train.contains(k)))
        .collect();
    let mut base = [0.0; FULL_PARAMETERS];
    for a in 0..3 {
        base[a] = recording.position[0][a];
        base[3 + a] = recording.velocity[0][a];
    }
    base[6..].copy_from_slice(&options.initial);
    let bounds = bounds_of(&options.free, options, &base)?;
    let mut problem = Problem {
        flight,
        recording,
        times: training.iter().map(|&i| recording.times[i]).collect(),
        training,
        sigmas,
        force_sigmas: options.fit.force().then_some(force_sigmas).flatten(),
        mass,
        fit: options.fit,
        free: options.free.clone(),
        base,
        options,
    };
    let theta0 = DVector::from_iterator(
        options.free.len(),
        options.free.iter().map(|p| base[p.index()]),
    );
    let lo = DVector::from_iterator(bounds.len(), bounds.iter().map(|b| b.0));
    let hi = DVector::from_iterator(bounds.len(), bounds.iter().map(|b| b.1));
    let settings = Settings {
        max_iterations: options.max_iterations,
        cost_tolerance: options.cost_tolerance,
        step_tolerance: options.step_tolerance,
    };
    let fit = levenberg_marquardt(&mut problem, &theta0, &lo, &hi, &settings)?;
    let stats = statistics(
        &fit.jacobian,
        &fit.residual,
        options.identifiability_threshold,
    );
    let mut final_values = problem.full(&fit.theta);
    for (k, p) in options.free.iter().enumerate() {
        if !stats.identifiable[k] {
            final_values[p.index()] = base[p.index()];
        }
    }
    // The whole recording simulated before and after.
    let t0 = recording.times[0];
    let simulate = |all: &[f64; FULL_PARAMETERS]| {
        let (y0, p) = (
            SVector::<f64, 6>::from_column_slice(&all[..6]),
            SVector::<f64, ODE_PARAMETERS>::from_column_slice(&all[6..]),
        );
        let fail = |source| IdentifyError::Integration {
            at: problem.at(all),
            source,
        };
        let states = flight
            .states(t0, &y0, &p, &recording.times, &options.integrator)
            .map_err(fail)?;
        let accelerations = flight
            .accelerations(&recording.times, &states, &p)
            .map_err(fail)?;
        Ok::<_, IdentifyError>((states, accelerations))
    };
    let (before, before_acc) = simulate(&base)?;
    let (after, after_acc) = simulate(&final_values)?;
    let agreement = |indices: &[usize]| {
        Some(BeforeAfter {
            before: Agreement::over(
                recording,
                &before,
                indices,
                &sigmas,
                Some((&before_acc, mass)),
            )?,
            after: Agreement::over(
                recording,
                &after,
                indices,
                &sigmas,
                Some((&after_acc, mass)),
            )?,
        })
    };
    let training_fit = agreement(&problem.training).ok_or(IdentifyError::TrainingWindow {
        window: train.to_string(),
        reason: "no recorded sample falls in it".into(),
    })?;
    let per_wingbeat = wingbeat_errors(&wingbeat, available, &train, t0, period, &agreement);
    let columns: Vec<usize> = (0..options.free.len()).collect();
    let (parameters, correlation) =
        estimates(&options.free, &columns, &fit.theta, &stats, &base, &bounds);
    let finite = |x: f64| x.is_finite().then_some(x);
    Ok(Identification {
        model: super::IdentifyModel::Position,
        thorax: None,
        converged: fit.converged,
        stop_reason: fit.reason,
        iterations: fit.iterations,
        parameters,
        not_identifiable: options
            .free
            .iter()
            .enumerate()
            .filter(|(k, _)| !stats.identifiable[*k])
            .map(|(_, p)| p.name())
            .collect(),
        correlation,
        condition_number: finite(stats.condition),
        condition_number_identifiable: finite(stats.condition_identifiable),
        residual_variance: stats.residual_variance,
        noise,
        period,
        wingbeats_available: available,
        train,
        training: training_fit,
        prediction: agreement(&prediction),
        per_wingbeat,
        fit: options.fit,
        final_values,
        simulated: [before, after],
        simulated_acceleration: [before_acc, after_acc],
    })
}

/// The noise model of `options`, or the recording's own sixth differences, checked.
pub(super) fn checked_noise(
    recording: &Recording,
    options: &IdentifyOptions,
) -> Result<NoiseModel, IdentifyError> {
    let noise = match options.noise {
        Some(n) => n,
        None => NoiseModel::from_differences(
            &recording.position,
            &recording.velocity,
            recording.acceleration.as_deref(),
        )
        .ok_or(IdentifyError::Recording {
            field: "times",
            index: recording.times.len(),
            reason: "too few samples to estimate the noise from differences".into(),
        })?,
    };
    if !noise.is_usable() {
        return Err(IdentifyError::Option {
            field: "noise",
            reason: format!("the noise sigmas {noise:?} must be positive and finite"),
        });
    }
    Ok(noise)
}

/// The bounds of the free parameters (`options.bounds` over [`Parameter::default_bounds`]),
/// each checked to hold its start value in `base`.
pub(super) fn bounds_of(
    free: &[Parameter],
    options: &IdentifyOptions,
    base: &[f64; FULL_PARAMETERS],
) -> Result<Vec<(f64, f64)>, IdentifyError> {
    let bounds: Vec<(f64, f64)> = free
        .iter()
        .map(|p| {
            options
                .bounds
                .iter()
                .find(|(q, _, _)| q == p)
                .map_or(p.default_bounds(), |(_, lo, hi)| (*lo, *hi))
        })
        .collect();
    for (p, (lo, hi)) in free.iter().zip(&bounds) {
        if lo.is_nan() || hi.is_nan() || lo > hi || !(*lo..=*hi).contains(&base[p.index()]) {
            return Err(IdentifyError::Option {
                field: "bounds",
                reason: format!(
                    "{}: [{lo}, {hi}] must hold the start value {}",
                    p.name(),
                    base[p.index()]
                ),
            });
        }
    }
    Ok(bounds)
}

/// The estimates of the named parameters `free`, whose columns of the fit are `columns`,
/// and their correlation matrix (the marginal one of the whole covariance).
pub(super) fn estimates(
    free: &[Parameter],
    columns: &[usize],
    theta: &DVector<f64>,
    stats: &super::solver::Statistics,
    base: &[f64; FULL_PARAMETERS],
    bounds: &[(f64, f64)],
) -> (Vec<Estimate>, Vec<Vec<Option<f64>>>) {
    let parameters = free
        .iter()
        .zip(columns)
        .enumerate()
        .map(|(k, (p, &c))| {
            let ok = stats.identifiable[c];
            let v = theta[c];
            let se = stats.covariance[(c, c)].sqrt();
            Estimate {
                name: p.name(),
                initial: base[p.index()],
                value: ok.then_some(v),
                standard_error: (ok && se.is_finite()).then_some(se),
                identifiable: ok,
                at_bound: ok && (v <= bounds[k].0 || v >= bounds[k].1),
                bounds: [bounds[k].0, bounds[k].1],
            }
        })
        .collect();
    let cov = &stats.covariance;
    let correlation = columns
        .iter()
        .map(|&a| {
            columns
                .iter()
                .map(|&b| {
                    let c = cov[(a, b)] / (cov[(a, a)] * cov[(b, b)]).sqrt();
                    c.is_finite().then_some(c)
                })
                .collect()
        })
        .collect();
    (parameters, correlation)
}

/// The agreement of each complete wingbeat `1..=available` (the samples `i` with
/// `wingbeat[i] == Some(k)`, a wingbeat of `period` from `t0`), and whether it trained
/// the fit; a wingbeat without samples is left out.
pub(super) fn wingbeat_errors(
    wingbeat: &[Option<usize>],
    available: usize,
    train: &WingbeatRange,
    t0: f64,
    period: f64,
    agreement: &dyn Fn(&[usize]) -> Option<BeforeAfter>,
) -> Vec<WingbeatError> {
    (1..=available)
        .filter_map(|k| {
            let idx: Vec<usize> = (0..wingbeat.len())
                .filter(|&i| wingbeat[i] == Some(k))
                .collect();
            Some(WingbeatError {
                wingbeat: k,
                training: train.contains(k),
                t_start: t0 + (k - 1) as f64 * period,
                t_end: t0 + k as f64 * period,
                fit: agreement(&idx)?,
            })
        })
        .collect()
}

/// Refuses a free parameter that the flight of `body` does not model: the added-mass scale without
/// the added mass in the aerodynamics, the body drag scale without the bodies' own loads
/// (each naming the key that turns it on), either without the insect to rebuild the body
/// from ([`super::ModelVariants::with_source`]).
pub(super) fn check_available(
    body: &danaus_dynamics::Multibody,
    variants: Option<&super::ModelVariants>,
    free: &[Parameter],
) -> Result<(), IdentifyError> {
    let options = body.options();
    let aero = options.aerodynamics;
    for p in free {
        let missing = match p {
            Parameter::AddedMass if !(aero && options.aero.added_mass) => Some(
                "the aerodynamics has no added-mass force; `[dynamics.aero] added_mass = true` \
                 turns it on",
            ),
            Parameter::BodyDrag if !body.has_body_aerodynamics() => Some(
                "the aerodynamics has no body drag; `[dynamics.aero.body] enabled = true` \
                 turns it on",
            ),
            Parameter::AddedMass | Parameter::BodyDrag
                if !variants.is_some_and(|v| v.has_source()) =>
            {
                Some(
                    "the flight cannot rebuild its body (the flight's variants need \
                     ModelVariants::with_source)",
                )
            }
            _ => None,
        };
        if let Some(reason) = missing {
            return Err(IdentifyError::Unavailable {
                name: p.name(),
                reason: reason.to_string(),
            });
        }
    }
    Ok(())
}
