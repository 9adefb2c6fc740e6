//! The full model (57) driven by the (61) torques of the Monarch's (62) orbit: the periodic
//! torque spline, the joint feedback, closure of the orbit, the variational monodromy
//! against central differences, and the stiff-joint limit (62).

use danaus_analysis::floquet::{
    FloquetOptions, FloquetProblem, FloquetReport, driven_full_model, eigen, full_coordinates,
    lift_thorax_state, orbit_torques, thorax_fixed_point,
};
use danaus_analysis::shooting::PoincareMap;
use danaus_analysis::torques::{FeedbackTorques, PeriodicTorques};
use danaus_dynamics::ModelKind;
use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_dynamics::{
    ComputedTorque, DynamicsOptions, FullModel, JointGains, JointTorques, Multibody, ZeroTorques,
    configuration_on_motion,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Vec3, so3};
use danaus_morphology::Insect;

/// A periodic cubic spline through samples of `a sin(2 pi m t / T + phi)` (a different
/// amplitude and phase per component): exact at the nodes, periodic, and within the
/// classical bound `5/384 h^4 max|f''''|` between them; halving `h` divides the error by
/// about 16 (fourth order).
#[test]
fn periodic_spline_is_fourth_order_within_its_bound() {
    let (t0, period, m) = (0.3, 0.1, 3.0);
    let w = 2.0 * std::f64::consts::PI * m / period;
    let f = |t: f64| -> [Vec3; 3] {
        std::array::from_fn(|l| {
            Vec3::from_fn(|c, _| {
                let k = (3 * l + c) as f64;
                (1.0 + 0.1 * k) * (w * (t - t0) + 0.4 * k).sin()
            })
        })
    };
    let amax = 1.8; // the largest amplitude, 1 + 0.1 * 8
    let mut errors = Vec::new();
    for n in [64usize, 128] {
        let samples = (0..n)
            .map(|i| f(t0 + i as f64 * period / n as f64))
            .collect();
        let s = PeriodicTorques::from_samples(t0, period, samples).unwrap();
        let h = period / n as f64;
        let bound = 5.0 / 384.0 * h.powi(4) * amax * w.powi(4);
        let mut err = 0.0_f64;
        for j in 0..(7 * n) {
            let t = t0 + j as f64 * period / (7 * n) as f64;
            let (a, b, c) = (s.torques_at(t), f(t), s.torques_at(t + 3.0 * period));
            for l in 0..3 {
                err = err.max((a[l] - b[l]).amax());
                // Periodic to rounding (the phase is reduced modulo n h).
                assert!((a[l] - c[l]).amax() < 1e-12, "not periodic at {t}");
            }
        }
        let node = s.torques_at(t0 + 5.0 * h);
        let exact = f(t0 + 5.0 * h);
        for l in 0..3 {
            assert!((node[l] - exact[l]).amax() < 1e-13, "not exact at a node");
        }
        assert!(
            err < bound,
            "n = {n}: error {err:e} above the bound {bound:e}"
        );
        errors.push(err);
    }
    let ratio = errors[0] / errors[1];
    assert!(ratio > 12.0 && ratio < 20.0, "order: error ratio {ratio}");
}

/// The joint feedback vanishes on the prescribed motion (so the (62) orbit stays an orbit)
/// and is a restoring spring off it: for `Q = Q* exp(e)` at the prescribed rates the
/// generalised torque `Q^T tau` is `-K e` up to `O(|e|^2)`.
#[test]
fn joint_feedback_vanishes_on_the_kinematics_and_restores_off_them() {
    let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
    let k = FlightKinematics::monarch_paper();
    let fb = JointGains {
        frequency_hz: 100.0,
        damping_ratio: 0.7,
    };
    let law = FeedbackTorques::new(ZeroTorques, k.clone(), &fb, body.mass_model());
    let t = 0.37 * k.period();
    let r = so3::exp_axis(danaus_lie::Axis::Y, 0.3);
    let (mut g, mut xi) = configuration_on_motion(
        &k,
        t,
        &Vec3::zeros(),
        &r,
        &Vec3::new(1.0, 0.0, -0.3),
        &Vec3::new(0.0, 2.0, 0.0),
    );
    let on = law.torques(t, &g, &xi);
    let gains = law.gains();
    let scale = gains.iter().map(|(kk, _)| kk.amax()).fold(0.0, f64::max);
    for v in on {
        assert!(
            v.amax() < 1e-12 * scale,
            "feedback on the kinematics: {v:?}"
        );
    }
    let e = Vec3::new(1e-4, -2e-4, 1.5e-4);
    let reference = k.right_wing(t);
    g.q[0] = reference.attitude * so3::exp(&e);
    // The prescribed rate transported to the displaced frame: no rate error.
    xi.omega_links[0] = so3::exp(&-e) * reference.angular_velocity;
    let tau = law.torques(t, &g, &xi);
    let u = g.q[0].transpose() * tau[0];
    let expected = -(gains[0].0 * e);
    assert!(
        (u - expected).norm() < 1e-3 * expected.norm(),
        "{u:?} vs {expected:?}"
    );
    assert!(u.dot(&e) < 0.0, "restoring");
    assert!(tau[1].amax() < 1e-12 * scale && tau[2].amax() < 1e-12 * scale);
}

