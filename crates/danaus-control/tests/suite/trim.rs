//! Trim of (63) and (62).

use danaus_control::{
    NP, Parameter, Params, PrescribedThorax, PrescribedWings, TrimSpec, trim, wingbeat_mean,
};
use danaus_dynamics::Multibody;
use danaus_lie::Vec3;

use super::fixture::{
    RECORDED, START_VELOCITY, assert_balances_weight, assert_reflown_periodic, for_wings,
    forward_free, hover_bounds, monarch, thorax_start, wings_start,
};

#[test]
fn forward_flight_trim_of_the_prescribed_thorax_model() {
    let (body, k) = monarch();
    let plant = PrescribedThorax::new(&body, &k);
    let v = RECORDED;
    let spec = TrimSpec::new(forward_free(), v);
    let y0 = thorax_start(&START_VELOCITY);
    let t = trim::<_, 0, 6, 6, { 6 + 36 + 6 * NP }>(&plant, &y0, &Params::zeros(), &spec).unwrap();
    eprintln!(
        "63 fwd: residual {:.2e} it {} time {:.2}s p {:?} v {:?}",
        t.residual,
        t.iterations,
        t.wall_time_s,
        t.params.as_slice(),
        t.mean_velocity
    );
    assert_reflown_periodic("63 fwd", &plant, &t, &spec);
    check_weight_balance(&body, &plant, &t, &spec);
}

#[test]
fn forward_trim_of_the_prescribed_wings_model() {
    let (body, k) = monarch();
    let plant = PrescribedWings::new(&body, &k);
    let spec = for_wings(TrimSpec::new(forward_free(), RECORDED));
    let y0 = wings_start(&k, &START_VELOCITY);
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
    assert_reflown_periodic("62 fwd", &plant, &t, &spec);
}

/// Hover of a Berman-Wang kinematics with (63): over a periodic wingbeat with zero mean
/// velocity the total linear momentum returns to its start, so the mean aerodynamic
/// force balances the weight (`mean F_z = -m g`, NED).
///
/// The illustrative law rotates the wing a quarter period late for this model's angle
/// convention (pitch phase 90 deg: about 8 % of the weight at p = 0, and more stroke makes
/// it worse), so the free set is the pitch phase, the stroke amplitude and the stroke
/// plane, from a quarter-period pitch lead; the hover orbit needs a stroke plane beyond
/// the default 20 deg (docs/control.md).
#[test]
fn berman_wang_hover_trim_balances_the_weight() {
    let (body, _) = monarch();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/kinematics/berman_wang_example.toml"
    );
    let k = danaus_kinematics::FlightKinematics::load(std::path::Path::new(path)).unwrap();
    let plant = PrescribedThorax::new(&body, &k);
    let mut spec = TrimSpec::new(
        vec![
            Parameter::PitchPhase,
            Parameter::StrokeAmplitude,
            Parameter::StrokePlane,
        ],
        Vec3::zeros(),
    );
    for (p, b) in [
        (Parameter::StrokeAmplitude, 0.6),
        (Parameter::StrokePlane, 46f64.to_radians()),
    ] {
        spec.bounds.lower[p.index()] = -b;
        spec.bounds.upper[p.index()] = b;
    }
    let mut guess = Params::zeros();
    guess[Parameter::PitchPhase.index()] = -90f64.to_radians();
    guess[Parameter::StrokeAmplitude.index()] = -0.25;
    let y0 = thorax_start(&Vec3::zeros());
    let t = trim::<_, 0, 6, 6, { 6 + 36 + 6 * NP }>(&plant, &y0, &guess, &spec).unwrap();
    eprintln!(
        "BW hover (63): residual {:.2e} it {} time {:.2}s p {:?}",
        t.residual,
        t.iterations,
        t.wall_time_s,
        t.params.as_slice()
    );
    assert_reflown_periodic("hover", &plant, &t, &spec);
    check_weight_balance(&body, &plant, &t, &spec);
}

/// Hover of (62) from the authors' kinematics: it needs a wing pitch offset beyond the
/// default 20 deg (docs/control.md). About 5 s in the test profile with the machine
/// loaded (the trim iterates on the free parameters' columns only, by forward
/// differences, at staged tolerances).
#[test]
fn hover_trim_of_the_prescribed_wings_model() {
    let (body, k) = monarch();
    let plant = PrescribedWings::new(&body, &k);
    let mut free = forward_free();
    free.extend([Parameter::StrokePlane, Parameter::PitchPhase]);
    let mut spec = for_wings(TrimSpec::new(free, Vec3::zeros()));
    spec.bounds = hover_bounds();
    let y0 = wings_start(&k, &Vec3::zeros());
    let t =
        trim::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(&plant, &y0, &Params::zeros(), &spec).unwrap();
    eprintln!(
        "62 hover: residual {:.2e} it {} time {:.2}s p {:?}",
        t.residual,
        t.iterations,
        t.wall_time_s,
        t.params.as_slice()
    );
    assert_reflown_periodic("hover", &plant, &t, &spec);
}

/// Over a periodic wingbeat the total linear momentum returns to its start, so the mean
/// aerodynamic force balances the weight, in hover and in steady forward flight alike.
/// The orbit is sampled densely (1600 samples against 800: the Berman-Wang laws'
/// near-triangle stroke and near-square pitch need many).
fn check_weight_balance(
    body: &Multibody,
    plant: &PrescribedThorax<'_>,
    t: &danaus_control::Trim<0, 6>,
    spec: &TrimSpec,
) {
    let means = wingbeat_mean(plant, &t.start, &t.params, &spec.integrator, 1600).unwrap();
    let weight = body.mass_model().total_mass() * body.gravity();
    assert_balances_weight(
        "trim",
        &Vec3::from(means.aerodynamic_force),
        weight,
        means.quadrature_error,
    );
}
