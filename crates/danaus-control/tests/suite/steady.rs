//! Steady flight of (63) across species and speeds: hover trims of the shipped species and
//! the Monarch's forward trims; on every periodic orbit the mean aerodynamic force
//! balances the weight.

use danaus_control::steady::{
    at_frequency, berman_wang_hover_guess, monarch_hover_spec, power_curve_spec, species_hover_spec,
};
use danaus_control::{Params, SPECIES_FREQUENCIES_HZ, SteadyFlight, hover, power_curve};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;

use super::fixture::{assert_balances_weight, data};

/// The trimmed orbit's mean aerodynamic force balances the weight.
fn check_balance(f: &SteadyFlight) {
    eprintln!(
        "{}: residual {:.1e} in {} iterations, W = {:.4e}, P_aero = {:.3e} W; p = {:?}",
        f.name, f.residual, f.iterations, f.weight, f.means.aerodynamic_power, f.parameters
    );
    let force = Vec3::from(f.means.aerodynamic_force);
    assert_balances_weight(&f.name, &force, f.weight, f.means.quadrature_error);
}

#[test]
fn each_species_hover_trim_balances_the_weight() {
    let bw = FlightKinematics::load(&data("kinematics/berman_wang_example.toml")).unwrap();
    for (name, hz) in SPECIES_FREQUENCIES_HZ {
        let insect = Insect::load(&data(&format!("species/{name}.toml"))).unwrap();
        let k = at_frequency(&bw, hz).unwrap();
        let f = hover(
            name,
            &insect,
            &k,
            &species_hover_spec(),
            &berman_wang_hover_guess(),
        )
        .unwrap();
        check_balance(&f);
    }
    // The Monarch flies the authors' Fourier kinematics.
    let monarch = Insect::load(&data("species/monarch.toml")).unwrap();
    let k = FlightKinematics::monarch_paper();
    let f = hover(
        "monarch",
        &monarch,
        &k,
        &monarch_hover_spec(),
        &Params::zeros(),
    )
    .unwrap();
    check_balance(&f);
}

#[test]
fn monarch_forward_trims_balance_the_weight() {
    let spec = power_curve_spec();
    let curve = power_curve(
        &Insect::monarch(),
        &FlightKinematics::monarch_paper(),
        &spec,
        &[1.0, 1.5],
    )
    .unwrap();
    for p in &curve {
        assert_eq!(p.failure, None);
        let f = p.flight.as_ref().unwrap();
        check_balance(f);
        // The wings work on the air in steady flight.
        assert!(f.means.aerodynamic_power > 0.0);
    }
}

/// The power curve with minimum-power trims (`spec.cost = Cost::Power`): at 2 m/s the
/// trim is first-order optimal, balances the weight and needs no more power than the
/// minimum-change trim of the same free set.
#[test]
fn minimum_power_point_of_the_power_curve_needs_no_more_power() {
    let mut spec = power_curve_spec();
    let at = |spec: &danaus_control::TrimSpec| {
        let curve = power_curve(
            &Insect::monarch(),
            &FlightKinematics::monarch_paper(),
            spec,
            &[2.0],
        )
        .unwrap();
        assert_eq!(curve[0].failure, None);
        curve[0].flight.clone().unwrap()
    };
    let change = at(&spec);
    spec.cost = danaus_control::Cost::Power;
    let power = at(&spec);
    check_balance(&power);
    assert!(power.projected_power_gradient.unwrap() <= spec.kkt_tolerance);
    // The same quadrature (trapezoid, `MEAN_SAMPLES`) on both periodic orbits.
    assert!(power.means.aerodynamic_power <= change.means.aerodynamic_power);
}
