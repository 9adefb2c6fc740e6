//! Identification of the kinematic offsets, of the wing mass centre, of the added-mass and
//! body drag scales and from the measured force on synthetic flights of model (63), and
//! the coverage of the reported standard errors as a binomial test.

use danaus_aero::AeroOptions;
use danaus_analysis::identify::{
    FitTarget, IdentifyError, IdentifyOptions, ModelVariants, ODE_NEUTRAL, ODE_PARAMETERS,
    Parameter, ScaledThorax, WingKinematics, identify, offset_joint_motion,
};
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{AccelerationCoupling, DynamicsOptions, JointMotion, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_morphology::Insect;

use nalgebra::SVector;

use super::identify::{
    EPS_RUN, EPS_VAR, TRUE, TRUE_EXTENDED, extended, given_noise, monarch, richardson, synthetic,
    synthetic_with,
};

/// With every offset zero the offset joint motion is the kinematics' own, bit for bit.
#[test]
fn zero_offsets_are_the_kinematics_itself() {
    let k = FlightKinematics::monarch_paper();
    for t in [0.0, 0.013, 0.041, 0.077] {
        assert_eq!(offset_joint_motion(&k, t, [0.0; 3]), k.joint_motion(t));
    }
    // And an offset moves the wing by exactly that angle: the stroke-plane offset is a
    // rotation about e2 of F_B applied to both wings (eqs. 3, 6: Q = exp(beta e2^) ...).
    let d = 0.1;
    let moved = offset_joint_motion(&k, 0.02, [0.0, 0.0, d]);
    let base = k.joint_motion(0.02);
    let turn = danaus_lie::so3::exp_axis(danaus_lie::so3::Axis::Y, d);
    for w in 0..2 {
        assert!((moved[w].attitude - turn * base[w].attitude).norm() < 1e-14);
        assert_eq!(moved[w].angular_velocity, base[w].angular_velocity);
    }
    assert_eq!(
        k.stroke_plane_angle(),
        WingKinematics::stroke_plane_angle(&k)
    );
}

/// From a noiseless flight with known scales and offsets, the fit of the start velocity,
/// the lift and drag scales and the three offsets recovers them to the fit's tolerance.
#[test]
fn kinematic_offsets_are_recovered_from_a_noiseless_flight() {
    let body = monarch(AeroOptions::default());
    let k = FlightKinematics::monarch_paper();
    let flight = ScaledThorax {
        body: &body,
        joints: &k,
        attitude: &k,
        variants: None,
    };
    let rec = synthetic(&flight, k.period(), 2.0, TRUE, None);
    let mut initial = ODE_NEUTRAL;
    initial[2] = TRUE[2]; // the rotational scale is not freed: at its truth
    let options = IdentifyOptions {
        free: Parameter::parse_list("v0,lift,drag,stroke,pitch,stroke_plane").unwrap(),
        initial,
        noise: Some(given_noise()),
        ..IdentifyOptions::default()
    };
    let id = identify(&flight, k.period(), &rec, &options).unwrap();
    assert!(id.converged, "{}", id.stop_reason);
    assert!(id.not_identifiable.is_empty(), "{:?}", id.not_identifiable);
    for (name, truth) in [
        ("lift", TRUE[0]),
        ("drag", TRUE[1]),
        ("stroke", TRUE[3]),
        ("pitch", TRUE[4]),
        ("stroke_plane", TRUE[5]),
    ] {
        let v = id.estimate(name).unwrap().value.unwrap();
        assert!((v - truth).abs() < 1e-5, "{name} = {v}, truth {truth}");
    }
    // The calibrated vector carries the estimates (offsets at indices 9..12).
    for (i, name) in [(9, "stroke"), (10, "pitch"), (11, "stroke_plane")] {
        assert_eq!(Some(id.final_values[i]), id.estimate(name).unwrap().value);
    }
}

/// A fit on the measured force alone: the acceleration of (63) does not depend on the
/// position, so the start position is reported not identifiable (its force columns are
/// exactly zero), while the scales are recovered from a noiseless flight. With both
/// targets the start position is seen again.
#[test]
fn a_force_fit_recovers_the_scales_and_cannot_see_the_start_position() {
    let body = monarch(AeroOptions::default());
    let k = FlightKinematics::monarch_paper();
    let flight = ScaledThorax {
        body: &body,
        joints: &k,
        attitude: &k,
        variants: None,
    };
    let truth = [0.9, 1.15, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0];
    let rec = synthetic(&flight, k.period(), 1.5, truth, None);
    let options = IdentifyOptions {
        free: Parameter::parse_list("x0,v0,lift,drag").unwrap(),
        fit: FitTarget::Force,
        noise: Some(given_noise()),
        ..IdentifyOptions::default()
    };
    let id = identify(&flight, k.period(), &rec, &options).unwrap();
    assert!(id.converged, "{}", id.stop_reason);
    assert_eq!(id.not_identifiable, ["x0_x", "x0_y", "x0_z"]);
    for (name, t) in [("lift", truth[0]), ("drag", truth[1])] {
        let v = id.estimate(name).unwrap().value.unwrap();
        assert!((v - t).abs() < 1e-5, "{name} = {v}");
    }
    let after = id.training.after.force_rms.unwrap();
    let before = id.training.before.force_rms.unwrap();
    assert!(after < 1e-4 * before, "{after} vs {before}");
    let both = identify(
        &flight,
        k.period(),
        &rec,
        &IdentifyOptions {
            fit: FitTarget::Both,
            ..options
        },
    )
    .unwrap();
    assert!(
        both.not_identifiable.is_empty(),
        "{:?}",
        both.not_identifiable
    );
    assert_eq!(both.fit, FitTarget::Both);
}

/// The sensitivities of the force rows (the thorax acceleration, `A_v Phi` and
/// `A_v Psi + B_v`) agree with central differences of the accelerations of whole runs,
/// for every parameter column and the start-velocity columns, within the a-priori
/// terms of `sensitivities_match_richardson_central_differences` carried through the
/// linearisation: Richardson's truncation estimate `|D(h) - D(h/2)| / 3`; the runs'
/// global state error `N eps_run (1 + |y|)` times `|A_v|` (the acceleration's Lipschitz
/// constant in the state, `|A_v| <= |A_v Phi| |Phi^-1|`), amplified `3 / h`; and the
/// variational side: `|A_v|` times the integrator's `N_var eps_var max(1, |Psi|)` and the
/// quotients' relative error below 1e-8 on `A_v`, `B_v` (`|B_v| <= |d a| + |A_v| |Psi|`).
#[test]
fn acceleration_sensitivities_match_richardson_central_differences() {
    const P: usize = ODE_PARAMETERS;
    let r = richardson();
    let p = SVector::from(TRUE_EXTENDED);
    let acc = r
        .flight()
        .acceleration_sensitivities(&r.times, &r.samples, &p, [true; P], 1e-6)
        .unwrap();
    for (column, c) in r.columns.iter().enumerate() {
        let (h, [d1, d2]) = (c.h, &c.accelerations);
        for (s, (sample, a)) in r.samples.iter().zip(&acc).enumerate() {
            let (analytic, sens) = if column < P {
                (
                    a.d_parameters.column(column).into_owned(),
                    sample.psi.column(column).norm(),
                )
            } else {
                (
                    a.d_start.column(column - P + 3).into_owned(),
                    sample.phi.column(column - P + 3).norm(),
                )
            };
            let a_norm = a.d_start.norm() * sample.phi.try_inverse().unwrap().norm();
            let richardson = (d2[s] * 4.0 - d1[s]) / 3.0;
            let e_run = a_norm * c.run_steps as f64 * EPS_RUN * (1.0 + sample.state.norm());
            let bound = (d1[s] - d2[s]).norm() / 3.0
                + 3.0 * e_run / h
                + a_norm * (r.var_steps * EPS_VAR * sens.max(1.0) + 2e-8 * sens)
                + 1e-8 * analytic.norm();
            let err = (analytic - richardson).norm();
            assert!(
                err < bound,
                "column {column}, t = {}: |variational - Richardson| = {err:.3e} > {bound:.3e}",
                r.times[s]
            );
            assert!(
                bound < 1e-3 * analytic.norm(),
                "column {column}: bound {bound:.3e} vs {:.3e}",
                analytic.norm()
            );
        }
    }
}

/// `P(X <= k)` for `X ~ Binomial(n, p)`.
fn binomial_cdf(k: usize, n: usize, p: f64) -> f64 {
    let mut term = (1.0 - p).powi(n as i32); // P(X = 0)
    let mut sum = term;
    for i in 1..=k {
        term *= (n - i + 1) as f64 / i as f64 * p / (1.0 - p);
        sum += term;
    }
    sum
}

/// The reported standard errors cover the truth as often as a normal law says, as a
/// binomial test. Each of `N` independent noise draws of a short synthetic flight (one
/// wingbeat at 100 Hz, `rtol` 1e-6, the start velocity and the three scales free,
/// weighted by the documented noise) gives one `z = (estimate - truth) / se`, of the
/// lift, drag and rotational scales in turn (one per draw, so that the draws are
/// independent; the estimates of one draw are correlated). With standard normal `z`, the
/// number within one standard error is Binomial(N, 0.6827) and within two
/// Binomial(N, 0.9545) (`se` carries `s` of 119 degrees of freedom: Student's t moves
/// those rates by 0.002, far inside the tolerance). The test
/// accepts the counts between the quantiles that leave at most 0.25 % in each tail of
/// each law (computed here exactly): a correct implementation fails with probability
/// below 1 %. A standard error off by 20 % (coverage 0.576 or 0.789 within one) moves the
/// count by about three of its standard deviations at `N = 90`.
#[test]
fn the_standard_errors_cover_the_truth_at_the_nominal_rates() {
    const N: usize = 90;
    let body = monarch(AeroOptions::default());
    let k = FlightKinematics::monarch_paper();
    let flight = ScaledThorax {
        body: &body,
        joints: &k,
        attitude: &k,
        variants: None,
    };
    let integrator = IntegratorOptions::adaptive(1e-6, 1e-8);
    let truth = [0.85, 1.2, 0.7, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0];
    let mut initial = ODE_NEUTRAL;
    initial[..3].copy_from_slice(&truth[..3]);
    let options = IdentifyOptions {
        free: Parameter::parse_list("v0,lift,drag,rotational").unwrap(),
        initial,
        integrator,
        noise: Some(given_noise()),
        ..IdentifyOptions::default()
    };
    let names = ["lift", "drag", "rotational"];
    let (mut one, mut two) = (0, 0);
    let mut z = Vec::new();
    for draw in 0..N {
        let rec = synthetic_with(
            &flight,
            k.period(),
            1.05,
            truth,
            Some(1000 + draw as u64),
            100.0,
            &integrator,
        );
        let id = identify(&flight, k.period(), &rec, &options).unwrap();
        assert!(id.converged, "draw {draw}: {}", id.stop_reason);
        let which = draw % 3;
        let e = id.estimate(names[which]).unwrap();
        let zi = (e.value.unwrap() - truth[which]) / e.standard_error.unwrap();
        one += usize::from(zi.abs() < 1.0);
        two += usize::from(zi.abs() < 2.0);
        z.push(zi);
    }
    let accepted = |p: f64| {
        let lo = (0..=N).find(|&c| binomial_cdf(c, N, p) > 0.0025).unwrap();
        let hi = (0..=N).find(|&c| binomial_cdf(c, N, p) >= 0.9975).unwrap();
        lo..=hi
    };
    let (r1, r2) = (accepted(0.6827), accepted(0.9545));
    eprintln!("{one} of {N} within 1 se (accepted {r1:?}), {two} within 2 se (accepted {r2:?})");
    assert!(
        r1.contains(&one),
        "{one} of {N} within 1 se, accepted {r1:?}: {z:?}"
    );
    assert!(
        r2.contains(&two),
        "{two} of {N} within 2 se, accepted {r2:?}: {z:?}"
    );
}

/// The wings' mass-centre offset: recovered from a noiseless flight generated with it
/// (with the lift scale and the start velocity), and reported not identifiable by a
/// flight that does not model it (`variants: None`, its column exactly zero).
#[test]
fn the_wing_mass_centre_is_recovered_or_reported_unmodelled() {
    let body = monarch(AeroOptions::default());
    let masses = ModelVariants::new(&body);
    let k = FlightKinematics::monarch_paper();
    let flight = ScaledThorax {
        body: &body,
        joints: &k,
        attitude: &k,
        variants: Some(&masses),
    };
    let truth = [0.9, 1.0, 1.0, 0.0, 0.0, 0.0, 0.004, 1.0, 1.0];
    let rec = synthetic(&flight, k.period(), 1.5, truth, None);
    let options = IdentifyOptions {
        free: Parameter::parse_list("v0,lift,wing_mass_centre").unwrap(),
        noise: Some(given_noise()),
        ..IdentifyOptions::default()
    };
    let id = identify(&flight, k.period(), &rec, &options).unwrap();
    assert!(id.converged, "{}", id.stop_reason);
    let v = id.estimate("wing_mass_centre").unwrap().value.unwrap();
    assert!((v - truth[6]).abs() < 1e-6, "wing_mass_centre = {v}");
    let unmodelled = ScaledThorax {
        variants: None,
        ..flight
    };
    let id = identify(&unmodelled, k.period(), &rec, &options).unwrap();
    assert_eq!(id.not_identifiable, ["wing_mass_centre"]);
}

/// The added-mass scale of [`ModelVariants`] (the wing model at the density `s rho`, the
/// other coefficients divided by `s`) is the added-mass force times `s` and nothing else:
/// with the acceleration coupling neglected (the loads then see the prescribed
/// accelerations only, so the acceleration of (63) is affine in every load), the
/// acceleration at `s` equals `a_0 + s (a_1 - a_0)`, `a_1` the model as built and `a_0` a
/// body built separately with `added_mass = false`, to round-off. The body drag scale
/// likewise against a body built without the bodies' loads. At 1 both are the model bit
/// for bit.
#[test]
fn the_added_mass_and_body_drag_scales_scale_those_forces_only() {
    let (insect, k) = (Insect::monarch(), FlightKinematics::monarch_paper());
    let build = |added_mass: bool, bodies: bool| {
        let mut aero = AeroOptions {
            added_mass,
            ..AeroOptions::default()
        };
        aero.body.enabled = bodies;
        let options = DynamicsOptions {
            aero,
            acceleration_coupling: AccelerationCoupling::Neglect,
            ..DynamicsOptions::default()
        };
        Multibody::for_flight(&insect, &k, options).unwrap()
    };
    let (on, no_added_mass, no_bodies) =
        (build(true, true), build(false, true), build(true, false));
    let variants = ModelVariants::new(&on).with_source(&insect, &k);
    let flight = |body| ScaledThorax {
        body,
        joints: &k,
        attitude: &k,
        variants: Some(&variants),
    };
    let times: Vec<f64> = (0..8)
        .map(|i| (i as f64 + 0.3) * k.period() / 8.0)
        .collect();
    let y = SVector::<f64, 6>::from_column_slice(&[0.0, 0.0, 0.0, 1.1, 0.1, -0.4]);
    let states = vec![y; times.len()];
    let at = |body, p: [f64; ODE_PARAMETERS]| {
        flight(body)
            .accelerations(&times, &states, &SVector::from(p))
            .unwrap()
    };
    let mut p = ODE_NEUTRAL;
    p[..3].copy_from_slice(&[0.9, 1.1, 0.8]);
    let a1 = at(&on, p);
    let a0 = at(&no_added_mass, p);
    let b0 = at(&no_bodies, p);
    let (mut scaled, mut drag) = (p, p);
    scaled[7] = 0.6;
    drag[8] = 1.7;
    let (a_s, a_b) = (at(&on, scaled), at(&on, drag));
    for i in 0..times.len() {
        let added = a1[i] - a0[i];
        let body = a1[i] - b0[i];
        assert!(added.norm() > 1e-3 * a1[i].norm() && body.norm() > 1e-6 * a1[i].norm());
        let e = (a_s[i] - (a0[i] + added * 0.6)).norm();
        assert!(
            e < 1e-12 * a1[i].norm(),
            "added mass, t = {}: {e:.3e}",
            times[i]
        );
        let e = (a_b[i] - (b0[i] + body * 1.7)).norm();
        assert!(
            e < 1e-12 * a1[i].norm(),
            "body drag, t = {}: {e:.3e}",
            times[i]
        );
    }
    // At 1 the variants are the body itself, bit for bit.
    let plain = ScaledThorax {
        body: &on,
        joints: &k,
        attitude: &k,
        variants: None,
    };
    assert_eq!(
        plain
            .accelerations(&times, &states, &SVector::from(p))
            .unwrap(),
        a1
    );
}

/// On a flight with the added mass and the bodies' loads, known added-mass and body drag
/// scales are recovered from a noiseless flight generated with them; on the paper's
/// aerodynamics, which have neither, freeing them is a one-line error naming the key that
/// turns them on, and the induced-power factor is refused naming why.
#[test]
fn added_mass_and_body_drag_are_recovered_or_refused() {
    let (body, k, variants) = extended();
    let flight = ScaledThorax {
        body: &body,
        joints: &k,
        attitude: &k,
        variants: Some(&variants),
    };
    let mut truth = ODE_NEUTRAL;
    truth[0] = 0.9;
    truth[7] = 0.8;
    truth[8] = 1.5;
    let rec = synthetic(&flight, k.period(), 1.5, truth, None);
    let options = IdentifyOptions {
        free: Parameter::parse_list("v0,lift,added_mass,body_drag").unwrap(),
        noise: Some(given_noise()),
        ..IdentifyOptions::default()
    };
    let id = identify(&flight, k.period(), &rec, &options).unwrap();
    assert!(id.converged, "{}", id.stop_reason);
    for (name, t) in [("lift", 0.9), ("added_mass", 0.8), ("body_drag", 1.5)] {
        let e = id.estimate(name).unwrap();
        let v = e.value.unwrap();
        assert!((v - t).abs() < 1e-5 * t, "{name} = {v}");
        assert!(e.bounds[0] > 0.0 || name != "added_mass");
    }

    let paper = monarch(AeroOptions::default());
    let plain = ScaledThorax {
        body: &paper,
        joints: &k,
        attitude: &k,
        variants: None,
    };
    for (name, key) in [
        ("added_mass", "`[dynamics.aero] added_mass = true`"),
        ("body_drag", "`[dynamics.aero.body] enabled = true`"),
    ] {
        let o = IdentifyOptions {
            free: Parameter::parse_list(&format!("v0,{name}")).unwrap(),
            ..options.clone()
        };
        let e = identify(&plain, k.period(), &rec, &o).unwrap_err();
        assert!(matches!(e, IdentifyError::Unavailable { name: ref n, .. } if n == name));
        let text = e.to_string();
        assert!(text.contains(key) && !text.contains('\n'), "{text}");
    }
    let e = Parameter::parse_list("lift,induced_power_factor").unwrap_err();
    assert!(matches!(e, IdentifyError::Unavailable { .. }));
    assert!(e.to_string().contains("P_i = k T |v_i|"), "{e}");
}
