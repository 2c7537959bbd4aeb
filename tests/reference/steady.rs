//! Hands-free steady circular motions against Basu-Mandal et al. (2007): Table 2 motions on
//! the traced families and solved from their radii, Table 3 eigenvalues, the special points
//! A, B, C, E, F, G, K, the family structure of their Figures 6–7; and identities (torque
//! residuals, the Lagrange equations at every reported point, mirror and time-reversal
//! symmetry).

use bike_core::Handlebar;
use bike_core::kinematics::coordinate::*;
use bike_core::steady::{
    FamilyEnd, FamilyHandlebar, FamilyOptions, SpecialKind, SteadyTurn, SteadyTurns, TurnFamily,
};
use bike_core::units::wrap_angle as wrap;
use bike_core::{C64, Formulation, NonlinearModel, Parameters, Torques};
use bike_tests::{basu_mandal2007, complex_list, multiset_distance};
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::OnceLock;

fn turns() -> &'static SteadyTurns {
    static T: OnceLock<SteadyTurns> = OnceLock::new();
    T.get_or_init(|| SteadyTurns::new(&Parameters::benchmark()).unwrap())
}

/// The benchmark's families, traced once for all tests.
fn families() -> &'static [TurnFamily] {
    static F: OnceLock<Vec<TurnFamily>> = OnceLock::new();
    F.get_or_init(|| turns().families(&FamilyOptions::default()).unwrap())
}

fn family(label: &str) -> &'static TurnFamily {
    families()
        .iter()
        .find(|f| f.label == label)
        .unwrap_or_else(|| panic!("no family {label}"))
}

/// A Table 2 motion in our coordinates (lean and steer positive right, z down): lean =
/// pi/2 - psi, steer = -psi_f, rear wheel rate = -beta_r', radius positive right = -R.
struct Motion {
    no: u64,
    lean: f64,
    steer: f64,
    rear_wheel_rate: f64,
    radius: f64,
}

fn table2() -> Vec<Motion> {
    let r = basu_mandal2007();
    r["table2"]["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|row| Motion {
            no: row["no"].as_u64().unwrap(),
            lean: FRAC_PI_2 - row["roll_psi"].as_f64().unwrap(),
            steer: -row["steer_psi_f"].as_f64().unwrap(),
            rear_wheel_rate: -row["rear_wheel_rate_beta_r_dot"].as_f64().unwrap(),
            radius: -row["R"].as_f64().unwrap(),
        })
        .collect()
}

fn special(key: &str) -> serde_json::Value {
    basu_mandal2007()["special_points"][key].clone()
}

fn num(v: &serde_json::Value) -> f64 {
    match v {
        serde_json::Value::String(s) => s.parse().unwrap(),
        other => other.as_f64().unwrap(),
    }
}

/// Table 2 prints 10 decimals: agreement to 1e-9 is agreement to its last digit.
const TABLE2_TOL: f64 = 1e-9;

fn assert_matches(t: &SteadyTurn, m: &Motion, how: &str) {
    let errors = [
        (t.lean - m.lean).abs(),
        wrap(t.steer - m.steer).abs(),
        (t.rear_wheel_rate - m.rear_wheel_rate).abs(),
        (t.radius_rear_wheel_centre - m.radius).abs(),
    ];
    assert!(
        errors.iter().all(|e| *e < TABLE2_TOL),
        "Table 2 no. {} {how}: errors (lean, steer, rear wheel rate, radius) {errors:?}",
        m.no
    );
}

