//! `bike turns`: hands-free steady circular motions (Basu-Mandal et al. 2007) — every
//! family, one turn by its radius, and the steer-torque map of rider-held turns.

use super::load_nonlinear_bicycle;
use crate::Failure;
use crate::args::{BicycleArgs, CsvJson, Format, Output, angle, formats, named};
use crate::output::emit;
use bike_core::Handlebar;
use bike_core::steady::{FamilyEnd, FamilyOptions, SteadyTurn, SteadyTurns, TurnFamily};
use clap::{Args, Subcommand};
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub enum TurnsCommand {
    /// Every family of hands-free steady turns, by scan and continuation, with stability.
    Families(FamiliesArgs),
    /// The hands-free steady turn whose rear wheel centre runs on a circle of a given radius.
    Solve(SolveArgs),
    /// Rider-held steady turns (lean balanced, steer held) over speeds and radii: the steer
    /// torque they need.
    TorqueMap(TorqueMapArgs),
}

#[derive(Debug, Args)]
pub struct FamiliesArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// Output format.
    #[arg(long, value_parser = formats(&[Format::Table, Format::Csv, Format::Json]), default_value_t = Format::Table)]
    format: Format,
    /// Write to this file instead of stdout; a name ending in `.mcap` gets the families and
    /// points as MCAP channels (`/steady/families`, `/steady/points`).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Plot of the paper's Figure 6: lean and steer against arctan(front wheel speed / 4),
    /// all four symmetric images, families coloured, stable parts thick (.svg, .png).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Largest continuation step, rad, or degrees with deg.
    #[arg(long, value_parser = angle, default_value_t = FamilyOptions::default().max_step)]
    max_step: f64,
    /// Fewest points per family.
    #[arg(long, default_value_t = FamilyOptions::default().min_points)]
    min_points: usize,
}

#[derive(Debug, Args)]
pub struct SolveArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// Radius of the rear wheel centre's path, m: positive for a turn to the right, negative
    /// to the left.
    #[arg(
        long,
        allow_negative_numbers = true,
        required_unless_present = "zero_gravity"
    )]
    radius: Option<f64>,
    /// Lean to start Newton's method from, rad, or degrees with deg. Without guesses the turn is looked up on the
    /// traced families (the one leaning least, on the chosen handlebar side).
    #[arg(long, allow_hyphen_values = true, value_parser = angle)]
    lean_guess: Option<f64>,
    /// Steer to start Newton's method from, rad, or degrees with deg.
    #[arg(long, allow_hyphen_values = true, value_parser = angle)]
    steer_guess: Option<f64>,
    /// Handlebar side of the turn looked up on the families (and of the default steer guess).
    #[arg(long, value_parser = named::<Handlebar>())]
    handlebar: Option<Handlebar>,
    /// Solve with gravity set to zero: the infinite-speed limit K (any speed; `--radius` is
    /// then not needed; without guesses, from the K ends of the families).
    #[arg(long)]
    zero_gravity: bool,
    /// Rear contact speed of the zero-gravity turn, m/s.
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
    /// Output format.
    #[arg(long, value_parser = formats(&[Format::Table, Format::Json]), default_value_t = Format::Table)]
    format: Format,
}

#[derive(Debug, Args)]
pub struct TorqueMapArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// Rear contact speeds, m/s: START:STOP:STEP or a comma-separated list.
    #[arg(long, allow_hyphen_values = true, default_value = "2:8:1")]
    speeds: String,
    /// Radii of the rear wheel centre's path, m (positive right): START:STOP:STEP or a list.
    #[arg(long, allow_hyphen_values = true, default_value = "5,10,20,50")]
    radii: String,
    #[command(flatten)]
    out: Output<CsvJson>,
}

pub fn run(c: TurnsCommand) -> Result<(), Failure> {
    match c {
        TurnsCommand::Families(a) => families(a),
        TurnsCommand::Solve(a) => solve(a),
        TurnsCommand::TorqueMap(a) => torque_map(a),
    }
}

