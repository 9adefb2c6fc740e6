//! Cost per sample of each output writer: `trajectory.csv` ([`TrajectoryCsv`]) and
//! `trajectory.mcap` ([`McapStream`]), streamed into memory, and both together into a
//! [`RunDir`] on disk (files, sync, manifest, rename). Throughput is in samples, so
//! criterion reports the time per sample directly.

use std::hint::black_box;
use std::io::Cursor;
use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use danaus::output::csv::TrajectoryCsv;
use danaus::output::mcap::McapStream;
use danaus::output::{RunDir, TrajectoryWriter};
use danaus::{Duration, Scenario, simulate};

fn benches(c: &mut Criterion) {
    let mut scenario = Scenario::monarch_default();
    scenario.duration = Duration::Wingbeats(10.0);
    let trajectory = simulate(&scenario).expect("simulates");
    let insect = scenario.resolve().expect("the Monarch loads").insect;
    let samples = &trajectory.samples;
    let mut g = c.benchmark_group("outputs");
    g.throughput(Throughput::Elements(samples.len() as u64));
    g.bench_function("csv_per_sample", |b| {
        b.iter(|| {
            let out = Vec::with_capacity(1 << 20);
            let mut csv = TrajectoryCsv::new(out, Path::new("t.csv")).expect("header");
            for s in samples {
                csv.push(black_box(s)).expect("row");
            }
            csv.finish().expect("flush").len()
        })
    });
    g.bench_function("mcap_per_sample", |b| {
        b.iter(|| {
            let out = Cursor::new(Vec::with_capacity(1 << 20));
            let mut mcap = McapStream::new(out, &insect, Path::new("t.mcap")).expect("header");
            for s in samples {
                mcap.push(black_box(s)).expect("messages");
            }
            mcap.finish().expect("summary").into_inner().len()
        })
    });
    let dir = tempfile::tempdir().expect("temporary directory");
    let target = dir.path().join("run");
    g.bench_function("run_dir_csv_and_mcap_per_sample", |b| {
        b.iter(|| {
            let mut run = RunDir::create(&target, "bench").expect("run");
            let mut w = TrajectoryWriter::create(&mut run, &insect).expect("files");
            for s in samples {
                w.push(black_box(s)).expect("sample");
            }
            w.finish().expect("finish");
            run.commit().expect("commit").len()
        })
    });
    g.finish();
}

criterion_group! {
    name = outputs;
    config = Criterion::default().sample_size(10);
    targets = benches
}
criterion_main!(outputs);
