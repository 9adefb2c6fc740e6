//! The full model (57) with computed torques (`FullPlant`): the joint rows of the
//! monodromy are the closed-form joint-error dynamics, the sensitivities match central
//! differences of whole wingbeats, the (57) and (62) trims are the same orbits, the joint
//! power balances the energy, and the LQR flies (57) closed loop.

use std::sync::OnceLock;
use std::time::Instant;

use danaus_control::sensitivity::{difference, retract};
use danaus_control::{
    FullPlant, JointGains, NP, Parameter, Params, Plant, PrescribedWings, Trim, TrimSpec,
    Variational, flow, sensitivities_with, trim, trim_full, wingbeat_mean,
};
use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_dynamics::{DynamicsOptions, JointMotion, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Vec3, so3};
use danaus_morphology::Insect;
use nalgebra::{DVector, Matrix2};

/// The full state's tangent: `N = M + 3K = 18 + 12`.
const N: usize = 30;
/// The augmented state of the variational equations, `M + N^2 + N NP`.
const MA: usize = 18 + N * N + N * NP;

fn monarch() -> (Multibody, FlightKinematics) {
    (
        Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap(),
        FlightKinematics::monarch_paper(),
    )
}

/// A (62) start near the recorded flight: the thorax pitch and rate of the kinematics at
/// phase 0, 1 m/s forward and 0.3 m/s up.
fn thorax_guess(k: &FlightKinematics) -> State<1, 9> {
    let th = k.thorax(0.0);
    PrescribedWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::new(1.0, 0.0, -0.3),
        &th.angular_velocity,
    )
}

/// `exp(A_e T)` of the joint-error dynamics `e'' + k_d e' + k_p e = 0` on `(e, e')`, in
/// closed form (under-damped, or the double integrator at zero gains).
fn error_flow(g: JointGains, t: f64) -> Matrix2<f64> {
    if g.is_open_loop() {
        return Matrix2::new(1.0, t, 0.0, 1.0);
    }
    let (w, z) = (g.omega_n(), g.damping_ratio);
    let wd = w * (1.0 - z * z).sqrt();
    let (s, c, d) = ((wd * t).sin(), (wd * t).cos(), (-z * w * t).exp());
    d * Matrix2::new(
        c + z * w / wd * s,
        s / wd,
        -w * w / wd * s,
        c - z * w / wd * s,
    )
}