#[test]
fn benchmark_has_the_three_families_of_the_paper() {
    let labels: Vec<&str> = families().iter().map(|f| f.label.as_str()).collect();
    assert_eq!(labels, ["B-A", "C-E", "F-K"]);
    let reasons = |f: &TurnFamily| [f.ends[0].reason, f.ends[1].reason];
    assert_eq!(
        reasons(family("B-A")),
        [FamilyEnd::CapsizeBifurcation, FamilyEnd::StaticEquilibrium]
    );
    assert_eq!(
        reasons(family("C-E")),
        [FamilyEnd::CapsizeBifurcation, FamilyEnd::FlatLimit]
    );
    assert_eq!(
        reasons(family("F-K")),
        [FamilyEnd::FlatLimit, FamilyEnd::InfiniteSpeed]
    );
    // Handlebar forward, reversed, and the family that changes side through pivoting.
    assert_eq!(family("B-A").handlebar, FamilyHandlebar::Forward);
    assert_eq!(family("C-E").handlebar, FamilyHandlebar::Reversed);
    assert_eq!(family("F-K").handlebar, FamilyHandlebar::Mixed);
    for f in families() {
        assert!(
            f.points.len() >= 500,
            "{}: {} points",
            f.label,
            f.points.len()
        );
    }
}

#[test]
fn stable_motions_lie_on_the_reversed_handlebar_parts_only() {
    // Figure 7: two small stable intervals, on CDE and on HJK, both handlebar reversed.
    assert!(family("B-A").points.iter().all(|p| !p.stable));
    for label in ["C-E", "F-K"] {
        let f = family(label);
        let stable: Vec<&SteadyTurn> = f.points.iter().filter(|p| p.stable).collect();
        assert!(!stable.is_empty(), "{label} has no stable point");
        assert!(
            stable.iter().all(|p| p.handlebar == Handlebar::Reversed),
            "{label}: a stable point with the handlebar forward"
        );
        // One interval: its ends are stability changes located by bisection.
        let changes: Vec<_> = f
            .special_points
            .iter()
            .filter(|s| s.kind == SpecialKind::StabilityChange)
            .collect();
        assert_eq!(changes.len(), 2, "{label}: stability changes {changes:?}");
        for c in changes {
            // At a change one eigenvalue crosses the imaginary axis.
            let re = c.turn.eigenvalues[0].re;
            assert!(
                re.abs() < 1e-6,
                "{label}: largest real part {re} at a change"
            );
        }
    }
}

#[test]
fn every_table_2_motion_is_on_a_family() {
    for m in table2() {
        let found: Vec<SteadyTurn> = families()
            .iter()
            .flat_map(|f| turns().on_family(f, m.radius))
            .filter(|t| (t.lean - m.lean).abs() < 1e-3 && wrap(t.steer - m.steer).abs() < 1e-3)
            .collect();
        assert_eq!(found.len(), 1, "Table 2 no. {}: found {found:?}", m.no);
        assert_matches(&found[0], &m, "on the families");
    }
}

#[test]
fn every_table_2_motion_is_solved_from_its_radius() {
    for m in table2() {
        // Guesses rounded to 0.1 rad, as a user would give them.
        let guess = [
            (m.lean * 10.0).round() / 10.0,
            (m.steer * 10.0).round() / 10.0,
        ];
        let t = turns().solve(m.radius, guess).unwrap();
        assert_matches(&t, &m, "solved from a rough guess");
        // Without guesses: among all the families' turns of that radius and handlebar side.
        let side = Handlebar::of(m.steer);
        let all = turns().at_radius(m.radius, Some(side)).unwrap();
        assert!(
            all.iter().any(|t| (t.lean - m.lean).abs() < TABLE2_TOL),
            "no. {}: not among the turns at its radius",
            m.no
        );
    }
}

#[test]
fn table_3_eigenvalues() {
    let r = basu_mandal2007();
    let motions = table2();
    for row in r["table3"]["rows"].as_array().unwrap() {
        let no = row["no"].as_u64().unwrap();
        let m = motions.iter().find(|m| m.no == no).unwrap();
        let t = turns().solve(m.radius, [m.lean, m.steer]).unwrap();
        let published = complex_list(&row["eigenvalues"]);
        let d = multiset_distance(&t.eigenvalues, &published);
        // Printed to 9 decimals; 1e-7 leaves room for their (Lagrange, MAPLE) round-off.
        assert!(
            d < 1e-7,
            "no. {no}: eigenvalues {:?} vs {published:?} ({d:e})",
            t.eigenvalues
        );
        // The paper: no. 5 oscillatory unstable, nos. 6 and 7 stable, the rest unstable.
        assert_eq!(t.stable, no == 6 || no == 7, "no. {no} stability");
    }
}

