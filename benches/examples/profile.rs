//! One workload of the criterion benches, run once, for instruction counts under callgrind
//! (timings drift on a shared machine; counts do not):
//!
//! ```sh
//! cargo build --release -p bike-benches --example profile
//! valgrind --tool=callgrind target/release/examples/profile m2
//! ```
//!
//! Workloads:
//! - `m2`: IFToMM M2, 20 s at rtol = atol = 1e-10, 100 Hz; `m2-forces`: the same with
//!   contact forces at the samples (`RATE=1` samples the M2 runs at 1 Hz instead of 100 Hz:
//!   the difference is what the samples cost; `SAMPLE_THREAD=1` records them on a second
//!   thread, `RunControl::sample_thread`);
//! - `lane-change`: the 180-node least-effort lane change (`RAYON_NUM_THREADS=1` for one
//!   core); `node`: one node's derivatives of its system, 1,000 times each, timed;
//! - `kane`: Kane's equations at one state, 100,000 times;
//! - `eigen`: 10,001 speeds with critical speeds;
//! - `sweep`: 200 × 200 bicycles, critical speeds on the coarse grid;
//! - `orbits`: 100 periodic weave orbits by pseudo-arclength from the Hopf point, with
//!   Floquet multipliers (`COUNT=n` for n orbits, `LOCATE=1` to locate the notable points).

use bike_core::simulate::{Inputs, RunControl, SimOptions};
use bike_core::{LinearModel, NonlinearModel, Parameters, SpeedGrid};
use std::hint::black_box;

fn m2(contact_forces: bool) {
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p).expect("the benchmark");
    let (start, opts) = bike_benches::iftomm_m2(&p);
    let rate = std::env::var("RATE").ok().and_then(|r| r.parse().ok());
    let opts = SimOptions {
        rate: rate.unwrap_or(opts.rate),
        contact_forces,
        ..opts
    };
    let control = RunControl {
        sample_thread: std::env::var_os("SAMPLE_THREAD").is_some(),
        ..Default::default()
    };
    let run = bike
        .simulate_with(&start, &Inputs::default(), &opts, &control)
        .expect("M2 runs");
    eprintln!(
        "{} steps, {} rejected, {} evaluations, energy drift {:.1e}",
        run.steps, run.rejected_steps, run.evaluations, run.energy_drift
    );
}

fn main() {
    let p = Parameters::benchmark();
    match std::env::args().nth(1).as_deref() {
        Some("m2") => m2(false),
        Some("m2-forces") => m2(true),
        Some("lane-change") => {
            // The 180-node least-effort lane change of the criterion bench, once.
            use bike_core::optimal::{SolverOptions, lane_change};
            let bike = NonlinearModel::new(&p).unwrap();
            let s = lane_change(&bike, 5.0, 1.0, 18.0, 180, &SolverOptions::default()).unwrap();
            eprintln!("{} iterations, objective {:.10}", s.iterations, s.objective);
        }
        Some("node") => {
            // One node's derivatives, 1,000 times each: the structured ones the solver uses
            // and the plain ones (dual numbers along every variable).
            use bike_core::optimal::{ControlSystem, SteerControlled, node_hessian, node_jacobian};
            let bike = NonlinearModel::new(&p).unwrap();
            let sys = SteerControlled::new(&bike);
            let z = [0.3, 0.1, 0.05, 0.02, -0.01, 0.1, 0.2, -16.0, 0.4];
            let mu = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8];
            let lin = sys.linearization(&z).unwrap();
            let mut sum = 0.0;
            let mut time = |name: &str, f: &mut dyn FnMut() -> f64| {
                let t0 = std::time::Instant::now();
                for _ in 0..1000 {
                    sum += f();
                }
                eprintln!("{name}: {:.1} us", t0.elapsed().as_secs_f64() * 1e3);
            };
            time("rates", &mut || {
                sys.rates(black_box(&z[..8]), &z[8..]).unwrap()[5]
            });
            time("linearization", &mut || {
                sys.linearization(black_box(&z)).unwrap().jacobian[3]
            });
            time("weighted_hessian", &mut || {
                sys.weighted_hessian(black_box(&z), &mu, &lin).unwrap()[30]
            });
            time("node_jacobian (plain)", &mut || {
                node_jacobian(&sys, black_box(&z)).unwrap().jacobian[3]
            });
            time("node_hessian (plain)", &mut || {
                node_hessian(&sys, black_box(&z), &mu).unwrap()[30]
            });
            eprintln!("{sum}");
        }
        Some("kane") => {
            // Kane's equations at one generic state, 100,000 times (pose included, pitch given).
            let bike = NonlinearModel::new(&p).unwrap();
            let s = bike.state(&bike_benches::generic_state()).unwrap();
            let w = [s.u[3], s.u[5], s.u[6]];
            let tau = bike_benches::GENERIC_TORQUES;
            let mut sum = 0.0;
            for _ in 0..100_000 {
                let q = black_box(s.q);
                sum += bike.fast_accelerations(&q, w, tau).unwrap().1[3];
            }
            eprintln!("{sum}");
        }
        Some("eigen") => {
            let speeds = "0:10:0.001".parse::<SpeedGrid>().unwrap().speeds().unwrap();
            let model = LinearModel::new(&p).unwrap();
            let c = model
                .eigen_sweep(&speeds)
                .unwrap()
                .critical_speeds()
                .unwrap();
            eprintln!("weave speed {:?}", c.weave_speed);
        }
        Some("sweep") => {
            use bike_core::sweep::{SweepAxis, sweep};
            let coarse = "0:10:0.1".parse::<SpeedGrid>().unwrap().speeds().unwrap();
            let trail: SweepAxis = "c=0:0.199:0.001".parse().unwrap();
            let tilt: SweepAxis = "lam=0.1:0.498:0.002".parse().unwrap();
            let s = sweep(&p, &[trail, tilt], &coarse, None, None).unwrap();
            eprintln!("{} points", s.points.len());
        }
        Some("orbits") => {
            // The branch of the criterion bench: 100 orbits by pseudo-arclength from the
            // Hopf point, with Floquet multipliers (`COUNT` orbits instead).
            use bike_core::Handlebar;
            use bike_core::periodic::BranchOptions;
            let count = std::env::var("COUNT").ok().and_then(|c| c.parse().ok());
            let bike = NonlinearModel::new(&p).unwrap();
            let hopf = bike.weave_hopf(Handlebar::Forward).unwrap();
            let opts = BranchOptions {
                max_orbits: count.unwrap_or(100),
                locate_points: std::env::var("LOCATE").is_ok(),
                ..BranchOptions::default()
            };
            let start = std::time::Instant::now();
            let branch = bike.orbit_branch(&hopf, &opts).unwrap();
            let iterations: usize = branch.orbits.iter().map(|o| o.iterations).sum();
            eprintln!(
                "{} orbits, {iterations} Newton iterations, {} points, {:.3} s",
                branch.orbits.len(),
                branch.points.len(),
                start.elapsed().as_secs_f64()
            );
        }
        other => {
            eprintln!(
                "unknown workload {other:?}: m2, m2-forces, lane-change, node, kane, eigen, \
                 sweep or orbits"
            );
            std::process::exit(2);
        }
    }
}