fn families(a: FamiliesArgs) -> Result<(), Failure> {
    if let Some(path) = &a.plot {
        crate::plot::check_plot_path(path)?;
    }
    let bicycle = load_nonlinear_bicycle(&a.bicycle)?;
    let p = &bicycle.parameters;
    let (turns, fams, options) = families_of(p, &a, None)?;
    if let Some(path) = &a.plot {
        crate::plot::turns(path, &bicycle.label, &fams)?;
    }
    if let Some(path) = a.output.as_deref() {
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("mcap"))
        {
            let mut meta = BTreeMap::new();
            meta.insert("command".into(), "turns families".into());
            meta.insert("max_step".into(), options.max_step.to_string());
            meta.insert("min_points".into(), options.min_points.to_string());
            bike_core::io::mcap::write_steady_families(path, &turns, &fams, meta)?;
            return Ok(());
        }
    }
    let text = match a.format {
        Format::Json => {
            serde_json::to_string(&families_json(p, &turns, &fams)).expect("finite JSON") + "\n"
        }
        Format::Csv => {
            let mut out = String::from(
                "family,index,lean,steer,pitch,speed,front_contact_speed,rear_wheel_rate,front_wheel_rate,yaw_rate,radius_rear_wheel_centre,steer_torque,stable,eig1_re,eig1_im,eig2_re,eig2_im,eig3_re,eig3_im,eig4_re,eig4_im\n",
            );
            for f in &fams {
                for (i, t) in f.points.iter().enumerate() {
                    let eig: Vec<String> = t
                        .eigenvalues
                        .iter()
                        .flat_map(|l| [l.re.to_string(), l.im.to_string()])
                        .collect();
                    let _ = writeln!(
                        out,
                        "{},{i},{},{},{},{},{},{},{},{},{},{},{},{}",
                        f.label,
                        t.lean,
                        t.steer,
                        t.pitch,
                        t.speed,
                        t.front_contact_speed,
                        t.rear_wheel_rate,
                        t.front_wheel_rate,
                        t.yaw_rate,
                        t.radius_rear_wheel_centre,
                        t.steer_torque,
                        t.stable,
                        eig.join(",")
                    );
                }
            }
            out
        }
        _ => families_table(&bicycle.label, &fams),
    };
    emit(&text, a.output.as_deref())
}

/// The families of hands-free steady turns of `p` with the options of `a`; `cancel` stops
/// the tracing with `Interrupted`.
pub fn families_of(
    p: &bike_core::Parameters,
    a: &FamiliesArgs,
    cancel: Option<&std::sync::atomic::AtomicBool>,
) -> Result<(SteadyTurns, Vec<TurnFamily>, FamilyOptions), Failure> {
    let turns = SteadyTurns::new(p)?;
    let options = FamilyOptions {
        max_step: a.max_step,
        min_points: a.min_points,
        max_points: FamilyOptions::default().max_points.max(a.min_points),
        ..FamilyOptions::default()
    };
    let fams = turns.families_with(&options, cancel)?;
    Ok((turns, fams, options))
}

/// The `--format json` object of `bike turns families`; its keys are an interface.
pub fn families_json(p: &bike_core::Parameters, turns: &SteadyTurns, fams: &[TurnFamily]) -> Value {
    let list: Vec<Value> = fams.iter().map(family_json).collect();
    json!({
        "bicycle": p.name,
        "gravity": turns.gravity(),
        "families": list,
    })
}

/// The points a families request may trace (the work of one request).
pub fn family_points(a: &FamiliesArgs) -> usize {
    a.min_points
}

fn opt(x: Option<f64>, digits: usize) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:.digits$}"),
        _ => "-".into(),
    }
}

fn families_table(label: &str, fams: &[TurnFamily]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Hands-free steady turns of {label}: {} families (one of each mirror pair; \
         lean and steer in rad, positive right; speeds m/s; radii m of the rear wheel centre)",
        fams.len()
    );
    for f in fams {
        let stable = f.points.iter().filter(|t| t.stable).count();
        let _ = writeln!(
            out,
            "\n{}  handlebar {}, {} points, {} stable",
            f.label,
            f.handlebar,
            f.points.len(),
            stable
        );
        for e in &f.ends {
            let _ = writeln!(
                out,
                "  end {:<2} {:<20} lean {:>13}  steer {:>13}  speed {:>10}  radius {:>13}",
                e.label,
                e.reason.as_str(),
                format!("{:.10}", e.lean),
                format!("{:.10}", e.steer),
                opt(e.speed, 4),
                opt(e.radius_rear_wheel_centre, 10)
            );
            // The two ends that are the continuation's, not the bicycle's, with what may help.
            let remedy = match e.reason {
                FamilyEnd::StepTooSmall => Some(
                    "the continuation's step fell below its least here, not an end of the family: a smaller --max-step may go on",
                ),
                FamilyEnd::MaxSteps => Some(
                    "the family had its most points here, not an end of it: a larger --max-step takes fewer",
                ),
                _ => None,
            };
            if let Some(remedy) = remedy {
                let _ = writeln!(out, "         ({remedy})");
            }
        }
        for s in &f.special_points {
            let t = &s.turn;
            let _ = writeln!(
                out,
                "  {:<17} lean {:>13.10}  steer {:>13.10}  speed {:>10.4}  rear wheel rate {:>13.10}  radius {:>13}",
                s.kind.as_str(),
                t.lean,
                t.steer,
                t.speed,
                t.rear_wheel_rate,
                opt(Some(t.radius_rear_wheel_centre), 10)
            );
        }
    }
    out
}

