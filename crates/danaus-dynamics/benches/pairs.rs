//! Criterion benches of the N-link right-hand sides (`prescribed_links`) beside the
//! three-link Lagrangian ones: one evaluation of (62) and (63) for the Monarch's pair and
//! abdomen (`PrescribedWingsModel` / `PrescribedThoraxModel` against `LinkedWingsModel` /
//! `LinkedThoraxModel` on the same links), and the linked models on the four-winged test
//! insect (`data/species/dragonfly_like.toml`, both pairs on the paper's kinematics), with
//! the default aerodynamics and implicit acceleration coupling; and the Monarch's linked
//! (62) with the `extended` aerodynamics (lifting-line coefficients, the bodies' loads and
//! an induced flow), the 1.5x budget over `paper`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use danaus_aero::AeroProfile;
use danaus_dynamics::integrate::LieOde;
use danaus_dynamics::{
    DynamicsOptions, LinkedBody, LinkedThoraxModel, LinkedWingsModel, Multibody,
    PrescribedThoraxModel, PrescribedWingsModel,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;

fn rhs_pairs(c: &mut Criterion) {
    let k = FlightKinematics::monarch_paper();
    let th = k.thorax(0.0);
    let x_dot = Vec3::new(1.0, 0.0, -0.3);
    let o = DynamicsOptions::default();
    let y62 = PrescribedWingsModel::<FlightKinematics>::state(
        &Vec3::zeros(),
        &th.attitude,
        &x_dot,
        &th.angular_velocity,
    );
    let y63 =
        PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(&Vec3::zeros(), &x_dot);
    let monarch = Insect::monarch();
    let lagrange = Multibody::new(&monarch, o.clone()).unwrap();
    let linked = LinkedBody::from_insect(&monarch, vec![k.clone()], o.clone()).unwrap();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/species/dragonfly_like.toml"
    );
    let four = Insect::load(std::path::Path::new(path)).unwrap();
    let four_wing = LinkedBody::from_insect(&four, vec![k.clone(), k.clone()], o).unwrap();

    let m = PrescribedWingsModel::new(lagrange.clone(), k.clone());
    c.bench_function("rhs_62_monarch_lagrange", |b| {
        b.iter(|| m.eval(black_box(0.013), black_box(&y62)).unwrap())
    });
    let m = LinkedWingsModel::new(linked.clone());
    c.bench_function("rhs_62_monarch_linked", |b| {
        b.iter(|| m.eval(black_box(0.013), black_box(&y62)).unwrap())
    });
    let extended = DynamicsOptions {
        aero: AeroProfile::Extended.options(),
        ..DynamicsOptions::default()
    };
    let linked_extended = LinkedBody::from_insect(&monarch, vec![k.clone()], extended.clone())
        .unwrap()
        .with_induced_flow(vec![Vec3::new(-0.1, 0.0, 0.25)])
        .unwrap();
    assert!(linked_extended.has_body_aerodynamics());
    let m = LinkedWingsModel::new(linked_extended);
    c.bench_function("rhs_62_monarch_linked_extended", |b| {
        b.iter(|| m.eval(black_box(0.013), black_box(&y62)).unwrap())
    });
    let m = LinkedWingsModel::new(four_wing.clone());
    c.bench_function("rhs_62_four_wing_linked", |b| {
        b.iter(|| m.eval(black_box(0.013), black_box(&y62)).unwrap())
    });
    let m = PrescribedThoraxModel::new(lagrange, k.clone(), k.clone());
    c.bench_function("rhs_63_monarch_lagrange", |b| {
        b.iter(|| m.eval(black_box(0.013), black_box(&y63)).unwrap())
    });
    let m = LinkedThoraxModel::new(linked, k.clone());
    c.bench_function("rhs_63_monarch_linked", |b| {
        b.iter(|| m.eval(black_box(0.013), black_box(&y63)).unwrap())
    });
    let m = LinkedThoraxModel::new(four_wing, k);
    c.bench_function("rhs_63_four_wing_linked", |b| {
        b.iter(|| m.eval(black_box(0.013), black_box(&y63)).unwrap())
    });
}

criterion_group!(benches, rhs_pairs);
criterion_main!(benches);
