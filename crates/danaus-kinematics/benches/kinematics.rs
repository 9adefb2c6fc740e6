//! Evaluating all four prescribed motions at one instant (the dynamics' per-step cost).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use danaus_kinematics::FlightKinematics;

fn all_four(c: &mut Criterion) {
    let k = FlightKinematics::monarch_paper();
    c.bench_function("monarch right+left+abdomen+thorax at one t", |b| {
        let mut t = 0.0;
        b.iter(|| {
            t += 1.3e-4;
            let t = black_box(t);
            black_box((k.right_wing(t), k.left_wing(t), k.abdomen(t), k.thorax(t)))
        })
    });
}

criterion_group!(benches, all_four);
criterion_main!(benches);
