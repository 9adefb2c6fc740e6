//! The wing-load evaluation a (62) right-hand side makes (both wings of the Monarch through
//! `wing_load_affine`, the default implicit acceleration coupling), on the default path
//! and with the chordwise options on (the feathering moment in the load), for the
//! before/after comparison of the default path and the cost of the option.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use danaus_aero::{
    AddedMassForm, AeroOptions, ChordwiseOptions, PitchAxisSource, QuasiSteadyModel, ThoraxState,
    WingState,
};
use danaus_lie::so3::Axis;
use danaus_lie::{Vec3, WingAngles, WingSide, so3, wing};
use danaus_morphology::Insect;

fn states(insect: &Insect) -> (ThoraxState, [WingState; 2]) {
    let thorax = ThoraxState {
        attitude: so3::exp_axis(Axis::Y, 0.3),
        velocity: Vec3::new(1.0, 0.0, -0.3),
        angular_velocity: Vec3::new(0.0, 4.0, 0.0),
        acceleration: Vec3::new(0.5, 0.0, 3.0),
        angular_acceleration: Vec3::new(0.0, -50.0, 0.0),
    };
    let angles = WingAngles::new(0.6, 0.4, -0.05);
    let rates = WingAngles::new(-30.0, 20.0, 5.0);
    let accels = WingAngles::new(-2000.0, 500.0, 100.0);
    let root = insect.right_wing_root();
    let wing_state = |side: WingSide| WingState {
        side,
        root: if side == WingSide::Right {
            root
        } else {
            Vec3::new(root.x, -root.y, root.z)
        },
        attitude: wing::attitude(side, 0.44, &angles),
        angular_velocity: wing::angular_velocity(side, &angles, &rates),
        angular_acceleration: wing::angular_acceleration(side, &angles, &rates, &accels),
    };
    (
        thorax,
        [wing_state(WingSide::Right), wing_state(WingSide::Left)],
    )
}

fn bench_rhs62_loads(c: &mut Criterion) {
    let insect = Insect::monarch();
    let (thorax, wings) = states(&insect);
    let wind = Vec3::zeros();
    let mut group = c.benchmark_group("rhs62_wing_loads");
    let default = QuasiSteadyModel::new(insect.wing(), insect.air_density, AeroOptions::default())
        .expect("valid options");
    group.bench_function("default", |b| {
        b.iter(|| {
            let r = default.wing_load_affine(black_box(&thorax), black_box(&wings[0]), &wind);
            let l = default.wing_load_affine(black_box(&thorax), black_box(&wings[1]), &wind);
            (r, l)
        })
    });
    // The paper's model with the (Sane-Dickinson) added mass: the same terms as the
    // extended variant below without the chord geometry.
    let added_mass = QuasiSteadyModel::new(
        insect.wing(),
        insect.air_density,
        AeroOptions {
            added_mass: true,
            ..AeroOptions::default()
        },
    )
    .expect("valid options");
    group.bench_function("added_mass", |b| {
        b.iter(|| {
            let r = added_mass.wing_load_affine(black_box(&thorax), black_box(&wings[0]), &wind);
            let l = added_mass.wing_load_affine(black_box(&thorax), black_box(&wings[1]), &wind);
            (r, l)
        })
    });
    // The extended variant: the feathering moment, the planform's pitching axis and the
    // impulse-form added mass (absent from the baseline of the old code).
    let extended = QuasiSteadyModel::new(
        insect.wing(),
        insect.air_density,
        AeroOptions {
            pitch_axis_source: PitchAxisSource::Planform,
            added_mass: true,
            added_mass_form: AddedMassForm::Impulse,
            chordwise: Some(ChordwiseOptions::default()),
            ..AeroOptions::default()
        },
    )
    .expect("valid options");
    {
        group.bench_function("chordwise_extended", |b| {
            b.iter(|| {
                let r = extended.wing_load_affine(black_box(&thorax), black_box(&wings[0]), &wind);
                let l = extended.wing_load_affine(black_box(&thorax), black_box(&wings[1]), &wind);
                (r, l)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_rhs62_loads);
criterion_main!(benches);
