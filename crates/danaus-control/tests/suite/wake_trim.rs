//! Trim with the wake (`danaus_control::trim::wake`): the fixed point of the wing pair's
//! induced velocity around the trims of (63).

use danaus_aero::AeroProfile;
use danaus_aero::induced::{ActuatorDisc, momentum_inflow};
use danaus_control::trim::wake::{DISC_SAMPLES, WakeSpec, trim_prescribed_thorax_in_wake};
use danaus_control::{
    Params, Plant, PrescribedThorax, TrimSpec, apply, flow, trim_prescribed_thorax,
};
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::run::{Run, run, wingbeat_times};
use danaus_dynamics::{DynamicsOptions, InitialCondition, ModelKind, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::so3::{self, Axis};
use danaus_lie::{Vec3, WingSide};
use danaus_morphology::Insect;

use super::fixture::{RECORDED, START_VELOCITY, forward_free, thorax_start};

/// The `extended` profile's dynamics options (the induced flow on).
fn extended() -> DynamicsOptions {
    DynamicsOptions {
        aero: AeroProfile::Extended.options(),
        ..DynamicsOptions::default()
    }
}

/// The wake spec of the Monarch for `options`.
fn wake_spec(insect: &Insect, options: &DynamicsOptions) -> WakeSpec {
    WakeSpec::new(
        &options.aero.induced,
        insect.wing().span(),
        insect.air_density,
    )
}

/// The (63) forward trim with the wake, from no induced flow: it converges, and its
/// trimmed wingbeat is a periodic orbit of the flight WITH the fixed point's induced
/// velocity (flown again at a 100 times tighter tolerance), whose own mean pair force gives
/// back that velocity by momentum theory, computed here independently of the trim's loop
/// (the dynamics' `run` of the kinematics with the trimmed parameters written in, another
/// quadrature, the disc from the written kinematics).
#[test]
fn wake_trim_is_periodic_in_its_own_momentum_wake() {
    let insect = Insect::monarch();
    let k = FlightKinematics::monarch_paper();
    let options = extended();
    assert!(options.aero.induced.enabled);
    let body = Multibody::for_flight_in_wake(&insect, &k, options.clone(), Vec3::zeros()).unwrap();
    let spec = TrimSpec::new(forward_free(), RECORDED);
    let wake = wake_spec(&insect, &options);
    let y0 = thorax_start(&START_VELOCITY);
    let w = trim_prescribed_thorax_in_wake(
        &body,
        &k,
        &y0,
        &Params::zeros(),
        &spec,
        &wake,
        Vec3::zeros(),
    )
    .unwrap();
    let t = &w.trim;
    eprintln!(
        "63 wake trim: {} outer iterations, |G(v) - v| = {:.2e} m/s, v = {:?} m/s, p = {:?}",
        w.iterations,
        w.residual,
        w.induced.as_slice(),
        t.params.as_slice()
    );
    assert!(w.iterations > 1 && w.induced.norm() > 0.1, "{w:?}");
    assert!(w.residual <= wake.tolerance * w.induced.norm());
    assert!(t.residual < spec.tolerance);

    // Periodic WITH the wake: one wingbeat at the fixed point's induced velocity, 100x
    // tighter than the trim's integrator.
    let held = body.clone().with_induced_flow(w.induced).unwrap();
    let plant = PrescribedThorax::new(&held, &k);
    let tight =
        IntegratorOptions::adaptive(spec.integrator.rtol / 100.0, spec.integrator.atol / 100.0);
    let end = flow(&plant, &t.start, &t.params, &tight).unwrap();
    let dv = (end.vector.fixed_rows::<3>(3) - t.start.vector.fixed_rows::<3>(3)).norm();
    let mean = end.vector.fixed_rows::<3>(0) / plant.period(&t.params);
    eprintln!(
        "re-flown: |x_dot(T) - x_dot(0)| = {dv:.2e} m/s, mean velocity {:?}",
        mean.as_slice()
    );
    assert!(dv < 1e-6, "{dv}");
    assert!((mean - RECORDED).norm() < 1e-6);

    // Momentum theory on that flight, independently: the kinematics with p* written in,
    // flown by the dynamics' run, the pair's mean force and free stream at 200 instants.
    let trimmed = apply(&k, &t.params).unwrap();
    let initial = InitialCondition {
        velocity: [t.start.vector[3], t.start.vector[4], t.start.vector[5]],
        ..InitialCondition::default()
    };
    let n = 200;
    let times = wingbeat_times(0.0, trimmed.period(), 1, n);
    let (mut force, mut air) = (Vec3::zeros(), Vec3::zeros());
    let flight = Run {
        kind: ModelKind::PrescribedThorax,
        body: &held,
        kinematics: &trimmed,
        initial: &initial,
        integrator: &tight,
    };
    run(&flight, &times[1..], &mut |s| {
        force += s.outputs.wing_force_body[0] + s.outputs.wing_force_body[1];
        air -= s.configuration.r.tr_mul(&s.velocity.x_dot);
    })
    .unwrap();
    let (force, air) = (force / n as f64, air / n as f64);
    // The disc is defined by the peak-to-peak flapping angle over DISC_SAMPLES instants
    // (the sampled peak is 1e-5 short of the true one at 720 instants).
    let m = DISC_SAMPLES;
    let phi: Vec<f64> = (0..m)
        .map(|j| {
            trimmed.wing_angles(WingSide::Right, trimmed.period() * j as f64 / m as f64)[0].phi
        })
        .collect();
    let amplitude = phi.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - phi.iter().cloned().fold(f64::INFINITY, f64::min);
    let normal = so3::exp_axis(Axis::Y, trimmed.stroke_plane_angle()) * Vec3::x();
    let disc = ActuatorDisc::swept(insect.wing().span(), amplitude, normal).unwrap();
    let again = momentum_inflow(
        &disc,
        &force,
        &air,
        insect.air_density,
        &options.aero.induced,
    )
    .unwrap()
    .velocity;
    let gap = (again - w.induced).norm() / w.induced.norm();
    eprintln!(
        "momentum inflow of the re-flown wingbeat {:?}: relative gap {gap:.2e}",
        again.as_slice()
    );
    // The trim averages at 64 instants, this at 200: the two quadratures of the wingbeat's
    // force differ by about 2e-6 relative (the rotational force's sign switch is not smooth).
    assert!(gap < 1e-5, "{gap}");
}

/// In vacuum (no aerodynamics, no gravity) the wake is zero: the trim with the wake takes
/// one outer iteration and is the plain trim bit for bit.
#[test]
fn wake_trim_in_vacuum_is_the_plain_trim() {
    let insect = Insect::monarch();
    let k = FlightKinematics::monarch_paper();
    let mut options = extended();
    options.aerodynamics = false;
    options.gravity = false;
    let body = Multibody::for_flight_in_wake(&insect, &k, options.clone(), Vec3::zeros()).unwrap();
    let plain_body = Multibody::new(&insect, options.clone()).unwrap();
    let mut spec = TrimSpec::new(forward_free(), RECORDED);
    spec.integrator = IntegratorOptions::adaptive(1e-8, 1e-10);
    spec.tolerance = 1e-6;
    let y0 = thorax_start(&START_VELOCITY);
    let wake = wake_spec(&insect, &options);
    let w = trim_prescribed_thorax_in_wake(
        &body,
        &k,
        &y0,
        &Params::zeros(),
        &spec,
        &wake,
        Vec3::zeros(),
    )
    .unwrap();
    let plain = trim_prescribed_thorax(
        &PrescribedThorax::new(&plain_body, &k),
        &y0,
        &Params::zeros(),
        &spec,
    )
    .unwrap();
    assert_eq!(
        (w.iterations, w.induced, w.residual),
        (1, Vec3::zeros(), 0.0)
    );
    assert_eq!(w.trim.params, plain.params);
    assert_eq!(w.trim.start.vector, plain.start.vector);
    assert_eq!(w.trim.residual, plain.residual);
}

/// A fixed point that cannot converge within its iterations (one trim from no induced
/// flow) is one typed line naming the key that bounds it.
#[test]
fn wake_trim_that_does_not_converge_names_the_key() {
    let insect = Insect::monarch();
    let k = FlightKinematics::monarch_paper();
    let options = extended();
    let body = Multibody::for_flight_in_wake(&insect, &k, options.clone(), Vec3::zeros()).unwrap();
    let mut spec = TrimSpec::new(forward_free(), RECORDED);
    spec.integrator = IntegratorOptions::adaptive(1e-8, 1e-10);
    spec.tolerance = 1e-6;
    let mut wake = wake_spec(&insect, &options);
    wake.max_iterations = 1;
    let e = trim_prescribed_thorax_in_wake(
        &body,
        &k,
        &thorax_start(&START_VELOCITY),
        &Params::zeros(),
        &spec,
        &wake,
        Vec3::zeros(),
    )
    .unwrap_err()
    .to_string();
    eprintln!("{e}");
    assert!(
        e.contains("[dynamics.aero.induced] max_iterations = 1"),
        "{e}"
    );
    assert!(!e.contains('\n'));
}