/// The joint rows of `Phi = dy(T)/dy(0)` are the joint-error dynamics, in closed form:
/// for joint `i` the sensitivity coordinates `(eta_i, dOmega_i)` map to the error
/// coordinates `(e_i, w_i) = (eta_i, dOmega_i - hat(Omega_ri(0)) eta_i)` (the same shear at
/// both ends of a wingbeat of the periodic reference), in which the flow is `exp(A_e T)`
/// per axis; and they do not depend on the thorax (the computed torque cancels it).
/// Checked with the default gains (contracting: multipliers `exp(-zeta omega_n T)`, about
/// 1e-22 at 120 Hz) and without feedback (the double integrator `[[1, T], [0, 1]]`, neutral).
/// Bound per entry: `1e-4 (1 + |expected|)`, a thousand times the variational
/// integration's rtol 1e-7 (its global error, with the atol raised to the rtol; the
/// shear makes entries up to `T |Omega_r|^2 ~ 1e3` without feedback); the central
/// differences of the right-hand side add ~1e-10.
#[test]
fn joint_rows_of_the_monodromy_are_the_closed_form_error_dynamics() {
    let (body, k) = monarch();
    let mut p = Params::zeros();
    p[Parameter::StrokeAmplitude.index()] = -0.1;
    p[Parameter::Frequency.index()] = 0.05;
    let opts = IntegratorOptions::adaptive(1e-7, 1e-9);
    for gains in [JointGains::default(), JointGains::NONE] {
        let plant = FullPlant::with_gains(&body, &k, gains);
        let y0 = plant.from_thorax(&p, &thorax_guess(&k));
        // Central differences, no parameter columns (not needed here).
        let how = Variational {
            columns: [false; NP],
            forward: false,
        };
        let s = sensitivities_with::<_, 4, 18, N, MA>(&plant, &y0, &p, &opts, 1e-6, &how).unwrap();
        let flow2 = error_flow(gains, s.period);
        let reference = danaus_control::Modulated::new(&k, p).joint_motion(0.0);
        let mut worst: f64 = 0.0;
        for (i, r) in reference.iter().enumerate() {
            // Error coordinates (e; w) = S (eta; dOmega), S = [[I, 0], [-hat(Omega_r), I]].
            let mut sm = nalgebra::SMatrix::<f64, 6, 6>::identity();
            sm.fixed_view_mut::<3, 3>(3, 0)
                .copy_from(&(-so3::hat(&r.angular_velocity)));
            let mut fe = nalgebra::SMatrix::<f64, 6, 6>::zeros();
            for a in 0..3 {
                for (rr, cc) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                    fe[(3 * rr + a, 3 * cc + a)] = flow2[(rr, cc)];
                }
            }
            let expected = sm.try_inverse().unwrap() * fe * sm;
            // Indices of (eta_i; dOmega_i) in the full tangent.
            let idx: Vec<usize> = (0..3)
                .map(|a| 18 + 3 * (i + 1) + a)
                .chain((0..3).map(|a| 9 + 3 * i + a))
                .collect();
            for (ri, &row) in idx.iter().enumerate() {
                for (ci, &col) in idx.iter().enumerate() {
                    let x = expected[(ri, ci)];
                    worst = worst.max((s.phi[(row, col)] - x).abs() / (1.0 + x.abs()));
                }
                // No dependence on the thorax state (x_dot, Omega, R) or on other joints.
                for col in (3..9).chain(18..21) {
                    worst = worst.max(s.phi[(row, col)].abs());
                }
            }
        }
        eprintln!(
            "gains {gains:?}: worst |Phi_joint - closed form| / (1 + |.|) = {worst:.2e} (T = {:.5} s)",
            s.period
        );
        assert!(worst < 1e-4, "{worst:.3e}");
    }
}

