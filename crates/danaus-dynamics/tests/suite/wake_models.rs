//! The one-pair runner in the free flight's wake ([`run_in_wake`]) against the linked
//! runner ([`run_linked`]): the same wake updated at every wingbeat end, two
//! implementations of the flight ((57) with computed torques on the one-pair multibody,
//! (62) on the linked body; the joints of (57) follow the kinematics, so the thorax flies
//! the same) agree to the integration error.

use danaus_aero::AeroProfile;
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::run::{LinkedRun, Run, run_in_wake, run_linked, wingbeat_times};
use danaus_dynamics::tethered::HeldInsect;
use danaus_dynamics::wake::Wake;
use danaus_dynamics::{DynamicsOptions, InitialCondition, LinkedBody, ModelKind, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;

#[test]
fn full_model_in_the_wake_flies_as_the_linked_runner() {
    let insect = Insect::monarch();
    let k = FlightKinematics::monarch_paper();
    let options = DynamicsOptions {
        aero: AeroProfile::Extended.options(),
        ..DynamicsOptions::default()
    };
    let initial = InitialCondition {
        velocity: [1.0, 0.0, -0.3],
        ..InitialCondition::default()
    };
    let (attitude, _) = initial.thorax_start(&k).unwrap();
    let pairs = [k.clone()];
    let held = HeldInsect {
        name: "monarch",
        insect: &insect,
        pair_kinematics: &pairs,
        aero: &options.aero,
        attitude,
        velocity: Vec3::from(initial.velocity),
        wind: Vec3::zeros(),
        t0: 0.0,
    };
    let wake = Wake::start(&held, 40).unwrap();
    assert!(wake.updates());
    let integrator = IntegratorOptions::adaptive(1e-10, 1e-12);
    let wingbeats = 3;
    let times = wingbeat_times(0.0, k.period(), wingbeats, 4);

    let start = wake.induced()[0];
    let one = Multibody::for_flight_in_wake(&insect, &k, options.clone(), start).unwrap();
    let mut full = Vec::new();
    let spec = Run {
        kind: ModelKind::Full,
        body: &one,
        kinematics: &k,
        initial: &initial,
        integrator: &integrator,
    };
    run_in_wake(&spec, Some(&wake), &times, &mut |s| {
        full.push((s.configuration.x, s.velocity.x_dot))
    })
    .unwrap();

    let linked = LinkedBody::from_insect(&insect, vec![k.clone()], options.clone()).unwrap();
    let mut thorax = Vec::new();
    let spec = LinkedRun {
        kind: ModelKind::PrescribedWings,
        body: &linked,
        kinematics: &k,
        wake: Some(&wake),
        initial: &initial,
        integrator: &integrator,
    };
    run_linked(&spec, &times, &mut |s| {
        thorax.push((s.evaluation.thorax.x, s.evaluation.thorax.x_dot))
    })
    .unwrap();

    // The held start wake alone (frozen) flies differently: the update matters.
    let mut frozen = Vec::new();
    let spec = Run {
        kind: ModelKind::PrescribedWings,
        body: &one,
        kinematics: &k,
        initial: &initial,
        integrator: &integrator,
    };
    danaus_dynamics::run::run(&spec, &times, &mut |s| frozen.push(s.velocity.x_dot)).unwrap();

    assert_eq!(full.len(), thorax.len());
    let (xf, vf) = full[full.len() - 1];
    let (xl, vl) = thorax[thorax.len() - 1];
    let (dx, dv) = ((xf - xl).norm(), (vf - vl).norm());
    let dfrozen = (frozen[frozen.len() - 1] - vl).norm();
    eprintln!(
        "after {wingbeats} wingbeats: |x_57 - x_62| = {dx:.2e} m, |v_57 - v_62| = {dv:.2e} m/s, \
         frozen wake off by {dfrozen:.2e} m/s"
    );
    assert!(dx < 1e-7 && dv < 1e-6, "{dx} {dv}");
    assert!(dfrozen > 100.0 * dv, "{dfrozen}");
}
