//! Abdomen-on-thorax pitch feedback inside the wingbeat (model (62) with an abdomen
//! actuator): its wingbeat-map multipliers from the variational equations against the
//! Floquet analysis of whole wingbeats, and the closed form of the actuator's multipliers
//! at zero gain.

use danaus_control::sensitivity::{difference, retract};
use danaus_control::{
    AbdomenFeedback, AbdomenFeedbackWings, NP, Parameter, Params, Plant, PrescribedWings, TrimSpec,
    abdomen_feedback_comparison, flow, linearise, sensitivities, trim,
};
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use nalgebra::DMatrix;

const RTOL: f64 = 1e-9;

fn spec() -> TrimSpec {
    let mut spec = TrimSpec::new(
        vec![
            Parameter::StrokeAmplitude,
            Parameter::MeanStroke,
            Parameter::PitchOffset,
        ],
        Vec3::new(1.30, 0.0, -0.38),
    );
    spec.integrator = IntegratorOptions::adaptive(RTOL, 1e-11);
    spec.tolerance = 1e-7;
    spec
}

fn feedback(k_theta: f64, k_omega: f64) -> AbdomenFeedback {
    AbdomenFeedback {
        k_theta,
        k_omega,
        bandwidth_hz: 30.0,
        damping: 0.7,
    }
}

/// At zero gain the actuator is driven by nothing: the deviation stays at rest, the
/// thorax flies the (62) orbit and the map is block triangular, so its multipliers are
/// those of (62) and the actuator's pair `exp((-zeta +- i sqrt(1 - zeta^2)) omega_n T)`,
/// of modulus `exp(-zeta omega_n T)`.
#[test]
fn at_zero_gain_the_multipliers_are_the_plain_ones_and_the_actuators() {
    let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
    let k = FlightKinematics::monarch_paper();
    let plain = PrescribedWings::new(&body, &k);
    let spec = spec();
    let th = k.thorax(0.0);
    let y0 = PrescribedWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &spec.velocity,
        &th.angular_velocity,
    );
    let t =
        trim::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(&plain, &y0, &Params::zeros(), &spec).unwrap();
    let f = feedback(0.0, 0.0);
    let with = AbdomenFeedbackWings::new(&body, &k, f).unwrap();
    let lifted = AbdomenFeedbackWings::lift(&t.start);
    // The right-hand sides agree bit for bit at rest.
    let a = plain.rhs(0.01, &t.start, &t.params).unwrap();
    let b = with.rhs(0.01, &lifted, &t.params).unwrap();
    assert_eq!(a.vector.as_slice(), &b.vector.as_slice()[..9]);
    assert_eq!(&b.vector.as_slice()[9..], &[0.0, 0.0]);
    let s = sensitivities::<_, 1, 11, 14, { 11 + 196 + 14 * NP }>(
        &with,
        &lifted,
        &t.params,
        &spec.integrator,
        1e-6,
    )
    .unwrap();
    let controls = [Parameter::StrokeAmplitude];
    let l_plain = linearise(&t.sensitivity, &controls).unwrap();
    let l_with = linearise(&s, &controls).unwrap();
    let w = 2.0 * std::f64::consts::PI * f.bandwidth_hz;
    let actuator = (-f.damping * w * plain.period(&t.params)).exp();
    let plain_mu: Vec<f64> = l_plain
        .open_loop_multipliers
        .iter()
        .map(|m| m.modulus())
        .collect();
    let got: Vec<f64> = l_with
        .open_loop_multipliers
        .iter()
        .map(|m| m.modulus())
        .collect();
    eprintln!("plain {plain_mu:?}\nwith  {got:?}\nactuator {actuator:.3e}");
    // The thorax block: both monodromy matrices come from variational integrations at
    // rtol 1e-9 with central differences of the right-hand side (entries to ~1e-6
    // relative, sensitivity.rs); their eigenvalues, amplified by the eigenvector
    // condition of the non-normal matrix, agree to 1e-4 relative. Only the multipliers
    // above 1e-4 are compared (the smallest plain one, ~6e-6, is below the entries'
    // absolute accuracy).
    let big = |v: &[f64]| v.iter().copied().filter(|m| *m > 1e-4).collect::<Vec<_>>();
    let (a, b) = (big(&plain_mu), big(&got));
    assert_eq!(a.len(), b.len());
    for (e, g) in a.iter().zip(&b) {
        assert!((e - g).abs() <= 1e-4 * e, "{e} vs {g}");
    }
    // The actuator pair, exp(-zeta omega_n T) ~ 2e-6: its block's entries range from
    // ~1e-8 (d delta / d delta_dot) to ~4e-4 and carry the absolute integration error
    // atol = rtol = 1e-9, so the pair's modulus is good to about 10 %.
    let pair = got
        .iter()
        .filter(|m| (*m / actuator - 1.0).abs() < 0.1)
        .count();
    assert_eq!(pair, 2, "actuator pair {actuator:.3e} not found in {got:?}");
}

