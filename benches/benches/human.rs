//! Criterion benchmarks of Yeadon's human inertia model (`bike_core::human`) on
//! BicycleParameters' rider Jason in his configuration on the Rigid bicycle: the whole body
//! (40 solids, 11 segments, the densities scaled to his measured mass) from parsed
//! measurements and joint angles, and the same from the files' text (parsing included).
//!
//! Run with `cargo bench -p bike-benches --bench human`. Goal: the whole body from parsed
//! inputs within 20 µs. The peer's time (yeadon 2.0.1's `Human`) is
//! `benches/peers/yeadon_timing.py`'s.

use bike_core::human::{Configuration, Human, HumanOptions, Measurements};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

const MEASUREMENTS: &str = include_str!("../../tests/data/yeadon/riders/JasonYeadonMeas.txt");
const CONFIGURATION: &str = include_str!("../../tests/data/yeadon/riders/JasonRigidYeadonCFG.txt");

fn human(c: &mut Criterion) {
    let meas = Measurements::parse(MEASUREMENTS).unwrap();
    let cfg = Configuration::parse(CONFIGURATION).unwrap();
    let options = HumanOptions::default();
    let mut group = c.benchmark_group("human");
    group.bench_function("jason_rigid_from_parsed", |b| {
        b.iter(|| {
            Human::new(black_box(&meas), black_box(&cfg), &options)
                .unwrap()
                .body()
        })
    });
    group.bench_function("jason_rigid_from_text", |b| {
        b.iter(|| {
            Human::from_text(
                black_box(MEASUREMENTS),
                Some(black_box(CONFIGURATION)),
                &options,
            )
            .unwrap()
            .body()
        })
    });
    group.bench_function("jason_parse_measurements", |b| {
        b.iter(|| Measurements::parse(black_box(MEASUREMENTS)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, human);
criterion_main!(benches);
