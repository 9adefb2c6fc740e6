//! Free flight with the `extended` aerodynamics (issue 20): the bodies' loads and the
//! wake ride on the linked (62)/(63) and on the one-pair (57); the coefficients alone fly
//! the same on both implementations of (62)/(63).

use danaus::lie::Vec3;
use danaus::loads::{LoadsOptions, tethered_loads};
use danaus::species::with_profile;
use danaus::{Duration, ModelKind, Scenario};

fn extended(model: ModelKind, wingbeats: f64) -> Scenario {
    let mut s = Scenario::monarch_default();
    s.dynamics.aero = with_profile(&s, "extended").unwrap();
    s.model = model;
    s.duration = Duration::Wingbeats(wingbeats);
    s.output.samples_per_wingbeat = 40;
    s
}

/// The frozen wake is the air pushed opposite to each pair's mean force (momentum
/// theory), held in the body frame: in `F_I` at the start it is antiparallel to the
/// tethered mean force of the wings at the start, and the run flies in it.
#[test]
fn the_frozen_wake_opposes_the_start_force_and_the_run_flies_in_it() {
    let s = extended(ModelKind::PrescribedThorax, 1.0);
    let resolved = s.resolve().unwrap();
    let v_b = danaus::pairs::frozen_inflow(&resolved).unwrap();
    assert_eq!(v_b.len(), 1);
    let (r0, _) = s.initial.thorax_start(&resolved.kinematics).unwrap();
    let o = LoadsOptions::for_scenario(&s, 1, false).unwrap();
    let tethered = tethered_loads(&resolved, &o).unwrap().summary;
    // The wings' force (the bodies' own drag is not the disc's).
    let f: Vec3 = tethered
        .per_wing
        .iter()
        .map(|w| Vec3::from(w.mean_force_inertial_N))
        .sum();
    let v = r0 * v_b[0];
    let cos = -v.dot(&f) / (v.norm() * f.norm());
    assert!(v.norm() > 0.05, "|v_i| = {}", v.norm());
    // The momentum balance's direction, to its solver tolerance.
    assert!((1.0 - cos).abs() < 1e-9, "cos = {cos}");
    let with = danaus::simulate::simulate(&s).unwrap();
    let mut dry = s.clone();
    dry.dynamics.aero.induced.enabled = false;
    let without = danaus::simulate::simulate(&dry).unwrap();
    let (a, b) = (
        with.samples.last().unwrap(),
        without.samples.last().unwrap(),
    );
    assert!(
        (a.position - b.position).norm() > 1e-4,
        "the wake changed nothing"
    );
}

/// With the bodies and the wake off, `extended` is the lifting-line coefficients alone,
/// which the one-pair multibody carries too: its (63) and (62) and the linked body's fly
/// the same path, to the integrators' tolerance (two implementations of the same rows of
/// (57), and the one resolution of the coefficients per pair).
#[test]
fn the_coefficients_alone_fly_the_same_on_both_implementations() {
    for model in [ModelKind::PrescribedThorax, ModelKind::PrescribedWings] {
        let mut s = extended(model, 0.5);
        s.dynamics.aero.body.enabled = false;
        s.dynamics.aero.induced.enabled = false;
        let resolved = s.resolve().unwrap();
        let multibody = danaus::simulate::simulate_resolved(&resolved, &mut |_| {}).unwrap();
        let mut linked = Vec::new();
        danaus::pairs::simulate_linked(&resolved, &mut |_| {}, &mut |x, _| linked.push(*x))
            .unwrap();
        assert_eq!(linked.len(), multibody.samples.len());
        let mut paper = s.clone();
        paper.dynamics.aero = danaus::aero::AeroOptions::default();
        let p = danaus::simulate::simulate(&paper).unwrap();
        let (mut gap, mut moved) = (0.0f64, 0.0f64);
        for ((a, b), c) in multibody.samples.iter().zip(&linked).zip(&p.samples) {
            gap = gap.max((a.position - b.position).norm());
            moved = moved.max((a.position - c.position).norm());
        }
        // rtol 1e-8 over half a wingbeat of ~0.1 m: the two agree far below the
        // coefficients' own effect on the path.
        assert!(gap < 1e-7, "{model:?}: {gap:e}");
        assert!(
            moved > 1e3 * gap,
            "{model:?}: the coefficients changed nothing"
        );
    }
}

