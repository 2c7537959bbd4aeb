//! `bike optimize`: optimal manoeuvres by direct collocation.

use super::load_nonlinear_bicycle;
use crate::Failure;
use crate::args::{BicycleArgs, Format, angle, formats, named};
use crate::output::emit;
use bike_core::NonlinearModel;
use bike_core::optimal::{
    Collocation, Manoeuvre, ManoeuvreObjective, ManoeuvreSettings, Path, STATE_NAMES, Solution,
    SolverEnd, SolverOptions, lane_change_with, nodes_trajectory, path_following,
};
use clap::{Args, Subcommand};
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub enum OptimizeCommand {
    /// Optimal lane change: from straight running to straight running shifted sideways.
    LaneChange(LaneChangeArgs),
    /// Optimal following of a given path (a CSV file of x, y points).
    Path(PathArgs),
}

#[derive(Debug, Args)]
pub struct LaneChangeArgs {
    /// Lateral shift, m (positive to the right).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    shift: f64,
    /// Length of the manoeuvre along the start's heading, m (its duration is length /
    /// speed unless the time is minimized).
    #[arg(long, allow_negative_numbers = true, default_value_t = 18.0)]
    length: f64,
    /// What to minimize: `effort` (∫ T_delta²), `tracking` (the squared distance to a
    /// quintic lane-change path) or `time` (with the drive torque, bounded torques).
    #[arg(long, value_parser = named::<ManoeuvreObjective>(), default_value_t = ManoeuvreObjective::Effort)]
    objective: ManoeuvreObjective,
    #[command(flatten)]
    common: ManoeuvreArgs,
}

#[derive(Debug, Args)]
pub struct PathArgs {
    /// The path: a CSV file of `x, y` points in m (an optional header line).
    #[arg(long)]
    path: PathBuf,
    /// What to minimize: `tracking` (the squared distance to the path, with a little
    /// effort); `effort` needs a --tracking-weight.
    #[arg(long, value_parser = named::<ManoeuvreObjective>(), default_value_t = ManoeuvreObjective::Tracking)]
    objective: ManoeuvreObjective,
    #[command(flatten)]
    common: ManoeuvreArgs,
}

/// The options both manoeuvres share.
#[derive(Debug, Args)]
pub struct ManoeuvreArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// Forward speed at the start, m/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 5.0)]
    speed: f64,
    /// Collocation nodes (at least 10).
    #[arg(long, default_value_t = 180)]
    nodes: usize,
    /// Weight of ∫ T_delta² dt, per N² m² s (default from --objective).
    #[arg(long, allow_negative_numbers = true)]
    effort_weight: Option<f64>,
    /// Weight of ∫ distance² dt to the path, per m² s (default from --objective).
    #[arg(long, allow_negative_numbers = true)]
    tracking_weight: Option<f64>,
    /// Weight of the duration, per s; positive frees the duration (default from
    /// --objective).
    #[arg(long, allow_negative_numbers = true)]
    time_weight: Option<f64>,
    /// Add the drive torque on the rear wheel as an input (always with --objective time).
    #[arg(long)]
    drive: bool,
    /// Bound on |steer torque|, N m.
    #[arg(long, allow_negative_numbers = true)]
    max_steer_torque: Option<f64>,
    /// Bound on |drive torque|, N m.
    #[arg(long, allow_negative_numbers = true)]
    max_drive_torque: Option<f64>,
    /// Bound on |lean|, rad, or degrees with deg (30deg).
    #[arg(long, value_parser = angle, allow_negative_numbers = true)]
    max_lean: Option<f64>,
    /// The collocation rule: `trapezoidal` (second order) or `backward-euler` (first
    /// order, opty's default).
    #[arg(long, value_parser = named::<Collocation>(), default_value_t = Collocation::Trapezoidal)]
    collocation: Collocation,
    /// Output format.
    #[arg(long, value_parser = formats(&[Format::Table, Format::Json]), default_value_t = Format::Table)]
    format: Format,
    /// Write the manoeuvre as an MCAP file (opens in Foxglove).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Plot the path, lean and steer, and the torques (.svg or .png).
    #[arg(long)]
    plot: Option<PathBuf>,
}

pub fn run(c: OptimizeCommand) -> Result<(), Failure> {
    match c {
        OptimizeCommand::LaneChange(a) => {
            let (shift, length) = (a.shift, a.length);
            solve_and_report(&a.common, a.objective, "lane change", None, |model, m| {
                lane_change_with(model, shift, length, m, &SolverOptions::default())
            })
        }
        OptimizeCommand::Path(a) => {
            let text = std::fs::read_to_string(&a.path).map_err(|e| Failure {
                code: 2,
                message: format!("--path {}: {e}", a.path.display()),
            })?;
            let path = Path::parse_csv(&text).map_err(|e| Failure {
                code: 2,
                message: format!("--path {}: {e}", a.path.display()),
            })?;
            solve_and_report(
                &a.common,
                a.objective,
                "path following",
                Some(&path),
                |model, m| path_following(model, &path, m, &SolverOptions::default()),
            )
        }
    }
}

