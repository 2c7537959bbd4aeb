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

/// Moore's (2012) leaning-rider bicycle (BicycleParameters' `mooreriderlean2012_browser_jason`):
/// the six eigenvalues followed over 1,001 speeds with their modes, and the critical speeds.
fn rider_lean(c: &mut Criterion) {
    use bike_core::rider_lean::{MooreRiderLean2012, RiderLeanModel};
    let model = RiderLeanModel::new(&MooreRiderLean2012::browser_jason()).unwrap();
    let speeds = "0:10:0.01".parse::<SpeedGrid>().unwrap().speeds().unwrap();
    assert_eq!(speeds.len(), 1_001);
    c.bench_function("rider_lean/state_space", |b| {
        b.iter(|| model.state_space(black_box(5.0)))
    });
    let mut group = c.benchmark_group("rider_lean");
    group.sample_size(50);
    group.bench_function("eigen_sweep_1001_speeds", |b| {
        b.iter(|| model.eigen_sweep(black_box(&speeds)).unwrap())
    });
    group.bench_function("eigen_sweep_1001_speeds_with_critical_speeds", |b| {
        b.iter(|| {
            let sweep = model.eigen_sweep(black_box(&speeds)).unwrap();
            sweep.critical_speeds().unwrap()
        })
    });
    group.finish();
}

fn dynamics(c: &mut Criterion) {
    use bike_core::{Formulation, Handlebar, NonlinearModel};
    let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
    let reduced = bike_benches::generic_state();
    let state = bike.state(&reduced).unwrap();
    let tau = bike_benches::GENERIC_TORQUES;
    c.bench_function("dynamics/newton_euler_with_contact_forces", |b| {
        b.iter(|| {
            bike.accelerations(black_box(&state), tau, Formulation::NewtonEuler)
                .unwrap()
        })
    });
    let w = [state.u[3], state.u[5], state.u[6]];
    c.bench_function("dynamics/fast_path_kane", |b| {
        b.iter(|| {
            bike.fast_accelerations(black_box(&state.q), w, tau)
                .unwrap()
        })
    });
    c.bench_function("dynamics/lagrange_by_ad", |b| {
        b.iter(|| {
            bike.accelerations(black_box(&state), tau, Formulation::Lagrange)
                .unwrap()
        })
    });
    c.bench_function(
        "dynamics/state_completion_pitch_and_dependent_speeds",
        |b| b.iter(|| bike.state(black_box(&reduced)).unwrap()),
    );
    {
        use bike_core::kinematics::{acceleration, motion, pose};
        let geo = bike.geometry();
        c.bench_function("kin/pose", |b| b.iter(|| pose(geo, black_box(&state.q))));
        let x = pose(geo, &state.q);
        c.bench_function("kin/motion", |b| {
            b.iter(|| motion(black_box(&x), black_box(&state.u)))
        });
        let m = motion(&x, &state.u);
        c.bench_function("kin/acceleration", |b| {
            b.iter(|| acceleration(geo, black_box(&x), &m, &state.u, &[0.0; 8]))
        });
    }
    c.bench_function("dynamics/energy", |b| {
        b.iter(|| bike.energy(black_box(&state)))
    });
    let mut group = c.benchmark_group("linear");
    group.sample_size(20);
    group.bench_function("linearize_newton_euler", |b| {
        b.iter(|| {
            bike.linearize(black_box(5.0), Handlebar::Forward, Formulation::NewtonEuler)
                .unwrap()
        })
    });
    group.finish();
}

