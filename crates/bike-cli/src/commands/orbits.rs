//! `bike orbits`: the Hopf point at the weave speed and the branch of periodic weave motions
//! born there.

use super::load_bicycle;
use crate::Failure;
use crate::args::{BicycleArgs, Format, formats, named};
use crate::output::emit;
use bike_core::Handlebar;
use bike_core::NonlinearModel;
use bike_core::hopf::HopfPoint;
use bike_core::periodic::{
    BranchEnd, BranchOptions, BranchPoint, CollocationOptions, Continuation, EnergyDirection,
    OrbitBranch, PeriodicOrbit,
};
use clap::Args;
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct OrbitsArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// Straight running with the handlebar forward or turned through pi.
    #[arg(long, value_parser = named::<Handlebar>(), default_value_t = Handlebar::Forward)]
    handlebar: Handlebar,
    /// Orbits of the branch to compute.
    #[arg(long, default_value_t = 20)]
    max_orbits: usize,
    /// Spacing of the orbits' energy levels, as the speed of straight running on them, m/s
    /// (with `--continuation arclength`, the first arclength step, in the same unit).
    #[arg(long, default_value_t = 0.02)]
    step: f64,
    /// How the branch is followed: on energy levels `step` apart (stops at a fold in
    /// energy), or by pseudo-arclength (round folds, with the notable points and the end).
    #[arg(long, value_parser = named::<Continuation>(), default_value_t = Continuation::Energy)]
    continuation: Continuation,
    /// Start from an approximately periodic run instead of the Hopf point: a CSV file of
    /// `bike sim --csv` (its columns `time`, `lean`, `steer`, `lean_rate`, `steer_rate`,
    /// `rear_wheel_rate`). The orbit in its last full period (between upward zero crossings
    /// of lean) is converged and the branch through it followed by pseudo-arclength.
    #[arg(long, value_name = "CSV")]
    from: Option<PathBuf>,
    /// With `--from`: which way along the energy the branch goes first.
    #[arg(long, value_parser = named::<EnergyDirection>(), default_value_t = EnergyDirection::Down, requires = "from")]
    direction: EnergyDirection,
    /// Mesh intervals of the collocation.
    #[arg(long, default_value_t = CollocationOptions::default().intervals)]
    intervals: usize,
    /// Move the mesh points to equidistribute the collocation error, orbit by orbit (the
    /// default mesh is equal).
    #[arg(long)]
    adaptive_mesh: bool,
    /// Output format.
    #[arg(long, value_parser = formats(&[Format::Table, Format::Json]), default_value_t = Format::Table)]
    format: Format,
    /// Write to this file instead of stdout; a name ending in `.mcap` gets the branch as
    /// MCAP channels (`/orbits/hopf`, `/orbits/branch`) and one period of `--mcap-orbits`
    /// of its orbits, one after another, as a 3-D scene with state channels.
    #[arg(long)]
    output: Option<PathBuf>,
    /// Orbits played in the MCAP file: this many, evenly spaced along the branch, the first
    /// and the last included.
    #[arg(long, default_value_t = 5)]
    mcap_orbits: usize,
    /// Plot the bifurcation diagram: lean amplitude against mean speed (.svg, .png).
    #[arg(long)]
    plot: Option<PathBuf>,
}

