//! Trim of (63) and (62).

use danaus_control::sensitivity::difference;
use danaus_control::{
    NP, Parameter, Params, PrescribedThorax, PrescribedWings, TrimSpec, flow, trim,
};
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;

fn body() -> Multibody {
    Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap()
}

#[test]
fn forward_flight_trim_of_the_prescribed_thorax_model() {
    let body = body();
    let k = FlightKinematics::monarch_paper();
    let plant = PrescribedThorax::new(&body, &k);
    let v = Vec3::new(1.30, 0.0, -0.38);
    let spec = TrimSpec::new(
        vec![
            Parameter::StrokeAmplitude,
            Parameter::MeanStroke,
            Parameter::PitchOffset,
        ],
        v,
    );
    let y0 = PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
    let t = trim::<_, 0, 6, 6, { 6 + 36 + 6 * NP }>(&plant, &y0, &Params::zeros(), &spec).unwrap();
    eprintln!(
        "63 fwd: residual {:.2e} it {} time {:.2}s p {:?} v {:?}",
        t.residual,
        t.iterations,
        t.wall_time_s,
        t.params.as_slice(),
        t.mean_velocity
    );
    assert!(t.residual < spec.tolerance);
    let end = flow(&plant, &t.start, &t.params, &spec.integrator).unwrap();
    let d = difference(&t.start, &end);
    assert!(d.rows(3, 3).norm() < spec.tolerance);
    assert!((t.mean_velocity - v).norm() < spec.tolerance);
}

#[test]
fn forward_trim_of_the_prescribed_wings_model() {
    let body = body();
    let k = FlightKinematics::monarch_paper();
    let plant = PrescribedWings::new(&body, &k);
    let mut spec = TrimSpec::new(
        vec![
            Parameter::StrokeAmplitude,
            Parameter::MeanStroke,
            Parameter::PitchOffset,
        ],
        Vec3::new(1.30, 0.0, -0.38),
    );
    spec.integrator = danaus_dynamics::integrate::IntegratorOptions::adaptive(1e-9, 1e-11);
    spec.tolerance = 1e-7;
    let th = k.thorax(0.0);
    let y0 = PrescribedWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::new(1.0, 0.0, -0.3),
        &th.angular_velocity,
    );
    let t =
        trim::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(&plant, &y0, &Params::zeros(), &spec).unwrap();
    eprintln!(
        "62 fwd: residual {:.2e} it {} time {:.2}s p {:?} v {:?}",
        t.residual,
        t.iterations,
        t.wall_time_s,
        t.params.as_slice(),
        t.mean_velocity
    );
    assert!(t.residual < spec.tolerance);
}