/// The keys scripts rely on (`label`, `handlebar`, `ends[{label, reason}]`, `points{…}`), and
/// more.
fn family_json(f: &TurnFamily) -> Value {
    let col = |g: &dyn Fn(&SteadyTurn) -> Value| -> Value {
        Value::Array(f.points.iter().map(g).collect())
    };
    json!({
        "label": f.label,
        "handlebar": f.handlebar,
        "ends": f.ends,
        "special_points": f.special_points.iter().map(|s| json!({
            "kind": s.kind,
            "index": s.index,
            "lean": s.turn.lean,
            "steer": s.turn.steer,
            "speed": s.turn.speed,
            "rear_wheel_rate": s.turn.rear_wheel_rate,
            "radius_rear_wheel_centre": s.turn.radius_rear_wheel_centre,
            "stable": s.turn.stable,
        })).collect::<Vec<_>>(),
        "points": {
            "lean": col(&|t| json!(t.lean)),
            "steer": col(&|t| json!(t.steer)),
            "pitch": col(&|t| json!(t.pitch)),
            "speed": col(&|t| json!(t.speed)),
            "front_contact_speed": col(&|t| json!(t.front_contact_speed)),
            "rear_wheel_rate": col(&|t| json!(t.rear_wheel_rate)),
            "front_wheel_rate": col(&|t| json!(t.front_wheel_rate)),
            "yaw_rate": col(&|t| json!(t.yaw_rate)),
            "radius_rear_wheel_centre": col(&|t| json!(t.radius_rear_wheel_centre)),
            "steer_torque": col(&|t| json!(t.steer_torque)),
            "stable": col(&|t| json!(t.stable)),
            "eigenvalues": col(&|t| json!(t.eigenvalues.map(|l| [l.re, l.im]))),
        },
    })
}

fn solve(a: SolveArgs) -> Result<(), Failure> {
    let bicycle = load_nonlinear_bicycle(&a.bicycle)?;
    let p = &bicycle.parameters;
    let turns = SteadyTurns::new(p)?;
    let side = a.handlebar;
    let t = if a.zero_gravity {
        let guess = match (a.lean_guess, a.steer_guess) {
            (None, None) => None,
            (l, s) => Some([l.unwrap_or(0.0), s.unwrap_or(0.0)]),
        };
        turns.find_zero_gravity(guess, a.speed)?
    } else {
        let radius = a
            .radius
            .expect("clap requires --radius without --zero-gravity");
        turns.find(radius, a.lean_guess, a.steer_guess, side)?
    };
    let text = match a.format {
        Format::Json | Format::Csv => {
            serde_json::to_string(&turn_json(&t)).expect("finite JSON") + "\n"
        }
        _ => turn_table(&t),
    };
    emit(&text, None)
}

/// The keys of `turns solve --format json`: every field of the turn (its serialization).
fn turn_json(t: &SteadyTurn) -> Value {
    serde_json::to_value(t).expect("serializable")
}

