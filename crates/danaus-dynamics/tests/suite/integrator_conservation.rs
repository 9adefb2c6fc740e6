//! Invariants: energy and momentum of rigid bodies, tolerance proportionality of the
//! adaptive method, and orthogonality of the attitudes over long runs.

use super::integrator_problems::{
    Flapper, FreeRigidBody, HeavyTop, SymmetricTop, body_initial_state, distance, log_log_slope,
};
use danaus_dynamics::integrate::{IntegratorOptions, Method, State, integrate, integrate_observed};
use danaus_lie::{Mat3, Vec3, so3};
use nalgebra::Vector3;

#[test]
fn free_rigid_body_conserves_energy_and_spatial_momentum() {
    let body = FreeRigidBody::asymmetric();
    let y0 = body_initial_state();
    let e0 = body.energy(&y0);
    let pi0 = body.spatial_momentum(&y0);
    // 200 time units: ~80 turns of the body about its momentum axis.
    let times: Vec<f64> = (1..=200).map(|i| i as f64).collect();
    let options = IntegratorOptions::adaptive(1e-12, 1e-14);
    let mut worst_e: f64 = 0.0;
    let mut worst_pi: f64 = 0.0;
    let mut worst_orth: f64 = 0.0;
    let stats = integrate_observed(
        &body,
        0.0,
        &y0,
        &times,
        &options,
        &mut |_t, y: &State<1, 3>| {
            worst_e = worst_e.max(((body.energy(y) - e0) / e0).abs());
            worst_pi = worst_pi.max((body.spatial_momentum(y) - pi0).norm() / pi0.norm());
            worst_orth = worst_orth.max(y.orthogonality_error());
        },
    )
    .unwrap();
    eprintln!(
        "free body: energy {worst_e:e}, momentum {worst_pi:e}, orth {worst_orth:e}, {stats:?}"
    );
    assert!(worst_e < 1e-10, "relative energy drift {worst_e}");
    assert!(
        worst_pi < 1e-10,
        "relative spatial momentum drift {worst_pi}"
    );
    assert!(worst_orth < 1e-13);
    // The motion is not trivial: the body rate changes direction.
    let sol = integrate(&body, 0.0, &y0, &[100.0], &options).unwrap();
    assert!((sol.states[0].vector - y0.vector).norm() > 0.1);
}

#[test]
fn free_rigid_body_invariants_with_fixed_step_rkmk4() {
    // Fixed-step RKMK4 is not symplectic: its drift is small and falls as h^4.
    let body = FreeRigidBody::asymmetric();
    let y0 = body_initial_state();
    let e0 = body.energy(&y0);
    let mut drifts = Vec::new();
    let hs = [0.02, 0.01];
    for &h in &hs {
        let sol = integrate(
            &body,
            0.0,
            &y0,
            &[50.0],
            &IntegratorOptions::fixed(Method::Rkmk4, h),
        )
        .unwrap();
        drifts.push(((body.energy(&sol.states[0]) - e0) / e0).abs());
    }
    eprintln!("RKMK4 energy drift {drifts:?}");
    assert!(drifts[1] < 1e-7);
    let ratio = drifts[0] / drifts[1];
    assert!(
        ratio > 8.0,
        "drift should fall at least like h^3, ratio {ratio}"
    );
}

#[test]
fn heavy_top_conserves_energy_and_vertical_momentum() {
    let top = HeavyTop::new();
    let y0 = State::new(
        [so3::exp(&Vec3::new(0.5, 0.1, 0.0))],
        Vector3::new(0.2, -0.4, 8.0),
    );
    let e0 = top.energy(&y0);
    let m0 = top.vertical_momentum(&y0);
    let times: Vec<f64> = (1..=50).map(|i| i as f64 * 0.5).collect();
    let options = IntegratorOptions::adaptive(1e-12, 1e-14);
    let sol = integrate(&top, 0.0, &y0, &times, &options).unwrap();
    let worst_e = sol
        .states
        .iter()
        .map(|y| ((top.energy(y) - e0) / e0).abs())
        .fold(0.0, f64::max);
    let worst_m = sol
        .states
        .iter()
        .map(|y| ((top.vertical_momentum(y) - m0) / m0).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "heavy top: energy {worst_e:e}, vertical momentum {worst_m:e}, {:?}",
        sol.stats
    );
    assert!(worst_e < 1e-10, "energy drift {worst_e}");
    assert!(worst_m < 1e-10, "vertical momentum drift {worst_m}");
    // Gravity does act: the spatial momentum is not conserved (it precesses).
    let pi_end = top.body.spatial_momentum(sol.last().unwrap());
    assert!((pi_end - top.body.spatial_momentum(&y0)).norm() > 1e-2);
}

