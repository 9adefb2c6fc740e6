//! The learning environment on the (62) wingbeat map: its observation is the sensors'
//! reading of the true error, its reward the LQR's stage cost, its flights independent
//! and reproducible, and the LQR law, optimal on the linearised map for that cost, earns
//! more than no control on the nonlinear one.

use danaus_control::environment::{DIVERGED_ATTITUDE_RAD, DIVERGED_VELOCITY_MPS};
use danaus_control::{Bounds, EnvironmentOptions, SensorOptions, WingbeatEnvironments};
use danaus_dynamics::integrate::IntegratorOptions;
use nalgebra::DVector;

use super::closed_loop::{CONTROLS, setup};

fn integrator() -> IntegratorOptions {
    IntegratorOptions::adaptive(1e-9, 1e-11)
}

/// A batch of `n` flights about the shared (62) trim with `options`, or its error.
fn try_batch(
    options: EnvironmentOptions,
    n: usize,
) -> danaus_control::Result<WingbeatEnvironments> {
    let s = setup();
    WingbeatEnvironments::new(
        s.body.clone(),
        s.k.clone(),
        &s.trim,
        &Bounds::default(),
        integrator(),
        options,
        n,
    )
}

/// [`try_batch`] of options that are valid.
fn batch(options: EnvironmentOptions, n: usize) -> WingbeatEnvironments {
    try_batch(options, n).unwrap()
}

fn exact() -> EnvironmentOptions {
    EnvironmentOptions {
        sensors: SensorOptions::exact(),
        ..EnvironmentOptions::default()
    }
}

/// With exact sensors the observation is the true error `z - z*` in the LQR's
/// coordinates (velocity, rates, attitude), at the start and after a step; the reward is
/// `-(e^T e + u^T u)` of that error and the applied action; the trim flown with zero
/// action returns to its start (the orbit is periodic).
#[test]
fn exact_sensors_observe_the_error_and_the_reward_is_the_lqr_stage_cost() {
    let mut env = batch(exact(), 1);
    let o0 = env.reset(0, 7).unwrap();
    let e0 = env.error(0);
    for (k, (o, e)) in o0.iter().zip(&e0).enumerate() {
        assert!((o - e).abs() < 1e-12, "{k}: {o} vs {e}");
    }
    let u = [0.01, -0.02, 0.005, 0.0, 0.003, -0.001];
    let step = env.step(&u).unwrap();
    let e1 = env.error(0);
    for (o, e) in step.observations.iter().zip(&e1) {
        assert!((o - e).abs() < 1e-12);
    }
    let cost: f64 = e1.iter().map(|x| x * x).sum::<f64>() + u.iter().map(|x| x * x).sum::<f64>();
    assert!(
        (step.rewards[0] + cost).abs() <= 1e-14 * cost,
        "{} vs {cost}",
        step.rewards[0]
    );
    assert!(!step.terminated[0] && !step.truncated[0]);

    // No perturbation, no action: the trimmed orbit comes back to its start to the
    // trim's periodicity (its residual tolerance 1e-7, times a margin for the
    // integrator's error at rtol 1e-9).
    let mut still = batch(
        EnvironmentOptions {
            perturbation: [0.0; 9],
            ..exact()
        },
        1,
    );
    let o = still.reset(0, 0).unwrap();
    assert!(o.iter().all(|x| x.abs() < 1e-15), "{o:?}");
    let step = still.step(&[0.0; 6]).unwrap();
    let e = DVector::from_row_slice(&step.observations).norm();
    assert!(e < 1e-6, "{e:e}");
}

/// A seed fixes a flight: the same seed, the same start and observations; a batch of
/// three steps each flight exactly as a batch of one (the parallel step keeps the
/// flights apart); the default sensors' noise makes the observation differ from the
/// error.
#[test]
fn flights_are_seeded_and_independent() {
    let actions = [
        [0.01, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, -0.01, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.01, 0.0, 0.002, 0.0],
    ];
    let mut three = batch(EnvironmentOptions::default(), 3);
    let mut starts = Vec::new();
    for i in 0..3 {
        starts.push(three.reset(i, 100 + i as u64).unwrap());
    }
    let flat: Vec<f64> = actions.iter().flatten().copied().collect();
    let step3 = three.step(&flat).unwrap();
    let rows = three.observation_size();
    for i in 0..3 {
        let mut one = batch(EnvironmentOptions::default(), 1);
        assert_eq!(one.reset(0, 100 + i as u64).unwrap(), starts[i]);
        let step1 = one.step(&actions[i]).unwrap();
        assert_eq!(
            step1.observations,
            step3.observations[i * rows..(i + 1) * rows]
        );
        assert_eq!(step1.rewards[0], step3.rewards[i]);
    }
    assert_ne!(starts[0], starts[1]);
    let e = three.error(0);
    let noisy = (0..9).any(|k| (step3.observations[k] - e[k]).abs() > 1e-9);
    assert!(noisy, "the default sensors are noisy");
}

