//! Sensors, delay and the per-wingbeat Kalman filter: with exact sensors and no delay the
//! estimate is the state; the filter's covariance is the Monte Carlo spread of its error
//! (a chi-square test); the loop with a delay is linearised by the delay-augmented map,
//! whose eigenvalues are the delay-free multipliers and zeros.

use danaus_control::estimation::Noise;
use danaus_control::sensitivity::retract;
use danaus_control::update::NP2;
use danaus_control::{
    ControlError, EstimationOptions, EstimatorDesign, Feedback, PrescribedWings, SensorOptions,
    SmoothFlight, delayed_closed_loop, fly_smooth,
};
use danaus_dynamics::integrate::State;
use danaus_lie::Vec3;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use super::closed_loop::setup;
use super::update::blend;

const EPS: f64 = f64::EPSILON;

/// The directions the consistency test resolves: standard deviations above this fraction
/// of the largest. Below it the filter's variance is smaller than the second-order
/// remainder of the map (measured quadratic coefficients of order 1 on errors of order
/// the largest deviation, so a remainder of that deviation squared) and no linear filter
/// can match it.
const FLOOR: f64 = 1e-2;

fn design(options: &EstimationOptions) -> EstimatorDesign<1, 9> {
    let s = setup();
    let b = blend();
    let plant = PrescribedWings::new(&s.body, &s.k);
    EstimatorDesign::new::<_, 12, { 9 + 144 + 12 * NP2 }>(
        &plant,
        &s.trim.start,
        &s.trim.params,
        &b.lin,
        &b.ctrl.update,
        options,
        &s.spec.integrator,
        1e-6,
    )
    .unwrap()
}

fn fly_on(design: &EstimatorDesign<1, 9>, y0: &State<1, 9>, n: usize) -> SmoothFlight<1, 9> {
    let s = setup();
    fly_smooth(
        &s.insect,
        &s.options,
        &s.k,
        &|body, k| Box::new(PrescribedWings::new(body, k)),
        &blend().ctrl,
        Feedback::Estimate(design),
        y0,
        n,
        &|_, _| Vec3::zeros(),
        &s.spec.integrator,
    )
    .unwrap()
}

fn perturbed(d: &[f64; 12]) -> State<1, 9> {
    retract(&setup().trim.start, d)
}

/// With noise-free sensors of the whole map state and no delay the filter's update is
/// `x + P H^T (H P H^T)^-1 (y - H x) = H^-1 y`: the estimate is the state. In floating
/// point the gain carries the condition of `S = H P H^T` (at most `(0.5 / 0.01)^2` of the
/// prior and `(1e-2 / 1e-4)^2` of the process noise, 1e4) times eps: bound 1e4 x 100 eps
/// relative to the state error.
#[test]
fn with_exact_sensors_and_no_delay_the_estimate_is_the_state() {
    let options = EstimationOptions {
        sensors: SensorOptions::exact(),
        ..EstimationOptions::default()
    };
    let d = design(&options);
    let mut p = [0.0; 12];
    p[3] = 0.03;
    p[6] = 0.3;
    p[11] = 1f64.to_radians();
    let f = fly_on(&d, &perturbed(&p), 5);
    for (k, (x, e)) in f.estimates.iter().zip(&f.errors).enumerate() {
        let err = (x - e).norm();
        eprintln!(
            "wingbeat {k}: |e| {:.3e}, |estimate - e| {err:.2e}",
            e.norm()
        );
        assert!(
            err <= 1e4 * 100.0 * EPS * (1.0 + e.norm()),
            "wingbeat {k}: {err:.3e}"
        );
    }
}

