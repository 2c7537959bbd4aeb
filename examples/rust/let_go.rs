//! Let the benchmark bicycle go at 4.6 m/s with a lean rate of 0.5 rad/s (IFToMM manoeuvre
//! M2) and compare the nonlinear run with the linear model's.
//!
//! `cargo run --release -p bike-tests --example let_go`

use bike_core::simulate::{Inputs, SimOptions};
use bike_core::{NonlinearModel, Parameters, ReducedState};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p)?;
    let start = ReducedState {
        lean_rate: 0.5,
        ..ReducedState::rolling(4.6, p.rR)
    };
    let opts = SimOptions {
        duration: 20.0,
        ..Default::default()
    };
    let run = bike.simulate(&start, &Inputs::default(), &opts)?;
    println!(
        "{:?} at {} s after {} steps; energy drift {:.1e}, constraint residual {:.1e}",
        run.end_reason, run.end_time, run.steps, run.energy_drift, run.max_constraint_residual
    );
    println!("  t (s)   lean (deg)  steer (deg)");
    for k in (0..run.time.len()).step_by(200) {
        println!(
            "{:7.2} {:12.4} {:12.4}",
            run.time[k],
            run.q[k][3].to_degrees(),
            run.q[k][5].to_degrees()
        );
    }
    // Inside the stable speed range (4.29 to 6.02 m/s) the disturbance dies out.
    let last = run.q.last().unwrap();
    assert!(last[3].abs() < 0.01 && run.energy_drift < 1e-10);
    Ok(())
}
