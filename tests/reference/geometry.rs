//! The geometric bicycle-and-rider model: derived parameters, a round trip through its own
//! derived dimensions, hand sums of mass, and Moore's (2006) findings on the road-bike preset
//! as signs of slopes.

use bike_core::geometry::Design;
use bike_core::{LinearModel, PARAMETER_KEYS, SpeedGrid};
use std::f64::consts::FRAC_PI_2;

fn critical(d: &Design) -> (f64, f64) {
    let p = d.parameters(None).unwrap();
    let speeds = "0:20:0.05".parse::<SpeedGrid>().unwrap().speeds().unwrap();
    let c = LinearModel::new(&p)
        .unwrap()
        .eigen_sweep(&speeds)
        .unwrap()
        .critical_speeds()
        .unwrap();
    (
        c.weave_speed.unwrap(),
        c.capsize_speed.unwrap_or(f64::INFINITY),
    )
}

fn increasing(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[1] > w[0])
}

#[test]
fn road_bike_parameters_follow_from_its_dimensions() {
    let d = Design::road_bike();
    let p = d.parameters(None).unwrap();
    assert_eq!(p.w, d.wheelbase);
    assert_eq!(p.lam, FRAC_PI_2 - d.head_angle);
    assert_eq!(p.rR, d.rear_wheel_diameter / 2.0);
    assert_eq!(p.rF, d.front_wheel_diameter / 2.0);
    // Trail from offset and head angle: c = (rF sin(lam) - offset) / cos(lam).
    let c = (p.rF * p.lam.sin() - d.fork_offset) / p.lam.cos();
    assert!((p.c - c).abs() < 1e-15);
    // Hand sum of the masses: rider, frame tubes, fork, handlebar, rims and hubs.
    let total = p.mR + p.mB + p.mH + p.mF;
    let [rw, b, h, fw] = d.bodies().unwrap();
    let tubes: f64 = b.parts[..6].iter().map(|s| s.mass).sum();
    let wheels = d.rim_mass.iter().chain(&d.hub_mass).sum::<f64>();
    let hand = d.rider_mass + tubes + d.fork_mass + d.handlebar_mass + wheels;
    assert!((total - hand).abs() < 1e-12, "{total} vs {hand}");
    assert_eq!(rw.rigid_body().mass, d.rim_mass[0] + d.hub_mass[0]);
    assert_eq!(fw.rigid_body().mass, d.rim_mass[1] + d.hub_mass[1]);
    assert!((h.rigid_body().mass - d.fork_mass - d.handlebar_mass).abs() < 1e-15);
    // A plausible road bicycle with rider: mass centre about 1 m up, 0.4 m ahead.
    assert!(
        p.zB < -0.8 && p.zB > -1.1 && p.xB > 0.3 && p.xB < 0.5,
        "{p:?}"
    );
    // And the preset is this design.
    let preset = bike_core::bicycles::preset("road-bike").unwrap();
    assert_eq!(preset.parameters.w, p.w);
    assert_eq!(
        preset.design,
        Some(bike_core::geometry::Design::road_bike())
    );
}

#[test]
fn rebuilt_from_its_derived_dimensions_it_is_the_same_bicycle() {
    let d = Design::road_bike();
    let p = d.parameters(None).unwrap();
    // The dimensions the parameters carry (wheelbase, head angle, wheel sizes, trail) give
    // the design back, and with it the same parameters.
    let rebuilt = Design {
        wheelbase: p.w,
        head_angle: FRAC_PI_2 - p.lam,
        rear_wheel_diameter: 2.0 * p.rR,
        front_wheel_diameter: 2.0 * p.rF,
        ..d
    }
    .with_trail(p.c);
    let q = rebuilt.parameters(None).unwrap();
    for k in PARAMETER_KEYS {
        let (a, b) = (p.get(k).unwrap(), q.get(k).unwrap());
        assert!((a - b).abs() <= 1e-12 * (1.0 + a.abs()), "{k}: {a} vs {b}");
    }
}

#[test]
fn moore_2006_trends_on_the_road_bike() {
    let d = Design::road_bike();
    // Trail (Fig. 16): both critical speeds rise with trail.
    let by_trail: Vec<(f64, f64)> = [0.03, 0.045, 0.06, 0.075, 0.09]
        .iter()
        .map(|&c| critical(&d.with_trail(c)))
        .collect();
    assert!(
        increasing(&by_trail.iter().map(|x| x.0).collect::<Vec<_>>()),
        "{by_trail:?}"
    );
    assert!(
        increasing(&by_trail.iter().map(|x| x.1).collect::<Vec<_>>()),
        "{by_trail:?}"
    );
    // Wheelbase (Fig. 19): the weave speed rises with it.
    let by_wheelbase: Vec<f64> = [0.95, 0.99, 1.03, 1.07]
        .iter()
        .map(|&w| critical(&Design { wheelbase: w, ..d }).0)
        .collect();
    assert!(increasing(&by_wheelbase), "{by_wheelbase:?}");
    // Front wheel size (Fig. 10): the weave speed falls as the wheel grows.
    let by_wheel: Vec<f64> = [0.55, 0.61, 0.672, 0.72]
        .iter()
        .map(|&f| -critical(&d.with_front_wheel_diameter(f)).0)
        .collect();
    assert!(increasing(&by_wheel), "weave speeds (negated) {by_wheel:?}");
}

#[test]
fn a_frame_that_cannot_close_is_refused() {
    let d = Design::road_bike();
    let bad = Design {
        bottom_bracket_drop: 0.5,
        ..d
    };
    let e = bad.parameters(None).unwrap_err().to_string();
    assert!(e.contains("bottom_bracket_drop"), "{e}");
    let e = Design {
        wheelbase: f64::NAN,
        ..d
    }
    .parameters(None)
    .unwrap_err()
    .to_string();
    assert!(e.contains("wheelbase"), "{e}");
    let e = Design {
        tyre_width: 0.5,
        ..d
    }
    .parameters(None)
    .unwrap_err()
    .to_string();
    assert!(e.contains("tyre_width"), "{e}");
}