/// From the default start perturbation the LQR law `u = -K e` (on the true error, exact
/// sensors) earns more over 30 wingbeats than holding the trim: the open-loop orbit is
/// unstable (|mu| > 1) and the LQR minimises this very cost on the linearised map. Held
/// open loop long enough, the flight diverges and terminates at the documented limits.
#[test]
fn the_lqr_law_beats_no_control_and_no_control_diverges() {
    let s = setup();
    assert!(s.lin.open_loop_multipliers[0].modulus() > 1.0);
    let n = 30;
    let mut lqr = batch(exact(), 1);
    let mut none = batch(exact(), 1);
    let mut o = lqr.reset(0, 3).unwrap();
    none.reset(0, 3).unwrap();
    let (mut r_lqr, mut r_none) = (0.0, 0.0);
    for _ in 0..n {
        let e = DVector::from_row_slice(&o);
        let u = -(&s.lqr.gain * e);
        let step = lqr.step(u.as_slice()).unwrap();
        o = step.observations;
        r_lqr += step.rewards[0];
        r_none += none.step(&[0.0; 6]).unwrap().rewards[0];
    }
    assert!(r_lqr > r_none, "LQR {r_lqr:e} vs none {r_none:e}");
    assert_eq!(CONTROLS.to_vec(), lqr.controls());

    let mut open = batch(
        EnvironmentOptions {
            max_wingbeats: 400,
            ..exact()
        },
        1,
    );
    open.reset(0, 3).unwrap();
    let mut ended = None;
    for k in 1..=400 {
        let step = open.step(&[0.0; 6]).unwrap();
        if step.terminated[0] {
            ended = Some(k);
            break;
        }
    }
    let k = ended.expect("the open loop diverges within 400 wingbeats");
    let e = open.error(0);
    let v = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
    let a = (e[6] * e[6] + e[7] * e[7] + e[8] * e[8]).sqrt();
    assert!(
        v > DIVERGED_VELOCITY_MPS || a > DIVERGED_ATTITUDE_RAD * (1.0 - 1e-12) || !v.is_finite(),
        "wingbeat {k}: v {v}, attitude {a}"
    );
}

/// Bad input is a one-line error naming what is wrong.
#[test]
fn bad_options_and_actions_are_named() {
    let make = |o: EnvironmentOptions, n: usize| try_batch(o, n).err().map(|e| e.to_string());
    let d = EnvironmentOptions::default();
    let mut negative = d.clone();
    negative.perturbation[4] = -1.0;
    let mut twice = d.clone();
    twice.controls.push(twice.controls[0]);
    for (o, n, needle) in [
        (d.clone(), 0, "num_envs"),
        (negative, 1, "perturbation"),
        (twice, 1, "twice"),
        (
            EnvironmentOptions {
                max_wingbeats: 0,
                ..d.clone()
            },
            1,
            "max_wingbeats",
        ),
        (
            EnvironmentOptions {
                controls: vec![],
                ..d.clone()
            },
            1,
            "controls",
        ),
    ] {
        let e = make(o, n).expect("refused");
        assert!(e.contains(needle) && !e.contains('\n'), "{needle}: {e}");
    }
    let mut env = batch(d, 2);
    let e = env.step(&[0.0; 6]).unwrap_err().to_string();
    assert!(e.contains("actions") && e.contains("2 flights"), "{e}");
    let mut a = [0.0; 12];
    a[8] = f64::NAN;
    let e = env.step(&a).unwrap_err().to_string();
    assert!(e.contains("entry 8 (flight 1)"), "{e}");
    assert!(env.reset(2, 0).is_err());
}