/// The one-pair multibody model (57) carries the bodies' own loads and the wake: it
/// starts at the tethered momentum solution ([`danaus::pairs::frozen_inflow`], what the
/// analyses on the model hold) and is advanced at every wingbeat end as on the linked
/// body, so (57) flies the thorax path of the linked (62) to the integrators' tolerance,
/// across a wake update.
#[test]
fn the_full_model_flies_the_wake_as_the_linked_body() {
    let full = extended(ModelKind::Full, 1.5);
    let resolved = full.resolve().unwrap();
    let body = resolved.multibody_in_start_wake().unwrap();
    assert!(body.has_body_aerodynamics());
    let start = danaus::pairs::frozen_inflow(&resolved).unwrap()[0];
    assert_eq!(body.induced_flow(), Some(start));
    let a = danaus::simulate::simulate(&full).unwrap();
    let b = danaus::simulate::simulate(&extended(ModelKind::PrescribedWings, 1.5)).unwrap();
    assert_eq!(a.samples.len(), b.samples.len());
    let gap = a
        .samples
        .iter()
        .zip(&b.samples)
        .map(|(x, y)| (x.position - y.position).norm() + (x.velocity - y.velocity).norm())
        .fold(0.0f64, f64::max);
    eprintln!("(57) vs linked (62) in the wake, 1.5 wingbeats: {gap:.2e}");
    // (57) integrates the wings' attitudes too (30 coordinates against 12) and takes other
    // steps: measured 3.2e-7 at the scenario's rtol 1e-8 on the unit scales of position
    // and velocity.
    assert!(gap < 100.0 * full.integrator.rtol, "{gap:e}");
}

/// Splitting the flight into wingbeats changes nothing but the wake: over the first
/// wingbeat the per-wingbeat and the frozen wake fly the same path (to the integrator's
/// tolerance), after it the updated wake flies another.
#[test]
fn the_wingbeat_wake_flies_the_frozen_path_until_it_updates() {
    let mut frozen = extended(ModelKind::PrescribedWings, 2.0);
    frozen.dynamics.aero.induced.free_flight = danaus::aero::induced::FreeFlightWake::Frozen;
    let wingbeat = extended(ModelKind::PrescribedWings, 2.0);
    let (a, b) = (
        danaus::simulate::simulate(&frozen).unwrap(),
        danaus::simulate::simulate(&wingbeat).unwrap(),
    );
    assert_eq!(a.samples.len(), b.samples.len());
    let t1 = frozen.initial.time + frozen.resolve().unwrap().kinematics.period();
    let (mut first, mut second) = (0.0f64, 0.0f64);
    for (x, y) in a.samples.iter().zip(&b.samples) {
        let d = (x.position - y.position).norm() + (x.velocity - y.velocity).norm();
        if x.t <= t1 + 1e-12 {
            first = first.max(d);
        } else {
            second = second.max(d);
        }
    }
    // The runs take different steps (the wingbeat run also stops at the averaging
    // instants), so they agree to the integrator's tolerance on the unit scales of
    // position and velocity (the scenario's rtol, 1e-8), with a factor 10 for the
    // accumulation over a wingbeat's steps; the update moves the path far more.
    let rtol = frozen.integrator.rtol;
    assert!(first < 10.0 * rtol, "first wingbeat: {first:e}");
    assert!(second > 1e3 * rtol, "second wingbeat: {second:e}");
}
