//! Floquet analysis of the Monarch: model (63) (stable, the paper's Fig. 13(c)) and model
//! (62) (unstable), each checked against brute-force simulation; the abdomen study.

use danaus_analysis::abdomen::{AbdomenStudyInput, study};
use danaus_analysis::floquet::{FloquetOptions, FloquetProblem, Verdict, analyse, eigen};
use danaus_analysis::shooting::{Coordinate, PoincareMap};
use danaus_dynamics::ModelKind;
use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_dynamics::{DynamicsOptions, Multibody, PrescribedWingsModel};
use danaus_kinematics::{AbdomenMode, FlightKinematics};
use danaus_lie::{Vec3, so3};
use danaus_morphology::Insect;
use nalgebra::DMatrix;

/// (63): Newton converges to the orbit of the forward simulation; the multipliers are
/// inside the unit circle; the variational and the central-difference monodromies agree;
/// and the Poincare samples from the paper's initial condition converge at the rate of the
/// largest *longitudinal* multiplier (the symmetric start never excites the lateral
/// mode), while a start with a sideways velocity converges at max |mu|.
#[test]
fn position_model_orbit_is_stable_at_the_predicted_rate() {
    let options = FloquetOptions {
        convergence_wingbeats: 12,
        ..FloquetOptions::default()
    };
    let r = analyse(
        &FloquetProblem::monarch(ModelKind::PrescribedThorax),
        &options,
    )
    .unwrap();
    assert_eq!(r.verdict, Verdict::Stable);
    assert!(r.max_modulus < 1.0 && r.decay_time_wingbeats > 0.0);
    // The two monodromies: central differences of P carry the integrator's noise
    // rtol / h = 1e-7 and a truncation h^2 |P'''| ~ 1e-6 (h = 1e-3).
    assert!(
        r.cross_check_difference.unwrap() < 1e-5,
        "{:?}",
        r.cross_check_difference
    );
    // The forward velocity of Fig. 13(c) is forward and climbing.
    assert!(
        r.fixed_point[0] > 1.0 && r.fixed_point[2] < -0.5,
        "{:?}",
        r.fixed_point
    );
    // Longitudinal multipliers: eigenvectors without a y component.
    let a = DMatrix::from_fn(3, 3, |i, j| r.monodromy[i][j]);
    let longitudinal = eigen(&a)
        .unwrap()
        .into_iter()
        .filter(|(_, v)| v[1].modulus() < 1e-6)
        .map(|(m, _)| m.modulus())
        .fold(0.0, f64::max);
    // The ratio of successive distances tends to |mu_1| with an error of order
    // (|mu_2| / |mu_1|)^k: over samples 5..10 (|mu_2/mu_1| ~ 0.6, 0.6^5 ~ 0.08 of the
    // second mode's share) the geometric mean is within 3 %.
    let rate = r.measured_rate.unwrap();
    assert!(
        (rate - longitudinal).abs() < 0.03 * longitudinal,
        "rate {rate}, longitudinal |mu| {longitudinal}"
    );
    // A sideways start excites the slowest (lateral) mode as well: the distance is then a
    // sum of two geometric decays, whose geometric-mean rate lies between the two rates
    // and tends to the larger.
    let mut p = FloquetProblem::monarch(ModelKind::PrescribedThorax);
    p.initial.velocity = [1.0, 0.3, -0.3];
    let r2 = analyse(
        &p,
        &FloquetOptions {
            cross_check: false,
            convergence_wingbeats: 12,
            ..FloquetOptions::default()
        },
    )
    .unwrap();
    let rate = r2.measured_rate.unwrap();
    assert!(
        r2.max_modulus > longitudinal,
        "the lateral mode is the slowest"
    );
    assert!(
        rate > longitudinal * 1.01 && rate < r2.max_modulus * 1.01,
        "rate {rate} outside (longitudinal {longitudinal}, max |mu| {})",
        r2.max_modulus
    );
    assert!(
        (r2.fixed_point[0] - r.fixed_point[0]).abs() < 1e-7,
        "the same orbit from another start"
    );
}

