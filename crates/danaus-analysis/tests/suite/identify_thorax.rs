//! Identification of the free thorax (62) by multiple shooting on synthetic flights of
//! Danaus's own (62): the per-segment sensitivities against central differences of whole
//! segment runs, the recovery of known scales within the reported standard errors, and
//! the errors of bad input.

use danaus_aero::AeroOptions;
use danaus_analysis::identify::{
    FREE_COORDINATES, FitTarget, IdentifyError, IdentifyModel, IdentifyOptions, ModelVariants,
    ODE_NEUTRAL, ODE_PARAMETERS, Parameter, Recording, ScaledFree, ThoraxRecording, WingbeatRange,
    identify_thorax,
};
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{PrescribedWingsModel, PrescribedWingsState};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Vec3, so3};
use nalgebra::{SVector, Vector3};

use super::identify::{
    EPS_RUN, EPS_VAR, Normal, RATE, SIGMA_V, SIGMA_X, TRUE, given_noise, monarch,
};

/// The documented attitude noise of the synthetic trials: white, Gaussian, independent
/// about each body axis, `R_rec = R exp(sigma n)`, 2 mrad (0.11 deg).
const SIGMA_R: f64 = 2e-3;
/// The noise on the recorded body rate, which only starts the nodes (rad/s).
const SIGMA_W: f64 = 0.5;

/// The start of the synthetic flights: the paper's thorax attitude and rate at 0, flying
/// at 1 m/s forward and 0.3 m/s up.
fn start(k: &FlightKinematics) -> PrescribedWingsState {
    let th = k.thorax(0.0);
    PrescribedWingsModel::<FlightKinematics>::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::new(1.0, 0.0, -0.3),
        &th.angular_velocity,
    )
}

/// The difference of two states of (62) in the coordinates `(x, x_dot, Omega, eta)`,
/// `eta = log(R_b^T R_a)`.
fn difference(a: &PrescribedWingsState, b: &PrescribedWingsState) -> SVector<f64, 12> {
    let mut d = SVector::<f64, 12>::zeros();
    d.fixed_rows_mut::<9>(0).copy_from(&(a.vector - b.vector));
    d.fixed_rows_mut::<3>(9)
        .copy_from(&so3::log(&(b.rotations[0].transpose() * a.rotations[0])));
    d
}

/// The per-segment sensitivities of (62) from the variational equations agree with
/// central differences of whole segment runs, for every parameter column the paper's
/// aerodynamics has (the three scales, the three kinematic offsets, the wing mass-centre
/// offset) and every differentiated start coordinate (velocity, body rate, attitude; the
/// attitude displaced as `R0 exp(h e_a)`), half a wingbeat and a whole wingbeat from the
/// node, within the a-priori bound of the (63) check
/// (`sensitivities_match_richardson_central_differences`) adapted to an unstable flow:
/// the Richardson estimate `|D(h) - D(h/2)| / 3` of the quotient's truncation, plus the
/// runs' error `3 N eps_run (1 + |y|) / h`, the variational integration's
/// `N_var eps_var max(1, |S|)` and the 1e-8 relative error of its difference-quotient
/// Jacobians (of the column's largest value over the segment), these three multiplied by
/// the segment's growth `max(1, |Phi(t)|_F)` (a local error made on the way is carried to
/// `t` by the flow, which (62) amplifies where (63) damps). The attitude rows are the
/// differences of `log(R*^T R)`, which the right-trivialised perturbation
/// `R = R* exp(eta)` of the variational equations describes; the position columns are
/// the identity (frozen: (62) does not depend on `x`) and are not checked.
#[test]
fn free_thorax_sensitivities_match_richardson_central_differences() {
    const P: usize = ODE_PARAMETERS;
    let body = monarch(AeroOptions::default());
    let k = FlightKinematics::monarch_paper();
    let variants = ModelVariants::new(&body);
    let flight = ScaledFree {
        body: &body,
        joints: &k,
        variants: Some(&variants),
    };
    let times = [0.5 * k.period(), k.period()];
    let p = SVector::from(TRUE);
    let y0 = start(&k);
    let mut free = [false; P];
    free[..7].fill(true);
    let var = IntegratorOptions::adaptive(EPS_VAR, 1e-12);
    let (samples, var_stats) = flight
        .sensitivities_with_stats(0.0, &y0, &p, free, 1e-6, &times, &var)
        .unwrap();
    let var_steps = (var_stats.accepted_steps + var_stats.rejected_steps) as f64;
    let run = IntegratorOptions::adaptive(EPS_RUN, EPS_RUN);
    let reference = flight.states(0.0, &y0, &p, &times, &run).unwrap();
    let run_steps = std::cell::Cell::new(0usize);
    let fly = |y: &PrescribedWingsState, q: &SVector<f64, P>| {
        let (s, stats) = flight.states_with_stats(0.0, y, q, &times, &run).unwrap();
        run_steps.set(
            run_steps
                .get()
                .max(stats.accepted_steps + stats.rejected_steps),
        );
        s
    };
    // Columns: the parameters 0..7, then the start coordinates 3..12.
    let columns: Vec<usize> = (0..7).chain(P + 3..P + FREE_COORDINATES).collect();
    for column in columns {
        let h = if column == 6 { 1e-4 } else { 1e-3 };
        let quotient = |d: f64| {
            let shifted = |d: f64| {
                let (mut y, mut q) = (y0, p);
                if column < P {
                    q[column] += d;
                } else if column - P < 9 {
                    y.vector[column - P] += d;
                } else {
                    let mut e = Vector3::zeros();
                    e[column - P - 9] = d;
                    y.rotations[0] *= so3::exp(&e);
                }
                fly(&y, &q)
            };
            let (a, b) = (shifted(d), shifted(-d));
            a.iter()
                .zip(&b)
                .zip(&reference)
                .map(|((a, b), r)| (difference(a, r) - difference(b, r)) / (2.0 * d))
                .collect::<Vec<_>>()
        };
        let (d1, d2) = (quotient(h), quotient(h / 2.0));
        let column_of = |sample: &danaus_analysis::identify::FreeSample| {
            if column < P {
                sample.psi.column(column).into_owned()
            } else {
                sample.phi.column(column - P).into_owned()
            }
        };
        let largest = samples
            .iter()
            .map(|s| column_of(s).norm())
            .fold(0.0, f64::max);
        for (s, sample) in samples.iter().enumerate() {
            let analytic = column_of(sample);
            // The flow's growth from the node: what carries a local error to `t`.
            let growth = sample.phi.norm().max(1.0);
            let richardson = (d2[s] * 4.0 - d1[s]) / 3.0;
            let e_run = run_steps.get() as f64 * EPS_RUN * (1.0 + sample.state.vector.norm());
            let bound = (d1[s] - d2[s]).norm() / 3.0
                + growth
                    * (3.0 * e_run / h
                        + var_steps * EPS_VAR * analytic.norm().max(1.0)
                        + 1e-8 * largest);
            let err = (analytic - richardson).norm();
            eprintln!(
                "column {column}, t = {:.4}: error {:.2e} of |S| = {:.3e}, bound {:.2e} of it, growth {growth:.1}",
                times[s],
                err / analytic.norm(),
                analytic.norm(),
                bound / analytic.norm()
            );
            assert!(
                err < bound,
                "column {column}, t = {}: |variational - Richardson| = {err:.3e} > {bound:.3e}",
                times[s]
            );
            // The comparison is not vacuous: the bound is below 1 % of the sensitivity.
            assert!(
                bound < 1e-2 * analytic.norm(),
                "column {column}: bound {bound:.3e} against |S| = {:.3e}",
                analytic.norm()
            );
        }
    }
}

