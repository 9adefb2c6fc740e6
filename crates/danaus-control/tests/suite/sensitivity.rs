//! `Phi = dy(T)/dy(0)` and `Psi = dy(T)/dp` from the variational equations against
//! central differences of whole wingbeats, with a Richardson error estimate.

use danaus_control::sensitivity::{difference, retract};
use danaus_control::{
    NP, Parameter, Params, Plant, PrescribedThorax, PrescribedWings, flow, sensitivities,
};
use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use nalgebra::DVector;

const RTOL: f64 = 1e-10;

fn integrator() -> IntegratorOptions {
    IntegratorOptions::adaptive(RTOL, 1e-12)
}

/// A small non-zero parameter vector (every modifier active).
fn some_params() -> Params {
    Params::from_fn(|i, _| {
        let hi = Parameter::ALL[i].default_bounds()[1];
        if i % 2 == 0 { 0.05 * hi } else { -0.05 * hi }
    })
}

/// Checks one column: `exact` against `D(h)`, `D(h/2)` of the map along `image(h)`.
/// Bound: three times the Richardson estimate `|D(h) - D(h/2)|` (the O(h^2) error of
/// `D(h/2)` is a third of it) plus the integration floor `100 rtol (1 + |y|) / h` (the
/// end points carry ~rtol relative error each, the adaptive controller's global error a
/// few times its local tolerance).
fn check_column(
    label: &str,
    exact: &DVector<f64>,
    central: &dyn Fn(f64) -> DVector<f64>,
    h: f64,
    scale: f64,
) -> f64 {
    let (d1, d2) = (central(h), central(h / 2.0));
    let estimate = (&d1 - &d2).norm();
    let floor = 100.0 * RTOL * (1.0 + scale) / (h / 2.0);
    let err = (exact - &d2).norm();
    assert!(
        err <= 3.0 * estimate + floor,
        "{label}: |variational - central| = {err:.3e} above 3 x {estimate:.3e} + {floor:.1e}\n\
         exact {exact:?}\ncentral {d2:?}"
    );
    err / (1.0 + exact.norm())
}

fn check<P: Plant<K, M>, const K: usize, const M: usize, const N: usize, const MA: usize>(
    plant: &P,
    y0: &State<K, M>,
    p: &Params,
) {
    let opts = integrator();
    let s = sensitivities::<P, K, M, N, MA>(plant, y0, p, &opts, 1e-6).unwrap();
    let centre = flow(plant, y0, p, &opts).unwrap();
    // The augmented and the plain integration choose different steps: their ends differ
    // by the two global errors, within the integration floor 100 rtol (1 + |y|).
    let ends = difference(&centre, &s.end).norm();
    assert!(
        ends < 100.0 * RTOL * (1.0 + centre.vector.norm()),
        "{ends:.2e}"
    );
    let scale = s.end.vector.norm();
    let mut worst: f64 = 0.0;
    for j in 0..NP {
        let central = |h: f64| {
            let mut pp = *p;
            pp[j] += h;
            let plus = flow(plant, y0, &pp, &opts).unwrap();
            pp[j] = p[j] - h;
            let minus = flow(plant, y0, &pp, &opts).unwrap();
            (difference(&centre, &plus) - difference(&centre, &minus)) / (2.0 * h)
        };
        let exact = s.psi.column(j).into_owned();
        worst = worst.max(check_column(
            Parameter::ALL[j].name(),
            &exact,
            &central,
            2e-3,
            scale,
        ));
    }
    for j in 0..N {
        let central = |h: f64| {
            let mut d = vec![0.0; N];
            d[j] = h;
            let plus = flow(plant, &retract(y0, &d), p, &opts).unwrap();
            d[j] = -h;
            let minus = flow(plant, &retract(y0, &d), p, &opts).unwrap();
            (difference(&centre, &plus) - difference(&centre, &minus)) / (2.0 * h)
        };
        let exact = s.phi.column(j).into_owned();
        worst = worst.max(check_column(
            &format!("state {j}"),
            &exact,
            &central,
            2e-3,
            scale,
        ));
    }
    eprintln!("worst relative difference variational vs central: {worst:.2e}");
}

fn monarch() -> (Multibody, FlightKinematics) {
    (
        Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap(),
        FlightKinematics::monarch_paper(),
    )
}

#[test]
fn sensitivities_of_the_prescribed_thorax_model_match_central_differences() {
    let (body, k) = monarch();
    let plant = PrescribedThorax::new(&body, &k);
    let y0 = PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
    check::<_, 0, 6, 6, { 6 + 36 + 6 * NP }>(&plant, &y0, &some_params());
}

#[test]
fn sensitivities_of_the_prescribed_wings_model_match_central_differences() {
    let (body, k) = monarch();
    let plant = PrescribedWings::new(&body, &k);
    let th = k.thorax(0.0);
    let y0 = PrescribedWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::new(1.0, 0.0, -0.3),
        &th.angular_velocity,
    );
    check::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(&plant, &y0, &some_params());
}
