//! Basins of attraction of straight running, checked against direct simulations (without
//! the early ends), the mirror symmetry of the bicycle, refinement of the grid, and the
//! linear verdict at speeds where straight running is unstable.

use bike_core::basin::{BasinEnd, BasinOptions, Perturbation, basin, disturbance_tolerance};
use bike_core::kinematics::coordinate::{LEAN, STEER};
use bike_core::simulate::{Inputs, SimOptions, SimulationEnd};
use bike_core::{NonlinearModel, Parameters, ReducedState};

fn benchmark() -> NonlinearModel {
    NonlinearModel::new(&Parameters::benchmark()).unwrap()
}

/// The largest |lean|, |steer|, |lean rate|, |steer rate| over the last second of a plain
/// 20 s run from the perturbation (no early end), or infinity where it fell or failed.
fn left_at_the_end(bike: &NonlinearModel, speed: f64, p: &[(Perturbation, f64)]) -> f64 {
    let mut s = ReducedState::rolling(speed, Parameters::benchmark().rR);
    for &(k, x) in p {
        k.apply(&mut s, x);
    }
    let opts = SimOptions {
        duration: 20.0,
        rate: 20.0,
        ..SimOptions::default()
    };
    let Ok(run) = bike.simulate(&s, &Inputs::default(), &opts) else {
        return f64::INFINITY;
    };
    if run.end_time < 20.0 {
        return f64::INFINITY;
    }
    let n = run.time.len();
    (n - 21..n)
        .map(|i| {
            let (q, u) = (run.q[i], run.u[i]);
            q[LEAN]
                .abs()
                .max(q[STEER].abs())
                .max(u[LEAN].abs())
                .max(u[STEER].abs())
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_refined_boundary_straddles_recovery_under_direct_simulation() {
    let bike = benchmark();
    let opts = BasinOptions {
        rays: 8,
        bisections: 8,
        ..BasinOptions::default()
    };
    let lean: Vec<f64> = (-5..=5).map(|i| i as f64 * 0.07).collect();
    let rate: Vec<f64> = (-5..=5).map(|i| i as f64 * 0.6).collect();
    let vary = [(Perturbation::Lean, lean), (Perturbation::LeanRate, rate)];
    let b = basin(&bike, 5.0, &vary, &opts, None, None).unwrap();
    let tolerance = opts.recovery.tolerance;
    assert_eq!(b.points.len(), 121);
    assert!(
        b.boundary.len() >= 6,
        "{} boundary points",
        b.boundary.len()
    );
    for e in &b.boundary {
        let at = |v: &[f64]| [(Perturbation::Lean, v[0]), (Perturbation::LeanRate, v[1])];
        // Recovered: over the last second of the plain 20 s run the motion is inside the
        // tolerance (it settled there and keeps decaying at the linear model's rates); not
        // recovered: it is outside it, or fell.
        let inside = left_at_the_end(&bike, 5.0, &at(&e.inside));
        let outside = left_at_the_end(&bike, 5.0, &at(&e.outside));
        assert!(inside < tolerance, "inside {:?}: {inside}", e.inside);
        assert!(outside > tolerance, "outside {:?}: {outside}", e.outside);
    }
    // Grid points agree with direct simulation too.
    for p in b.points.iter().step_by(7) {
        let left = left_at_the_end(
            &bike,
            5.0,
            &[
                (Perturbation::Lean, p.values[0]),
                (Perturbation::LeanRate, p.values[1]),
            ],
        );
        assert_eq!(
            p.outcome.recovered,
            left < tolerance,
            "{:?}: {left}",
            p.values
        );
    }
}

/// Every point of a 20 x 20 basin (5 m/s, lean ±0.35 rad, lean rate ±3 rad/s, the region
/// where runs fall and lift wheels between the 20 Hz samples) ends as a direct simulation
/// from the same state with the same options ends (what `bike sim` runs): a fall, a wheel
/// lift, a loss of contact or a failure at the same time to the bit (the two follow the same
/// steps up to the end), and a recovery, a periodic motion or the time limit where the
/// direct run reaches its end time. No point fails.
#[test]
fn the_basin_ends_every_run_as_a_direct_simulation_does() {
    let bike = benchmark();
    let opts = BasinOptions {
        rays: 2,
        bisections: 1,
        ..BasinOptions::default()
    };
    let axis = |half: f64| -> Vec<f64> {
        (0..20)
            .map(|i| -half + 2.0 * half * i as f64 / 19.0)
            .collect()
    };
    let vary = [
        (Perturbation::Lean, axis(0.35)),
        (Perturbation::LeanRate, axis(3.0)),
    ];
    let b = basin(&bike, 5.0, &vary, &opts, None, None).unwrap();
    assert_eq!(b.points.len(), 400);
    let sim = opts.simulation();
    let mut ends = std::collections::BTreeMap::new();
    for p in &b.points {
        let mut s = ReducedState::rolling(5.0, Parameters::benchmark().rR);
        Perturbation::Lean.apply(&mut s, p.values[0]);
        Perturbation::LeanRate.apply(&mut s, p.values[1]);
        let run = bike.simulate(&s, &Inputs::default(), &sim).unwrap();
        let o = &p.outcome;
        *ends.entry(o.end_reason.as_str()).or_insert(0) += 1;
        let direct = match run.end_reason {
            SimulationEnd::Fell => Some(BasinEnd::Fell),
            SimulationEnd::WheelLift => Some(BasinEnd::WheelLift),
            SimulationEnd::NoContact => Some(BasinEnd::NoContact),
            SimulationEnd::EndTime => None,
            e => {
                assert!(e.is_numerical_failure(), "{e:?}");
                Some(BasinEnd::Failed)
            }
        };
        match direct {
            Some(end) => {
                assert_eq!(o.end_reason, end, "{:?}", p.values);
                assert_eq!(o.end_time, run.end_time, "{:?}", p.values);
            }
            None => assert!(
                matches!(
                    o.end_reason,
                    BasinEnd::Recovered | BasinEnd::Periodic | BasinEnd::TimeLimit
                ),
                "{:?} {:?}",
                p.values,
                o
            ),
        }
        assert_ne!(
            o.end_reason,
            BasinEnd::Failed,
            "{:?} {:?}",
            p.values,
            o.detail
        );
    }
    // Both kinds of ends occur, so the comparison compares something.
    assert!(ends.get("wheel_lift").is_some_and(|&n| n > 10), "{ends:?}");
    assert!(ends.get("recovered").is_some_and(|&n| n > 10), "{ends:?}");
}

/// A recovery is a threshold located like an event: a run recovers `settle_time` after the
/// deviation (the largest of |lean|, |steer|, |lean rate|, |steer rate|) last entered the
/// tolerance band. Checked on direct runs from the same state with the same options: one
/// that ends at that entry time ends with the deviation at the tolerance (to 1e-7, the
/// interpolant's error at rtol 1e-8 against a step's own end state), and one sampled at
/// 1 kHz up to the recovery stays inside the band from the entry on, having been outside
/// just before it (the entry is the last crossing).
#[test]
fn a_recovery_is_located_where_the_motion_enters_the_band() {
    let bike = benchmark();
    let opts = BasinOptions::default();
    for (speed, rate) in [(5.0, 0.5), (5.0, -1.5), (5.5, 0.5)] {
        let push = [(Perturbation::LeanRate, rate)];
        let o = bike.perturbed_run(speed, &push, &opts, None).unwrap();
        assert_eq!(o.end_reason, BasinEnd::Recovered);
        let entry = o.end_time - opts.recovery.settle_time;
        let mut s = ReducedState::rolling(speed, Parameters::benchmark().rR);
        Perturbation::LeanRate.apply(&mut s, rate);
        let run = |duration: f64, rate: f64| {
            let sim = SimOptions {
                duration,
                rate,
                contact_forces: false,
                ..opts.simulation()
            };
            bike.simulate(&s, &Inputs::default(), &sim).unwrap()
        };
        let deviation = |q: &[f64; 8], u: &[f64; 8]| {
            q[LEAN]
                .abs()
                .max(q[STEER].abs())
                .max(u[LEAN].abs())
                .max(u[STEER].abs())
        };
        let at_entry = run(entry, 10.0);
        assert_eq!(*at_entry.time.last().unwrap(), entry);
        let d = deviation(at_entry.q.last().unwrap(), at_entry.u.last().unwrap());
        assert!(
            (d - opts.recovery.tolerance).abs() < 1e-7,
            "{d} at {entry} s"
        );
        let dense = run(o.end_time, 1000.0);
        for (k, &t) in dense.time.iter().enumerate() {
            let d = deviation(&dense.q[k], &dense.u[k]);
            if t > entry + 1e-3 {
                assert!(
                    d < opts.recovery.tolerance,
                    "{d} at {t} s (entry {entry} s)"
                );
            }
        }
        let before = dense.time.iter().rposition(|&t| t < entry - 1e-3).unwrap();
        let d = deviation(&dense.q[before], &dense.u[before]);
        assert!(
            d > opts.recovery.tolerance,
            "{d} before the entry at {entry} s"
        );
    }
}

#[test]
fn the_basin_has_the_mirror_symmetry_of_the_bicycle() {
    // Lean and steer and their rates change sign together under the mirror image: the
    // outcome at (phi, phi_dot) is that at (-phi, -phi_dot), and the end times are equal.
    let bike = benchmark();
    let opts = BasinOptions {
        rays: 0,
        ..BasinOptions::default()
    };
    let lean: Vec<f64> = (-3..=3).map(|i| i as f64 * 0.07).collect();
    let rate: Vec<f64> = (-3..=3).map(|i| i as f64 * 0.7).collect();
    let vary = [(Perturbation::Lean, lean), (Perturbation::LeanRate, rate)];
    let b = basin(&bike, 5.5, &vary, &opts, None, None).unwrap();
    let n = b.points.len();
    for i in 0..n {
        let (a, m) = (&b.points[i], &b.points[n - 1 - i]);
        assert_eq!(a.values[0], -m.values[0]);
        assert_eq!(a.outcome.end_reason, m.outcome.end_reason, "{:?}", a.values);
        let (ta, tm) = (a.outcome.end_time, m.outcome.end_time);
        assert!((ta - tm).abs() <= 0.06, "{:?}: {ta} vs {tm}", a.values);
    }
    assert!(b.points.iter().any(|p| p.outcome.recovered));
    assert!(b.points.iter().any(|p| !p.outcome.recovered));
}

#[test]
fn the_boundary_converges_as_the_grid_is_refined() {
    // In 1-D the crossing along each ray is bisected to 2^-12 of the ray: a grid twice as
    // fine brackets the same crossing.
    let bike = benchmark();
    let opts = BasinOptions::default();
    let grid = |step: f64| {
        let n = (3.0 / step).round() as i64;
        let values: Vec<f64> = (-n..=n).map(|i| i as f64 * step).collect();
        let b = basin(
            &bike,
            5.0,
            &[(Perturbation::LeanRate, values)],
            &opts,
            None,
            None,
        )
        .unwrap();
        let mut ends: Vec<f64> = b.boundary.iter().map(|e| e.values[0]).collect();
        ends.sort_by(f64::total_cmp);
        ends
    };
    let (coarse, fine) = (grid(0.5), grid(0.25));
    assert_eq!(coarse.len(), 2);
    assert_eq!(fine.len(), 2);
    for (c, f) in coarse.iter().zip(&fine) {
        assert!((c - f).abs() < 2e-3, "{c} vs {f}");
    }
    // Mirror symmetry again: the two ends are opposite.
    assert!((coarse[0] + coarse[1]).abs() < 1e-9);
}

#[test]
fn the_linear_verdict_holds_for_small_perturbations() {
    // Inside the stable speed range (4.29 to 6.02 m/s) a small push dies out; below the
    // weave speed the weave grows and nothing recovers; above the capsize speed the slow
    // capsize divergence keeps it from recovering. At 8 m/s the motion stays within the
    // tolerance from about 1 s to 9 s while the capsize mode grows: it is the linear verdict
    // at the run's speed that keeps it from counting as recovered.
    let bike = benchmark();
    let opts = BasinOptions::default();
    let push = [(Perturbation::LeanRate, 0.05)];
    for (speed, recovers) in [(3.5, false), (4.6, true), (5.5, true), (8.0, false)] {
        let o = bike.perturbed_run(speed, &push, &opts, None).unwrap();
        assert_eq!(o.recovered, recovers, "{speed} m/s: {o:?}");
    }
    let t = disturbance_tolerance(
        &bike,
        &[3.5, 5.0],
        Perturbation::LeanRate,
        2.0,
        &BasinOptions {
            bisections: 8,
            ..opts
        },
        None,
    )
    .unwrap();
    assert_eq!(t[0].0, 0.0);
    // The 1-D basin's boundary at 5 m/s is the tolerance in that direction.
    let (lo, hi) = (t[1].0, t[1].1.unwrap());
    assert!(lo > 1.0 && hi - lo <= 2.0 / 256.0 + 1e-12, "{lo} {hi}");
    let o = bike
        .perturbed_run(5.0, &[(Perturbation::LeanRate, lo)], &opts, None)
        .unwrap();
    assert_eq!(o.end_reason, BasinEnd::Recovered);
}

#[test]
fn bad_requests_are_refused() {
    let bike = benchmark();
    let opts = BasinOptions::default();
    let lean = || (Perturbation::Lean, vec![0.0, 0.1]);
    let err = |r: Result<bike_core::basin::Basin, bike_core::BikeError>| r.unwrap_err().to_string();
    assert!(err(basin(&bike, f64::NAN, &[lean()], &opts, None, None)).contains("speed"));
    assert!(err(basin(&bike, 5.0, &[lean(), lean()], &opts, None, None)).contains("twice"));
    assert!(err(basin(&bike, 5.0, &[], &opts, None, None)).contains("one or two"));
    let down = (Perturbation::Steer, vec![0.1, 0.0]);
    assert!(err(basin(&bike, 5.0, &[down], &opts, None, None)).contains("increase"));
    let big = (
        Perturbation::Lean,
        (0..1001).map(|i| i as f64 * 1e-4).collect(),
    );
    let big2 = (
        Perturbation::Steer,
        (0..1001).map(|i| i as f64 * 1e-4).collect(),
    );
    assert!(err(basin(&bike, 5.0, &[big, big2], &opts, None, None)).contains("limit"));
    let short = BasinOptions {
        duration: 0.5,
        ..opts
    };
    assert!(err(basin(&bike, 5.0, &[lean()], &short, None, None)).contains("settling time"));
    assert!("lean_angle".parse::<Perturbation>().is_err());
}