fn simulate(c: &mut Criterion) {
    use bike_core::NonlinearModel;
    use bike_core::simulate::dop853::Tolerances;
    use bike_core::simulate::{Inputs, RunControl, SimOptions};
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p).unwrap();
    // IFToMM manoeuvre M2 at the peer's tolerances rtol = atol = 1e-10 (the speed goal of
    // docs/performance.md), and at the default atol = 1e-12.
    let (start, opts) = bike_benches::iftomm_m2(&p);
    let with_forces = SimOptions {
        contact_forces: true,
        ..opts
    };
    let mut group = c.benchmark_group("simulate");
    group.sample_size(20);
    group.bench_function("iftomm_4p6_20s_100hz_with_contact_forces", |b| {
        b.iter(|| {
            bike.simulate(black_box(&start), &Inputs::default(), &with_forces)
                .unwrap()
        })
    });
    group.sample_size(20);
    group.bench_function("iftomm_4p6_20s_100hz", |b| {
        b.iter(|| {
            bike.simulate(black_box(&start), &Inputs::default(), &opts)
                .unwrap()
        })
    });
    let tight = SimOptions {
        tolerances: Tolerances {
            atol: 1e-12,
            ..opts.tolerances
        },
        ..opts
    };
    group.bench_function("iftomm_4p6_20s_100hz_atol_1e-12", |b| {
        b.iter(|| {
            bike.simulate(black_box(&start), &Inputs::default(), &tight)
                .unwrap()
        })
    });
    // Plain DOP853 step control, the interpolant unchecked (what SciPy does): fewer steps,
    // samples ten times less accurate than the steps.
    let steps_only = SimOptions {
        tolerances: Tolerances {
            dense_output_control: false,
            ..opts.tolerances
        },
        ..opts
    };
    group.bench_function("iftomm_4p6_20s_100hz_step_control_only", |b| {
        b.iter(|| {
            bike.simulate(black_box(&start), &Inputs::default(), &steps_only)
                .unwrap()
        })
    });
    // The same runs with the samples recorded on the second core, pipelined with the
    // integration (what `bike sim` does); the last is `bike sim`'s own run (default
    // tolerances, atol = 1e-12, with contact forces).
    let threaded = RunControl {
        sample_thread: true,
        ..Default::default()
    };
    let cli = SimOptions {
        duration: 20.0,
        ..Default::default()
    };
    for (name, opts) in [
        ("iftomm_4p6_20s_100hz_sample_thread", &opts),
        (
            "iftomm_4p6_20s_100hz_with_contact_forces_sample_thread",
            &with_forces,
        ),
        ("bike_sim_4p6_20s_sample_thread", &cli),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                bike.simulate_with(black_box(&start), &Inputs::default(), opts, &threaded)
                    .unwrap()
            })
        });
    }
    group.finish();
}

fn sweeps(c: &mut Criterion) {
    use bike_core::sweep::{SweepAxis, sweep};
    let p = Parameters::benchmark();
    let coarse = "0:10:0.1".parse::<SpeedGrid>().unwrap().speeds().unwrap();
    let fine = "0:10:0.01".parse::<SpeedGrid>().unwrap().speeds().unwrap();
    let trail: SweepAxis = "c=0:0.199:0.001".parse().unwrap();
    let tilt: SweepAxis = "lam=0.1:0.498:0.002".parse().unwrap();
    assert_eq!((trail.values.len(), tilt.values.len()), (200, 200));
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    // 200 x 200 bicycles, critical speeds and stable ranges (both cores).
    group.bench_function("2d_200x200_critical_speeds", |b| {
        b.iter(|| {
            sweep(
                &p,
                &[trail.clone(), tilt.clone()],
                black_box(&coarse),
                None,
                None,
            )
            .unwrap()
        })
    });
    // 1,000 bicycles, eigenvalues at 1,001 speeds each.
    let wheelbase: SweepAxis = "w=0.8:1.2995:0.0005".parse().unwrap();
    assert_eq!(wheelbase.values.len(), 1000);
    group.bench_function("1d_1000x1001_speeds", |b| {
        b.iter(|| {
            sweep(
                &p,
                std::slice::from_ref(&wheelbase),
                black_box(&fine),
                None,
                None,
            )
            .unwrap()
        })
    });
    group.finish();
}

