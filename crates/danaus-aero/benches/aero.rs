//! One wing evaluation of the quasi-steady model at 8, 16 and 50 spanwise nodes, with the
//! default split span (the state below has both sign changes inside the span, so three
//! pieces) and with the fixed rule; the new terms of issue 20: the momentum inflow, the
//! slender-body load and the lifting-line coefficients (alone and in a wing load, beside
//! the Sane-Dickinson fit).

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

fn bench_new_terms(c: &mut Criterion) {
    use danaus_aero::body::{AIR_KINEMATIC_VISCOSITY, SlenderBody};
    use danaus_aero::induced::{ActuatorDisc, InducedFlowOptions, momentum_inflow};
    use danaus_aero::{CoefficientModel, ForceCoefficients, LiftingLineSuction};
    let insect = Insect::monarch();
    let disc = ActuatorDisc::swept(0.061, 2.0, Vec3::new(0.4, 0.0, -1.0)).expect("valid disc");
    let force = Vec3::new(2e-4, 0.0, -2.5e-3);
    let air = Vec3::new(-1.0, 0.0, 0.3);
    let options = InducedFlowOptions::default();
    let mut group = c.benchmark_group("issue20");
    group.bench_function("momentum_inflow", |b| {
        b.iter(|| {
            momentum_inflow(
                black_box(&disc),
                black_box(&force),
                black_box(&air),
                1.225,
                &options,
            )
        })
    });
    let abdomen = SlenderBody::abdomen(&insect).expect("valid body");
    group.bench_function("body_load", |b| {
        b.iter(|| abdomen.load(black_box(&air), 1.225, AIR_KINEMATIC_VISCOSITY))
    });
    group.bench_function("body_load_rotating", |b| {
        b.iter(|| {
            abdomen.load_rotating(
                black_box(&air),
                black_box(&Vec3::new(0.0, 12.0, 0.0)),
                1.225,
                AIR_KINEMATIC_VISCOSITY,
            )
        })
    });
    let ll = LiftingLineSuction::default().resolved(insect.wing().aspect_ratio(), 3000.0);
    group.bench_function("lifting_line_coefficients", |b| {
        b.iter(|| {
            let a = black_box(0.7);
            ll.lift(a) + ll.drag(a)
        })
    });
    let angles = WingAngles::new(0.6, 0.4, -0.05);
    let rates = WingAngles::new(-30.0, 20.0, 5.0);
    let thorax = ThoraxState {
        velocity: Vec3::new(1.0, 0.0, -0.3),
        ..ThoraxState::at_rest()
    };
    let wing_state = WingState {
        side: WingSide::Right,
        root: insect.right_wing_root(),
        attitude: wing::attitude(WingSide::Right, 0.44, &angles),
        angular_velocity: wing::angular_velocity(WingSide::Right, &angles, &rates),
        angular_acceleration: Vec3::zeros(),
    };
    for (name, coefficients) in [
        ("wing_load_sane_dickinson", CoefficientModel::default()),
        ("wing_load_lifting_line", CoefficientModel::LiftingLine(ll)),
    ] {
        let model = QuasiSteadyModel::new(
            insect.wing(),
            insect.air_density,
            AeroOptions {
                coefficients,
                ..AeroOptions::default()
            },
        )
        .expect("valid options");
        group.bench_function(name, |b| {
            b.iter(|| model.wing_load(black_box(&thorax), black_box(&wing_state), &Vec3::zeros()))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_wing_load, bench_new_terms);
criterion_main!(benches);