/// The filter is consistent: over independent flights whose start is drawn from the
/// filter's prior and whose sensors draw their noise (and the gyro bias) from their
/// seeds, the normalised estimation error `(x^ - x)^T P^-1 (x^ - x)` of the 12 filter
/// states (9 map states, 3 biases) on the `r` eigen-directions of `P` it resolves (see
/// [`FLOOR`]) is chi-square with `r` degrees of freedom per run if `P` is the covariance
/// of the error; summed over the runs, `nu = sum r`. Acceptance: within 4 standard
/// deviations `4 sqrt(2 nu)` of `nu` (two-sided false alarm 6e-5; 13 % relative for 200
/// runs of 9 directions). Delay 0.5 wingbeat: the measurement at mid-wingbeat, delivered
/// at the next start and predicted through the commands. The plant has no process
/// noise, so the filter assumes none; prior and noise are a tenth of the defaults, so
/// that the map's second-order remainder stays well below the tolerance.
#[test]
fn the_filter_covariance_is_the_monte_carlo_spread() {
    let mut options = EstimationOptions::default();
    options.filter.process_std = [0.0; 3];
    options.filter.initial_std = [2e-4, 5e-3, 2e-4];
    let sensors = &mut options.sensors;
    for s in [
        &mut sensors.velocity.noise_std,
        &mut sensors.rate_gyro.noise_std,
        &mut sensors.rate_gyro.bias_std,
        &mut sensors.attitude.noise_std,
    ] {
        *s *= 0.1;
    }
    options.delay_wingbeats = 0.5;
    let d = design(&options);
    let runs = 200usize;
    let wingbeats = 3;
    let nees: Vec<(f64, usize)> = (0..runs)
        .into_par_iter()
        .map(|r| -> (f64, usize) {
            let mut o = d.clone();
            o.options.sensors.seed = r as u64;
            // The start from the prior, from a seed of its own.
            let mut draw = Noise::new(1_000_000 + r as u64);
            let std = options.filter.initial_std;
            let mut p = [0.0; 12];
            for a in 0..3 {
                p[3 + a] = std[0] * draw.normal();
                p[6 + a] = std[1] * draw.normal();
                p[9 + a] = std[2] * draw.normal();
            }
            let f = fly_on(&o, &perturbed(&p), wingbeats);
            let k = wingbeats - 1;
            let e = &f.estimates[k] - &f.errors[k];
            // The NEES on the directions the filter resolves above the model's accuracy.
            let eig = f.covariances[k].clone().symmetric_eigen();
            let mut nees = 0.0;
            let mut dof = 0usize;
            let max = eig.eigenvalues.max();
            for (i, l) in eig.eigenvalues.iter().enumerate() {
                if *l > FLOOR * FLOOR * max {
                    let c = eig.eigenvectors.column(i).dot(&e);
                    nees += c * c / l;
                    dof += 1;
                }
            }
            (nees, dof)
        })
        .collect();
    let nu: f64 = nees.iter().map(|(_, d)| *d as f64).sum();
    let nees: Vec<f64> = nees.iter().map(|(n, _)| *n).collect();
    let sum: f64 = nees.iter().sum();
    let sd = (2.0 * nu).sqrt();
    eprintln!(
        "NEES: sum {sum:.1} over {runs} runs, expected {nu} +- {sd:.1} (mean per run {:.2})",
        sum / runs as f64
    );
    assert!((sum - nu).abs() <= 4.0 * sd, "{sum} vs {nu} +- 4 x {sd}");
}