#[test]
fn adaptive_global_error_is_proportional_to_the_tolerance() {
    let top = SymmetricTop::new(1.0, 2.5);
    let y0 = body_initial_state();
    let t_end = 10.0;
    let exact = top.exact(&y0, t_end);
    let rtols = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
    let mut errs = Vec::new();
    let mut steps = Vec::new();
    for &rtol in &rtols {
        let options = IntegratorOptions::adaptive(rtol, rtol * 1e-2);
        let sol = integrate(&top, 0.0, &y0, &[t_end], &options).unwrap();
        let err = distance(&sol.states[0], &exact);
        errs.push(err);
        steps.push(sol.stats.accepted_steps);
        // Tolerance met to within a modest factor over ~t_end of accumulation.
        assert!(err < 50.0 * rtol, "rtol {rtol}: global error {err}");
    }
    let slope = log_log_slope(&rtols, &errs);
    eprintln!("adaptive: errors {errs:?}, steps {steps:?}, slope vs rtol {slope:.3}");
    assert!((0.75..1.15).contains(&slope), "error ~ rtol^{slope}");
    // Work grows like rtol^(-1/5) for a fifth-order method.
    let work = log_log_slope(&rtols, &steps.iter().map(|&s| s as f64).collect::<Vec<_>>());
    eprintln!("steps ~ rtol^{work:.3}");
    assert!((-0.26..-0.14).contains(&work), "work exponent {work}");
}

#[test]
fn attitudes_stay_orthogonal_over_1000_wingbeats_without_projection() {
    // A 10 Hz flapping rotation, 1000 periods at 100 RKMK4 steps each (4e5 evaluations),
    // never re-projected.
    let flapper = Flapper {
        frequency: 10.0,
        amplitude: 0.8,
    };
    let y0 = State::new([flapper.attitude(0.0)], Default::default());
    let times: Vec<f64> = (1..=100).map(|i| i as f64 * 1.0).collect();
    let options = IntegratorOptions {
        max_steps: 200_000,
        ..IntegratorOptions::fixed(Method::Rkmk4, 1e-3)
    };
    let sol = integrate(&flapper, 0.0, &y0, &times, &options).unwrap();
    assert_eq!(sol.stats.accepted_steps, 100_000);
    let orth = sol
        .states
        .iter()
        .map(State::orthogonality_error)
        .fold(0.0, f64::max);
    let det = sol.last().unwrap().rotations[0].determinant();
    // The attitude still follows the flapping law (accuracy is not traded for it).
    let err =
        so3::log(&(flapper.attitude(100.0).transpose() * sol.last().unwrap().rotations[0])).norm();
    eprintln!(
        "1000 wingbeats: |R^T R - I| = {orth:e}, det - 1 = {:e}, attitude error {err:e}",
        det - 1.0
    );
    assert!(orth < 1e-12, "orthogonality defect {orth}");
    assert!((det - 1.0).abs() < 1e-12);
    assert!(err < 1e-3);

    // The adaptive method, likewise, over the same 1000 periods.
    let sol = integrate(
        &flapper,
        0.0,
        &y0,
        &[100.0],
        &IntegratorOptions::adaptive(1e-8, 1e-10),
    )
    .unwrap();
    let orth = sol.states[0].orthogonality_error();
    eprintln!(
        "adaptive, {} steps: |R^T R - I| = {orth:e}",
        sol.stats.accepted_steps
    );
    assert!(orth < 1e-12);
}

#[test]
fn explicit_orthonormalize_repairs_a_perturbed_attitude() {
    let mut y = body_initial_state();
    let r = y.rotations[0];
    y.rotations[0] = r + Mat3::new(1e-6, 2e-6, 0.0, 0.0, -1e-6, 3e-6, 0.0, 0.0, 2e-6);
    assert!(y.orthogonality_error() > 1e-7);
    y.orthonormalize();
    assert!(y.orthogonality_error() < 1e-14);
    assert!((y.rotations[0] - r).norm() < 1e-5);
}