/// (62): Newton shooting finds a periodic orbit; it is unstable; the heading multiplier is
/// 1 (yaw symmetry); the two monodromies agree; and a start displaced from the orbit along
/// the leading eigenvector moves away at the predicted rate |mu_1| per wingbeat.
#[test]
fn thorax_model_orbit_is_unstable_at_the_predicted_rate() {
    // The paper's initial condition: Newton from it stalls (the thorax tumbles within a
    // wingbeat), which is the trigger of `analyse`'s retry from the (63) orbit's velocity;
    // the report must say the retry ran.
    let options = super::orbits::monarch_62_options();
    let r = super::orbits::monarch_62();
    assert!(r.start.starts_with("retry from"), "{}", r.start);
    assert_eq!(r.verdict, Verdict::Unstable);
    assert_eq!(r.symmetry_multipliers.len(), 1);
    assert!((r.symmetry_multipliers[0].modulus() - 1.0).abs() < 1e-4);
    // Rebuild p* and displace it along the leading (real) eigenvector.
    let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
    let k = FlightKinematics::monarch_paper();
    let model = PrescribedWingsModel::new(body, k.clone());
    let mut coords: Vec<Coordinate> = (3..6).map(Coordinate::Vector).collect();
    coords.extend((0..3).map(|axis| Coordinate::Rotation { k: 0, axis }));
    coords.extend((6..9).map(Coordinate::Vector));
    let labels: Vec<String> = (0..9).map(|i| format!("c{i}")).collect();
    let map = PoincareMap::new(
        &model,
        0.0,
        k.period(),
        coords.clone(),
        labels.clone(),
        State::identity(),
        IntegratorOptions::adaptive(1e-10, 1e-12),
    )
    .unwrap();
    let fp = &r.fixed_point;
    let pstar = PrescribedWingsModel::<FlightKinematics>::state(
        &Vec3::zeros(),
        &so3::exp(&Vec3::new(fp[3], fp[4], fp[5])),
        &Vec3::new(fp[0], fp[1], fp[2]),
        &Vec3::new(fp[6], fp[7], fp[8]),
    );
    // Newton accepts p* below `accept_residual (1 + |p*|)`; rebuilding p* from the report
    // (exp of the logged attitude) moves it by rounding only, but the adaptive steps'
    // accept/reject decisions make P noisy at ~1e-6 (docs/equations/danaus-analysis.md):
    // the rebuilt point's residual is bounded by the acceptance threshold, not by
    // Newton's last residual (measured: 6.1e-7 reported, 2.7e-6 rebuilt).
    let norm_p = fp.iter().map(|x| x * x).sum::<f64>().sqrt();
    let residual = map.residual(&pstar).unwrap().0.norm();
    assert!(
        residual < options.accept_residual * (1.0 + norm_p),
        "rebuilt p* residual {residual:e}"
    );
    assert!(r.multipliers[0].im == 0.0);
    // The two monodromies of the report against the errors of each, estimated at p*
    // (instead of a blanket 5 %):
    // - central differences, step h: truncation by Richardson, |A(h) - A(2h)| / 3, plus
    //   the integrator's noise rtol |P| / h;
    // - variational: the integration error by halving the tolerances (an error
    //   proportional to the tolerance halves with it: e ~ 2 |A(tol) - A(tol / 2)|), plus
    //   the truncation of the right-hand side's central differences inside the
    //   variational equations, by Richardson on `rhs_step`.
    // To first order the leading multiplier moves by at most kappa |dA|_2 <= kappa |dA|_F
    // (kappa = |y| |v| / |y^T v|, y and v its left and right eigenvectors); allowed: 10
    // times that, as the error estimates are themselves estimates.
    let var = DMatrix::from_fn(9, 9, |i, j| r.monodromy[i][j]);
    let cd = DMatrix::from_fn(9, 9, |i, j| r.cross_check_monodromy.as_ref().unwrap()[i][j]);
    let (tol, h, rhs_step) = (
        options.integrator,
        options.difference_step,
        options.rhs_step,
    );
    let map_with = |integrator: IntegratorOptions, rhs_step: f64| {
        PoincareMap::new(
            &model,
            0.0,
            k.period(),
            coords.clone(),
            labels.clone(),
            State::identity(),
            integrator,
        )
        .unwrap()
        .with_rhs_step(rhs_step)
    };
    let halved = IntegratorOptions {
        rtol: tol.rtol / 2.0,
        atol: tol.atol / 2.0,
        ..tol
    };
    let base = map_with(tol, rhs_step);
    let (end, cd_h) = base.jacobian_central(&pstar, h).unwrap();
    let (_, cd_2h) = base.jacobian_central(&pstar, 2.0 * h).unwrap();
    let (_, var_p) = base.jacobian_variational::<9, 90>(&pstar).unwrap();
    let (_, var_half) = map_with(halved, rhs_step)
        .jacobian_variational::<9, 90>(&pstar)
        .unwrap();
    let (_, var_2rhs) = map_with(tol, 2.0 * rhs_step)
        .jacobian_variational::<9, 90>(&pstar)
        .unwrap();
    let noise = tol.rtol * end.vector.amax().max(1.0) / h;
    let error = (&cd_h - &cd_2h).abs() / 3.0
        + DMatrix::from_element(9, 9, noise)
        + (&var_p - &var_half).abs() * 2.0
        + (&var_p - &var_2rhs).abs() / 3.0;
    let right = eigen(&var).unwrap();
    let (mu, v) = &right[0];
    let left = eigen(&var.transpose()).unwrap();
    let (_, y) = left
        .iter()
        .min_by(|a, b| {
            let d = |z: &danaus_analysis::floquet::Complex| (z.re - mu.re).hypot(z.im - mu.im);
            d(&a.0).total_cmp(&d(&b.0))
        })
        .unwrap();
    let norm = |u: &[danaus_analysis::floquet::Complex]| {
        u.iter()
            .map(|z| z.re * z.re + z.im * z.im)
            .sum::<f64>()
            .sqrt()
    };
    let (yv_re, yv_im) = y.iter().zip(v).fold((0.0, 0.0), |(re, im), (a, b)| {
        (
            re + a.re * b.re - a.im * b.im,
            im + a.re * b.im + a.im * b.re,
        )
    });
    let kappa = norm(y) * norm(v) / yv_re.hypot(yv_im);
    let allowed = 10.0 * kappa * error.norm();
    let other = eigen(&cd).unwrap()[0].0.modulus();
    let diff = (other - r.max_modulus).abs();
    eprintln!(
        "leading multiplier: variational {} vs central {other}: {diff:.3e}, allowed {allowed:.3e} (kappa {kappa:.2}, |dA|_F {:.3e}, |A_var - A_cd|_F {:.3e})",
        r.max_modulus,
        error.norm(),
        (&var - &cd).norm()
    );
    assert!(
        diff < allowed,
        "variational {} vs central {other}: {diff:e} >= {allowed:e}",
        r.max_modulus
    );
    let v: Vec<f64> = r.slowest_mode.iter().map(|(_, z)| z.re * 1e-4).collect();
    let iterates = map.iterate(&map.retract(&pstar, &v), 6).unwrap();
    let d: Vec<f64> = iterates
        .iter()
        .map(|y| map.difference(&pstar, y).norm())
        .collect();
    let rate = (d[6] / d[1]).powf(1.0 / 5.0);
    eprintln!("distances {d:?}");
    assert!(
        (rate - r.max_modulus).abs() < 0.03 * r.max_modulus,
        "rate {rate}, max |mu| {} ({d:?})",
        r.max_modulus
    );
}