/// The delay-augmented map of a lag `L` has the eigenvalues of the delay-free closed
/// loop `M_0 = [A B_from; 0 0] - [B_to; I] K` and `L (n + m)` more at zero: its
/// characteristic polynomial is `det(M - z I) = (-z)^{L (n + m)} det(M_0 - z I)`, checked at
/// points `z` away from the spectrum (LU determinants, rounding `dim eps cond`: 1e-8
/// relative), and each multiplier of the design above 1e-3 is a root (`sigma_min(M - mu I)`
/// at the rounding of `M` times its eigenvector condition, 1e-9 |M|); the spectral radii
/// agree.
#[test]
fn the_delay_augmented_map_has_the_delay_free_multipliers_and_zeros() {
    let b = blend();
    let (k_e, k_u) = (b.ctrl.law.gain.clone(), b.ctrl.previous_gain.clone());
    let free = delayed_closed_loop(&b.lin, &k_e, &k_u, 0).unwrap();
    let direct = &b.lin.augmented.a - &b.lin.augmented.b * &b.lqr.gain;
    assert!((&free - &direct).norm() <= 1e-14 * direct.norm());
    let dim0 = free.nrows();
    for lag in [1usize, 2] {
        let m = delayed_closed_loop(&b.lin, &k_e, &k_u, lag).unwrap();
        let n = m.nrows();
        assert_eq!(n, (lag + 1) * dim0);
        for z in [0.5, -0.7, 1.3, 2.0] {
            let lhs = (&m - DMatrix::identity(n, n) * z).determinant();
            let rhs = (-z).powi((n - dim0) as i32)
                * (&free - DMatrix::identity(dim0, dim0) * z).determinant();
            assert!(
                (lhs - rhs).abs() <= 1e-8 * rhs.abs(),
                "lag {lag}, z {z}: {lhs:.6e} vs {rhs:.6e}"
            );
        }
        let size = m.norm();
        for l in b
            .lqr
            .closed_loop_multipliers
            .iter()
            .filter(|l| l.modulus() > 1e-3)
        {
            // sigma_min(M - mu I) for complex mu via the real 2n x 2n form.
            let mut big = DMatrix::zeros(2 * n, 2 * n);
            let shifted = &m - DMatrix::identity(n, n) * l.re;
            big.view_mut((0, 0), (n, n)).copy_from(&shifted);
            big.view_mut((n, n), (n, n)).copy_from(&shifted);
            big.view_mut((0, n), (n, n))
                .copy_from(&(DMatrix::identity(n, n) * l.im));
            big.view_mut((n, 0), (n, n))
                .copy_from(&(DMatrix::identity(n, n) * -l.im));
            let smin = big.singular_values().min();
            assert!(
                smin <= 1e-9 * size,
                "lag {lag}, mu {l:?}: sigma_min {smin:.2e}"
            );
        }
        let mu = danaus_analysis::floquet::eigen(&m).unwrap();
        let rho = mu.iter().map(|(l, _)| l.modulus()).fold(0.0, f64::max);
        eprintln!(
            "lag {lag}: spectral radius {rho:.6} (delay-free {:.6})",
            b.lqr.closed_loop_multipliers[0].modulus()
        );
        assert!((rho - b.lqr.closed_loop_multipliers[0].modulus()).abs() <= 1e-8);
    }
}

/// The loop flown on delayed estimates (1.5 wingbeats: the measurement at mid-wingbeat
/// two wingbeats back) is linearised by the delay-augmented map: from the lag on, the
/// flown errors follow `X_{k+1} = M X_k` up to second order in the perturbation. The
/// drift of the unperturbed flight (the integrator) is subtracted; halving the
/// perturbation must divide the discrepancy by about 4 (between 3 and 5), where a wrong
/// map would leave a first-order discrepancy (ratio 2).
#[test]
fn the_loop_with_delay_is_linearised_by_the_delay_augmented_map() {
    let s = setup();
    let b = blend();
    let options = EstimationOptions {
        sensors: SensorOptions::exact(),
        delay_wingbeats: 1.5,
        ..EstimationOptions::default()
    };
    let d = design(&options);
    assert_eq!(d.lag, 2);
    let m = delayed_closed_loop(&b.lin, &b.ctrl.law.gain, &b.ctrl.previous_gain, d.lag).unwrap();
    let wingbeats = 8;
    let lag = d.lag;
    let (n, nc) = (9, 6);
    let state_of = |f: &SmoothFlight<1, 9>, k: usize| {
        // X_k = (e_k, ..., e_{k-L}, u_{k-1}, ..., u_{k-L-1}).
        let mut x = DVector::zeros((lag + 1) * (n + nc));
        for i in 0..=lag {
            x.rows_mut(i * n, n).copy_from(&f.errors[k - i].rows(0, n));
        }
        for i in 0..=lag {
            let j = k as isize - 1 - i as isize;
            if j >= 0 {
                let p = &f.log[j as usize].params;
                let u = DVector::from_iterator(
                    nc,
                    b.ctrl
                        .law
                        .controls
                        .iter()
                        .map(|c| p[c.index()] - s.trim.params[c.index()]),
                );
                x.rows_mut((lag + 1) * n + i * nc, nc).copy_from(&u);
            }
        }
        x
    };
    let discrepancy = |scale: f64, base: &SmoothFlight<1, 9>| {
        let mut p = [0.0; 12];
        p[3] = 2e-4 * scale;
        p[5] = -1e-4 * scale;
        p[7] = 2e-3 * scale;
        p[9] = 5e-3f64.to_radians() * scale;
        let f = fly_on(&d, &perturbed(&p), wingbeats);
        let mut x = state_of(&f, lag + 1) - state_of(base, lag + 1);
        for _ in lag + 1..wingbeats - 1 {
            x = &m * x;
        }
        let flown = state_of(&f, wingbeats - 1) - state_of(base, wingbeats - 1);
        let size = flown.rows(0, n).norm();
        ((flown.rows(0, n) - x.rows(0, n)).norm(), size)
    };
    let base = fly_on(&d, &s.trim.start, wingbeats);
    let (d1, s1) = discrepancy(1.0, &base);
    let (d2, s2) = discrepancy(0.5, &base);
    let ratio = d1 / d2;
    eprintln!(
        "delay 1.5: discrepancy {d1:.3e} (|e| {s1:.2e}) and {d2:.3e} (|e| {s2:.2e}) at half: ratio {ratio:.2}"
    );
    assert!((3.0..=5.0).contains(&ratio), "{ratio}");
    assert!(
        d1 < 0.2 * s1,
        "the linear map must describe the flight: {d1} vs {s1}"
    );
}

