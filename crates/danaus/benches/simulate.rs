//! End-to-end simulation benches of the facade: 5 wingbeats of the paper's Fig. 12 run
//! (model 63) and 1 wingbeat of the prescribed-wings model (62), scenario to trajectory.

use criterion::{Criterion, criterion_group, criterion_main};
use danaus::{Duration, ModelKind, Scenario, simulate};

fn benches(c: &mut Criterion) {
    let fig12 = Scenario::monarch_default();
    c.bench_function("facade/simulate_63_5_wingbeats", |b| {
        b.iter(|| simulate(std::hint::black_box(&fig12)).expect("simulates"))
    });
    let mut wings = Scenario::monarch_default();
    wings.model = ModelKind::PrescribedWings;
    wings.duration = Duration::Wingbeats(1.0);
    c.bench_function("facade/simulate_62_1_wingbeat", |b| {
        b.iter(|| simulate(std::hint::black_box(&wings)).expect("simulates"))
    });
}

criterion_group! {
    name = facade;
    config = Criterion::default().sample_size(10);
    targets = benches
}
criterion_main!(facade);