/// Hands-free steady turns: every family of the benchmark with stability at >= 500 points
/// per family (goal: under 1 s on one core; the family search is single-threaded).
fn steady(c: &mut Criterion) {
    use bike_core::steady::{FamilyOptions, SteadyTurns};
    let turns = SteadyTurns::new(&bike_core::Parameters::benchmark()).unwrap();
    let options = FamilyOptions::default();
    let mut group = c.benchmark_group("steady");
    group.sample_size(10);
    group.bench_function("families_benchmark", |b| {
        b.iter(|| {
            let f = turns.families(black_box(&options)).unwrap();
            assert!(f.len() == 3 && f.iter().all(|f| f.points.len() >= 500));
            f
        })
    });
    let row2 = [-0.3470328386, -0.4049333918];
    group.bench_function("solve_table2_no2", |b| {
        b.iter(|| turns.solve(black_box(-2.2588798195), row2).unwrap())
    });
    group.finish();
}

/// Basins of straight running at 5 m/s with 20 s horizons: a 20 x 20 grid of lean and lean
/// rate (the 100 x 100 basin of the goal, under 10 s on 2 cores, is 25 times as many runs;
/// `bike basin` times it whole) and one recovering run.
fn basins(c: &mut Criterion) {
    use bike_core::NonlinearModel;
    use bike_core::basin::{BasinOptions, Perturbation, basin};
    let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
    let grid = |lo: f64, hi: f64| -> Vec<f64> {
        (0..20).map(|i| lo + (hi - lo) * i as f64 / 19.0).collect()
    };
    let vary = [
        (Perturbation::Lean, grid(-0.35, 0.35)),
        (Perturbation::LeanRate, grid(-3.0, 3.0)),
    ];
    let opts = BasinOptions::default();
    let mut group = c.benchmark_group("basin");
    group.sample_size(10);
    group.bench_function("benchmark_5ms_20x20_20s_32_rays", |b| {
        b.iter(|| basin(&bike, 5.0, black_box(&vary), &opts, None, None).unwrap())
    });
    group.bench_function("one_recovering_run_lean_rate_0p5", |b| {
        b.iter(|| {
            let o = bike
                .perturbed_run(
                    5.0,
                    &[(Perturbation::LeanRate, black_box(0.5))],
                    &opts,
                    None,
                )
                .unwrap();
            assert!(o.recovered);
        })
    });
    group.finish();
}

/// The Hopf point at the weave speed with its first Lyapunov coefficient, and a branch of
/// periodic weave motions from it with Floquet multipliers: 10 on energy levels, and the
/// goal's 100 by pseudo-arclength (under 1 s on one core).
fn orbits(c: &mut Criterion) {
    use bike_core::Handlebar;
    use bike_core::NonlinearModel;
    use bike_core::periodic::{BranchOptions, CollocationOptions};
    let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
    let mut group = c.benchmark_group("orbits");
    group.sample_size(10);
    group.bench_function("weave_hopf_first_lyapunov_coefficient", |b| {
        b.iter(|| bike.weave_hopf(black_box(Handlebar::Forward)).unwrap())
    });
    let hopf = bike.weave_hopf(Handlebar::Forward).unwrap();
    let opts = CollocationOptions::default();
    group.bench_function("branch_10_orbits_step_0p02_floquet", |b| {
        b.iter(|| {
            let o = bike
                .weave_orbits(&hopf, black_box(10), 0.02, &opts)
                .unwrap();
            assert_eq!(o.len(), 10);
            o
        })
    });
    // The goal's branch: 100 orbits by pseudo-arclength, round the energy folds, with
    // their Floquet multipliers; then the same with its 10 notable points located.
    let branch = BranchOptions {
        max_orbits: 100,
        locate_points: false,
        ..BranchOptions::default()
    };
    group.bench_function("branch_100_orbits_arclength_floquet", |b| {
        b.iter(|| {
            let o = bike.orbit_branch(&hopf, black_box(&branch)).unwrap();
            assert_eq!(o.orbits.len(), 100);
            o
        })
    });
    let located = BranchOptions {
        locate_points: true,
        ..branch
    };
    group.bench_function("branch_100_orbits_arclength_points_located", |b| {
        b.iter(|| {
            let o = bike.orbit_branch(&hopf, black_box(&located)).unwrap();
            assert!(o.points.iter().all(|p| p.located));
            o
        })
    });
    group.finish();
}