/// A flight of Danaus's (62) from [`start`] with the parameters `p`, sampled at `rate`
/// over `wingbeats` wingbeats, with the documented noise of `seed` (none for `None`):
/// [`SIGMA_X`] on the position, [`SIGMA_V`] on the velocity, [`SIGMA_R`] about each body
/// axis on the attitude, [`SIGMA_W`] on the body rate (which only starts the nodes).
fn synthetic_free(
    flight: &ScaledFree<'_, &FlightKinematics>,
    k: &FlightKinematics,
    wingbeats: f64,
    p: [f64; ODE_PARAMETERS],
    seed: Option<u64>,
    rate: f64,
) -> (Recording, ThoraxRecording) {
    let n = (wingbeats * k.period() * rate).floor() as usize;
    let times: Vec<f64> = (0..=n).map(|i| i as f64 / rate).collect();
    let exact = IntegratorOptions::adaptive(1e-11, 1e-13);
    let states = flight
        .states(0.0, &start(k), &SVector::from(p), &times, &exact)
        .unwrap();
    let mut g = Normal(seed.unwrap_or(0));
    let mut noise = |s: f64| if seed.is_some() { s * g.sample() } else { 0.0 };
    let mut v3 = |y: &PrescribedWingsState, o: usize, s: f64| {
        Vec3::new(
            y.vector[o] + noise(s),
            y.vector[o + 1] + noise(s),
            y.vector[o + 2] + noise(s),
        )
    };
    let position = states.iter().map(|y| v3(y, 0, SIGMA_X)).collect();
    let velocity = states.iter().map(|y| v3(y, 3, SIGMA_V)).collect();
    let angular_velocity = states.iter().map(|y| v3(y, 6, SIGMA_W)).collect();
    let attitude = states
        .iter()
        .map(|y| {
            let e = v3(
                &PrescribedWingsState::new([y.rotations[0]], SVector::zeros()),
                0,
                SIGMA_R,
            );
            y.rotations[0] * so3::exp(&e)
        })
        .collect();
    (
        Recording {
            times,
            position,
            velocity,
            acceleration: None,
        },
        ThoraxRecording {
            attitude,
            angular_velocity,
            noise: [SIGMA_R; 3],
            source: "given",
        },
    )
}