/// `Phi` and `Psi` of (57) against central differences of whole wingbeats at steps `h`
/// and `h/2` (as the (62) and (63) tests): bound three times the Richardson estimate
/// `|D(h) - D(h/2)|` plus the integration floor `100 rtol (1 + |y|) / h`. A subset of the
/// columns (thorax velocity, rate and attitude, one wing's rate and attitude, three
/// parameters including the frequency with its moving end time) keeps the test to ~40
/// wingbeats.
#[test]
fn sensitivities_of_the_full_model_match_central_differences() {
    const RTOL: f64 = 1e-10;
    let clock = Instant::now();
    let (body, k) = monarch();
    let plant = FullPlant::new(&body, &k);
    let p = Params::from_fn(|i, _| {
        let hi = Parameter::ALL[i].default_bounds()[1];
        if i % 2 == 0 { 0.05 * hi } else { -0.05 * hi }
    });
    let y0 = plant.from_thorax(&p, &thorax_guess(&k));
    let opts = IntegratorOptions::adaptive(RTOL, 1e-12);
    let free = [
        Parameter::StrokeAmplitude,
        Parameter::PitchOffset,
        Parameter::Frequency,
    ];
    // Central differences on the checked parameter columns only.
    let how = Variational {
        forward: false,
        ..Variational::forward(&free)
    };
    let s = sensitivities_with::<_, 4, 18, N, MA>(&plant, &y0, &p, &opts, 1e-6, &how).unwrap();
    let centre = flow(&plant, &y0, &p, &opts).unwrap();
    let scale = s.end.vector.norm();
    let check = |label: &str, exact: DVector<f64>, central: &dyn Fn(f64) -> DVector<f64>| {
        let h = 2e-3;
        let (d1, d2) = (central(h), central(h / 2.0));
        let estimate = (&d1 - &d2).norm();
        let floor = 100.0 * RTOL * (1.0 + scale) / (h / 2.0);
        let err = (&exact - &d2).norm();
        assert!(
            err <= 3.0 * estimate + floor,
            "{label}: {err:.3e} above 3 x {estimate:.3e} + {floor:.1e}"
        );
        err / (1.0 + exact.norm())
    };
    let mut worst: f64 = 0.0;
    for f in free {
        let j = f.index();
        let central = |h: f64| {
            let (mut pp, mut pm) = (p, p);
            pp[j] += h;
            pm[j] -= h;
            let plus = flow(&plant, &y0, &pp, &opts).unwrap();
            let minus = flow(&plant, &y0, &pm, &opts).unwrap();
            (difference(&centre, &plus) - difference(&centre, &minus)) / (2.0 * h)
        };
        worst = worst.max(check(f.name(), s.psi.column(j).into_owned(), &central));
    }
    // x_dot_x, Omega_y, Omega_R_x, eta_R_y, eta_thorax_y.
    for j in [3, 7, 9, 22, 19] {
        let central = |h: f64| {
            let mut d = vec![0.0; N];
            d[j] = h;
            let plus = flow(&plant, &retract(&y0, &d), &p, &opts).unwrap();
            d[j] = -h;
            let minus = flow(&plant, &retract(&y0, &d), &p, &opts).unwrap();
            (difference(&centre, &plus) - difference(&centre, &minus)) / (2.0 * h)
        };
        worst = worst.max(check(
            &format!("state {j}"),
            s.phi.column(j).into_owned(),
            &central,
        ));
    }
    eprintln!(
        "(57) worst relative difference variational vs central: {worst:.2e} ({:.1} s)",
        clock.elapsed().as_secs_f64()
    );
}

/// The forward-flight spec of both trims: the recorded 1.30 m/s forward and 0.38 m/s climb,
/// free stroke amplitude, mean stroke and pitch offset (`docs/control.md`), rtol 1e-9,
/// tolerance 1e-7.
fn spec() -> TrimSpec {
    let mut spec = TrimSpec::new(
        vec![
            Parameter::StrokeAmplitude,
            Parameter::MeanStroke,
            Parameter::PitchOffset,
        ],
        Vec3::new(1.30, 0.0, -0.38),
    );
    spec.integrator = IntegratorOptions::adaptive(1e-9, 1e-11);
    spec.tolerance = 1e-7;
    spec
}

struct Trims {
    body: Multibody,
    k: FlightKinematics,
    wings: Trim<1, 9>,
}

/// The (62) trim of [`spec`].
fn trims() -> &'static Trims {
    static T: OnceLock<Trims> = OnceLock::new();
    T.get_or_init(|| {
        let (body, k) = monarch();
        let spec = spec();
        let guess = thorax_guess(&k);
        let wings = trim::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(
            &PrescribedWings::new(&body, &k),
            &guess,
            &Params::zeros(),
            &spec,
        )
        .unwrap();
        eprintln!(
            "(62) trim: residual {:.2e}, {} iterations, {:.2} s",
            wings.residual, wings.iterations, wings.wall_time_s
        );
        Trims { body, k, wings }
    })
}

/// The (57) trim started from the (62) trim, joints on the reference at `p*`.
fn warm_full_trim() -> &'static Trim<4, 18> {
    static T: OnceLock<Trim<4, 18>> = OnceLock::new();
    T.get_or_init(|| {
        let t = trims();
        let plant = FullPlant::new(&t.body, &t.k);
        let y0 = plant.from_thorax(&t.wings.params, &t.wings.start);
        let full = trim::<_, 4, 18, N, MA>(&plant, &y0, &t.wings.params, &spec()).unwrap();
        eprintln!(
            "(57) trim from the (62) trim: residual {:.2e}, {} iterations, {:.2} s (the (62) \
             trim took {:.2} s)",
            full.residual, full.iterations, full.wall_time_s, t.wings.wall_time_s
        );
        full
    })
}

