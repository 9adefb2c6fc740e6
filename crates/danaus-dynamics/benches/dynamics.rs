//! Criterion benches: one right-hand-side evaluation of each model, with the default
//! aerodynamics (12 Gauss nodes per piece of the span split at the sign changes of `e1.U`
//! and `e3.U`: 36 blade elements per wing at the benchmarked state) and with one 16-node
//! Gauss rule over the whole span (the "16 aerodynamic nodes"); 5 wingbeats of model
//! (63) at rtol 1e-6 and 50 wingbeats of model (62) at rtol 1e-8.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use danaus_aero::AeroOptions;
use danaus_dynamics::integrate::{IntegratorOptions, LieOde};
use danaus_dynamics::options::AccelerationCoupling;
use danaus_dynamics::{
    DynamicsOptions, FullModel, Multibody, PrescribedThoraxModel, PrescribedWingsModel,
    integrate::integrate,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;

fn body(coupling: AccelerationCoupling) -> Multibody {
    body_with(coupling, AeroOptions::default())
}

fn body_with(coupling: AccelerationCoupling, aero: AeroOptions) -> Multibody {
    let o = DynamicsOptions {
        acceleration_coupling: coupling,
        aero,
        ..DynamicsOptions::default()
    };
    Multibody::new(&Insect::monarch(), o).unwrap()
}

/// One 16-node Gauss-Legendre rule over the whole span, no splitting.
fn sixteen_fixed_nodes() -> AeroOptions {
    AeroOptions {
        nodes: 16,
        split_span: false,
        ..AeroOptions::default()
    }
}

fn rhs(c: &mut Criterion) {
    let k = FlightKinematics::monarch_paper();
    let th = k.thorax(0.0);
    let x_dot = Vec3::new(1.0, 0.0, -0.3);
    for (name, b) in [
        ("implicit", body(AccelerationCoupling::Implicit)),
        ("neglect", body(AccelerationCoupling::Neglect)),
        (
            "implicit_16_nodes",
            body_with(AccelerationCoupling::Implicit, sixteen_fixed_nodes()),
        ),
    ] {
        let m63 = PrescribedThoraxModel::new(b.clone(), k.clone(), k.clone());
        let y63 = PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(
            &Vec3::zeros(),
            &x_dot,
        );
        c.bench_function(&format!("rhs_63_{name}"), |bch| {
            bch.iter(|| m63.eval(black_box(0.013), black_box(&y63)).unwrap())
        });
        let m62 = PrescribedWingsModel::new(b.clone(), k.clone());
        let y62 = PrescribedWingsModel::<FlightKinematics>::state(
            &Vec3::zeros(),
            &th.attitude,
            &x_dot,
            &th.angular_velocity,
        );
        c.bench_function(&format!("rhs_62_{name}"), |bch| {
            bch.iter(|| m62.eval(black_box(0.013), black_box(&y62)).unwrap())
        });
        let (g, xi) = danaus_dynamics::configuration_on_motion(
            &k,
            0.0,
            &Vec3::zeros(),
            &th.attitude,
            &x_dot,
            &th.angular_velocity,
        );
        let full = FullModel::new(b.clone(), danaus_dynamics::ZeroTorques);
        let yf = FullModel::<danaus_dynamics::ZeroTorques>::state(&g, &xi);
        c.bench_function(&format!("rhs_57_{name}"), |bch| {
            bch.iter(|| full.eval(black_box(0.013), black_box(&yf)).unwrap())
        });
        // (57) under the computed-torque driver (the product's (57)): one pass.
        let driven = FullModel::new(
            b.clone(),
            danaus_dynamics::ComputedTorque::new(b.clone(), k.clone()),
        );
        c.bench_function(&format!("rhs_57_computed_torque_{name}"), |bch| {
            bch.iter(|| driven.eval(black_box(0.013), black_box(&yf)).unwrap())
        });
    }
}

fn trajectories(c: &mut Criterion) {
    let k = FlightKinematics::monarch_paper();
    let period = k.period();
    let th = k.thorax(0.0);
    let x_dot = Vec3::new(1.0, 0.0, -0.3);
    let mut group = c.benchmark_group("trajectories");
    group.sample_size(10);
    let b = body(AccelerationCoupling::Implicit);
    let m63 = PrescribedThoraxModel::new(b.clone(), k.clone(), k.clone());
    let y63 =
        PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(&Vec3::zeros(), &x_dot);
    let o6 = IntegratorOptions::adaptive(1e-6, 1e-9);
    group.bench_function("model_63_5_wingbeats_rtol_1e-6", |bch| {
        bch.iter(|| integrate(&m63, 0.0, &y63, &[5.0 * period], &o6).unwrap())
    });
    let y62 = PrescribedWingsModel::<FlightKinematics>::state(
        &Vec3::zeros(),
        &th.attitude,
        &x_dot,
        &th.angular_velocity,
    );
    let o8 = IntegratorOptions::adaptive(1e-8, 1e-11);
    for (name, coupling) in [
        ("implicit", AccelerationCoupling::Implicit),
        ("neglect", AccelerationCoupling::Neglect),
    ] {
        let m62 = PrescribedWingsModel::new(body(coupling), k.clone());
        group.bench_function(format!("model_62_50_wingbeats_rtol_1e-8_{name}"), |bch| {
            bch.iter(|| integrate(&m62, 0.0, &y62, &[50.0 * period], &o8).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, rhs, trajectories);
criterion_main!(benches);
