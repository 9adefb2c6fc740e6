//! Tethered loads (`danaus_dynamics::tethered`): a held Monarch on the paper's kinematics.
//! The means split exactly into the wings' and the terms' means (sums of the same numbers,
//! so the bounds are round-off), inputs out of range are typed errors, and the induced
//! flow's fixed point converges or names the key that bounds it.

use danaus_aero::AeroOptions;
use danaus_dynamics::tethered::{
    HeldBody, HeldInsect, Sampling, Scales, TetheredError, tethered_loads, tethered_loads_in_air,
    tethered_loads_of, wing_pair,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Mat3, Vec3};
use danaus_morphology::Insect;

fn sampling(wingbeats: usize, samples_per_wingbeat: usize) -> Sampling {
    Sampling {
        wingbeats,
        samples_per_wingbeat,
        nondimensional: false,
    }
}

fn held<'a>(
    insect: &'a Insect,
    kinematics: &'a [FlightKinematics],
    aero: &'a AeroOptions,
) -> HeldInsect<'a> {
    HeldInsect {
        name: "monarch",
        insect,
        pair_kinematics: kinematics,
        aero,
        attitude: Mat3::identity(),
        velocity: Vec3::new(1.0, 0.0, -0.3),
        wind: Vec3::zeros(),
        t0: 0.0,
    }
}

/// The totals are the sums over the wings, each wing's force and moment the sum of its
/// five terms, and the mirror wingbeat has no side force; the series has
/// `wingbeats * n + 1` instants.
#[test]
fn the_means_are_the_sums_over_the_wings_and_the_terms() {
    let insect = Insect::monarch();
    let kinematics = [FlightKinematics::monarch_paper()];
    let aero = AeroOptions::default();
    let run = tethered_loads(&held(&insect, &kinematics, &aero), &sampling(2, 64)).unwrap();
    assert_eq!(run.series.len(), 2 * 64 + 1);
    let s = &run.summary;
    let f = Vec3::from(s.mean_force_body_N);
    let wings: Vec3 = s
        .per_wing
        .iter()
        .map(|w| Vec3::from(w.mean_force_body_N))
        .sum();
    assert!((f - wings).norm() <= 1e-14 * f.norm(), "{f} vs {wings}");
    for w in &s.per_wing {
        let total = w.terms.total();
        let wf = Vec3::from(w.mean_force_body_N);
        assert!((Vec3::from(total.force_body_N) - wf).norm() <= 1e-13 * wf.norm());
    }
    assert!(f.y.abs() <= 1e-12 * f.norm());
    assert!(s.weight_ratio > 0.0 && s.mean_power_W > 0.0, "{s:?}");
    assert!(s.bodies.is_empty() && s.induced.is_none());
}

/// Sampling out of range, no wings, a wrong count of air velocities or of kinematics are
/// typed errors whose text names the bound.
#[test]
fn inputs_out_of_range_are_typed_errors() {
    let insect = Insect::monarch();
    let kinematics = [FlightKinematics::monarch_paper()];
    let aero = AeroOptions::default();
    let h = held(&insect, &kinematics, &aero);
    let e = tethered_loads(&h, &sampling(0, 64)).unwrap_err();
    assert!(matches!(e, TetheredError::Sampling(_)), "{e:?}");
    assert_eq!(e.to_string(), "--wingbeats 0 is outside [1, 1000]");
    let e = tethered_loads(&h, &sampling(1, 1)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "samples per wingbeat 1 is outside [2, 10000]"
    );
    let none = HeldInsect {
        pair_kinematics: &[],
        ..h
    };
    assert!(matches!(
        tethered_loads(&none, &sampling(1, 8)),
        Err(TetheredError::NoKinematics { .. })
    ));
    let body = HeldBody {
        name: "pair".into(),
        attitude: Mat3::identity(),
        velocity: Vec3::zeros(),
        wind: Vec3::zeros(),
        t0: 0.0,
        frequency: kinematics[0].frequency(),
        weight: 1.0,
        scales: Scales::new(0.05, kinematics[0].frequency(), 1.225),
    };
    assert!(matches!(
        tethered_loads_of(&[], &body, &sampling(1, 8)),
        Err(TetheredError::NoWings)
    ));
    let pair = insect.wing_pairs()[0].clone();
    let wings = wing_pair(
        "",
        &pair.planform,
        pair.right.joint,
        insect.air_density,
        &aero,
        &kinematics[0],
    )
    .unwrap();
    let air = [Vec3::zeros()];
    assert!(matches!(
        tethered_loads_in_air(&wings, &body, &sampling(1, 8), Some(&air)),
        Err(TetheredError::AirPerWing)
    ));
}

/// With the induced flow on, the fixed point converges (the reported residual within the
/// tolerance of its induced velocity) and the wake's share is reported; one iteration is
/// too few, an error naming `[dynamics.aero.induced] max_iterations`.
#[test]
fn the_induced_flow_converges_or_names_its_bound() {
    let insect = Insect::monarch();
    let kinematics = [FlightKinematics::monarch_paper()];
    let mut aero = AeroOptions::default();
    aero.induced.enabled = true;
    let run = tethered_loads(&held(&insect, &kinematics, &aero), &sampling(1, 32)).unwrap();
    let induced = run.summary.induced.as_ref().unwrap();
    let p = &induced.pairs[0];
    let v = Vec3::from(p.induced_velocity_mps).norm();
    assert!(v > 0.0 && p.iterations >= 2, "{p:?}");
    let tol = danaus_dynamics::tethered::induced::fixed_point_tolerance(&aero.induced);
    assert!(p.residual_mps <= tol * v.max(1e-9) * 1.0001, "{p:?}");
    // At rest the momentum balance is closed-form, so one wingbeat leaves the fixed point
    // (not the balance) unconverged.
    aero.induced.max_iterations = 1;
    let at_rest = HeldInsect {
        velocity: Vec3::zeros(),
        ..held(&insect, &kinematics, &aero)
    };
    let e = tethered_loads(&at_rest, &sampling(1, 32)).unwrap_err();
    assert!(matches!(e, TetheredError::InducedFlow { .. }), "{e:?}");
    assert!(
        e.to_string()
            .contains("[dynamics.aero.induced] max_iterations = 1"),
        "{e}"
    );
}