/// (a) Two independent implementations agree: the (62) trim (the 6 x 6 solve of eq. (62))
/// is an orbit of (57) (the 15 x 15 solve of eq. (57) with the torques of eq. (61),
/// integrated on the whole state): flown by (57) from it, with the joints on the
/// reference at `p*`, the whole state (27 coordinates besides the position) returns to
/// itself within the trim tolerance `tol` plus the integration floor
/// `100 rtol (1 + |y|)` (the two integrations' global errors), with the commanded mean
/// velocity.
#[test]
fn the_prescribed_wings_trim_is_an_orbit_of_the_full_model() {
    let t = trims();
    let spec = spec();
    let plant = FullPlant::new(&t.body, &t.k);
    let y0 = plant.from_thorax(&t.wings.params, &t.wings.start);
    let end = flow(&plant, &y0, &t.wings.params, &spec.integrator).unwrap();
    let bound = spec.tolerance
        + 100.0
            * spec.integrator.rtol
            * (1.0 + DVector::from_column_slice(end.vector.as_slice()).norm());
    let periodic = difference(&y0, &end).rows(3, N - 3).norm();
    let mean = end.vector.fixed_rows::<3>(0) / plant.period(&t.wings.params);
    eprintln!(
        "(62) trim flown by (57): whole-state periodicity {periodic:.2e} (bound {bound:.2e})"
    );
    assert!(periodic < bound, "{periodic:.3e}");
    assert!((mean - spec.velocity).norm() < bound, "{mean:?}");
}

/// (a) through the trim itself: started at the (62) trim, the (57) trim converges without
/// a step (its whole-state residual is below the tolerance at once) and is the (62) trim;
/// both directions of the cross-check hold. It also feeds the closed-loop test.
#[test]
fn the_prescribed_wings_trim_is_a_trim_of_the_full_model() {
    let t = trims();
    let spec = spec();
    let full = warm_full_trim();
    assert!(full.residual < spec.tolerance, "{:.3e}", full.residual);
    assert_eq!(full.iterations, 0);
    cross_check(t, full, &spec);
}

/// Both directions of (a) for a (57) trim `full`: flown by (62) its thorax start is
/// periodic with the commanded mean velocity, and the (62) trim flown by (57) is periodic
/// in the whole state; the joints of the (57) start are on the reference at its `p`.
fn cross_check(t: &Trims, full: &Trim<4, 18>, spec: &TrimSpec) {
    let floor =
        |y: &[f64]| 100.0 * spec.integrator.rtol * (1.0 + DVector::from_column_slice(y).norm());
    let plant = FullPlant::new(&t.body, &t.k);
    let y0 = plant.from_thorax(&t.wings.params, &t.wings.start);
    let end = flow(&plant, &y0, &t.wings.params, &spec.integrator).unwrap();
    let periodic = difference(&y0, &end).rows(3, N - 3).norm();
    let bound = spec.tolerance + floor(end.vector.as_slice());
    eprintln!(
        "(62) trim flown by (57): whole-state periodicity {periodic:.2e} (bound {bound:.2e})"
    );
    assert!(periodic < bound, "{periodic:.3e}");
    let wings = PrescribedWings::new(&t.body, &t.k);
    let z0 = FullPlant::thorax(&full.start);
    let end = flow(&wings, &z0, &full.params, &spec.integrator).unwrap();
    let periodic = difference(&z0, &end).rows(3, 9).norm();
    assert!(periodic < bound, "{periodic:.3e}");
    let mean =
        (end.vector.fixed_rows::<3>(0) - z0.vector.fixed_rows::<3>(0)) / wings.period(&full.params);
    assert!((mean - spec.velocity).norm() < bound, "{mean:?}");
    let on_reference = plant.from_thorax(&full.params, &z0);
    let dj = difference(&on_reference, &full.start).norm();
    assert!(dj < bound, "{dj:.3e}");
    let free = |p: &Params| spec.free.iter().map(|f| p[f.index()]).collect::<Vec<_>>();
    eprintln!(
        "(57) vs (62) trim: |dz| = {:.2e}, |dp| = {:.2e}; p* (62) = {:?}, (57) = {:?}",
        difference(&t.wings.start, &z0).norm(),
        (t.wings.params - full.params).norm(),
        free(&t.wings.params),
        free(&full.params)
    );
}

