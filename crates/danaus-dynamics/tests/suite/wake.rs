//! The wake of a free flight (`danaus_dynamics::wake`): it starts at the tethered momentum
//! fixed point, relaxes wingbeat by wingbeat to the momentum solution of the wingbeat it
//! is held at (Pitt-Peters), stays put when frozen, and a start that does not converge is
//! a typed error naming the key.

use danaus_aero::induced::{ActuatorDisc, FreeFlightWake, InducedFlowOptions, momentum_inflow};
use danaus_aero::{AeroOptions, AeroProfile};
use danaus_dynamics::InitialCondition;
use danaus_dynamics::tethered::{HeldInsect, Sampling, TetheredError, tethered_loads};
use danaus_dynamics::wake::Wake;
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_lie::so3::{self, Axis};
use danaus_morphology::Insect;

/// Instants per wingbeat of the start's tethered wingbeat.
const SAMPLES: usize = 40;

/// The Monarch held at the paper's start (`x_dot = [1, 0, -0.3]` m/s, the thorax law's
/// attitude at `t0 = 0`) in still air.
fn held<'a>(
    insect: &'a Insect,
    kinematics: &'a [FlightKinematics],
    aero: &'a AeroOptions,
) -> HeldInsect<'a> {
    let initial = InitialCondition {
        velocity: [1.0, 0.0, -0.3],
        ..InitialCondition::default()
    };
    let (attitude, _) = initial.thorax_start(&kinematics[0]).unwrap();
    HeldInsect {
        name: "monarch",
        insect,
        pair_kinematics: kinematics,
        aero,
        attitude,
        velocity: Vec3::from(initial.velocity),
        wind: Vec3::zeros(),
        t0: initial.time,
    }
}

/// The wake of a free flight is the dynamic inflow state advanced wingbeat by wingbeat:
/// held at one wingbeat's mean force and free stream it relaxes to their momentum
/// solution (Glauert's balance), each wingbeat shrinking the gap by about
/// `exp(-T / tau)`.
#[test]
fn the_wingbeat_wake_relaxes_to_the_momentum_solution_of_its_wingbeat() {
    let insect = Insect::monarch();
    let kinematics = [FlightKinematics::monarch_paper()];
    let aero = AeroProfile::Extended.options();
    let held = held(&insect, &kinematics, &aero);
    let mut wake = Wake::start(&held, SAMPLES).unwrap();
    assert!(wake.updates());
    let start = wake.own()[0];
    // A wingbeat at a higher speed and a larger force than the start's (F_B).
    let force = Vec3::new(0.004, 0.0, -0.006);
    let free_stream = Vec3::new(-1.5, 0.0, 0.4);
    let sampling = Sampling {
        wingbeats: 1,
        samples_per_wingbeat: SAMPLES,
        nondimensional: false,
    };
    let report = tethered_loads(&held, &sampling)
        .unwrap()
        .summary
        .induced
        .unwrap();
    // The start is the tethered fixed point, in F_B.
    let v_i = held
        .attitude
        .tr_mul(&Vec3::from(report.pairs[0].induced_velocity_mps));
    assert_eq!(start, v_i);
    let normal = so3::exp_axis(Axis::Y, kinematics[0].stroke_plane_angle()) * Vec3::x();
    let disc = ActuatorDisc::new(report.pairs[0].disc_area_m2, normal).unwrap();
    let rho = insect.air_density;
    let target = momentum_inflow(
        &disc,
        &force,
        &free_stream,
        rho,
        &InducedFlowOptions::default(),
    )
    .unwrap()
    .velocity;
    let mut gaps = vec![(start - target).norm()];
    for _ in 0..12 {
        wake.end_wingbeat(&[force], &free_stream);
        gaps.push((wake.own()[0] - target).norm());
    }
    assert!(gaps[0] > 0.05 * target.norm(), "{gaps:?}");
    // Twelve wingbeats of about five time constants each: at the solution to round-off.
    assert!(gaps[12] <= 1e-12 * target.norm(), "{gaps:?}");
    // Linear convergence: every late step shrinks the gap by the same factor, below 1.
    let ratio = gaps[3] / gaps[2];
    assert!(
        ratio < 0.1 && (gaps[4] / gaps[3] - ratio).abs() < 0.1 * ratio,
        "{gaps:?}"
    );
}

/// A frozen wake holds the start's induced flow whatever the wingbeats do.
#[test]
fn the_frozen_wake_holds_the_start() {
    let insect = Insect::monarch();
    let kinematics = [FlightKinematics::monarch_paper()];
    let mut aero = AeroProfile::Extended.options();
    aero.induced.free_flight = FreeFlightWake::Frozen;
    let mut wake = Wake::start(&held(&insect, &kinematics, &aero), SAMPLES).unwrap();
    assert!(!wake.updates());
    let start = wake.induced();
    wake.end_wingbeat(&[Vec3::new(0.004, 0.0, -0.006)], &Vec3::new(-1.5, 0.0, 0.4));
    assert_eq!(wake.induced(), start);
}

/// A start whose fixed point does not converge is the tethered run's error, named as
/// the wake's start.
#[test]
fn a_start_that_does_not_converge_is_a_wake_start_error() {
    let insect = Insect::monarch();
    let kinematics = [FlightKinematics::monarch_paper()];
    let mut aero = AeroProfile::Extended.options();
    aero.induced.max_iterations = 1;
    // At rest one wingbeat leaves the fixed point unconverged (the tethered tests).
    let at_rest = HeldInsect {
        velocity: Vec3::zeros(),
        ..held(&insect, &kinematics, &aero)
    };
    let e = Wake::start(&at_rest, SAMPLES).unwrap_err();
    assert!(matches!(&e, TetheredError::InducedFlow { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("[dynamics.aero.induced] max_iterations = 1") && !text.contains('\n'),
        "{text}"
    );
}
