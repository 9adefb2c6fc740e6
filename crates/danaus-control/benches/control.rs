//! Criterion benches: a (63) forward-flight trim, the (62) forward and hover trims, one
//! and 200 closed-loop (62) wingbeats, and the Monte Carlo throughput (4 runs x 10
//! wingbeats), one wingbeat step of the learning environment for 1 and 64 flights, and
//! the wingbeat map of the full model (57) against (62). The targets (docs/control.md): (62) hover and forward trims under 10 s,
//! 200 closed-loop wingbeats under 1 s, on one core.

use criterion::{Criterion, criterion_group, criterion_main};
use danaus_control::{
    Bounds, Controller, NP, Parameter, Params, PrescribedThorax, PrescribedWings, TrimSpec, fly,
    linearise, lqr, monte_carlo, trim,
};
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use nalgebra::DMatrix;

fn benches(c: &mut Criterion) {
    let insect = Insect::monarch();
    let options = DynamicsOptions::default();
    let body = Multibody::new(&insect, options.clone()).unwrap();
    let k = FlightKinematics::monarch_paper();
    let free = vec![
        Parameter::StrokeAmplitude,
        Parameter::MeanStroke,
        Parameter::PitchOffset,
    ];
    let v = Vec3::new(1.30, 0.0, -0.38);
    let mut spec = TrimSpec::new(free, v);
    spec.integrator = IntegratorOptions::adaptive(1e-9, 1e-11);
    spec.tolerance = 1e-7;
    let mut group = c.benchmark_group("control");
    group.sample_size(10);
    let thorax = PrescribedThorax::new(&body, &k);
    let y63 = PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
    group.bench_function("trim_63_forward", |b| {
        b.iter(|| {
            trim::<_, 0, 6, 6, { 6 + 36 + 6 * NP }>(&thorax, &y63, &Params::zeros(), &spec).unwrap()
        })
    });
    let wings = PrescribedWings::new(&body, &k);
    let th = k.thorax(0.0);
    let y62 = PrescribedWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::new(1.0, 0.0, -0.3),
        &th.angular_velocity,
    );
    let t =
        trim::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(&wings, &y62, &Params::zeros(), &spec).unwrap();
    group.bench_function("trim_62_forward", |b| {
        b.iter(|| {
            trim::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(&wings, &y62, &Params::zeros(), &spec)
                .unwrap()
        })
    });
    let hover = hover_spec();
    let y62_rest = PrescribedWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::zeros(),
        &th.angular_velocity,
    );
    group.bench_function("trim_62_hover", |b| {
        b.iter(|| {
            trim::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(&wings, &y62_rest, &Params::zeros(), &hover)
                .unwrap()
        })
    });
    let controls = danaus_control::FLY_CONTROLS;
    let lin = linearise(&t.sensitivity, &controls).unwrap();
    let design = lqr(&lin, &DMatrix::identity(9, 9), &DMatrix::identity(6, 6)).unwrap();
    let ctrl = Controller {
        start: t.start,
        params: t.params,
        controls: controls.to_vec(),
        gain: design.gain,
        bounds: Bounds::default(),
        sensing: danaus_control::WindSensing::Ground,
    };
    group.bench_function("closed_loop_wingbeat_62", |b| {
        b.iter(|| {
            fly(
                &insect,
                &options,
                &k,
                &ctrl,
                &t.start,
                1,
                &|_| Vec3::zeros(),
                &spec.integrator,
            )
            .unwrap()
        })
    });
    group.bench_function("closed_loop_200_wingbeats_62", |b| {
        b.iter(|| {
            fly(
                &insect,
                &options,
                &k,
                &ctrl,
                &t.start,
                200,
                &|_| Vec3::zeros(),
                &spec.integrator,
            )
            .unwrap()
        })
    });
    group.bench_function("monte_carlo_4x10", |b| {
        b.iter(|| {
            monte_carlo(
                &insect,
                &options,
                &k,
                &ctrl,
                4,
                10,
                [0.05, 0.02, 0.5],
                1.0,
                &spec.integrator,
            )
        })
    });
    // The learning environment: one wingbeat step of a batch of 1 and of 64 flights.
    for n in [1usize, 64] {
        let mut envs = danaus_control::WingbeatEnvironments::new(
            body.clone(),
            k.clone(),
            &t,
            &Bounds::default(),
            spec.integrator,
            danaus_control::EnvironmentOptions::default(),
            n,
        )
        .unwrap();
        let actions = vec![0.0; 6 * n];
        group.bench_function(format!("environment_step_{n}"), |b| {
            b.iter(|| {
                for i in 0..n {
                    envs.reset(i, i as u64).unwrap();
                }
                envs.step(&actions).unwrap()
            })
        });
    }
    group.finish();
}

/// The (62) hover trim of `docs/control.md`: five free parameters, the offsets in
/// +-45 deg and the stroke amplitude down to -0.6.
fn hover_spec() -> TrimSpec {
    let mut spec = TrimSpec::new(
        vec![
            Parameter::StrokeAmplitude,
            Parameter::MeanStroke,
            Parameter::PitchOffset,
            Parameter::StrokePlane,
            Parameter::PitchPhase,
        ],
        Vec3::zeros(),
    );
    spec.integrator = IntegratorOptions::adaptive(1e-9, 1e-11);
    spec.tolerance = 1e-7;
    for p in [
        Parameter::PitchOffset,
        Parameter::StrokePlane,
        Parameter::MeanStroke,
    ] {
        spec.bounds.lower[p.index()] = -45f64.to_radians();
        spec.bounds.upper[p.index()] = 45f64.to_radians();
    }
    spec.bounds.lower[Parameter::StrokeAmplitude.index()] = -0.6;
    spec
}

/// The wingbeat map of the full model (57) with computed torques (`FullPlant`) against
/// that of (62), one wingbeat each from the same thorax start at `p = 0`, rtol 1e-9: the
/// cost of flying or trimming (57) instead of (62).
fn full_model_benches(c: &mut Criterion) {
    let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
    let k = FlightKinematics::monarch_paper();
    let th = k.thorax(0.0);
    let y62 = PrescribedWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::new(1.0, 0.0, -0.3),
        &th.angular_velocity,
    );
    let full = danaus_control::FullPlant::new(&body, &k);
    let p = Params::zeros();
    let y57 = full.from_thorax(&p, &y62);
    let wings = PrescribedWings::new(&body, &k);
    let opts = IntegratorOptions::adaptive(1e-9, 1e-11);
    let mut group = c.benchmark_group("control");
    group.sample_size(10);
    group.bench_function("wingbeat_map_57", |b| {
        b.iter(|| danaus_control::flow(&full, &y57, &p, &opts).unwrap())
    });
    group.bench_function("wingbeat_map_62", |b| {
        b.iter(|| danaus_control::flow(&wings, &y62, &p, &opts).unwrap())
    });
    group.finish();
}

criterion_group!(control, benches, full_model_benches);
criterion_main!(control);
