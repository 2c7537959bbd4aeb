//! Criterion benchmarks of bike-core, mirroring its modules, on the benchmark bicycle.
//!
//! Run with `cargo bench -p bike-benches`.

use bike_core::{LinearModel, Parameters, SpeedGrid, canonical_matrices};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn linear(c: &mut Criterion) {
    let p = Parameters::benchmark();
    c.bench_function("linear/canonical_matrices", |b| {
        b.iter(|| canonical_matrices(black_box(&p)))
    });
    let model = LinearModel::new(&p).unwrap();
    c.bench_function("linear/state_space", |b| {
        b.iter(|| model.state_space(black_box(5.0)))
    });
}

fn eigen(c: &mut Criterion) {
    let model = LinearModel::new(&Parameters::benchmark()).unwrap();
    c.bench_function("eigen/eigenvalues_one_speed", |b| {
        b.iter(|| model.eigenvalues(black_box(5.0)).unwrap())
    });
    c.bench_function("eigen/schur_one_speed", |b| {
        let (a, _) = model.state_space(5.0);
        b.iter(|| bike_core::eigen::schur_eigenvalues(black_box(&a), 5.0).unwrap())
    });
    let speeds = "0:10:0.001".parse::<SpeedGrid>().unwrap().speeds().unwrap();
    assert_eq!(speeds.len(), 10_001);
    let mut group = c.benchmark_group("eigen");
    group.sample_size(50);
    group.bench_function("sweep_10001_speeds", |b| {
        b.iter(|| model.eigen_sweep(black_box(&speeds)).unwrap())
    });
    group.bench_function("sweep_10001_speeds_with_critical_speeds", |b| {
        b.iter(|| {
            let sweep = model.eigen_sweep(black_box(&speeds)).unwrap();
            sweep.critical_speeds().unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, linear, eigen);
criterion_main!(benches);
