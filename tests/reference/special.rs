//! The special bicycles: the two-mass-skate bicycle of Kooijman et al. (2011), self-stable
//! with neither gyroscopic nor caster effect, and the bicycle of the projection-method paper.

use bike_core::{LinearModel, ParameterError, Parameters, SpeedGrid, canonical_matrices};

/// Kooijman et al. (2011): the two-mass-skate bicycle has no spin angular momentum (skates)
/// and no trail, yet it is self-stable from a speed on, up to any speed we look at. Checked
/// three independent ways: the eigenvalue sweep's stable range, the Routh–Hurwitz verdict of
/// the characteristic polynomial at every grid speed, and the eigenvalues at single speeds
/// far above the range's start.
#[test]
fn two_mass_skate_is_self_stable_without_gyroscopic_or_caster_effect() {
    let p = Parameters::two_mass_skate();
    assert_eq!(p.c, 0.0);
    // It is a linear model only: the nonlinear model needs wheels.
    p.validate_linear().unwrap();
    assert!(matches!(
        p.validate(),
        Err(ParameterError::NotPositive { field: "rR", .. })
    ));
    // No gyroscopic and no caster effect: the wheels' gyrostatic coefficients and the trail
    // ratio mu = c cos(lam) / w vanish.
    let a = bike_core::linear::AssemblyQuantities::new(&p);
    assert_eq!((a.SR, a.SF, a.mu), (0.0, 0.0, 0.0));
    let q = canonical_matrices(&p);
    let model = LinearModel::new(&p).unwrap();
    let speeds = "0:30:0.01".parse::<SpeedGrid>().unwrap().speeds().unwrap();
    let c = model
        .eigen_sweep(&speeds)
        .unwrap()
        .critical_speeds()
        .unwrap();
    assert_eq!(
        c.stable_speed_ranges.len(),
        1,
        "{:?}",
        c.stable_speed_ranges
    );
    let from = c.stable_speed_ranges[0].from.unwrap();
    assert!(from > 0.5 && from < 5.0, "stable from {from}");
    assert_eq!(
        c.stable_speed_ranges[0].to, None,
        "stable to the end of the grid: open there"
    );
    for &v in &speeds {
        if (v - from).abs() > 0.02 {
            assert_eq!(model.routh_hurwitz_stable(v), v > from, "v = {v}");
        }
    }
    for v in [50.0, 100.0, 1000.0] {
        let e = model.eigenvalues(v).unwrap();
        assert!(e.iter().all(|z| z.re < 0.0), "v = {v}: {e:?}");
    }
    // The C1 and K2 entries that come from spin are absent: C1[1][0] = -(mu ST + SF cos lam)
    // is zero with ST = SF = 0 and mu = 0 (no trail).
    assert_eq!(q.c1[(1, 0)], 0.0);
    println!(
        "two-mass-skate: stable from {from:.6} m/s (weave {:?})",
        c.weave_speed
    );
}

/// A zero-radius wheel must not spin, and the linear model's other requirements name the
/// field.
#[test]
fn linear_only_validation_names_the_field() {
    let mut p = Parameters::two_mass_skate();
    p.IRxx = 0.1;
    p.IRyy = 0.1;
    let e = p.validate_linear().unwrap_err().to_string();
    assert!(e.contains("IRyy") && e.contains("skate"), "{e}");
    let mut p = Parameters::two_mass_skate();
    p.mB = -1.0;
    assert_eq!(
        p.validate_linear().unwrap_err().to_string(),
        "parameter `mB` must not be negative, got -1"
    );
    let mut p = Parameters::two_mass_skate();
    p.mH = 0.0;
    assert!(p.validate_linear().unwrap_err().to_string().contains("mH"));
    // Both point masses on the ground: they have no lever arm about the ground line, so the
    // lean row of M vanishes and M is singular.
    let mut p = Parameters::two_mass_skate();
    p.zB = 0.0;
    p.zH = 0.0;
    assert!(matches!(
        bike_core::LinearModel::new(&p),
        Err(ParameterError::MassMatrixNotPositiveDefinite { .. })
    ));
    // Every valid bicycle is a valid linear model.
    Parameters::benchmark().validate_linear().unwrap();
}

/// The projection-method bicycle as read from its Table 1: the derived benchmark geometry
/// puts the front wheel centre 0.06 m (the offset) ahead of the steer axis and the handle's
/// mass centre on the axis, 0.55 m (the fork length) from the foot of the perpendicular
/// through the wheel centre; the frame's mass centre is 0.5 m high; it is a valid bicycle
/// for both models.
#[test]
fn projection_method_bicycle_matches_its_table() {
    let p = Parameters::projection_method();
    p.validate().unwrap();
    let (s, co) = p.lam.sin_cos();
    // Steer axis through (w + c, 0) on the ground, pointing down along (sin lam, cos lam)
    // in (x forward, z down). Signed distance ahead of it and position along it (up).
    let across = |x: f64, z: f64| (x - (p.w + p.c)) * co - z * s;
    let along_up = |x: f64, z: f64| -((x - (p.w + p.c)) * s + z * co);
    assert!((across(p.w, -p.rF) - 0.06).abs() < 1e-15);
    assert!(across(p.xH, p.zH).abs() < 1e-15);
    assert!((along_up(p.xH, p.zH) - along_up(p.w, -p.rF) - 0.55).abs() < 1e-15);
    assert_eq!(
        (p.w, p.rR, p.rF, p.zB, p.mB + p.mH + p.mR + p.mF),
        (1.07, 0.33, 0.33, -0.5, 20.0)
    );
    assert!((p.lam - 20f64.to_radians()).abs() < 1e-16);
    let c = LinearModel::new(&p)
        .unwrap()
        .eigen_sweep(&"0:10:0.01".parse::<SpeedGrid>().unwrap().speeds().unwrap())
        .unwrap()
        .critical_speeds()
        .unwrap();
    println!(
        "projection-method: trail {:.6} m, weave {:?}, capsize {:?}, stable {:?}",
        p.c, c.weave_speed, c.capsize_speed, c.stable_speed_ranges
    );
    bike_core::NonlinearModel::new(&p).unwrap();
}

/// Every preset loads by name, validates for the linear model, and round-trips through
/// TOML exactly.
#[test]
fn every_preset_loads() {
    for name in bike_core::PRESETS {
        let p = bike_core::bicycles::resolve(name).unwrap().parameters;
        p.validate_linear().unwrap();
        assert_eq!(p.name.as_deref(), Some(name));
        let back: Parameters = Parameters::from_toml_str(&p.to_toml_string()).unwrap();
        assert_eq!(back, p, "{name}");
    }
}