/// `trim_full` (the product's (57) trim: (62) first, then (57) from its lift) is the
/// (62) trim followed by the warm (57) trim, the same deterministic stages: its start and
/// parameters are the warm trim's to the last bit, and it passes the warm trim's
/// independent cross-check (an orbit of (62) with the commanded mean velocity, the joints
/// on the reference), with its iterations counting both stages.
#[test]
fn the_full_trim_is_the_62_trim_then_the_warm_57_trim() {
    let t = trims();
    let spec = spec();
    let plant = FullPlant::new(&t.body, &t.k);
    let full = trim_full(&plant, &thorax_guess(&t.k), &Params::zeros(), &spec).unwrap();
    let warm = warm_full_trim();
    eprintln!(
        "trim_full: {} iterations, {:.2} s; the warm (57) stage alone {} iterations",
        full.iterations, full.wall_time_s, warm.iterations
    );
    assert_eq!(full.params, warm.params);
    assert_eq!(full.start.vector, warm.start.vector);
    assert_eq!(full.iterations, t.wings.iterations + warm.iterations);
    cross_check(t, &full, &spec);
}

/// (a) from a cold start: the (57) trim from the (62) trim's first guess (joints on the
/// kinematics at `p = 0`) converges, and its result is an orbit of (62) with the commanded
/// mean velocity (and the (62) trim one of (57)). The trim is underdetermined (three free
/// parameters against a one-parameter family of solutions) and the (57) steps also move
/// the joint start, so the two iterations take different minimum-norm paths: the points
/// need not coincide, only lie on the common solution set (every iteration integrates
/// the 1338-component variational system of (57); wall time in `docs/control.md`).
#[test]
fn cold_full_model_trim_lands_on_the_prescribed_wings_solution_set() {
    let t = trims();
    let spec = spec();
    let plant = FullPlant::new(&t.body, &t.k);
    let y0 = plant.from_thorax(&Params::zeros(), &thorax_guess(&t.k));
    let full = trim::<_, 4, 18, N, MA>(&plant, &y0, &Params::zeros(), &spec).unwrap();
    eprintln!(
        "cold (57) trim: residual {:.2e}, {} iterations, {:.2} s; (62): {} iterations, {:.2} s",
        full.residual, full.iterations, full.wall_time_s, t.wings.iterations, t.wings.wall_time_s
    );
    assert!(full.residual < spec.tolerance);
    cross_check(t, &full, &spec);
}