#[test]
fn static_equilibrium_a() {
    let a = &family("B-A").ends[1];
    assert_eq!(a.label, "A");
    let p = special("A_static_equilibrium");
    // Mirrored to the right: steer positive.
    assert!(
        (a.steer - num(&p["psi_f"])).abs() < 1e-9,
        "steer {}",
        a.steer
    );
    assert!(a.lean.abs() < 1e-12);
    // The radius is printed to 10 decimals; ours differs by 2.2e-9 (a different limiting
    // process at zero speed: ours is the geometry of the rolling directions), so 1e-8.
    let r = a.radius_rear_wheel_centre.unwrap();
    assert!((r - num(&p["R"])).abs() < 1e-8, "radius {r}");
}

#[test]
fn pivoting_point_g_at_upright() {
    let p = special("G_pivoting_point");
    let g: Vec<_> = family("F-K")
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialKind::Upright)
        .collect();
    assert_eq!(g.len(), 1, "upright crossings {g:?}");
    let t = &g[0].turn;
    // Our turn is the paper's mirrored (steer positive right) and rolls the rear wheel
    // forward (negative rate); the radius of the mirror image changes sign.
    assert!(
        (t.steer - num(&p["psi_f"])).abs() < 1e-9,
        "steer {}",
        t.steer
    );
    assert!((t.rear_wheel_rate + num(&p["beta_r_dot"])).abs() < 1e-9);
    assert!((t.radius_rear_wheel_centre - num(&p["R"])).abs() < 1e-9);
    // The family passes through pivoting about the rear contact: the rear wheel stops.
    let pivot: Vec<_> = family("F-K")
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialKind::Pivot)
        .collect();
    assert_eq!(pivot.len(), 1);
    assert!(pivot[0].turn.rear_wheel_rate.abs() < 1e-9);
}

#[test]
fn infinite_speed_point_k_with_zero_gravity() {
    let p = special("K_high_speed_limit");
    let (lean, steer) = (FRAC_PI_2 - num(&p["psi"]), -num(&p["psi_f"]));
    let zero_g = turns().clone().with_gravity(0.0).unwrap();
    for speed in [1.0, 7.0] {
        let k = zero_g.solve_zero_gravity([-0.1, 1.7], speed).unwrap();
        assert!((k.lean - lean).abs() < 1e-9, "lean {}", k.lean);
        assert!((k.steer - steer).abs() < 1e-9, "steer {}", k.steer);
        assert!((k.radius_rear_wheel_centre + num(&p["R"])).abs() < 1e-9);
        assert!((k.speed - speed).abs() < 1e-12);
        assert!(k.lean_torque.abs() < 1e-9 && k.steer_torque.abs() < 1e-9);
    }
    // The F-K family ends there (found by the same zero-gravity solve from its last points).
    let end = &family("F-K").ends[1];
    assert_eq!(
        (end.label.as_str(), end.reason),
        ("K", FamilyEnd::InfiniteSpeed)
    );
    assert!((end.lean - lean).abs() < 1e-9 && (end.steer - steer).abs() < 1e-9);
}

#[test]
fn capsize_bifurcations_b_and_c() {
    let b = &family("B-A").ends[0];
    let c = &family("C-E").ends[0];
    assert_eq!((b.label.as_str(), c.label.as_str()), ("B", "C"));
    let pb = num(&special("B_capsize_speed_HF_m_per_s"));
    let pc = num(&special("C_capsize_speed_HR_m_per_s"));
    // Printed to 4 decimals.
    assert!((b.speed.unwrap() - pb).abs() < 5e-5, "B {:?}", b.speed);
    assert!((c.speed.unwrap() - pc).abs() < 5e-5, "C {:?}", c.speed);
    // The traced families approach them: their first points run at nearly that speed.
    for (f, v) in [(family("B-A"), pb), (family("C-E"), pc)] {
        let first = &f.points[0];
        assert!(first.lean.abs() < 1e-3);
        assert!(
            (first.speed - v).abs() < 1e-2,
            "{}: {}",
            f.label,
            first.speed
        );
    }
}

