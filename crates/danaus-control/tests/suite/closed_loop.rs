//! Linearisation, LQR and closed-loop flight of the (62) Monarch trimmed for the recorded
//! forward flight (1.30 m/s forward, 0.38 m/s climb).

use std::sync::OnceLock;
use std::time::Instant;

use danaus_control::sensitivity::{difference, retract};
use danaus_control::{
    Bounds, ClosedLoopReport, Controller, Linearisation, Lqr, NP, Parameter, Params,
    PrescribedWings, Trim, TrimSpec, fly, linearise, lqr, monte_carlo, trim,
};
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use nalgebra::DMatrix;

/// The six controls of the (62) LQR (shared with `update` and `estimation`).
pub const CONTROLS: [Parameter; 6] = danaus_control::FLY_CONTROLS;

/// The (62) Monarch trimmed for the recorded flight, its linearisation and LQR (built
/// once per test binary; shared with `update` and `estimation`).
pub struct Setup {
    pub insect: Insect,
    pub options: DynamicsOptions,
    pub body: Multibody,
    pub k: FlightKinematics,
    pub spec: TrimSpec,
    pub trim: Trim<1, 9>,
    pub lin: Linearisation,
    pub lqr: Lqr,
    pub ctrl: Controller<1, 9>,
}

/// The shared setup.
pub fn setup() -> &'static Setup {
    static S: OnceLock<Setup> = OnceLock::new();
    S.get_or_init(|| {
        let insect = Insect::monarch();
        let options = DynamicsOptions::default();
        let body = Multibody::new(&insect, options.clone()).unwrap();
        let k = FlightKinematics::monarch_paper();
        let plant = PrescribedWings::new(&body, &k);
        let mut spec = TrimSpec::new(
            vec![Parameter::StrokeAmplitude, Parameter::MeanStroke, Parameter::PitchOffset],
            Vec3::new(1.30, 0.0, -0.38),
        );
        spec.integrator = IntegratorOptions::adaptive(1e-9, 1e-11);
        spec.tolerance = 1e-7;
        let th = k.thorax(0.0);
        let y0 = PrescribedWings::state(
            &Vec3::zeros(),
            &th.attitude,
            &Vec3::new(1.0, 0.0, -0.3),
            &th.angular_velocity,
        );
        let trim =
            trim::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(&plant, &y0, &Params::zeros(), &spec)
                .unwrap();
        let lin = linearise(&trim.sensitivity, &CONTROLS).unwrap();
        let q = DMatrix::identity(9, 9);
        let r = DMatrix::identity(6, 6);
        let lqr = lqr(&lin, &q, &r).unwrap();
        let ctrl = Controller {
            start: trim.start,
            params: trim.params,
            controls: CONTROLS.to_vec(),
            gain: lqr.gain.clone(),
            bounds: Bounds::default(),
            sensing: danaus_control::WindSensing::Ground,
        };
        eprintln!(
            "trim: residual {:.2e}, {} iterations, {:.2} s; p = {:?}",
            trim.residual,
            trim.iterations,
            trim.wall_time_s,
            trim.params.as_slice()
        );
        eprintln!(
            "open loop |mu|: {:?}",
            lin.open_loop_multipliers.iter().map(|m| m.modulus()).collect::<Vec<_>>()
        );
        eprintln!(
            "rank {} gramian cond {:.2e}; closed loop |mu|: {:?}; DARE residual {:.1e} ({} doublings)",
            lin.controllability_rank,
            lin.gramian_condition,
            lqr.closed_loop_multipliers.iter().map(|m| m.modulus()).collect::<Vec<_>>(),
            lqr.dare_residual,
            lqr.iterations
        );
        Setup { insect, options, body, k, spec, trim, lin, lqr, ctrl }
    })
}