/// The abdomen study runs all six cases; for (63) the paper's ordering
/// measured > fixed > opposite holds on the cases' means, and the abdomen's mean joint
/// power vanishes when it is fixed.
#[test]
fn abdomen_study_reports_all_cases() {
    let mut input = AbdomenStudyInput::monarch();
    input.wingbeats = 12;
    input.average_wingbeats = 4;
    input.samples_per_wingbeat = 16;
    let r = study(&input).unwrap();
    assert_eq!(r.cases.len(), 6);
    assert_eq!(r.orderings.len(), 4);
    // The paper's claim (section V.D, Fig. 13) for (63), from the cases' own means and
    // not from the report's `holds`: the measured undulation flies faster and climbs more
    // than a fixed abdomen, which beats the opposite phase.
    let case = |mode| r.case(ModelKind::PrescribedThorax, mode).unwrap();
    let (m, f, o) = (
        case(AbdomenMode::Measured),
        case(AbdomenMode::Fixed),
        case(AbdomenMode::Opposite),
    );
    assert!(m.forward_speed > f.forward_speed && f.forward_speed > o.forward_speed);
    assert!(m.climb_rate > f.climb_rate && f.climb_rate > o.climb_rate);
    assert!(![m, f, o].iter().any(|c| c.steadiness.diverged));
    let fixed = r
        .case(ModelKind::PrescribedThorax, AbdomenMode::Fixed)
        .unwrap();
    assert!(
        fixed.joint_power[2].abs() < 1e-12,
        "a fixed abdomen does no work: {}",
        fixed.joint_power[2]
    );
    // The two wings of symmetric kinematics need the same power.
    let m = r
        .case(ModelKind::PrescribedThorax, AbdomenMode::Measured)
        .unwrap();
    assert!((m.joint_power[0] - m.joint_power[1]).abs() < 1e-9 * m.joint_power[0].abs());
    assert_eq!(m.samples.len(), 12 * 16 + 1);
    let table = r.render_table();
    assert!(table.contains("measured") && table.contains("opposite"));
    eprintln!("{table}");
}

/// The free model (62) is open-loop unstable (its orbit's largest |mu| is above 1, see the
/// Floquet test above): over the paper's 50 wingbeats the insect tumbles, and the study must
/// say so: every (62) case is flagged, its orderings are marked, the table carries the
/// marker and the report returns one warning per flagged case. The prescribed-thorax model
/// (63), whose velocity converges (Fig. 13(c)), is not flagged.
#[test]
fn abdomen_study_flags_the_diverging_free_model() {
    let r = study(&AbdomenStudyInput::monarch()).unwrap();
    let table = r.render_table();
    eprintln!("{table}");
    for c in &r.cases {
        eprintln!("{} {:?} {:?}", c.model, c.mode, c.steadiness);
        let free = c.model == ModelKind::PrescribedWings;
        assert_eq!(c.steadiness.diverged, free, "{} {:?}", c.model, c.mode);
    }
    for o in &r.orderings {
        assert_eq!(o.diverged, o.model == ModelKind::PrescribedWings);
    }
    assert!(table.contains("DIVERGED"));
    let warnings = r.warnings();
    assert_eq!(warnings.len(), 3, "{warnings:?}");
    assert!(warnings.iter().all(|w| w.contains("diverges")));
}