/// (c) Energy balance over the trimmed wingbeat: the mean joint power of (57),
/// `sum_i tau_i . (Q_i Omega_i)`, equals the mean power the wings of the (62) orbit give
/// the air, `-xi . f_a`, plus the change of the (62) vehicle's energy over the wingbeat
/// (kinetic energy periodic, potential `m g` times the climb) divided by `T`: `dE/dt` is
/// the power of the joint torques plus that of the aerodynamic forces (gravity is in `E`).
/// Bound: three times the trapezoid estimate `|P(800) - P(400)|` of both means plus the
/// weight times the integration floor of the velocity, `m g 100 rtol (1 + |y|)`, and the
/// trim tolerance times `m |v|` (the orbits agree to it).
#[test]
fn mean_joint_power_balances_the_energy_of_the_orbit() {
    let t = trims();
    let spec = spec();
    let full = FullPlant::new(&t.body, &t.k);
    let wings = PrescribedWings::new(&t.body, &t.k);
    let (p, z0) = (t.wings.params, t.wings.start);
    let y0 = full.from_thorax(&p, &z0);
    let mean = |n| {
        let f = wingbeat_mean(&full, &y0, &p, &spec.integrator, n).unwrap();
        let w = wingbeat_mean(&wings, &z0, &p, &spec.integrator, n).unwrap();
        (f.joint_power, w.aerodynamic_power)
    };
    let (joint, air) = mean(800);
    let (joint_c, air_c) = mean(400);
    let end = flow(&wings, &z0, &p, &spec.integrator).unwrap();
    let period = wings.period(&p);
    let energy = |y: &State<1, 9>, time: f64| {
        let e = wings.evaluate(time, y, &p).unwrap();
        t.body.outputs(&e).total_energy()
    };
    let de = (energy(&end, period) - energy(&z0, 0.0)) / period;
    let mass = Insect::monarch().mass_model();
    let weight = mass.total_mass() * mass.gravity;
    let bound = 3.0 * ((joint - joint_c).abs() + (air - air_c).abs())
        + weight * 100.0 * spec.integrator.rtol * (1.0 + end.vector.norm())
        + spec.tolerance * mass.total_mass() * 1.4;
    let gap = joint - (air + de);
    eprintln!(
        "mean joint power (57) {:.6} mW, air power (62) {:.6} mW, dE/T {:.6} mW \
         (m g climb {:.6} mW): gap {gap:.2e} W, bound {bound:.2e} W",
        joint * 1e3,
        air * 1e3,
        de * 1e3,
        weight * 0.38 * 1e3
    );
    assert!(gap.abs() < bound, "{gap:.3e} above {bound:.3e}");
}

