//! Criterion benchmarks of Yeadon's human inertia model (`bike_core::human`) on
//! BicycleParameters' rider Jason in his configuration on the Rigid bicycle: the whole body
//! (40 solids, 11 segments, the densities scaled to his measured mass) from parsed
//! measurements and joint angles, and the same from the files' text (parsing included).
//!
//! Also seating Jason on the Browser from its bench measurements (`Rider::seat_on`: the
//! posture solved, the body rebuilt in it, added to the rear frame).
//!
//! Run with `cargo bench -p bike-benches --bench human`. Goals: the whole body from parsed
//! inputs within 20 µs, seating a rider within 2 ms. The peer's time (yeadon 2.0.1's `Human`) is
//! `benches/peers/yeadon_timing.py`'s.

use bike_core::bench::BenchMeasurements;
use bike_core::human::{Configuration, Human, HumanOptions, Measurements};
use bike_core::rider::Rider;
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
    let browser = BenchMeasurements::parse(include_str!(
        "../../tests/data/bicycleparameters/measured/raw/bicycles/Browser/RawData/BrowserMeasured.txt"
    ))
    .unwrap();
    let jason = Rider::from_text(
        "Jason",
        MEASUREMENTS,
        Some(include_str!(
            "../../tests/data/yeadon/riders/JasonBrowserYeadonCFG.txt"
        )),
        &options,
    )
    .unwrap();
    group.bench_function("jason_seated_on_browser", |b| {
        b.iter(|| {
            black_box(&jason)
                .seat_on(black_box(&browser))
                .unwrap()
                .parameters
        })
    });
    group.finish();
}

criterion_group!(benches, human);
criterion_main!(benches);