/// With the feedback on, the multipliers of the variational monodromy matrix agree with
/// those of the Floquet analysis by central differences of whole wingbeats.
#[test]
fn feedback_multipliers_agree_with_the_floquet_analysis() {
    let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
    let k = FlightKinematics::monarch_paper();
    let spec = spec();
    let f = feedback(-0.3, 0.0075);
    let plant = AbdomenFeedbackWings::new(&body, &k, f).unwrap();
    let th = k.thorax(0.0);
    let y0 = AbdomenFeedbackWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &spec.velocity,
        &th.angular_velocity,
        [0.0, 0.0],
    );
    let t =
        trim::<_, 1, 11, 14, { 11 + 196 + 14 * NP }>(&plant, &y0, &Params::zeros(), &spec).unwrap();
    let a = t.sensitivity.phi.view((3, 3), (11, 11)).into_owned();
    let map = |d: &[f64]| {
        let mut y = retract(&t.start, d);
        y.vector[0] = 0.0;
        y.vector[1] = 0.0;
        y.vector[2] = 0.0;
        flow(&plant, &y, &t.params, &spec.integrator).unwrap()
    };
    let centre = map(&[0.0; 14]);
    let jac = |h: f64| {
        DMatrix::from_columns(
            &(0..11)
                .map(|j| {
                    let mut d = [0.0; 14];
                    d[3 + j] = h;
                    let plus = map(&d);
                    d[3 + j] = -h;
                    let minus = map(&d);
                    let c = (difference(&centre, &plus) - difference(&centre, &minus)) / (2.0 * h);
                    c.rows(3, 11).into_owned()
                })
                .collect::<Vec<_>>(),
        )
    };
    let h = 1e-4;
    let (j1, j2) = (jac(h), jac(h / 2.0));
    let estimate = (&j1 - &j2).norm();
    // Bound: three times the Richardson estimate (the O(h^2) error of D(h/2) is a third
    // of |D(h) - D(h/2)|) plus the integration floor 100 rtol (1 + |y|) / h.
    let floor = 100.0 * RTOL * (1.0 + t.start.vector.norm()) / (h / 2.0);
    let err = (&a - &j2).norm();
    eprintln!("|A - J_cd| = {err:.2e} (estimate {estimate:.2e}, floor {floor:.1e})");
    assert!(err <= 3.0 * estimate + floor);
    let var = danaus_analysis::floquet::eigen(&a).unwrap();
    let fd = danaus_analysis::floquet::eigen(&j2).unwrap();
    eprintln!(
        "variational |mu| {:?}\nFloquet     |mu| {:?}",
        var.iter().map(|m| m.0.modulus()).collect::<Vec<_>>(),
        fd.iter().map(|m| m.0.modulus()).collect::<Vec<_>>()
    );
    // The spectral radii agree within the matrix difference tenfold (eigenvalues move by
    // at most the perturbation times the eigenvector condition).
    let bound = 10.0 * (err + 3.0 * estimate + floor);
    assert!((var[0].0.modulus() - fd[0].0.modulus()).abs() <= bound);
}

/// The comparison: open loop unstable, the LQR alone and with the feedback stable, and
/// the pitch-rate feedback lowers the largest open-loop multiplier (2.9 -> 1.5 at these
/// gains, docs/control.md) without stabilising the second unstable mode.
#[test]
fn the_comparison_reports_four_cases() {
    let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
    let k = FlightKinematics::monarch_paper();
    let controls = danaus_control::FLY_CONTROLS;
    let r = abdomen_feedback_comparison(&body, &k, &spec(), &feedback(-0.3, 0.0075), &controls)
        .unwrap();
    eprintln!("{}", serde_json::to_string(&r).unwrap());
    let names: Vec<&str> = r.cases.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "open_loop",
            "abdomen_feedback",
            "lqr",
            "abdomen_feedback_and_lqr"
        ]
    );
    assert!(r.cases[0].max_modulus > 1.0);
    assert!(r.cases[1].max_modulus < r.cases[0].max_modulus);
    assert!(r.cases[2].max_modulus < 1.0 && r.cases[3].max_modulus < 1.0);
    assert_eq!(r.cases[0].multipliers.len(), 9);
    assert_eq!(r.cases[1].multipliers.len(), 11);
}