fn manoeuvres(c: &mut Criterion) {
    use bike_core::NonlinearModel;
    use bike_core::control::GainSchedule;
    use bike_core::optimal::{
        Manoeuvre, ManoeuvreObjective, Path, SolverOptions, lane_change, lane_change_with,
        path_following,
    };
    use bike_core::simulate::{Cruise, Feedback, Inputs, SimOptions};
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p).unwrap();
    let mut group = c.benchmark_group("manoeuvres");
    group.sample_size(10);
    // The lane change of the peers' published example: 5 m/s, 1 m over 18 m, 180 nodes.
    group.bench_function("lane_change_180_nodes", |b| {
        b.iter(|| {
            let s = lane_change(
                &bike,
                5.0,
                1.0,
                black_box(18.0),
                180,
                &SolverOptions::default(),
            )
            .unwrap();
            assert!(s.converged());
            s
        })
    });
    // The least-time lane change (drive torque, both torques bounded: the interior point).
    let fastest = Manoeuvre::new(ManoeuvreObjective::Time, 5.0, 180);
    group.bench_function("lane_change_least_time_180_nodes", |b| {
        b.iter(|| {
            let s = lane_change_with(
                &bike,
                1.0,
                black_box(18.0),
                &fastest,
                &SolverOptions::default(),
            )
            .unwrap();
            assert!(s.converged());
            s
        })
    });
    // Following a 12 m arc from upright (the tracking objective, a path parameter per node).
    let arc: Vec<(f64, f64)> = (0..60)
        .map(|k| {
            let a = k as f64 * 0.03;
            (12.0 * a.sin(), 12.0 * (1.0 - a.cos()))
        })
        .collect();
    let arc = Path::new(&arc).unwrap();
    let tracking = Manoeuvre::new(ManoeuvreObjective::Tracking, 5.0, 180);
    group.bench_function("path_following_arc_180_nodes", |b| {
        b.iter(|| {
            let s = path_following(&bike, black_box(&arc), &tracking, &SolverOptions::default())
                .unwrap();
            assert!(s.converged());
            s
        })
    });
    // The same 180-node lane change NLP solved by ripopt (a pure-Rust IPOPT-style interior
    // point, faer's sparse solver), for comparison, with its agreement printed.
    {
        use bike_core::optimal::{Nlp, NoRunningCost, lane_change_problem};
        let effort = Manoeuvre::new(ManoeuvreObjective::Effort, 5.0, 180);
        let (system, problem) = lane_change_problem(&bike, 1.0, 18.0, &effort).unwrap();
        let ours = lane_change(&bike, 5.0, 1.0, 18.0, 180, &SolverOptions::default()).unwrap();
        let options = ripopt::SolverOptions {
            tol: 1e-8,
            print_level: 0,
            ..Default::default()
        };
        let solve = || {
            let nlp = RipoptLaneChange {
                nlp: Nlp::new(&system, &NoRunningCost, &problem).unwrap(),
            };
            ripopt::solve(&nlp, &options)
        };
        let first = solve();
        let agreement = (first.objective - ours.objective).abs() / ours.objective;
        eprintln!(
            "ripopt: {:?} after {} iterations, objective {:.10} (ours {:.10}, relative {agreement:.1e})",
            first.status, first.iterations, first.objective, ours.objective
        );
        group.bench_function("lane_change_180_nodes_ripopt", |b| b.iter(solve));
    }
    let schedule = GainSchedule::riding_support(&bike_core::LinearModel::new(&p).unwrap()).unwrap();
    let inputs = Inputs {
        feedback: Some(Feedback::Scheduled(schedule)),
        cruise: Some(Cruise::new(5.0)),
        ..Default::default()
    };
    let start = bike_core::ReducedState {
        lean: 0.05,
        ..bike_core::ReducedState::rolling(1.0, p.rR)
    };
    let opts = SimOptions {
        duration: 20.0,
        ..Default::default()
    };
    group.bench_function("riding_support_ride_1_to_5_ms_20s", |b| {
        b.iter(|| bike.simulate(black_box(&start), &inputs, &opts).unwrap())
    });
    group.finish();
}

