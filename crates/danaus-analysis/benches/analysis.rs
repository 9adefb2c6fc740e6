//! Benches: one Floquet analysis of the position model (63) and a 100-point sweep of a
//! cheap case (4 wingbeats of (63) per point).

use criterion::{Criterion, criterion_group, criterion_main};
use danaus_analysis::floquet::{FloquetOptions, FloquetProblem, analyse};
use danaus_analysis::sweep::{BuiltinEvaluator, Shard, SweepSpec, run_sweep};
use danaus_dynamics::ModelKind;

fn floquet(c: &mut Criterion) {
    let problem = FloquetProblem::monarch(ModelKind::PrescribedThorax);
    let options = FloquetOptions {
        cross_check: false,
        convergence_wingbeats: 0,
        ..FloquetOptions::default()
    };
    c.bench_function("floquet (63) analysis", |b| {
        b.iter(|| analyse(&problem, &options).expect("analysis"))
    });
}

fn sweep(c: &mut Criterion) {
    let spec = SweepSpec::from_toml_str(
        r#"
design = "grid"
outputs = ["forward_speed", "climb_rate", "power_total"]
[base]
model = "position"
wingbeats = 4
average_wingbeats = 2
samples_per_wingbeat = 8
[[parameters]]
name = "frequency_hz"
min = 9.0
max = 11.0
count = 10
[[parameters]]
name = "abdomen_amplitude_scale"
min = -1.0
max = 1.0
count = 10
"#,
        "bench",
    )
    .expect("spec");
    let ev = BuiltinEvaluator::monarch(spec.base.clone());
    c.bench_function("sweep 100 points (63), 4 wingbeats each", |b| {
        b.iter(|| run_sweep(&spec, Shard::ALL, &ev, &|_, _| {}).expect("sweep"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = floquet, sweep
}
criterion_main!(benches);