#[test]
fn lqr_stabilises_and_matches_the_closed_loop_floquet_analysis() {
    let s = setup();
    assert_eq!(s.lin.controllability_rank, 9);
    // The doubling stops at a relative change 1e-13; the residual is rounding of that
    // order times the size of the products (cond ~ |A|^2): 1e-8 is generous.
    assert!(s.lqr.dare_residual < 1e-8, "{}", s.lqr.dare_residual);
    assert!(s.lin.open_loop_multipliers[0].modulus() > 1.0);
    let max_closed = s.lqr.closed_loop_multipliers[0].modulus();
    assert!(max_closed < 1.0);
    // The closed-loop Poincare map by central differences of whole wingbeats.
    let plant = PrescribedWings::new(&s.body, &s.k);
    let z = s
        .ctrl
        .closed_loop_map(&plant, &s.trim.start, &s.spec.integrator)
        .unwrap();
    let jac = |h: f64| {
        DMatrix::from_columns(
            &(0..9)
                .map(|j| {
                    let mut d = vec![0.0; 12];
                    d[3 + j] = h;
                    let plus = s
                        .ctrl
                        .closed_loop_map(&plant, &retract(&s.trim.start, &d), &s.spec.integrator)
                        .unwrap();
                    d[3 + j] = -h;
                    let minus = s
                        .ctrl
                        .closed_loop_map(&plant, &retract(&s.trim.start, &d), &s.spec.integrator)
                        .unwrap();
                    let c = (difference(&z, &plus) - difference(&z, &minus)) / (2.0 * h);
                    c.rows(3, 9).into_owned()
                })
                .collect::<Vec<_>>(),
        )
    };
    let h = 1e-3;
    let (j1, j2) = (jac(h), jac(h / 2.0));
    let closed = &s.lin.a - &s.lin.b * &s.lqr.gain;
    let estimate = (&j1 - &j2).norm();
    // Bound: 3x the Richardson estimate plus the integration floor 100 rtol / h.
    let floor = 100.0 * 1e-9 * (1.0 + s.trim.start.vector.norm()) / (h / 2.0);
    let err = (&closed - &j2).norm();
    eprintln!("|A - BK - J_cd| = {err:.2e} (estimate {estimate:.2e}, floor {floor:.1e})");
    assert!(err <= 3.0 * estimate + floor);
    let mu = danaus_analysis::floquet::eigen(&j2).unwrap();
    eprintln!(
        "closed-loop Floquet |mu| (central differences): {:?}",
        mu.iter().map(|m| m.0.modulus()).collect::<Vec<_>>()
    );
    // Eigenvalues move at most by the perturbation norm times the eigenvector condition;
    // the spectral radii agree within the matrix difference tenfold.
    assert!((mu[0].0.modulus() - max_closed).abs() <= 10.0 * (err + 3.0 * estimate + floor));
}

#[test]
fn a_perturbed_monarch_returns_to_the_trim() {
    let s = setup();
    // 0.1 m/s forward and 0.05 m/s vertical, 2 deg pitch and 1 deg roll, 1 rad/s pitch rate.
    let mut d = [0.0; 12];
    d[3] = 0.1;
    d[5] = 0.05;
    d[7] = 1.0;
    d[9] = 1f64.to_radians();
    d[10] = 2f64.to_radians();
    let y0 = retract(&s.trim.start, &d);
    // The flight integrates at rtol 1e-7 (the trim at 1e-9): the fixed point moves by
    // the difference of the two global errors, ~1e-6 over a wingbeat.
    let flight = IntegratorOptions::adaptive(1e-7, 1e-9);
    let clock = Instant::now();
    let log = fly(
        &s.insect,
        &s.options,
        &s.k,
        &s.ctrl,
        &y0,
        200,
        &|_| Vec3::zeros(),
        &flight,
    )
    .unwrap();
    let wall = clock.elapsed().as_secs_f64();
    let moduli = s
        .lqr
        .closed_loop_multipliers
        .iter()
        .map(|m| m.modulus())
        .collect();
    let report = ClosedLoopReport::new(moduli, &log, 1e-4);
    eprintln!(
        "200 wingbeats in {wall:.2} s; first errors {:.3e} m/s {:.2} deg; last {:.3e} m/s {:.2e} deg; {}",
        log[0].velocity_error,
        log[0].attitude_error_deg,
        log[199].velocity_error,
        log[199].attitude_error_deg,
        serde_json::to_string(&report).unwrap()
    );
    // The error contracts like max|mu|^k down to the trim's accuracy (1e-7) plus the
    // shift of the fixed point by the coarser flight integrator.
    assert!(report.success);
    assert!(log[199].attitude_error_deg < 1e-2);
}

#[test]
fn gusts_are_rejected() {
    let s = setup();
    // A 0.01 m/s head-wind step for wingbeats 20..60, a 0.01 m/s lateral sinusoid of 10
    // wingbeats' period for 80..120, then calm air.
    let wind = |k: usize| {
        if (20..60).contains(&k) {
            Vec3::new(-0.01, 0.0, 0.0)
        } else if (80..120).contains(&k) {
            Vec3::new(
                0.0,
                0.01 * (2.0 * std::f64::consts::PI * k as f64 / 10.0).sin(),
                0.0,
            )
        } else {
            Vec3::zeros()
        }
    };
    let log = fly(
        &s.insect,
        &s.options,
        &s.k,
        &s.ctrl,
        &s.trim.start,
        220,
        &wind,
        &s.spec.integrator,
    )
    .unwrap();
    let worst = log.iter().map(|l| l.velocity_error).fold(0.0, f64::max);
    eprintln!(
        "gusts: worst velocity error {worst:.3} m/s, worst attitude {:.2} deg, final {:.2e} m/s, saturated {}",
        log.iter().map(|l| l.attitude_error_deg).fold(0.0, f64::max),
        log[219].velocity_error,
        log.iter().filter(|l| l.saturated).count()
    );
    // Rejected, as acceptance criteria (not measured values): during the gusts the
    // ground-speed error stays below five times the gust and the attitude within 5 deg
    // (an unseen wind acts like an airspeed error, which pitches the open-loop (62)
    // wingbeat by ~2.3 deg per 0.01 m/s before the next update), and 100 wingbeats after
    // the last gust the flight is back on the trim (the success threshold 1e-4 m/s).
    let worst_attitude = log.iter().map(|l| l.attitude_error_deg).fold(0.0, f64::max);
    assert!(
        worst < 0.05 && worst_attitude < 5.0,
        "{worst} m/s, {worst_attitude} deg"
    );
    assert!(log[219].velocity_error < 1e-4);
}

