//! [`identify_thorax`]: the free-thorax (62) fit by multiple shooting and its report.

use danaus_dynamics::PrescribedWingsState;
use danaus_lie::{Mat3, Vec3, euler, so3};
use nalgebra::{DVector, SVector};

use super::flight::{ODE_PARAMETERS, WingKinematics};
use super::free::{FREE_COORDINATES, ScaledFree};
use super::parameters::FULL_PARAMETERS;
use super::report::{Agreement, BeforeAfter};
use super::run::{bounds_of, check_available, checked_noise, estimates, wingbeat_errors};
use super::shooting::{
    ANGULAR_VELOCITY_BOUND, ATTITUDE_OFFSET_BOUND, MIN_SEGMENT_SAMPLES, NODE_NAMES, NodeEstimate,
    Segment, Shooting, ThoraxFit, ThoraxRecording, node_state,
};
use super::solver::{Settings, levenberg_marquardt, statistics};
use super::{
    FitTarget, Identification, IdentifyError, IdentifyModel, IdentifyOptions, Parameter, Recording,
    WingbeatRange,
};

/// Identifies the free parameters of `options` from `recording` and the recorded thorax
/// attitude `thorax`, the flight being the free thorax (62) under the prescribed wing and
/// abdomen kinematics (`flight`) with wingbeat period `period`, by multiple shooting: each
/// training wingbeat is a segment flown from its own node `(x, x_dot, Omega, eta)` at its
/// first sample (`R = R_rec exp(eta)`), the nodes estimated with the model parameters
/// (see the `shooting` module and `docs/identification.md`). The residual stacks, at every
/// training sample, `(x_rec - x_sim) / sigma_x`, `(v_rec - v_sim) / sigma_v` and
/// `log(R_rec^T R_sim) / sigma_R`; its Jacobian comes from the variational equations of
/// (62) per segment ([`ScaledFree::sensitivities`]).
///
/// `x0` and `v0` in the free list free the position and velocity of every node (held at
/// the recorded ones otherwise); the body rate and the attitude offset of every node are
/// always free. The wingbeats outside the training window are flown from their recorded
/// state (position, velocity, attitude and rate) with the identified parameters: a
/// one-wingbeat prediction. `final_values` holds the first training node's position and
/// velocity and the parameters.
///
/// ```
/// use danaus_analysis::identify::{
///     IdentifyOptions, NoiseModel, ODE_NEUTRAL, Parameter, Recording, ScaledFree,
///     ThoraxRecording, identify_thorax,
/// };
/// use danaus_dynamics::{DynamicsOptions, Multibody, PrescribedWingsModel};
/// use danaus_kinematics::FlightKinematics;
/// use danaus_lie::Vec3;
/// use danaus_morphology::Insect;
/// use nalgebra::SVector;
///
/// let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
/// let k = FlightKinematics::monarch_paper();
/// let flight = ScaledFree { body: &body, joints: &k, variants: None };
/// // A "recording" of one wingbeat of (62) with the lift coefficient at 0.9.
/// let times: Vec<f64> = (0..=20).map(|i| i as f64 * k.period() / 20.0).collect();
/// let th = k.thorax(0.0);
/// let y0 = PrescribedWingsModel::<FlightKinematics>::state(
///     &Vec3::zeros(), &th.attitude, &Vec3::new(1.0, 0.0, -0.3), &th.angular_velocity);
/// let mut p = SVector::from(ODE_NEUTRAL);
/// p[0] = 0.9;
/// let opts = IdentifyOptions {
///     free: Parameter::parse_list("lift")?,
///     noise: Some(NoiseModel {
///         position: [1e-4; 3], velocity: [1e-2; 3], acceleration: None, source: "given",
///     }),
///     ..IdentifyOptions::default()
/// };
/// let states = flight.states(0.0, &y0, &p, &times, &opts.integrator)?;
/// let v = |s: &danaus_dynamics::PrescribedWingsState, o| {
///     Vec3::new(s.vector[o], s.vector[o + 1], s.vector[o + 2])
/// };
/// let recording = Recording {
///     times: times.clone(),
///     position: states.iter().map(|s| v(s, 0)).collect(),
///     velocity: states.iter().map(|s| v(s, 3)).collect(),
///     acceleration: None,
/// };
/// let thorax = ThoraxRecording {
///     attitude: states.iter().map(|s| s.rotations[0]).collect(),
///     angular_velocity: states.iter().map(|s| v(s, 6)).collect(),
///     noise: [1e-3; 3],
///     source: "given",
/// };
/// let id = identify_thorax(&flight, k.period(), &recording, &thorax, &opts)?;
/// assert!(id.converged);
/// assert!((id.estimate("lift").unwrap().value.unwrap() - 0.9).abs() < 1e-5);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// As [`super::identify`], and a fit target other than the trajectory, a recorded
/// attitude of the wrong length or not a rotation, a training wingbeat with fewer than
/// [`MIN_SEGMENT_SAMPLES`] samples ([`IdentifyError`], each naming the item).
pub fn identify_thorax<P: WingKinematics + Sync>(
    flight: &ScaledFree<'_, P>,
    period: f64,
    recording: &Recording,
    thorax: &ThoraxRecording,
    options: &IdentifyOptions,
) -> Result<Identification, IdentifyError> {
    recording.validate()?;
    let n = recording.times.len();
    thorax.validate(n)?;
    if !(period.is_finite() && period > 0.0) {
        return Err(IdentifyError::Option {
            field: "period",
            reason: format!("{period} s is not a positive wingbeat period"),
        });
    }
    if options.fit != FitTarget::Trajectory {
        return Err(IdentifyError::Option {
            field: "fit",
            reason: format!(
                "`{}`: the free-thorax model (62) fits the trajectory only (position, \
                 velocity and attitude)",
                options.fit.name()
            ),
        });
    }
    check_available(flight.body, flight.variants, &options.free)?;
    let available = recording.wingbeats(period);
    if available == 0 {
        return Err(IdentifyError::TrainingWindow {
            window: options.train.map_or("all".into(), |w| w.to_string()),
            reason: format!(
                "the recording ({:.4} s) is shorter than one wingbeat ({period:.4} s)",
                recording.times[n - 1] - recording.times[0]
            ),
        });
    }
    let train = options.train.unwrap_or(WingbeatRange {
        first: 1,
        last: available,
    });
    train.check(available)?;
    let noise = checked_noise(recording, options)?;
    let s6 = noise.sigmas();
    let sigmas = [
        s6[0],
        s6[1],
        s6[2],
        s6[3],
        s6[4],
        s6[5],
        thorax.noise[0],
        thorax.noise[1],
        thorax.noise[2],
    ];
    let wingbeat: Vec<Option<usize>> = (0..n)
        .map(|i| recording.wingbeat_of(i, period, available))
        .collect();
    // Every complete wingbeat is a segment; the incomplete tail is flown on the last.
    let mut all: Vec<Segment> = (1..=available)
        .map(|k| {
            let samples: Vec<usize> = (0..n).filter(|&i| wingbeat[i] == Some(k)).collect();
            Segment {
                wingbeat: k,
                node: samples.first().copied().unwrap_or(0),
                samples,
            }
        })
        .collect();
    for s in &all {
        if train.contains(s.wingbeat) && s.samples.len() < MIN_SEGMENT_SAMPLES {
            return Err(IdentifyError::TrainingWindow {
                window: train.to_string(),
                reason: format!(
                    "wingbeat {} holds {} recorded sample(s); a segment of the free thorax \
                     needs at least {MIN_SEGMENT_SAMPLES} ({FREE_COORDINATES} node unknowns)",
                    s.wingbeat,
                    s.samples.len()
                ),
            });
        }
    }
    let record = |i: usize| -> [f64; FREE_COORDINATES] {
        let (x, v, w) = (
            recording.position[i],
            recording.velocity[i],
            thorax.angular_velocity[i],
        );
        [
            x[0], x[1], x[2], v[0], v[1], v[2], w[0], w[1], w[2], 0.0, 0.0, 0.0,
        ]
    };
    let training: Vec<Segment> = all
        .iter()
        .filter(|s| train.contains(s.wingbeat))
        .cloned()
        .collect();
    let shared: Vec<Parameter> = options
        .free
        .iter()
        .copied()
        .filter(|p| p.index() >= 6)
        .collect();
    let mut node_free: Vec<usize> = options
        .free
        .iter()
        .filter(|p| p.index() < 6)
        .map(|p| p.index())
        .collect();
    node_free.sort_unstable();
    node_free.extend(6..FREE_COORDINATES);
    let mut base = [0.0; FULL_PARAMETERS];
    base[..6].copy_from_slice(&record(training[0].node)[..6]);
    base[6..].copy_from_slice(&options.initial);
    let shared_bounds = bounds_of(&shared, options, &base)?;
    let node_bound = |j: usize| -> (f64, f64) {
        match j {
            0..6 => {
                let p = Parameter::ALL[j];
                options
                    .bounds
                    .iter()
                    .find(|(q, _, _)| *q == p)
                    .map_or(p.default_bounds(), |(_, lo, hi)| (*lo, *hi))
            }
            6..9 => (-ANGULAR_VELOCITY_BOUND, ANGULAR_VELOCITY_BOUND),
            _ => (-ATTITUDE_OFFSET_BOUND, ATTITUDE_OFFSET_BOUND),
        }
    };
    let base_nodes: Vec<[f64; FREE_COORDINATES]> =
        training.iter().map(|s| record(s.node)).collect();
    let mut lo: Vec<f64> = shared_bounds.iter().map(|b| b.0).collect();
    let mut hi: Vec<f64> = shared_bounds.iter().map(|b| b.1).collect();
    for (s, node) in training.iter().zip(&base_nodes) {
        for &j in &node_free {
            let (l, h) = node_bound(j);
            if !(l..=h).contains(&node[j]) {
                return Err(IdentifyError::Option {
                    field: "bounds",
                    reason: format!(
                        "wingbeat {}'s node {}: [{l}, {h}] must hold the recorded value {}",
                        s.wingbeat, NODE_NAMES[j], node[j]
                    ),
                });
            }
            lo.push(l);
            hi.push(h);
        }
    }
    let mut problem = Shooting {
        flight,
        recording,
        thorax,
        segments: training,
        sigmas,
        shared: shared.clone(),
        node_free: node_free.clone(),
        base_p: options.initial,
        base_nodes,
        options,
    };
    let theta0 = problem.theta0();
    let settings = Settings {
        max_iterations: options.max_iterations,
        cost_tolerance: options.cost_tolerance,
        step_tolerance: options.step_tolerance,
    };
    let fit = levenberg_marquardt(
        &mut problem,
        &theta0,
        &DVector::from_vec(lo),
        &DVector::from_vec(hi),
        &settings,
    )?;
    let stats = statistics(
        &fit.jacobian,
        &fit.residual,
        options.identifiability_threshold,
    );
    // What the data do not determine keeps its start value.
    let kept = DVector::from_fn(theta0.len(), |c, _| {
        if stats.identifiable[c] {
            fit.theta[c]
        } else {
            theta0[c]
        }
    });
    let (p_after, nodes_after) = problem.unpack(&kept);
    let p_before = SVector::from(options.initial);
    let mut final_values = base;
    final_values[..6].copy_from_slice(&nodes_after[0][..6]);
    final_values[6..].copy_from_slice(p_after.as_slice());
    // Every wingbeat flown from its node: the fitted one in training, else the recorded.
    if let Some(last) = all.last_mut() {
        last.samples
            .extend((0..n).filter(|&i| wingbeat[i].is_none()));
    }
    let node_of = |s: &Segment, fitted: bool| -> [f64; FREE_COORDINATES] {
        match problem
            .segments
            .iter()
            .position(|t| t.wingbeat == s.wingbeat)
        {
            Some(k) if fitted => nodes_after[k],
            _ => record(s.node),
        }
    };
    let fly = |p: &SVector<f64, ODE_PARAMETERS>, fitted: bool| {
        let mut states = vec![SVector::<f64, 6>::zeros(); n];
        let mut attitudes = vec![Mat3::identity(); n];
        let mut accelerations = vec![Vec3::zeros(); n];
        for s in &all {
            let y0 = node_state(&thorax.attitude[s.node], &node_of(s, fitted));
            let times: Vec<f64> = s.samples.iter().map(|&i| recording.times[i]).collect();
            let fail = |source| IdentifyError::Integration {
                at: format!("wingbeat {} from its node", s.wingbeat),
                source,
            };
            let ys = flight
                .states(times[0], &y0, p, &times, &options.integrator)
                .map_err(fail)?;
            for ((&i, y), &t) in s.samples.iter().zip(&ys).zip(&times) {
                states[i] = y.vector.fixed_rows::<6>(0).into_owned();
                attitudes[i] = y.rotations[0];
                let d = flight.derivative(t, y, p).map_err(|source| {
                    fail(danaus_dynamics::integrate::IntegrationError::Rhs { t, source })
                })?;
                accelerations[i] = d.vector.fixed_rows::<3>(3).into_owned();
            }
        }
        Ok::<_, IdentifyError>((states, attitudes, accelerations))
    };
    let (before, before_att, before_acc) = fly(&p_before, false)?;
    let (after, after_att, after_acc) = fly(&p_after, true)?;
    let mass = flight.body.mass_model().total_mass();
    let attitude_rms = |att: &[Mat3], idx: &[usize]| {
        let sum: f64 = idx
            .iter()
            .map(|&i| so3::log(&(thorax.attitude[i].transpose() * att[i])).norm_squared())
            .sum();
        (sum / idx.len() as f64).sqrt()
    };
    let s6 = noise.sigmas();
    let agreement = |idx: &[usize]| {
        let one = |states: &[SVector<f64, 6>], att: &[Mat3], acc: &[Vec3]| {
            Agreement::over(recording, states, idx, &s6, Some((acc, mass))).map(|mut a| {
                a.attitude_rms = Some(attitude_rms(att, idx));
                a
            })
        };
        Some(BeforeAfter {
            before: one(&before, &before_att, &before_acc)?,
            after: one(&after, &after_att, &after_acc)?,
        })
    };
    let in_window = |fitted: bool| -> Vec<usize> {
        (0..n)
            .filter(|&i| wingbeat[i].is_some_and(|k| train.contains(k) == fitted))
            .collect()
    };
    let training_fit = agreement(&in_window(true)).ok_or(IdentifyError::TrainingWindow {
        window: train.to_string(),
        reason: "no recorded sample falls in it".into(),
    })?;
    let t0 = recording.times[0];
    let per_wingbeat = wingbeat_errors(&wingbeat, available, &train, t0, period, &agreement);
    let columns: Vec<usize> = (0..shared.len()).collect();
    let (parameters, correlation) =
        estimates(&shared, &columns, &fit.theta, &stats, &base, &shared_bounds);
    let mut not_identifiable: Vec<String> = shared
        .iter()
        .enumerate()
        .filter(|(c, _)| !stats.identifiable[*c])
        .map(|(_, p)| p.name())
        .collect();
    let nodes = problem
        .segments
        .iter()
        .enumerate()
        .map(|(s, segment)| {
            let mut standard_errors = [None; FREE_COORDINATES];
            for (m, &j) in node_free.iter().enumerate() {
                let c = problem.node_column(s) + m;
                let se = stats.covariance[(c, c)].sqrt();
                if stats.identifiable[c] {
                    standard_errors[j] = se.is_finite().then_some(se);
                } else {
                    not_identifiable
                        .push(format!("wingbeat{}.{}", segment.wingbeat, NODE_NAMES[j]));
                }
            }
            let state: PrescribedWingsState =
                node_state(&thorax.attitude[segment.node], &nodes_after[s]);
            NodeEstimate {
                wingbeat: segment.wingbeat,
                time: recording.times[segment.node],
                values: nodes_after[s],
                standard_errors,
                thorax_pitch: euler::euler_321(&state.rotations[0])[1],
            }
        })
        .collect();
    let finite = |x: f64| x.is_finite().then_some(x);
    Ok(Identification {
        model: IdentifyModel::Thorax,
        converged: fit.converged,
        stop_reason: fit.reason,
        iterations: fit.iterations,
        parameters,
        not_identifiable,
        correlation,
        condition_number: finite(stats.condition),
        condition_number_identifiable: finite(stats.condition_identifiable),
        residual_variance: stats.residual_variance,
        noise,
        period,
        wingbeats_available: available,
        train,
        training: training_fit,
        prediction: agreement(&in_window(false)),
        per_wingbeat,
        fit: options.fit,
        final_values,
        thorax: Some(ThoraxFit {
            attitude_noise: thorax.noise,
            attitude_noise_source: thorax.source,
            nodes,
            simulated_attitude: [before_att, after_att],
        }),
        simulated: [before, after],
        simulated_acceleration: [before_acc, after_acc],
    })
}