pub fn run(a: OrbitsArgs) -> Result<(), Failure> {
    if let Some(path) = &a.plot {
        crate::plot::check_plot_path(path)?;
    }
    let mcap = a.output.as_ref().filter(|p| {
        p.extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("mcap"))
    });
    if mcap.is_some() && a.mcap_orbits == 0 {
        return Err(Failure::input("--mcap-orbits must be at least 1, got 0"));
    }
    let bicycle = load_bicycle(&a.bicycle)?;
    let model = NonlinearModel::new(&bicycle.parameters)?;
    let handlebar = a.handlebar;
    let hopf = model.weave_hopf(handlebar)?;
    let opts = CollocationOptions {
        intervals: a.intervals,
        adaptive_mesh: a.adaptive_mesh,
        ..CollocationOptions::default()
    };
    let branch_options = BranchOptions::new(a.max_orbits, a.step, opts);
    let mut branch = match (&a.from, a.continuation) {
        (Some(path), _) => {
            let (times, states) = read_run(path)?;
            let start = model.orbit_from_samples(&times, &states, handlebar, &opts)?;
            let direction = a.direction;
            model.orbit_branch_from(
                &start.times,
                &start.states,
                start.period,
                handlebar,
                direction,
                &branch_options,
            )?
        }
        (None, Continuation::Energy) => {
            model.weave_orbit_levels(&hopf, a.max_orbits, a.step, &opts)?
        }
        (None, Continuation::Arclength) => model.orbit_branch(&hopf, &branch_options)?,
    };
    let orbits = std::mem::take(&mut branch.orbits);
    if let Some(path) = &a.plot {
        // Straight running's stable speeds, from its linear model (a range open at the end
        // of the speed grid runs on past the plot).
        let stable: Vec<[f64; 2]> = model
            .straight_running_critical_speeds(handlebar)?
            .stable_speed_ranges
            .iter()
            .map(|r| r.within(0.0, f64::INFINITY))
            .collect();
        crate::plot::orbits(
            path,
            &bicycle.label,
            &hopf,
            &orbits,
            a.from.is_none(),
            &stable,
        )?;
    }
    if let Some(path) = mcap {
        let periods = crate::plot::evenly_spaced(orbits.len(), a.mcap_orbits)
            .into_iter()
            .map(|i| Ok((i, orbits[i].one_period(&model, 100.0)?)))
            .collect::<Result<Vec<_>, bike_core::BikeError>>()?;
        let mut meta = std::collections::BTreeMap::new();
        meta.insert(
            "command_line".to_string(),
            std::env::args().collect::<Vec<_>>().join(" "),
        );
        bike_core::io::mcap::write_orbits(path, &model, &hopf, &orbits, &periods, meta)?;
        return Ok(());
    }
    let text = match a.format {
        Format::Json => {
            let mut value = json(&hopf, &orbits);
            value["points"] = points_json(&branch.points);
            value["end"] = json!(branch.end.as_str());
            serde_json::to_string(&value).expect("finite JSON") + "\n"
        }
        _ => table(&hopf, &orbits) + &branch_table(&branch),
    };
    emit(&text, a.output.as_deref())
}

