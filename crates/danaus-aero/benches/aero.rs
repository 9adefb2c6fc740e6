//! One wing evaluation of the quasi-steady model at 8, 16 and 50 spanwise nodes, with the
//! default split span (the state below has both sign changes inside the span, so three
//! pieces) and with the fixed rule.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use danaus_aero::{AeroOptions, QuasiSteadyModel, ThoraxState, WingState};
use danaus_lie::so3::Axis;
use danaus_lie::{Vec3, WingAngles, WingSide, so3, wing};
use danaus_morphology::Insect;

fn bench_wing_load(c: &mut Criterion) {
    let insect = Insect::monarch();
    let angles = WingAngles::new(0.6, 0.4, -0.05);
    let rates = WingAngles::new(-30.0, 20.0, 5.0);
    let accels = WingAngles::new(-2000.0, 500.0, 100.0);
    let thorax = ThoraxState {
        attitude: so3::exp_axis(Axis::Y, 0.3),
        velocity: Vec3::new(1.0, 0.0, -0.3),
        angular_velocity: Vec3::new(0.0, 4.0, 0.0),
        acceleration: Vec3::new(0.5, 0.0, 3.0),
        angular_acceleration: Vec3::new(0.0, -50.0, 0.0),
    };
    let wing_state = WingState {
        side: WingSide::Right,
        root: insect.right_wing_root(),
        attitude: wing::attitude(WingSide::Right, 0.44, &angles),
        angular_velocity: wing::angular_velocity(WingSide::Right, &angles, &rates),
        angular_acceleration: wing::angular_acceleration(WingSide::Right, &angles, &rates, &accels),
    };
    let wind = Vec3::zeros();
    let mut group = c.benchmark_group("wing_load");
    for (nodes, split_span) in [
        (8usize, true),
        (16, true),
        (50, true),
        (8, false),
        (16, false),
        (50, false),
    ] {
        let model = QuasiSteadyModel::new(
            insect.wing(),
            insect.air_density,
            AeroOptions {
                nodes,
                split_span,
                ..AeroOptions::default()
            },
        )
        .expect("valid options");
        let evaluated = model.spanwise(&thorax, &wing_state, &wind).elements.len();
        let name = if split_span {
            format!("{nodes}_nodes")
        } else {
            format!("{nodes}_nodes_fixed")
        };
        eprintln!("{name}: {evaluated} blade elements evaluated");
        group.bench_function(name, |b| {
            b.iter(|| model.wing_load(black_box(&thorax), black_box(&wing_state), black_box(&wind)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_wing_load);
criterion_main!(benches);