/// The LQR on the six stroke controls (`Q = I_27`, `R = I_6`) designed at the (57) trim
/// flies (57) closed loop for 60 wingbeats from the start perturbed as in the (62) test
/// (0.1 m/s forward, 0.05 m/s vertical, 1 rad/s pitch rate, 1 deg roll, 2 deg pitch; the
/// joints on the trimmed reference) back to the trim, and so does (62) under its own
/// LQR: both at rtol 1e-7 (the fixed point moves by the difference of the global
/// errors of the trim's 1e-9 and the flight's 1e-7, ~1e-6 per wingbeat), success below
/// 1e-4 m/s over the last ten wingbeats. Sixty wingbeats suffice for the same claim as
/// two hundred: with the largest closed-loop multiplier below 0.9 (asserted) an error of
/// the perturbation's 0.1 m/s is below `0.1 x 0.9^50 = 5e-4` m/s after fifty wingbeats
/// on the slowest mode alone, and the measured modulus (0.82) makes it `2e-5`, five
/// times below the success threshold. The wall times are printed as a ratio.
#[test]
fn lqr_flies_the_full_model_back_to_the_trim() {
    use danaus_control::{
        Bounds, ClosedLoopReport, Controller, WindSensing, fly_plant, linearise, lqr,
    };
    use nalgebra::DMatrix;
    const CONTROLS: [Parameter; 6] = danaus_control::FLY_CONTROLS;
    const WINGBEATS: usize = 60;
    let t = trims();
    let full = warm_full_trim();
    let insect = Insect::monarch();
    let options = DynamicsOptions::default();
    let flight = IntegratorOptions::adaptive(1e-7, 1e-9);
    let mut d = [0.0; 12];
    d[3] = 0.1;
    d[5] = 0.05;
    d[7] = 1.0;
    d[9] = 1f64.to_radians();
    d[10] = 2f64.to_radians();
    fn design<const K: usize, const M: usize>(
        s: &danaus_control::Sensitivity<K, M>,
    ) -> (danaus_control::Linearisation, DMatrix<f64>, Vec<f64>) {
        let lin = linearise(s, &CONTROLS).unwrap();
        let n = lin.a.nrows();
        let l = lqr(&lin, &DMatrix::identity(n, n), &DMatrix::identity(6, 6)).unwrap();
        let moduli = l
            .closed_loop_multipliers
            .iter()
            .map(|m| m.modulus())
            .collect();
        (lin, l.gain, moduli)
    }
    // (57).
    let (lin, gain, moduli) = design(&full.sensitivity);
    let law = Controller {
        start: full.start,
        params: full.params,
        controls: CONTROLS.to_vec(),
        gain,
        bounds: Bounds::default(),
        sensing: WindSensing::Ground,
    };
    let mut d57 = [0.0; N];
    d57[3..9].copy_from_slice(&d[3..9]);
    d57[18..21].copy_from_slice(&d[9..12]);
    let y0 = retract(&full.start, &d57);
    let clock = Instant::now();
    let flown = fly_plant(
        &insect,
        &options,
        &t.k,
        &|b, k| Box::new(FullPlant::new(b, k)),
        &law,
        &y0,
        WINGBEATS,
        &|_, _| Vec3::zeros(),
        &flight,
        &mut (),
    )
    .unwrap();
    let wall57 = clock.elapsed().as_secs_f64();
    let report57 = ClosedLoopReport::new(moduli.clone(), &flown.log, 1e-4);
    eprintln!(
        "(57) open loop |mu| max {:.3}, rank {}; closed loop |mu| {:?}",
        lin.open_loop_multipliers[0].modulus(),
        lin.controllability_rank,
        &moduli[..6]
    );
    // (62).
    let (_, gain, moduli62) = design(&t.wings.sensitivity);
    let law62 = Controller {
        start: t.wings.start,
        params: t.wings.params,
        controls: CONTROLS.to_vec(),
        gain,
        bounds: Bounds::default(),
        sensing: WindSensing::Ground,
    };
    let clock = Instant::now();
    let flown62 = fly_plant(
        &insect,
        &options,
        &t.k,
        &|b, k| Box::new(PrescribedWings::new(b, k)),
        &law62,
        &retract(&t.wings.start, &d),
        WINGBEATS,
        &|_, _| Vec3::zeros(),
        &flight,
        &mut (),
    )
    .unwrap();
    let wall62 = clock.elapsed().as_secs_f64();
    let report62 = ClosedLoopReport::new(moduli62.clone(), &flown62.log, 1e-4);
    let last = &flown.log[WINGBEATS - 1];
    eprintln!(
        "(57) {WINGBEATS} wingbeats in {wall57:.2} s, (62) in {wall62:.2} s: ratio {:.2}; (57) first \
         {:.3e} m/s {:.2} deg, last {:.3e} m/s {:.2e} deg; {}; (62) {}",
        wall57 / wall62,
        flown.log[0].velocity_error,
        flown.log[0].attitude_error_deg,
        last.velocity_error,
        last.attitude_error_deg,
        serde_json::to_string(&report57).unwrap(),
        serde_json::to_string(&report62).unwrap()
    );
    let largest = |m: &[f64]| m.iter().copied().fold(0.0, f64::max);
    let (r57, r62) = (largest(&moduli), largest(&moduli62));
    assert!(r57 < 0.9 && r62 < 0.9, "{r57:.3} {r62:.3}");
    assert!(report57.success && report62.success);
    assert!(last.attitude_error_deg < 1e-2);
    // The joints stay on the reference: the joint part of the final error (rates, rad/s,
    // and attitudes, rad) is the integration's, the flight's rtol 1e-7 times the
    // O(100 rad/s) wing rates, plus the command's change of the reference (converged).
    let e = law.error(&flown.end);
    let joints = e.rows(6, 9).norm() + e.rows(18, 9).norm();
    assert!(joints < 1e-3, "{joints:.3e}");
}
