//! `bike optimize`: optimal manoeuvres by direct collocation.

use super::load_nonlinear_bicycle;
use crate::Failure;
use crate::output::emit;
use bike_core::NonlinearModel;
use bike_core::optimal::{Solution, SolverOptions, lane_change, nodes_trajectory};
use clap::{Args, Subcommand, ValueEnum};
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub enum OptimizeCommand {
    /// Least-effort lane change: from straight running to straight running shifted sideways.
    LaneChange(LaneChangeArgs),
}

#[derive(Debug, Args)]
pub struct LaneChangeArgs {
    /// Preset name (`benchmark`) or parameter file.
    #[arg(long, default_value = "benchmark")]
    bicycle: String,
    /// Forward speed at the start, m/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 5.0)]
    speed: f64,
    /// Lateral shift, m (positive to the right).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    shift: f64,
    /// Length of the manoeuvre along the start's heading at the start's speed, m (its
    /// duration is length / speed).
    #[arg(long, allow_negative_numbers = true, default_value_t = 18.0)]
    length: f64,
    /// Collocation nodes (at least 10).
    #[arg(long, default_value_t = 180)]
    nodes: usize,
    /// What to minimize: `effort`, the integral of the squared steer torque.
    #[arg(long, value_enum, default_value_t = Objective::Effort)]
    objective: Objective,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Write the manoeuvre as an MCAP file (opens in Foxglove).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Plot the path, lean and steer, and the steer torque (.svg or .png).
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Objective {
    Effort,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Format {
    Table,
    Json,
}

pub fn run(c: OptimizeCommand) -> Result<(), Failure> {
    match c {
        OptimizeCommand::LaneChange(a) => run_lane_change(a),
    }
}

fn run_lane_change(a: LaneChangeArgs) -> Result<(), Failure> {
    if let Some(path) = &a.plot {
        crate::plot::check_plot_path(path)?;
    }
    let bicycle = load_nonlinear_bicycle(&a.bicycle)?;
    let model = NonlinearModel::new(&bicycle.parameters)?;
    let Objective::Effort = a.objective;
    let s = lane_change(
        &model,
        a.speed,
        a.shift,
        a.length,
        a.nodes,
        &SolverOptions::default(),
    )?;
    let text = match a.format {
        Format::Json => serde_json::to_string_pretty(&json_of(&s)).expect("finite JSON") + "\n",
        Format::Table => table(&s),
    };
    if !s.converged {
        // The last iterate, for the record, and a one-line failure.
        emit(&text, None)?;
        return Err(Failure {
            code: 1,
            message: format!(
                "the lane change did not converge in {} iterations (constraint violation {:.1e}, \
                 stationarity {:.1e}); the last iterate is printed: try a smaller shift, a \
                 longer length or more nodes",
                s.iterations, s.max_constraint_violation, s.stationarity
            ),
        });
    }
    let run = nodes_trajectory(&model, &s)?;
    if let Some(path) = &a.output {
        let mut meta = std::collections::BTreeMap::new();
        meta.insert(
            "command_line".to_string(),
            std::env::args().collect::<Vec<_>>().join(" "),
        );
        bike_core::io::mcap::write_simulation(path, &model, &run, meta)?;
    }
    if let Some(path) = &a.plot {
        crate::plot::manoeuvre(path, &bicycle.label, &run)?;
    }
    emit(&text, None)
}

/// The `--format json` object; its keys are an interface (README, "bike optimize").
pub fn json_of(s: &Solution) -> Value {
    let nodes: Vec<Value> = s
        .times
        .iter()
        .zip(s.states.iter().zip(&s.inputs))
        .map(|(t, (x, u))| {
            json!({"t": t, "x": x[0], "y": x[1], "yaw": x[2], "lean": x[3], "steer": x[4],
                   "lean_rate": x[5], "steer_rate": x[6], "rear_wheel_rate": x[7],
                   "steer_torque": u[0]})
        })
        .collect();
    json!({
        "converged": s.converged,
        "iterations": s.iterations,
        "objective": s.objective,
        "max_constraint_violation": s.max_constraint_violation,
        "stationarity": s.stationarity,
        "time": s.times.last(),
        "nodes": nodes,
    })
}

fn table(s: &Solution) -> String {
    let mut out = String::new();
    let last = s.states.last().cloned().unwrap_or_default();
    let peak = s.inputs.iter().fold(0.0f64, |m, u| m.max(u[0].abs()));
    let peak_lean = s.states.iter().fold(0.0f64, |m, x| m.max(x[3].abs()));
    let _ = writeln!(
        out,
        "converged:                {} after {} iterations",
        s.converged, s.iterations
    );
    let _ = writeln!(out, "objective (∫ T_delta²):   {:.9e} N² m² s", s.objective);
    let _ = writeln!(
        out,
        "max constraint violation: {:.3e}; stationarity {:.3e}",
        s.max_constraint_violation, s.stationarity
    );
    let _ = writeln!(
        out,
        "duration:                 {:.6} s on {} nodes",
        s.times.last().copied().unwrap_or(0.0),
        s.times.len()
    );
    let _ = writeln!(out, "peak |steer torque|:      {peak:.6} N m");
    let _ = writeln!(out, "peak |lean|:              {peak_lean:.6} rad");
    if last.len() == 8 {
        let _ = writeln!(
            out,
            "end:                      x {:.6} m, y {:.6} m, yaw {:.3e} rad",
            last[0], last[1], last[2]
        );
    }
    out
}