#[test]
fn flat_limits_e_and_f() {
    let e = &family("C-E").ends[1];
    let f = &family("F-K").ends[0];
    assert_eq!((e.label.as_str(), f.label.as_str()), ("E", "F"));
    let (re, rf) = (
        e.radius_rear_wheel_centre.unwrap(),
        f.radius_rear_wheel_centre.unwrap(),
    );
    let pf = num(&special("F_HF_flat_limit")["R_approx"]);
    let pe = num(&special("E_HR_flat_limit")["R_approx"]);
    // F agrees with the paper's extrapolation to its 4 decimals' rounding.
    assert!((rf - pf).abs() < 1e-3, "F radius {rf} vs {pf}");
    // E: ours is 3.3102, the paper's extrapolation 3.3049 (0.16% lower). The motions we
    // extrapolate from are exact (the Lagrange check below holds on every point) and their
    // radius rises monotonically to the limit, so we hold E to 0.2% and check the
    // extrapolation against the last exact points instead.
    assert!((re - pe).abs() / pe < 2e-3, "E radius {re} vs {pe}");
    for (fam, limit) in [(family("C-E"), re), (family("F-K"), rf)] {
        let near = fam
            .points
            .iter()
            .max_by(|a, b| a.lean.abs().total_cmp(&b.lean.abs()))
            .unwrap();
        assert!(FRAC_PI_2 - near.lean.abs() < 2e-2);
        assert!(
            (near.radius_rear_wheel_centre - limit).abs() < 1e-3,
            "{}: {} near the flat limit, extrapolated {limit}",
            fam.label,
            near.radius_rear_wheel_centre
        );
    }
}