/// A 0.05 m/s head-wind step and a 0.2 m/s lateral sinusoid, five and twenty times the
/// unseen gusts above, rejected by sensing the airspeed.
#[test]
fn strong_gusts_are_rejected_with_airspeed_sensing() {
    let s = setup();
    let mut ctrl = s.ctrl.clone();
    ctrl.sensing = danaus_control::WindSensing::Airspeed;
    let gust = |k: usize| {
        if (5..25).contains(&k) {
            Vec3::new(-0.05, 0.0, 0.0)
        } else if (30..50).contains(&k) {
            Vec3::new(
                0.0,
                0.2 * (2.0 * std::f64::consts::PI * k as f64 / 10.0).sin(),
                0.0,
            )
        } else {
            Vec3::zeros()
        }
    };
    let n = 120;
    let log = fly(
        &s.insect,
        &s.options,
        &s.k,
        &ctrl,
        &s.trim.start,
        n,
        &gust,
        &s.spec.integrator,
    )
    .unwrap();
    // A uniform wind enters (62) only through the airspeed x_dot - w. When the wind
    // changes between wingbeats the ground velocity is continuous, so the airspeed jumps
    // by the change of the wind (at most 0.05 m/s for the step, 2 x 0.2 sin(pi / 10) = 0.124
    // m/s per wingbeat for the sinusoid); the law sees that jump at once and returns the
    // airspeed to the trim. Acceptance criteria (not measured values): the airspeed error
    // stays below twice the largest jump, the attitude within 10 deg, and 70 wingbeats
    // after the last gust the airspeed error is back below 1e-4 m/s (0.87^70 of 0.124).
    let worst = log.iter().map(|l| l.airspeed_error).fold(0.0, f64::max);
    let worst_attitude = log.iter().map(|l| l.attitude_error_deg).fold(0.0, f64::max);
    eprintln!(
        "airspeed sensing: worst airspeed error {worst:.3} m/s, worst attitude {worst_attitude:.2} deg, final {:.2e} m/s, saturated {}",
        log[n - 1].airspeed_error,
        log.iter().filter(|l| l.saturated).count()
    );
    assert!(
        worst < 2.0 * 0.124 && worst_attitude < 10.0,
        "{worst} m/s, {worst_attitude} deg"
    );
    assert!(log[n - 1].airspeed_error < 1e-4);
    assert!(log[n - 1].velocity_error < 1e-4);
}

#[test]
fn saturation_is_respected() {
    let s = setup();
    // Bounds 0.02 around the trim on every control: the first commands after a 0.1 m/s,
    // 2 deg perturbation exceed them.
    let mut ctrl = s.ctrl.clone();
    let mut b = Bounds::default();
    for c in CONTROLS {
        b.lower[c.index()] = s.trim.params[c.index()] - 0.02;
        b.upper[c.index()] = s.trim.params[c.index()] + 0.02;
    }
    ctrl.bounds = b;
    let mut d = [0.0; 12];
    d[3] = 0.1;
    d[10] = 2f64.to_radians();
    let y0 = retract(&s.trim.start, &d);
    let log = fly(
        &s.insect,
        &s.options,
        &s.k,
        &ctrl,
        &y0,
        100,
        &|_| Vec3::zeros(),
        &s.spec.integrator,
    )
    .unwrap();
    eprintln!(
        "saturation: {} saturated wingbeats, final {:.2e} m/s",
        log.iter().filter(|l| l.saturated).count(),
        log[99].velocity_error
    );
    for l in &log {
        for i in 0..NP {
            assert!(l.params[i] >= b.lower[i] && l.params[i] <= b.upper[i]);
        }
    }
    assert!(log[0].saturated);
}

#[test]
fn monte_carlo_over_perturbed_starts() {
    let s = setup();
    let mc = monte_carlo(
        &s.insect,
        &s.options,
        &s.k,
        &s.ctrl,
        8,
        150,
        [0.1, 2f64.to_radians(), 1.0],
        1e-4,
        &s.spec.integrator,
    );
    eprintln!("Monte Carlo: {mc:?}");
    assert_eq!(mc.success_rate, 1.0);
}
