//! Parameter sweeps: each point equals the single-bicycle analysis exactly; bad grids fail.

use bike_core::sweep::{SweepAxis, sweep};
use bike_core::{LinearModel, Parameters, SpeedGrid};

fn speeds() -> Vec<f64> {
    "0:10:0.05".parse::<SpeedGrid>().unwrap().speeds().unwrap()
}

#[test]
fn every_point_equals_the_direct_analysis() {
    let base = Parameters::benchmark();
    let axes: Vec<SweepAxis> = vec![
        "c=0:0.12:0.03".parse().unwrap(),
        "lam=0.2:0.4:0.1".parse().unwrap(),
    ];
    let s = sweep(&base, &axes, &speeds(), None, None).unwrap();
    assert_eq!(s.keys, vec!["c", "lam"]);
    assert_eq!(s.points.len(), 5 * 3);
    for pt in &s.points {
        let mut p = base.clone();
        p.c = pt.values[0];
        p.lam = pt.values[1];
        let sweep_direct = LinearModel::new(&p)
            .unwrap()
            .eigen_sweep(&speeds())
            .unwrap();
        let critical = sweep_direct.critical_speeds().unwrap();
        let (ours, ours_c) = pt.result.as_ref().unwrap();
        assert_eq!(ours, &sweep_direct);
        assert_eq!(ours_c, &critical);
    }
}

/// Moore (2006): on the benchmark, more trail raises both the weave and the capsize speed.
#[test]
fn trail_raises_the_weave_and_capsize_speeds() {
    let s = sweep(
        &Parameters::benchmark(),
        &["c=0.02:0.14:0.02".parse().unwrap()],
        &speeds(),
        None,
        None,
    )
    .unwrap();
    let w: Vec<f64> = s
        .points
        .iter()
        .map(|p| p.result.as_ref().unwrap().1.weave_speed.unwrap())
        .collect();
    let k: Vec<f64> = s
        .points
        .iter()
        .map(|p| p.result.as_ref().unwrap().1.capsize_speed.unwrap())
        .collect();
    assert!(w.windows(2).all(|x| x[1] > x[0]), "{w:?}");
    assert!(k.windows(2).all(|x| x[1] > x[0]), "{k:?}");
}

#[test]
fn bad_grids_are_errors() {
    for bad in [
        "trial=0:1:0.1",
        "c=0:1",
        "c=0:nan:0.1",
        "c=1:0:0.1",
        "c",
        "c=0:1:0",
    ] {
        assert!(bad.parse::<SweepAxis>().is_err(), "{bad}");
    }
    let base = Parameters::benchmark();
    let c: SweepAxis = "c=0:0.1:0.05".parse().unwrap();
    assert!(sweep(&base, &[], &speeds(), None, None).is_err());
    assert!(sweep(&base, &[c.clone(), c.clone()], &speeds(), None, None).is_err());
    assert!(
        sweep(
            &base,
            &[c.clone(), c.clone(), c.clone()],
            &speeds(),
            None,
            None
        )
        .is_err()
    );
    // Invalid bicycles inside the grid are reported per point, not as a failed sweep: a
    // negative radius, and a zero radius with the benchmark's spinning wheel (the linear
    // model takes zero radii only for skates, which do not spin).
    let s = sweep(
        &base,
        &["rR=-0.1:0.1:0.1".parse().unwrap()],
        &speeds(),
        None,
        None,
    )
    .unwrap();
    assert!(
        s.points[0].result.is_err() && s.points[1].result.is_err() && s.points[2].result.is_ok()
    );
}

#[test]
fn a_sweep_can_be_cancelled() {
    let flag = std::sync::atomic::AtomicBool::new(true);
    let s = sweep(
        &Parameters::benchmark(),
        &["c=0:0.1:0.01".parse().unwrap()],
        &speeds(),
        Some(&flag),
        None,
    );
    assert_eq!(s, Err(bike_core::BikeError::Interrupted));
}

#[test]
fn geometric_sweeps_rebuild_the_design_at_each_point() {
    use bike_core::geometry::Design;
    use bike_core::sweep::{SweepAxis, sweep_design};
    let d = Design::road_bike();
    let speeds: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
    let trail: SweepAxis = "trail=0.03:0.09:0.03".parse().unwrap();
    let head: SweepAxis = "head_angle=1.22:1.30:0.04".parse().unwrap();
    let s = sweep_design(&d, &[trail, head], &speeds, None, None).unwrap();
    assert_eq!(s.keys, ["trail", "head_angle"]);
    assert_eq!(s.points.len(), 9);
    for pt in &s.points {
        let rebuilt = d
            .set("trail", pt.values[0])
            .unwrap()
            .set("head_angle", pt.values[1])
            .unwrap();
        let p = rebuilt.parameters(None).unwrap();
        assert!((p.c - pt.values[0]).abs() < 1e-15);
        let expected = bike_core::LinearModel::new(&p)
            .unwrap()
            .eigen_sweep(&speeds)
            .unwrap();
        let (got, _) = pt.result.as_ref().unwrap();
        assert_eq!(got.eigenvalues, expected.eigenvalues);
    }
    // Geometric names need a design; an unknown name is refused at parse time.
    let base = bike_core::Parameters::benchmark();
    let trail: SweepAxis = "trail=0.03:0.09:0.03".parse().unwrap();
    let e = bike_core::sweep::sweep(&base, &[trail], &speeds, None, None).unwrap_err();
    assert!(e.to_string().contains("geometric"), "{e}");
    let e = "tyre_pressure=1:2:1"
        .parse::<SweepAxis>()
        .unwrap_err()
        .to_string();
    assert!(e.contains("tyre_pressure") && e.contains("trail"), "{e}");
}

/// An angle grid written in degrees is the same grid as written in radians, point for point
/// and result for result.
#[test]
fn degree_grids_equal_radian_grids() {
    let degrees: SweepAxis = "head_angle=68deg:75deg:1deg".parse().unwrap();
    let radians: SweepAxis = format!(
        "head_angle={}:{}:{}",
        68f64.to_radians(),
        75f64.to_radians(),
        1f64.to_radians()
    )
    .parse()
    .unwrap();
    assert_eq!(degrees, radians);
    assert_eq!(degrees.values.len(), 8);
    let design = bike_core::geometry::Design::road_bike();
    let speeds: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
    let a = bike_core::sweep::sweep_design(&design, &[degrees], &speeds, None, None).unwrap();
    let b = bike_core::sweep::sweep_design(&design, &[radians], &speeds, None, None).unwrap();
    assert_eq!(a, b);
    assert!(a.points.iter().all(|p| p.result.is_ok()));
    // Degrees on a key that is no angle are refused.
    let e = "c=1deg:2deg:1deg"
        .parse::<SweepAxis>()
        .unwrap_err()
        .to_string();
    assert!(e.contains("not an angle"), "{e}");
}