fn turn_table(t: &SteadyTurn) -> String {
    let num = |v: f64| format!("{v:.12}");
    let rows = [
        ("lean", num(t.lean), "rad"),
        ("steer", num(t.steer), "rad"),
        ("pitch", num(t.pitch), "rad"),
        ("handlebar", t.handlebar.as_str().to_string(), ""),
        ("speed", num(t.speed), "m/s"),
        ("rear_wheel_rate", num(t.rear_wheel_rate), "rad/s"),
        ("front_wheel_rate", num(t.front_wheel_rate), "rad/s"),
        ("yaw_rate", num(t.yaw_rate), "rad/s"),
        (
            "radius_rear_wheel_centre",
            num(t.radius_rear_wheel_centre),
            "m",
        ),
        ("radius_rear_contact", num(t.radius_rear_contact), "m"),
        ("radius_front_contact", num(t.radius_front_contact), "m"),
        ("steer_torque", format!("{:.3e}", t.steer_torque), "N m"),
        (
            "friction needed",
            format!("rear {:.4}, front {:.4}", t.friction[0], t.friction[1]),
            "",
        ),
        ("stable", t.stable.to_string(), ""),
    ];
    let mut out = String::new();
    for (k, v, u) in rows {
        let _ = writeln!(out, "{k:<25} {v:>22} {u}");
    }
    let eig: Vec<String> = t
        .eigenvalues
        .iter()
        .map(|l| format!("{:.9}{:+.9}i", l.re, l.im))
        .collect();
    let _ = writeln!(out, "{:<25} {}", "eigenvalues [1/s]", eig.join("  "));
    out
}

/// `START:STOP:STEP` or a comma-separated list of numbers.
fn values(name: &str, s: &str) -> Result<Vec<f64>, Failure> {
    bike_core::sweep::parse_values(s).map_err(|e| Failure::input(format!("--{name} {s}: {e}")))
}

fn torque_map(a: TorqueMapArgs) -> Result<(), Failure> {
    let bicycle = load_nonlinear_bicycle(&a.bicycle)?;
    let p = &bicycle.parameters;
    let speeds = values("speeds", &a.speeds)?;
    let radii = values("radii", &a.radii)?;
    let turns = SteadyTurns::new(p)?;
    let map = turns.torque_map(&speeds, &radii)?;
    let text = match a.out.format {
        Format::Json => {
            let cells: Vec<Value> = map
                .turns
                .iter()
                .enumerate()
                .flat_map(|(i, row)| {
                    row.iter().enumerate().map(move |(j, t)| match t {
                        Some(t) => {
                            let mut v = turn_json(t);
                            v["speed_index"] = json!(i);
                            v["radius_index"] = json!(j);
                            v
                        }
                        None => json!({"speed_index": i, "radius_index": j, "error": "not found"}),
                    })
                })
                .collect();
            serde_json::to_string(&json!({
                "speeds": map.speeds,
                "radii": map.radii,
                "turns": cells,
            }))
            .expect("finite JSON")
                + "\n"
        }
        _ => {
            let mut out = String::from(
                "speed,radius_rear_wheel_centre,lean,steer,handlebar,steer_torque,stable\n",
            );
            for (i, row) in map.turns.iter().enumerate() {
                for (j, t) in row.iter().enumerate() {
                    match t {
                        Some(t) => {
                            let _ = writeln!(
                                out,
                                "{},{},{},{},{},{},{}",
                                map.speeds[i],
                                map.radii[j],
                                t.lean,
                                t.steer,
                                t.handlebar.as_str(),
                                t.steer_torque,
                                t.stable
                            );
                        }
                        None => {
                            let _ = writeln!(out, "{},{},,,,,", map.speeds[i], map.radii[j]);
                        }
                    }
                }
            }
            out
        }
    };
    emit(&text, a.out.output.as_deref())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A family cut short by its most points says so in the table, with what may help; an
    /// end of the bicycle's own (a capsize bifurcation) carries no such note.
    #[test]
    fn ends_of_the_continuation_carry_a_remedy() {
        let p = bike_core::Parameters::benchmark();
        let turns = SteadyTurns::new(&p).unwrap();
        let short = FamilyOptions {
            max_points: 10,
            min_points: 10,
            ..FamilyOptions::default()
        };
        let fams = turns.families(&short).unwrap();
        assert!(
            fams.iter()
                .any(|f| f.ends.iter().any(|e| e.reason == FamilyEnd::MaxSteps))
        );
        let text = families_table("benchmark", &fams);
        assert!(text.contains("max-steps"), "{text}");
        assert!(
            text.contains("not an end of it: a larger --max-step takes fewer"),
            "{text}"
        );
        let full = turns.families(&FamilyOptions::default()).unwrap();
        let text = families_table("benchmark", &full);
        assert!(!text.contains("not an end of"), "{text}");
    }
}
