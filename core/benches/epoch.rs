//! Milliseconds per training epoch at the paper's batch sizes (issue: speed figure).
//!
//! `cargo bench -p eqln-core --bench epoch`. One start, one thread: phi1 has 1 200 training
//! samples (6 demonstrations × 200), phi3 5 400 (27 × 200); batch 150, 3 hidden layers of
//! `1 x {I, sin, cos, sigma, x, sech}`. Measured in phase 1 (data term only) and in phase 2
//! (with L1); the penalty epoch adds one extra forward/backward of N = 150 inputs per step
//! every 50th epoch.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use criterion::{criterion_group, criterion_main, Criterion};
use eqln_core::data::{BuiltinTask, Samples};
use eqln_core::train::{TrainConfig, TrainData, Trainer};

fn bench_task(c: &mut Criterion, kind: BuiltinTask) {
    let task = kind.task();
    let mut config = TrainConfig::paper_for_task(kind);
    // A very long schedule keeps every measured epoch in the phase we ask for.
    config.schedule.epochs = 1 << 40;
    let columns: Vec<usize> = (0..task.outputs.len()).collect();
    let (fit, holdout) = Samples::training_split(&task, &columns, 0);
    let data = TrainData::whole(&task, &fit, &holdout);
    let mut group = c.benchmark_group(format!("{}_epoch_{}_samples", kind.name(), fit.len()));
    group.sample_size(30);
    let mut trainer = Trainer::new(&data, &config, 0);
    group.bench_function("phase1", |b| b.iter(|| trainer.epoch()));
    let mut phase2 = config.clone();
    phase2.schedule.phase_ends = [0.0, 1.0];
    let mut trainer = Trainer::new(&data, &phase2, 0);
    group.bench_function("phase2_l1", |b| b.iter(|| trainer.epoch()));
    group.finish();
}

fn epochs(c: &mut Criterion) {
    bench_task(c, BuiltinTask::Phi1);
    bench_task(c, BuiltinTask::Phi3);
}

criterion_group!(benches, epochs);
criterion_main!(benches);