/// Every option is checked and named; the same seed flies the same flight and another
/// seed another; serde refuses unknown fields and fills missing ones from the defaults.
#[test]
fn options_are_checked_and_flights_reproducible() {
    let mut o = EstimationOptions::default();
    o.sensors.rate_gyro.noise_std = -1.0;
    let named = |o: &EstimationOptions, field: &str| match o.validate() {
        Err(ControlError::InvalidInput { field: f, .. }) => assert_eq!(f, field),
        other => panic!("{field}: {other:?}"),
    };
    named(&o, "sensors.rate_gyro.noise_std");
    let o = EstimationOptions {
        delay_wingbeats: 100.0,
        ..EstimationOptions::default()
    };
    named(&o, "delay_wingbeats");
    // A delay no shorter than the flight: no measurement would ever arrive.
    let late = design(&EstimationOptions {
        delay_wingbeats: 3.0,
        ..EstimationOptions::default()
    });
    let s = setup();
    match fly_smooth(
        &s.insect,
        &s.options,
        &s.k,
        &|body, k| Box::new(PrescribedWings::new(body, k)),
        &blend().ctrl,
        Feedback::Estimate(&late),
        &s.trim.start,
        3,
        &|_, _| Vec3::zeros(),
        &s.spec.integrator,
    ) {
        Err(ControlError::InvalidInput { field, .. }) => assert_eq!(field, "delay_wingbeats"),
        other => panic!("{:?}", other.map(|f| f.time)),
    }
    let mut o = EstimationOptions::default();
    o.filter.process_std[1] = f64::NAN;
    named(&o, "filter.process_std[1]");
    let mut o = EstimationOptions::default();
    o.sensors.motion_capture.enabled = true;
    o.sensors.motion_capture.frame_rate_hz = 0.0;
    named(&o, "sensors.motion_capture.frame_rate_hz");
    let parsed: EstimationOptions = serde_json::from_str(
        r#"{"delay_wingbeats": 1, "sensors": {"velocity": {"frame": "air"}}}"#,
    )
    .unwrap();
    assert_eq!(parsed.delay_wingbeats, 1.0);
    assert_eq!(
        parsed.sensors.velocity.noise_std,
        SensorOptions::default().velocity.noise_std
    );
    assert!(serde_json::from_str::<EstimationOptions>(r#"{"delay": 1}"#).is_err());
    assert!(
        serde_json::from_str::<EstimationOptions>(r#"{"sensors": {"rate_gyro": {"noise": 1}}}"#)
            .is_err()
    );
    // Reproducible, with motion capture at its frame rate.
    let mut o = EstimationOptions::default();
    o.sensors.motion_capture.enabled = true;
    let d = design(&o);
    let y0 = setup().trim.start;
    let (a, b) = (fly_on(&d, &y0, 2), fly_on(&d, &y0, 2));
    assert_eq!(a.estimates, b.estimates);
    assert_eq!(a.mocap, b.mocap);
    let mut other = d.clone();
    other.options.sensors.seed = 7;
    assert_ne!(fly_on(&other, &y0, 2).estimates[1], a.estimates[1]);
    let rate = o.sensors.motion_capture.frame_rate_hz;
    assert_eq!(a.mocap.len(), (a.time * rate).ceil() as usize);
    for (i, f) in a.mocap.iter().enumerate() {
        assert!((f.t - i as f64 / rate).abs() <= 1e-15);
    }
}