#[test]
fn every_point_is_hands_free_and_satisfies_the_lagrange_equations() {
    let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
    for f in families() {
        for t in &f.points {
            assert!(
                t.lean_torque.abs() < 1e-9 && t.steer_torque.abs() < 1e-9,
                "{}: torques {} {} at lean {}",
                f.label,
                t.lean_torque,
                t.steer_torque,
                t.lean
            );
        }
        // The independent formulation: at the steady state, Lagrange's equations give zero
        // lean, steer and wheel accelerations, and the velocity turning at the yaw rate.
        for t in f.points.iter().step_by(5) {
            let a = bike
                .accelerations(&t.state, Torques::default(), Formulation::Lagrange)
                .unwrap();
            let u = &t.state.u;
            let scale = u.iter().fold(1.0_f64, |m, v| m.max(v.abs())).powi(2);
            let expected = [-u[YAW] * u[Y], u[YAW] * u[X], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            let err = a
                .udot
                .iter()
                .zip(expected)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(
                err < 1e-9 * scale,
                "{}: Lagrange residual {err:e} (scale {scale:e}) at lean {} steer {}",
                f.label,
                t.lean,
                t.steer
            );
        }
    }
}

#[test]
fn mirror_and_time_reversal_symmetry() {
    let st = turns();
    for f in families() {
        for t in f.points.iter().step_by(50) {
            // Speed scale of this point, from the rear wheel or (at the pivot) the yaw rate.
            let c = st.coefficients(t.lean, t.steer).unwrap();
            let s = t.state.u[YAW] / c.n[YAW];
            let mirror = st.turn_at(-t.lean, -t.steer, s).unwrap();
            let back = st.turn_at(t.lean, t.steer, -s).unwrap();
            let tol = 1e-9 * (1.0 + t.speed.abs());
            assert!((mirror.radius_rear_wheel_centre + t.radius_rear_wheel_centre).abs() < tol);
            assert!((mirror.yaw_rate + t.yaw_rate).abs() < tol);
            for (what, x) in [("mirror", &mirror), ("reversed", &back)] {
                assert!(
                    x.lean_torque.abs() < 1e-9 && x.steer_torque.abs() < 1e-9,
                    "{}: {what} torques {} {} at lean {} steer {} (original {} {})",
                    f.label,
                    x.lean_torque,
                    x.steer_torque,
                    t.lean,
                    t.steer,
                    t.lean_torque,
                    t.steer_torque
                );
            }
            assert!((back.yaw_rate + t.yaw_rate).abs() < tol);
            let scale = t.eigenvalues.iter().map(|l| l.norm()).fold(1.0, f64::max);
            let d = multiset_distance(&mirror.eigenvalues, &t.eigenvalues);
            assert!(
                d < 1e-7 * scale,
                "{}: mirror eigenvalues differ by {d:e}",
                f.label
            );
            // Reversing every speed reverses time: the eigenvalues change sign.
            let negated: Vec<C64> = t.eigenvalues.iter().map(|l| -l).collect();
            let d = multiset_distance(&back.eigenvalues, &negated);
            assert!(
                d < 1e-7 * scale,
                "{}: reversed eigenvalues differ by {d:e}",
                f.label
            );
        }
    }
}

#[test]
fn changed_bicycles_give_classified_families() {
    for (name, change) in [
        (
            "trail 0.12 m",
            Box::new(|p: &mut Parameters| p.c = 0.12) as Box<dyn Fn(&mut Parameters)>,
        ),
        (
            "head angle lam = pi/8",
            Box::new(|p: &mut Parameters| p.lam = PI / 8.0),
        ),
    ] {
        let mut p = Parameters::benchmark();
        change(&mut p);
        let st = SteadyTurns::new(&p).unwrap();
        let fams = st.families(&FamilyOptions::default()).unwrap();
        assert!(!fams.is_empty(), "{name}: no family");
        for f in &fams {
            for e in &f.ends {
                assert!(
                    "ABCEFK".contains(e.label.as_str()) && e.label.len() == 1,
                    "{name}: family {} has an unclassified end {e:?}",
                    f.label
                );
            }
            for t in &f.points {
                assert!(
                    t.lean_torque.abs() < 1e-9 && t.steer_torque.abs() < 1e-9,
                    "{name}: {} torques {} {} at lean {} steer {} speed {}",
                    f.label,
                    t.lean_torque,
                    t.steer_torque,
                    t.lean,
                    t.steer,
                    t.speed
                );
            }
        }
        // Two capsize bifurcations, each the start of one family.
        let capsizes = fams
            .iter()
            .flat_map(|f| &f.ends)
            .filter(|e| e.reason == FamilyEnd::CapsizeBifurcation)
            .count();
        assert_eq!(capsizes, 2, "{name}");
    }
}

#[test]
fn bad_input_is_refused() {
    let st = turns();
    assert!(st.solve(f64::NAN, [0.1, 0.1]).is_err());
    assert!(st.solve(0.0, [0.1, 0.1]).is_err());
    assert!(st.at_radius(f64::INFINITY, None).is_err());
    assert!(st.clone().with_gravity(-1.0).is_err());
    let bad = FamilyOptions {
        max_step: 0.0,
        ..Default::default()
    };
    assert!(st.families(&bad).is_err());
    assert!(st.turn_at(0.1, 0.1, f64::NAN).is_err());
}

#[test]
fn held_turns_through_a_hands_free_motion_need_no_steer_torque() {
    // Table 2 no. 2 is hands-free: the rider-held turn at its speed and radius is the same
    // motion, with zero steer torque (an identity between the two solvers).
    let m = table2().into_iter().find(|m| m.no == 2).unwrap();
    let free = turns().solve(m.radius, [m.lean, m.steer]).unwrap();
    let held = turns()
        .held_turn(free.speed, m.radius, [m.lean + 0.05, m.steer - 0.05])
        .unwrap();
    assert!((held.lean - m.lean).abs() < 1e-9 && wrap(held.steer - m.steer).abs() < 1e-9);
    assert!(
        held.steer_torque.abs() < 1e-9,
        "steer torque {}",
        held.steer_torque
    );
    // Elsewhere the steer torque is not zero, and the Lagrange equations with that torque
    // applied hold the turn steady.
    let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
    for (v, r) in [(3.0, 5.0), (5.0, -10.0), (7.0, 20.0)] {
        let t = turns().held_turn(v, r, [0.0, 0.0]).unwrap();
        assert!((t.speed - v).abs() < 1e-12 && (t.radius_rear_wheel_centre - r).abs() < 1e-9);
        assert!(t.lean_torque.abs() < 1e-9 && t.steer_torque.abs() > 1e-3);
        let torques = Torques {
            steer: t.steer_torque,
            ..Default::default()
        };
        let a = bike
            .accelerations(&t.state, torques, Formulation::Lagrange)
            .unwrap();
        for k in [LEAN, STEER, PITCH, REAR_WHEEL, FRONT_WHEEL, YAW] {
            assert!(
                a.udot[k].abs() < 1e-9,
                "v {v} R {r}: udot[{k}] = {}",
                a.udot[k]
            );
        }
    }
}

#[test]
fn held_turns_on_large_circles_tend_to_straight_running() {
    // On a circle of 10 km the held turn's eigenvalues are the linear model's of upright
    // straight running (Meijaard et al. 2007) to O(1/R).
    let linear = bike_core::LinearModel::new(&Parameters::benchmark()).unwrap();
    for v in [1.0, 3.0, 5.0, 8.0] {
        let t = turns().held_turn(v, 1e4, [0.0, 0.0]).unwrap();
        let straight = linear.eigenvalues(v).unwrap();
        let d = multiset_distance(&t.eigenvalues, &straight);
        assert!(d < 1e-3, "v {v}: {:?} vs {straight:?}", t.eigenvalues);
    }
    // The map fills every cell of a small grid, balanced in lean.
    let map = turns()
        .torque_map(&[2.0, 4.0, 6.0], &[-20.0, 5.0, 50.0])
        .unwrap();
    for row in &map.turns {
        for t in row {
            let t = t.as_ref().expect("a held turn in every cell");
            assert!(t.lean_torque.abs() < 1e-9);
        }
    }
}

#[test]
fn enum_names_match_their_serialization() {
    use FamilyEnd::*;
    for r in [
        CapsizeBifurcation,
        StaticEquilibrium,
        InfiniteSpeed,
        FlatLimit,
        ClosedLoop,
        NoContact,
        StepTooSmall,
        MaxSteps,
    ] {
        assert_eq!(serde_json::to_value(r).unwrap(), r.as_str());
    }
    use SpecialKind::*;
    for k in [Upright, Pivot, SpeedFold, LeanFold, StabilityChange] {
        assert_eq!(serde_json::to_value(k).unwrap(), k.as_str());
    }
    for h in [Handlebar::Forward, Handlebar::Reversed] {
        assert_eq!(serde_json::to_value(h).unwrap(), h.as_str());
    }
    for h in [
        FamilyHandlebar::Forward,
        FamilyHandlebar::Reversed,
        FamilyHandlebar::Mixed,
    ] {
        assert_eq!(serde_json::to_value(h).unwrap(), h.as_str());
    }
}

#[test]
fn steady_turns_need_no_propulsion() {
    // Along the motion itself the inertial and gravity forces do no work (kinetic and
    // potential energy are constant), so no thrust is needed: the identity behind dropping
    // the circumferential rear-wheel equation (Basu-Mandal et al. 2007, §8, l2 = 0).
    for f in families() {
        for t in f.points.iter().step_by(25) {
            let c = turns().coefficients(t.lean, t.steer).unwrap();
            let [inertial, gravity] = c.propulsion;
            let scale = c.a[0].abs() + c.a[1].abs() + c.b[0].abs() + c.b[1].abs();
            assert!(
                inertial.abs() < 1e-12 * scale && gravity.abs() < 1e-12 * scale,
                "{}: propulsion {inertial:e}, {gravity:e} (scale {scale:e}) at lean {}",
                f.label,
                t.lean
            );
        }
    }
}