/// The times and hands-free states (`[lean, steer, lean_rate, steer_rate,
/// rear_wheel_rate]`) of a run written by `bike sim --csv`.
fn read_run(path: &std::path::Path) -> Result<(Vec<f64>, Vec<[f64; 5]>), Failure> {
    let name = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::input(format!("--from {name}: cannot read it: {e}")))?;
    let mut lines = text.lines().enumerate();
    let header: Vec<&str> = lines
        .next()
        .map(|(_, h)| h.split(',').map(str::trim).collect())
        .unwrap_or_default();
    let columns = [
        "time",
        "lean",
        "steer",
        "lean_rate",
        "steer_rate",
        "rear_wheel_rate",
    ];
    let at: Vec<usize> = columns
        .iter()
        .map(|c| {
            header.iter().position(|h| h == c).ok_or_else(|| {
                Failure::input(format!(
                    "--from {name}: no column `{c}` (a run of `bike sim --csv` has {})",
                    columns.join(", ")
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    let (mut times, mut states) = (Vec::new(), Vec::new());
    for (i, line) in lines.filter(|(_, l)| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let mut row = [0.0; 6];
        for (k, &c) in at.iter().enumerate() {
            let cell = cells.get(c).copied().unwrap_or("");
            row[k] = cell.parse().map_err(|_| {
                Failure::input(format!(
                    "--from {name}, line {}: `{}` is not a number: {cell:?}",
                    i + 1,
                    columns[k]
                ))
            })?;
        }
        times.push(row[0]);
        states.push([row[1], row[2], row[3], row[4], row[5]]);
    }
    Ok((times, states))
}

/// The notable points of a pseudo-arclength branch (`points` of `--format json`).
fn points_json(points: &[BranchPoint]) -> Value {
    points
        .iter()
        .map(|p| {
            json!({
                "kind": p.kind.as_str(),
                "index": p.index,
                "mean_speed": p.mean_speed,
                "energy": p.energy,
                "period": p.period,
                "lean_amplitude": p.lean_amplitude,
                "multiplier": p.multiplier,
                "stable_after": p.stable_after,
                "located": p.located,
            })
        })
        .collect()
}

fn branch_table(b: &OrbitBranch) -> String {
    let mut out = String::new();
    for p in &b.points {
        let _ = writeln!(
            out,
            "{} between orbits {} and {}{}: mean speed {:.6} m/s, energy {:.6} J, period {:.6} s, \
             lean amplitude {:.4} deg{}",
            p.kind.as_str(),
            p.index - 1,
            p.index,
            if p.located { "" } else { " (midway)" },
            p.mean_speed,
            p.energy,
            p.period,
            p.lean_amplitude.to_degrees(),
            if p.stable_after {
                ", stable after"
            } else {
                ", unstable after"
            }
        );
    }
    let remedy = match b.end {
        BranchEnd::NoConvergence => {
            " (no orbit on the next energy level, as past a fold in energy; \
             --continuation arclength goes round folds)"
        }
        _ => "",
    };
    let _ = writeln!(out, "the branch ends: {}{remedy}", b.end);
    out
}

/// The `--format json` object; its keys are an interface (docs/cli.md, "bike orbits").
pub fn json(hopf: &HopfPoint, orbits: &[PeriodicOrbit]) -> Value {
    let orbits: Vec<Value> = orbits
        .iter()
        .map(|o| {
            let [lean, steer, lean_rate, steer_rate, rear_wheel_rate] = o.state;
            json!({
                "period": o.period,
                "energy": o.energy,
                "mean_speed": o.mean_speed,
                "lean_amplitude": o.lean_amplitude,
                "steer_amplitude": o.steer_amplitude,
                "unfolding": o.unfolding,
                "floquet_multipliers": o.floquet_multipliers,
                "stable": o.stable,
                "state": {
                    "lean": lean,
                    "steer": steer,
                    "lean_rate": lean_rate,
                    "steer_rate": steer_rate,
                    "rear_wheel_rate": rear_wheel_rate,
                    "speed": o.speed,
                },
            })
        })
        .collect();
    json!({
        "hopf": {
            "handlebar": hopf.handlebar.as_str(),
            "speed": hopf.speed,
            "frequency": hopf.frequency,
            "period": hopf.period,
            "energy": hopf.energy,
            "first_lyapunov_coefficient": hopf.first_lyapunov_coefficient,
            "criticality": hopf.criticality.as_str(),
        },
        "orbits": orbits,
    })
}

fn table(hopf: &HopfPoint, orbits: &[PeriodicOrbit]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Hopf point at the weave speed {:.9} m/s: frequency {:.9} rad/s (period {:.6} s), first Lyapunov coefficient {:.6e}: {}",
        hopf.speed,
        hopf.frequency,
        hopf.period,
        hopf.first_lyapunov_coefficient,
        hopf.criticality.as_str()
    );
    let _ = writeln!(
        out,
        "{:>10} {:>12} {:>12} {:>12} {:>11} {:>10} {:>9}",
        "period_s", "mean_speed", "lean_amp", "steer_amp", "unfolding", "|mu|_max", "stable"
    );
    for o in orbits {
        let largest = o.floquet_multipliers[2..]
            .iter()
            .map(|m| m.re.hypot(m.im))
            .fold(0.0, f64::max);
        let _ = writeln!(
            out,
            "{:>10.6} {:>12.6} {:>12.6} {:>12.6} {:>11.1e} {:>10.6} {:>9}",
            o.period,
            o.mean_speed,
            o.lean_amplitude,
            o.steer_amplitude,
            o.unfolding,
            largest,
            o.stable
        );
    }
    out
}