/// The manoeuvre of `args` under `objective`: weights and bounds from the flags, solved by
/// `solve`, reported, written and plotted.
fn solve_and_report(
    a: &ManoeuvreArgs,
    objective: ManoeuvreObjective,
    what: &str,
    path: Option<&Path>,
    solve: impl Fn(&NonlinearModel, &Manoeuvre) -> Result<Solution, bike_core::BikeError>,
) -> Result<(), Failure> {
    if let Some(plot) = &a.plot {
        crate::plot::check_plot_path(plot)?;
    }
    let bicycle = load_nonlinear_bicycle(&a.bicycle)?;
    let model = NonlinearModel::new(&bicycle.parameters)?;
    let settings = ManoeuvreSettings {
        effort_weight: a.effort_weight,
        tracking_weight: a.tracking_weight,
        time_weight: a.time_weight,
        drive: a.drive,
        max_steer_torque: a.max_steer_torque,
        max_drive_torque: a.max_drive_torque,
        max_lean: a.max_lean,
        collocation: a.collocation,
    };
    let m = Manoeuvre::configured(objective, a.speed, a.nodes, path.is_some(), &settings);
    let s = solve(&model, &m)?;
    let text = match a.format {
        Format::Json => {
            serde_json::to_string_pretty(&json_of(&s, m.drive)).expect("finite JSON") + "\n"
        }
        _ => table(&s, &m, path.is_some()),
    };
    if !s.converged() {
        // The last iterate, for the record, and a one-line failure.
        emit(&text, None)?;
        let how = match s.end {
            SolverEnd::NoAcceptableStep => {
                format!(
                    "did not converge: no acceptable step after {} iterations",
                    s.iterations
                )
            }
            _ => format!("did not converge in {} iterations", s.iterations),
        };
        return Err(Failure {
            code: 1,
            message: format!(
                "the {what} {how} (constraint violation {:.1e}, stationarity {:.1e}); the last \
                 iterate is printed: try a gentler manoeuvre, a longer length, looser bounds or \
                 more nodes",
                s.max_constraint_violation, s.stationarity
            ),
        });
    }
    let run = nodes_trajectory(&model, &s, m.drive)?;
    if let Some(file) = &a.output {
        let mut meta = std::collections::BTreeMap::new();
        meta.insert(
            "command_line".to_string(),
            std::env::args().collect::<Vec<_>>().join(" "),
        );
        bike_core::io::mcap::write_simulation(file, &model, &run, meta)?;
    }
    if let Some(plot) = &a.plot {
        crate::plot::manoeuvre(plot, &bicycle.label, &run, path)?;
    }
    emit(&text, None)
}

/// The `--format json` object; its keys are an interface (docs/cli.md, "bike optimize").
pub fn json_of(s: &Solution, drive: bool) -> Value {
    let nodes: Vec<Value> = s
        .times
        .iter()
        .zip(s.states.iter().zip(&s.inputs))
        .map(|(t, (x, u))| {
            let mut node = json!({"t": t, "steer_torque": u[0]});
            for (name, value) in STATE_NAMES.iter().zip(x) {
                node[*name] = json!(value);
            }
            if drive {
                node["drive_torque"] = json!(u[1]);
            }
            node
        })
        .collect();
    json!({
        "converged": s.converged(),
        "iterations": s.iterations,
        "objective": s.objective,
        "max_constraint_violation": s.max_constraint_violation,
        "stationarity": s.stationarity,
        "complementarity": s.complementarity,
        "time": s.times.last(),
        "nodes": nodes,
    })
}

fn table(s: &Solution, m: &Manoeuvre, tracking: bool) -> String {
    let mut out = String::new();
    let last = s.states.last().cloned().unwrap_or_default();
    let peak = |i: usize| s.inputs.iter().fold(0.0f64, |a, u| a.max(u[i].abs()));
    let peak_lean = s.states.iter().fold(0.0f64, |a, x| a.max(x[3].abs()));
    let _ = writeln!(
        out,
        "converged:                {} after {} iterations",
        s.converged(),
        s.iterations
    );
    let mut terms = vec![format!("{} ∫ T_delta²", m.effort_weight)];
    if m.drive {
        terms.push(format!("{} ∫ T_d²", m.drive_effort_weight));
    }
    if m.tracking_weight > 0.0 || tracking {
        terms.push(format!("{} ∫ distance²", m.tracking_weight));
    }
    if m.time_weight > 0.0 {
        terms.push(format!("{} T", m.time_weight));
    }
    let _ = writeln!(
        out,
        "objective:                {:.9e} ({})",
        s.objective,
        terms.join(" + ")
    );
    let _ = writeln!(
        out,
        "max constraint violation: {:.3e}; stationarity {:.3e}; complementarity {:.3e}",
        s.max_constraint_violation, s.stationarity, s.complementarity
    );
    let _ = writeln!(
        out,
        "duration:                 {:.6} s on {} nodes",
        s.times.last().copied().unwrap_or(0.0),
        s.times.len()
    );
    let _ = writeln!(out, "peak |steer torque|:      {:.6} N m", peak(0));
    if m.drive {
        let _ = writeln!(out, "peak |drive torque|:      {:.6} N m", peak(1));
    }
    let _ = writeln!(
        out,
        "peak |lean|:              {peak_lean:.6} rad ({:.3}°)",
        peak_lean.to_degrees()
    );
    if last.len() == 8 {
        let _ = writeln!(
            out,
            "end:                      x {:.6} m, y {:.6} m, yaw {:.3e} rad, rear wheel {:.6} rad/s",
            last[0], last[1], last[2], last[7]
        );
    }
    out
}
