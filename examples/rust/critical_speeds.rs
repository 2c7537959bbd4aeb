//! Weave and capsize speeds of every preset bicycle, from the linear model.
//!
//! `cargo run --release -p bike-tests --example critical_speeds`

use bike_core::{LinearModel, PRESETS, Parameters, SpeedGrid, bicycles};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let speeds = "0:30:0.01".parse::<SpeedGrid>()?.speeds()?;
    println!(
        "{:<18} {:>12} {:>12}  stable speed ranges (m/s)",
        "bicycle", "weave", "capsize"
    );
    for name in PRESETS {
        let p = bicycles::resolve(name)?.parameters;
        let c = LinearModel::new(&p)?
            .eigen_sweep(&speeds)?
            .critical_speeds()?;
        let show = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.6}"));
        println!(
            "{name:<18} {:>12} {:>12}  {:?}",
            show(c.weave_speed),
            show(c.capsize_speed),
            c.stable_speed_ranges
        );
    }
    // The benchmark's published critical speeds (Meijaard et al. 2007, section 6).
    let c = LinearModel::new(&Parameters::benchmark())?
        .eigen_sweep(&speeds)?
        .critical_speeds()?;
    assert!((c.weave_speed.unwrap() - 4.29238253634111).abs() < 1e-10);
    assert!((c.capsize_speed.unwrap() - 6.02426201538837).abs() < 1e-10);
    Ok(())
}