/// The (62) orbit of the Monarch from the paper's initial condition (found by `analyse`'s
/// retry: Newton from the initial condition itself stalls).
fn thorax_orbit() -> (FloquetProblem, FloquetReport) {
    let mut problem = FloquetProblem::monarch(ModelKind::PrescribedWings);
    let r = super::orbits::monarch_62().clone();
    problem.model = ModelKind::Full;
    (problem, r)
}

fn with_feedback(frequency_hz: f64, torque_nodes: usize) -> FloquetOptions {
    FloquetOptions {
        joint_feedback: JointGains {
            frequency_hz,
            damping_ratio: 0.7,
        },
        torque_nodes,
        ..FloquetOptions::default()
    }
}

/// The full model on the Monarch's (62) orbit (one test: the (62) orbit is found once):
///
/// 1. Closure: driven by the splined (61) torques (and a stiff joint feedback, which is zero
///    on the orbit), the full model from the lifted (62) fixed point follows the same
///    trajectory as driven by the exact (61) torques computed from its own state
///    ([`ComputedTorque`], with the same feedback). Both runs share the integrator's
///    error (2e-6 at rtol 1e-10, measured against rtol 1e-12), which cancels in their
///    difference; what remains is the linear response to the interpolation error, so
///    it must fall at least by the factor the estimated interpolation error falls
///    between 512 and 2048 nodes (about 9: kinks in the quasi-steady loads make the
///    estimate order 1.6, not 4), within a factor 2.
/// 2. Variational against central differences on the flow over T/16 (the same code path
///    as the monodromy, at 1/16 of the cost): they agree within the central differences'
///    own error, estimated by Richardson (`|A(h) - A(2h)| / 3`) plus the noise
///    `rtol |P| / h`, times 10.
/// 3. Stiff joints: with a 120 Hz feedback (12 wingbeat frequencies) the 26 non-heading
///    multipliers are the 8 of (62), moved by `O((f / f_n)^2)` ~ 1 % times the coupling
///    (allowed: 5 % of max |mu|), and 18 joint modes that decay within the wingbeat
///    (`exp(-zeta w T)` ~ e^-50; allowed 1e-3 for the noise of the differences).
/// 4. Open loop: the orbit is violently unstable (max |mu| > 1e3; measured ~2e5).
#[test]
fn full_model_on_the_thorax_orbit() {
    let started = std::time::Instant::now();
    let (problem, r62) = thorax_orbit();
    let k = &problem.kinematics;
    let (t0, period) = (problem.initial.time, k.period());
    let integrator = IntegratorOptions::adaptive(1e-10, 1e-12);
    let p62 = thorax_fixed_point(&r62).unwrap();
    let start = lift_thorax_state(k, t0, &p62);
    let (coords, labels) = full_coordinates();
    let stiff = 120.0;
    // 1. Closure against the exact torques.
    let body = Multibody::new(&problem.insect, problem.dynamics.clone()).unwrap();
    let exact = FullModel::new(
        body.clone(),
        FeedbackTorques::new(
            // The exact (61) torques of the state, without the computed torque's own
            // joint-error feedback (the PD feedback is the one under test).
            ComputedTorque::with_gains(body.clone(), k.clone(), JointGains::NONE),
            k.clone(),
            &with_feedback(stiff, 4).joint_feedback,
            body.mass_model(),
        ),
    );
    let reference = PoincareMap::new(
        &exact,
        t0,
        period,
        coords.clone(),
        labels.clone(),
        State::identity(),
        integrator,
    )
    .unwrap()
    .apply(&start)
    .unwrap();
    let mut closure = Vec::new();
    for nodes in [256, 1024] {
        let options = with_feedback(stiff, nodes);
        let torques = orbit_torques(&problem, &options, &r62).unwrap();
        let model = driven_full_model(&problem, &options, &torques).unwrap();
        let map = PoincareMap::new(
            &model,
            t0,
            period,
            coords.clone(),
            labels.clone(),
            State::identity(),
            integrator,
        )
        .unwrap();
        let d = map
            .difference(&reference, &map.apply(&start).unwrap())
            .amax();
        eprintln!(
            "nodes {}: interpolation error {:.3e} of {:.3e} N m, closure {d:.3e}",
            torques.nodes(),
            torques.interpolation_error(),
            torques.scale()
        );
        closure.push((torques.interpolation_error(), d));
    }
    let expected = closure[0].0 / closure[1].0;
    let measured = closure[0].1 / closure[1].1;
    // The tolerance on the fine closure, from the coarse one scaled by the estimated
    // interpolation errors (with a factor 2): the estimate is conservative (the spline's
    // true error falls faster than the coarse-spline estimate, measured 25 against 9),
    // so the closure must fall at least as fast.
    let tolerance = 2.0 * closure[0].1 / expected;
    assert!(
        expected > 4.0 && closure[1].1 < tolerance,
        "closure {:e} above {tolerance:e} (ratio {measured}, interpolation-error ratio {expected})",
        closure[1].1
    );
    eprintln!("closure done at {:.1} s", started.elapsed().as_secs_f64());
    // 2. Variational against central differences, over T/16.
    let options = with_feedback(stiff, 1024);
    let torques = orbit_torques(&problem, &options, &r62).unwrap();
    let model = driven_full_model(&problem, &options, &torques).unwrap();
    let short = PoincareMap::new(
        &model,
        t0,
        period / 16.0,
        coords.clone(),
        labels.clone(),
        State::identity(),
        integrator,
    )
    .unwrap();
    let (end, var) = short.jacobian_variational::<27, 747>(&start).unwrap();
    let h = 1e-3;
    let (_, cd) = short.jacobian_central(&start, h).unwrap();
    let (_, cd2) = short.jacobian_central(&start, 2.0 * h).unwrap();
    let scale = end.vector.amax().max(1.0);
    let tol = 10.0 * ((&cd - &cd2).amax() / 3.0 + integrator.rtol * scale / h);
    let diff = (&var - &cd).amax();
    eprintln!(
        "variational vs central over T/16: {diff:.3e} (tolerance {tol:.3e}, max |A| {:.3e}); {:.1} s",
        var.amax(),
        started.elapsed().as_secs_f64()
    );
    assert!(diff < tol, "variational vs central: {diff:e} >= {tol:e}");
    // 3. Stiff joints: the multipliers of (62) plus fast joint modes. The monodromy's
    // central differences at step h carry an integration error ~ rtol |P| / h; at
    // rtol = 1e-8 that is ~1e-5, far inside the 5 % of the largest multiplier compared
    // below, so parts 3 and 4 integrate at 1e-8 (part 1 needs the tight tolerance: its
    // closure is ~1e-8).
    let monodromy_integrator = IntegratorOptions::adaptive(1e-8, 1e-10);
    let map = PoincareMap::new(
        &model,
        t0,
        period,
        coords.clone(),
        labels.clone(),
        State::identity(),
        monodromy_integrator,
    )
    .unwrap();
    let (_, mono) = map.jacobian_central(&start, h).unwrap();
    let mut full: Vec<_> = eigen(&mono).unwrap().into_iter().map(|(m, _)| m).collect();
    eprintln!(
        "stiff multipliers {:?}; {:.1} s",
        full.iter()
            .take(9)
            .map(|m| m.to_string())
            .collect::<Vec<_>>(),
        started.elapsed().as_secs_f64()
    );
    let allowed = 0.05 * r62.max_modulus;
    for m in r62.multipliers.iter() {
        let (i, d) = full
            .iter()
            .enumerate()
            .map(|(i, z)| (i, (z.re - m.re).hypot(z.im - m.im)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(
            d < allowed,
            "(62) multiplier {m}: nearest full one {} ({d:e})",
            full[i]
        );
        full.remove(i);
    }
    assert_eq!(full.len(), 18);
    for m in &full {
        assert!(m.modulus() < 1e-3, "a joint mode {m} does not decay fast");
    }
    // 4. Open loop.
    let open = with_feedback(0.0, 1024);
    let model = driven_full_model(&problem, &open, &torques).unwrap();
    let map = PoincareMap::new(
        &model,
        t0,
        period,
        coords,
        labels,
        State::identity(),
        monodromy_integrator,
    )
    .unwrap();
    let (_, mono) = map.jacobian_central(&start, 1e-7).unwrap();
    let top = eigen(&mono).unwrap()[0].0.modulus();
    eprintln!(
        "open loop max |mu| {top:.3e}; {:.1} s",
        started.elapsed().as_secs_f64()
    );
    assert!(top > 1e3, "open loop max |mu| {top}");
}