criterion_group!(
    benches, linear, eigen, rider_lean, dynamics, simulate, sweeps, steady, basins, orbits,
    manoeuvres
);
criterion_main!(benches);

/// The collocation NLP of bike-core handed to ripopt (`NlpProblem`, IPOPT's interface).
struct RipoptLaneChange<'a> {
    nlp: bike_core::optimal::Nlp<
        'a,
        bike_core::optimal::SteerControlled<'a>,
        bike_core::optimal::NoRunningCost,
    >,
}

impl ripopt::NlpProblem for RipoptLaneChange<'_> {
    fn num_variables(&self) -> usize {
        self.nlp.sizes().0
    }
    fn num_constraints(&self) -> usize {
        self.nlp.sizes().1
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64]) {
        let (lo, hi) = self.nlp.bounds();
        x_l.copy_from_slice(&lo);
        x_u.copy_from_slice(&hi);
    }
    fn constraint_bounds(&self, g_l: &mut [f64], g_u: &mut [f64]) {
        g_l.fill(0.0);
        g_u.fill(0.0);
    }
    fn initial_point(&self, x0: &mut [f64]) {
        x0.copy_from_slice(&self.nlp.start());
    }
    fn objective(&self, x: &[f64], _new_x: bool, obj: &mut f64) -> bool {
        self.nlp.objective(x).map(|v| *obj = v).is_ok()
    }
    fn gradient(&self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> bool {
        self.nlp
            .gradient(x)
            .map(|g| grad.copy_from_slice(&g))
            .is_ok()
    }
    fn constraints(&self, x: &[f64], _new_x: bool, g: &mut [f64]) -> bool {
        self.nlp
            .constraints(x)
            .map(|c| g.copy_from_slice(&c))
            .is_ok()
    }
    fn jacobian_structure(&self) -> (Vec<usize>, Vec<usize>) {
        let z = self.nlp.start();
        let j = self.nlp.jacobian(&z).unwrap();
        (
            j.iter().map(|e| e.row).collect(),
            j.iter().map(|e| e.column).collect(),
        )
    }
    fn jacobian_values(&self, x: &[f64], _new_x: bool, vals: &mut [f64]) -> bool {
        match self.nlp.jacobian(x) {
            Ok(j) => {
                for (v, e) in vals.iter_mut().zip(j) {
                    *v = e.value;
                }
                true
            }
            Err(_) => false,
        }
    }
    fn hessian_structure(&self) -> (Vec<usize>, Vec<usize>) {
        let z = self.nlp.start();
        let lambda = vec![0.0; self.nlp.sizes().1];
        let h = self.nlp.hessian(&z, 1.0, &lambda).unwrap();
        (
            h.iter().map(|e| e.row).collect(),
            h.iter().map(|e| e.column).collect(),
        )
    }
    fn hessian_values(
        &self,
        x: &[f64],
        _new_x: bool,
        obj_factor: f64,
        lambda: &[f64],
        vals: &mut [f64],
    ) -> bool {
        match self.nlp.hessian(x, obj_factor, lambda) {
            Ok(h) => {
                for (v, e) in vals.iter_mut().zip(h) {
                    *v = e.value;
                }
                true
            }
            Err(_) => false,
        }
    }
}
