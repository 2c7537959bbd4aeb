//! Criterion benchmarks of the uncertainty of a measured bicycle: BicycleParameters' bench
//! measurements of the Browser (`<Name>Measured.txt`) read into the 26 parameters and their
//! exact Jacobian, the first-order σ of its critical speeds, and Monte Carlo.
//!
//! Run with `cargo bench -p bike-benches --bench uncertainty`: under a minute on an idle
//! two-core machine, most of it the eleven Monte Carlo runs (criterion's least sample size,
//! 10, and a warm-up).
//! Goals (docs/performance.md): the first-order σ of both critical speeds within 1 ms, Monte
//! Carlo of 10,000 samples over 1,001 speeds within 1 s on two cores.

use bike_core::uncertainty::MonteCarloOptions;
use bike_core::{LinearModel, SpeedGrid, bicycles};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

/// BicycleParameters' bench measurement file of the Browser.
const BROWSER: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../tests/data/bicycleparameters/measured/raw/bicycles/Browser/RawData/BrowserMeasured.txt"
);

/// 0 to 10 m/s by 0.01: 1,001 speeds.
fn speeds() -> Vec<f64> {
    let speeds = "0:10:0.01".parse::<SpeedGrid>().unwrap().speeds().unwrap();
    assert_eq!(speeds.len(), 1001);
    speeds
}

fn uncertainty(c: &mut Criterion) {
    let speeds = speeds();
    let bike = bicycles::read(BROWSER).unwrap();
    let p = bike.parameters.clone();
    let u = bike.uncertainty.clone().expect("a measured file carries σ");
    let sweep = LinearModel::new(&p).unwrap().eigen_sweep(&speeds).unwrap();
    let critical = sweep.critical_speeds().unwrap();
    assert!(critical.weave_speed.is_some() && critical.capsize_speed.is_some());

    let mut group = c.benchmark_group("uncertainty");
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(3));
    // (c) The file read and parsed, the 26 parameters and their Jacobian with respect to the
    // bench measurements (one dual-number pass per uncertain measurement).
    group.bench_function("load_measured_browser", |b| {
        b.iter(|| bicycles::read(black_box(BROWSER)).unwrap())
    });
    // (a) First-order σ of the weave and capsize speeds of the loaded bicycle, its critical
    // speeds already found (the implicit function theorem on exact derivatives).
    group.bench_function("critical_speed_sigmas_browser", |b| {
        b.iter(|| u.critical_speed_sigmas(black_box(&p), &critical).unwrap())
    });
    // (a') The whole path: the file, the parameters and the Jacobian, the sweep over 1,001
    // speeds with the critical speeds, and their σ.
    group.bench_function("browser_file_to_critical_speed_sigmas", |b| {
        b.iter(|| {
            let bike = bicycles::read(black_box(BROWSER)).unwrap();
            let u = bike.uncertainty.as_ref().unwrap();
            let critical = LinearModel::new(&bike.parameters)
                .unwrap()
                .eigen_sweep(&speeds)
                .unwrap()
                .critical_speeds()
                .unwrap();
            u.critical_speed_sigmas(&bike.parameters, &critical)
                .unwrap()
        })
    });
    // (b) Monte Carlo: 10,000 samples, each sample's parameters recomputed from its drawn
    // measurements, its eigenvalues at the 1,001 speeds and its critical speeds (both cores).
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(10));
    let options = MonteCarloOptions {
        samples: 10_000,
        seed: 0,
    };
    group.bench_function("monte_carlo_10000x1001_browser", |b| {
        b.iter(|| {
            u.monte_carlo(black_box(&p), &sweep, &critical, &options)
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, uncertainty);
criterion_main!(benches);