/// Known scales (lift 0.85, drag 1.2, rotational 0.7 of the paper's) are recovered from
/// two wingbeats of Danaus's own (62) at 200 Hz under the documented noise, every node
/// (position, velocity, body rate, attitude offset) estimated with them: each estimate
/// within 3.5 of its reported standard errors of the truth (a normal deviate beyond 3.5
/// has probability 4.7e-4, so the six checks of two seeds fail a correct implementation
/// with probability below 0.3 %; two seeds only, for the test's time), and the residual
/// variance `s^2` near 1, as it must be when the weights are the noise's (with about 430
/// residuals its standard deviation is `sqrt(2 / 430) = 0.07`; the interval
/// `[0.75, 1.3]` is four of them).
#[test]
fn a_synthetic_free_flight_is_recovered_within_its_standard_errors() {
    let body = monarch(AeroOptions::default());
    let k = FlightKinematics::monarch_paper();
    let flight = ScaledFree {
        body: &body,
        joints: &k,
        variants: None,
    };
    let truth = [0.85, 1.2, 0.7];
    let mut p = ODE_NEUTRAL;
    p[..3].copy_from_slice(&truth);
    for seed in [11, 12] {
        let (rec, thorax) = synthetic_free(&flight, &k, 2.05, p, Some(seed), RATE);
        let options = IdentifyOptions {
            free: Parameter::parse_list("x0,v0,lift,drag,rotational").unwrap(),
            noise: Some(given_noise()),
            ..IdentifyOptions::default()
        };
        let id = identify_thorax(&flight, k.period(), &rec, &thorax, &options).unwrap();
        assert!(id.converged, "seed {seed}: {}", id.stop_reason);
        assert_eq!(id.model, IdentifyModel::Thorax);
        assert!(id.not_identifiable.is_empty(), "{:?}", id.not_identifiable);
        let fit = id.thorax.as_ref().unwrap();
        assert_eq!(fit.nodes.len(), 2);
        for (name, t) in ["lift", "drag", "rotational"].iter().zip(truth) {
            let e = id.estimate(name).unwrap();
            let (v, se) = (e.value.unwrap(), e.standard_error.unwrap());
            let z = (v - t) / se;
            eprintln!("seed {seed}: {name} = {v:.5} +- {se:.2e} (truth {t}, z = {z:+.2})");
            assert!(
                z.abs() < 3.5,
                "seed {seed}: {name} = {v} +- {se}, truth {t}"
            );
        }
        let s2 = id.residual_variance;
        eprintln!("seed {seed}: s^2 = {s2:.3}, {} iterations", id.iterations);
        assert!((0.75..1.3).contains(&s2), "seed {seed}: s^2 = {s2}");
    }
}

/// Bad input to the free-thorax fit: a force fit, a wingbeat with too few samples for its
/// node, a recorded attitude of the wrong length, a training window beyond the
/// recording: each a one-line typed error naming the item.
#[test]
fn bad_free_thorax_input_is_a_one_line_error() {
    let body = monarch(AeroOptions::default());
    let k = FlightKinematics::monarch_paper();
    let flight = ScaledFree {
        body: &body,
        joints: &k,
        variants: None,
    };
    let options = IdentifyOptions {
        free: Parameter::parse_list("v0,lift").unwrap(),
        noise: Some(given_noise()),
        ..IdentifyOptions::default()
    };
    let one_line = |e: &IdentifyError| {
        let s = e.to_string();
        assert_eq!(s.lines().count(), 1, "{s}");
        s
    };
    let (rec, thorax) = synthetic_free(&flight, &k, 1.05, ODE_NEUTRAL, None, RATE);
    let force = IdentifyOptions {
        fit: FitTarget::Both,
        ..options.clone()
    };
    let e = identify_thorax(&flight, k.period(), &rec, &thorax, &force).unwrap_err();
    let s = one_line(&e);
    assert!(s.contains("`fit`") && s.contains("(62)"), "{s}");
    let mut short = thorax.clone();
    short.attitude.pop();
    let e = identify_thorax(&flight, k.period(), &rec, &short, &options).unwrap_err();
    let s = one_line(&e);
    assert!(
        matches!(
            e,
            IdentifyError::Recording {
                field: "attitude",
                ..
            }
        ),
        "{s}"
    );
    let beyond = IdentifyOptions {
        train: Some(WingbeatRange { first: 1, last: 2 }),
        ..options.clone()
    };
    let e = identify_thorax(&flight, k.period(), &rec, &thorax, &beyond).unwrap_err();
    assert!(one_line(&e).contains("only 1 complete wingbeat"), "{e}");
    // Two samples a wingbeat: fewer than a node needs.
    let (sparse, sparse_thorax) =
        synthetic_free(&flight, &k, 2.05, ODE_NEUTRAL, None, 1.5 / k.period());
    let e = identify_thorax(&flight, k.period(), &sparse, &sparse_thorax, &options).unwrap_err();
    let s = one_line(&e);
    assert!(
        matches!(e, IdentifyError::TrainingWindow { .. }) && s.contains("at least 3"),
        "{s}"
    );
}
