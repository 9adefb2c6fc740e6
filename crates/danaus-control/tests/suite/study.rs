//! The closed-loop abdomen study of (62) (the paper's Fig. 13 cases, each under the LQR
//! around its own trim).

use danaus_control::{Parameter, TrimSpec, closed_loop_abdomen_study};
use danaus_dynamics::DynamicsOptions;
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;

#[test]
fn every_abdomen_mode_is_held_on_its_trim_and_balances_the_weight() {
    let insect = Insect::monarch();
    let k = FlightKinematics::monarch_paper();
    let v = Vec3::new(1.30, 0.0, -0.38);
    let mut spec = TrimSpec::new(
        vec![
            Parameter::StrokeAmplitude,
            Parameter::MeanStroke,
            Parameter::PitchOffset,
        ],
        v,
    );
    spec.integrator = IntegratorOptions::adaptive(1e-9, 1e-11);
    spec.tolerance = 1e-7;
    let controls = danaus_control::FLY_CONTROLS;
    // 0.05 m/s forward, 1 deg pitch off the trim.
    let mut d = [0.0; 12];
    d[3] = 0.05;
    d[10] = 1f64.to_radians();
    let study = closed_loop_abdomen_study(
        &insect,
        &DynamicsOptions::default(),
        &k,
        &spec,
        &controls,
        120,
        &d,
        1e-4,
    )
    .unwrap();
    eprintln!("{}", serde_json::to_string_pretty(&study).unwrap());
    let weight = insect.mass_model().total_mass() * insect.gravity;
    for c in &study.cases {
        assert!(c.steady, "{} is not steady", c.mode);
        // Over the last ten wingbeats the flight is back on the trimmed orbit, whose mean
        // velocity is the commanded one: the trim tolerance 1e-7 plus the remaining
        // closed-loop error (below the 1e-4 steadiness threshold).
        let mean = Vec3::from(c.mean_velocity_last10);
        assert!((mean - v).norm() < 1e-4, "{}: {mean:?}", c.mode);
        // A periodic orbit returns the total linear momentum: the mean aerodynamic force
        // balances the weight. Bound: 1e-4 of the weight (the dense-output interpolant
        // ~1e-7 relative and the periodicity residual 1e-7 m/s, each a thousandth of it)
        // plus the quadrature estimate.
        let f = Vec3::from(c.trimmed_means.aerodynamic_force);
        let bound = 1e-4 * weight + c.trimmed_means.quadrature_error;
        assert!(
            (f.z + weight).abs() < bound,
            "{}: {f:?} vs {weight}",
            c.mode
        );
        assert!(f.x.abs() < bound && f.y.abs() < bound, "{}: {f:?}", c.mode);
    }
}
