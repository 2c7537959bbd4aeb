//! `bike sim`: simulate the nonlinear bicycle (and optionally its linear companion).

use super::load_nonlinear_bicycle;
use crate::Failure;
use crate::args::{BicycleArgs, Format, angle, formats};
use crate::output::{emit, write_file};
use crate::plot;
use bike_core::kinematics::coordinate::*;
use bike_core::simulate::dop853::Tolerances;
use bike_core::simulate::{
    Controller, Cruise, Inputs, LinearTrajectory, Signal, SimOptions, Trajectory,
};
use bike_core::{LinearModel, NonlinearModel, ReducedState};
use clap::Args;
use serde_json::json;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct SimArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// Initial forward speed of the rear contact, m/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 4.6)]
    speed: f64,
    /// Initial lean, rad, or degrees with deg (5deg).
    #[arg(long, allow_hyphen_values = true, value_parser = angle, default_value_t = 0.0)]
    lean: f64,
    /// Initial steer, rad, or degrees with deg.
    #[arg(long, allow_hyphen_values = true, value_parser = angle, default_value_t = 0.0)]
    steer: f64,
    /// Initial lean rate, rad/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.5)]
    lean_rate: f64,
    /// Initial steer rate, rad/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    steer_rate: f64,
    /// Duration, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
    duration: f64,
    /// Output sample rate, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 100.0)]
    rate: f64,
    /// Steer torque: VALUE, step:START:VALUE, ramp:START:END:VALUE, pulse:START:DURATION:VALUE,
    /// sine:AMPLITUDE:FREQUENCY[:PHASE] or csv:PATH (time,value), N m.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    steer_torque: String,
    /// Lean torque, same forms as --steer-torque, N m.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    lean_torque: String,
    /// Drive torque on the rear wheel (reaction on the rear frame), same forms as
    /// --steer-torque, N m: positive drives forward, negative brakes.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    drive_torque: String,
    /// Hold this forward speed (m/s) with a drive torque added to --drive-torque:
    /// gain × (speed error), limited to ±--cruise-max-torque.
    #[arg(long, allow_negative_numbers = true)]
    cruise_speed: Option<f64>,
    /// Gain of the speed-holding drive, N m per m/s.
    #[arg(
        long,
        allow_negative_numbers = true,
        default_value_t = 20.0,
        requires = "cruise_speed"
    )]
    cruise_gain: f64,
    /// Largest drive (and braking) torque of the speed-holding drive, N m.
    #[arg(
        long,
        allow_negative_numbers = true,
        default_value_t = 15.0,
        requires = "cruise_speed"
    )]
    cruise_max_torque: f64,
    /// Balance controller: none, lqr (designed at --speed), scheduled (steer-torque LQR
    /// scheduled in the current forward speed, for runs whose speed changes) or
    /// gains:K11,...,K24.
    #[arg(long, default_value = "none")]
    controller: String,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-10)]
    rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value_t = 1e-12)]
    atol: f64,
    /// Also run the linear model from the same perturbation.
    #[arg(long)]
    linear: bool,
    /// Write the run as an MCAP file (opens in Foxglove: state, contact forces, inputs, /tf
    /// and a 3D scene).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Write the samples as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Plot lean, steer and speed against time (.svg or .png).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Summary format.
    #[arg(long, value_parser = formats(&[Format::Table, Format::Json]), default_value_t = Format::Table)]
    format: Format,
}

/// The torque signal of the flag `flag` (named in the error).
fn signal(flag: &str, spec: &str) -> Result<Signal, Failure> {
    match spec.strip_prefix("csv:") {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                Failure::input(format!("--{flag}: cannot read torque table {path}: {e}"))
            })?;
            Signal::from_csv(&text).map_err(|e| Failure::input(format!("--{flag}: {e}")))
        }
        None => spec
            .parse::<Signal>()
            .map_err(|e| Failure::input(format!("--{flag}: {e}"))),
    }
}

/// A simulated run of the nonlinear model, and of the linear one when `--linear` asks.
pub struct SimRun {
    /// The model simulated.
    pub bike: NonlinearModel,
    /// The nonlinear run.
    pub run: Trajectory,
    /// The linear companion run.
    pub linear: Option<LinearTrajectory>,
}

/// Simulate `p` as `a` asks; `control` may stop the run and reports its progress.
pub fn simulate(
    p: &bike_core::Parameters,
    a: &SimArgs,
    control: &bike_core::simulate::RunControl<'_>,
) -> Result<SimRun, Failure> {
    let bike = NonlinearModel::new(p)?;
    let linear = LinearModel::new(p)?;
    if !a.speed.is_finite() {
        return Err(Failure::input(format!(
            "--speed must be finite, got {}",
            a.speed
        )));
    }
    let feedback = a
        .controller
        .parse::<Controller>()?
        .feedback(&linear, a.speed)?;
    let inputs = Inputs {
        lean: signal("lean-torque", &a.lean_torque)?,
        steer: signal("steer-torque", &a.steer_torque)?,
        drive: signal("drive-torque", &a.drive_torque)?,
        feedback,
        cruise: a.cruise_speed.map(|speed| Cruise {
            speed,
            gain: a.cruise_gain,
            max_torque: a.cruise_max_torque,
        }),
    };
    let opts = SimOptions {
        duration: a.duration,
        rate: a.rate,
        tolerances: Tolerances {
            rtol: a.rtol,
            atol: a.atol,
            ..Default::default()
        },
        ..Default::default()
    };
    let initial = ReducedState {
        lean: a.lean,
        steer: a.steer,
        lean_rate: a.lean_rate,
        steer_rate: a.steer_rate,
        ..ReducedState::rolling(a.speed, p.rR)
    };
    let run = bike.simulate_with(&initial, &inputs, &opts, control)?;
    let linear = if a.linear {
        Some(linear.simulate(
            a.speed,
            [a.lean, a.steer, a.lean_rate, a.steer_rate],
            &inputs,
            &SimOptions {
                duration: run.end_time.max(1.0 / a.rate),
                ..opts
            },
        )?)
    } else {
        None
    };
    Ok(SimRun { bike, run, linear })
}

/// The samples a run with these options asks for (the work of one request).
pub fn samples(a: &SimArgs) -> f64 {
    (a.duration * a.rate).abs()
}

/// The torque signals name a file (`csv:PATH`), which a server must not read.
pub fn reads_files(a: &SimArgs) -> bool {
    [&a.steer_torque, &a.lean_torque, &a.drive_torque]
        .iter()
        .any(|s| s.starts_with("csv:"))
}

/// The options as the MCAP file's metadata records them.
pub fn options_json(a: &SimArgs) -> serde_json::Value {
    json!({"duration": a.duration, "rate": a.rate, "rtol": a.rtol, "atol": a.atol,
           "speed": a.speed, "lean": a.lean, "steer": a.steer, "lean_rate": a.lean_rate,
           "steer_rate": a.steer_rate, "steer_torque": a.steer_torque,
           "lean_torque": a.lean_torque, "drive_torque": a.drive_torque,
           "cruise_speed": a.cruise_speed, "cruise_gain": a.cruise_gain,
           "cruise_max_torque": a.cruise_max_torque,
           "controller": a.controller})
}

pub fn run(a: SimArgs) -> Result<(), Failure> {
    if let Some(path) = &a.plot {
        plot::check_plot_path(path)?;
    }
    let bicycle = load_nonlinear_bicycle(&a.bicycle)?;
    let p = &bicycle.parameters;
    // Ctrl-C stops the run after the current step; what was computed is still written.
    static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, std::sync::atomic::Ordering::Relaxed));
    // A progress bar on stderr, only on a terminal (indicatif hides it otherwise).
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(1000),
        indicatif::ProgressDrawTarget::stderr(),
    );
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {percent:>3}% simulated, {elapsed} elapsed",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let progress = |f: f64| bar.set_position((f.clamp(0.0, 1.0) * 1000.0) as u64);
    // One run: its samples on the second core, pipelined with the integration.
    let control = bike_core::simulate::RunControl {
        cancel: Some(&INTERRUPTED),
        progress: Some(&progress),
        sample_thread: true,
        ..Default::default()
    };
    let SimRun {
        bike,
        run,
        linear: lin,
    } = simulate(p, &a, &control)?;
    bar.finish_and_clear();
    if let Some(path) = &a.output {
        let mut meta = std::collections::BTreeMap::new();
        meta.insert(
            "command_line".to_string(),
            std::env::args().collect::<Vec<_>>().join(" "),
        );
        meta.insert("options".to_string(), options_json(&a).to_string());
        bike_core::io::mcap::write_simulation(path, &bike, &run, meta)?;
    }
    if let Some(path) = &a.csv {
        write_file(path, &csv(&run, lin.as_ref()))?;
    }
    if let Some(path) = &a.plot {
        plot::simulation(path, &bicycle.label, &run, lin.as_ref())?;
    }
    let text = match a.format {
        Format::Json => {
            serde_json::to_string_pretty(&summary_json(&run, lin.as_ref())).expect("finite JSON")
                + "\n"
        }
        _ => summary_table(&run),
    };
    emit(&text, None)
}

/// The work of each input from the start to the end, J.
/// The `--format json` summary; its keys are an interface (docs/cli.md, "bike sim").
pub fn summary_json(run: &Trajectory, lin: Option<&LinearTrajectory>) -> serde_json::Value {
    let mut v = serde_json::to_value(run.summary()).expect("a summary of finite numbers");
    if let Some(l) = lin {
        let x = l.state.last().copied().unwrap_or([0.0; 4]);
        v["linear_final"] =
            json!({"lean": x[0], "steer": x[1], "lean_rate": x[2], "steer_rate": x[3]});
    }
    v
}

/// The samples for plots: time, lean, steer, yaw, the rear contact's path `x, y` and the
/// speed (and the linear run's lean and steer), SI units.
pub fn trajectory_json(run: &Trajectory, lin: Option<&LinearTrajectory>) -> serde_json::Value {
    let of = |k: usize| run.q.iter().map(|q| q[k]).collect::<Vec<_>>();
    let mut v = json!({
        "time": run.time, "lean": of(LEAN), "steer": of(STEER), "yaw": of(YAW),
        "x": of(X), "y": of(Y), "speed": run.speed,
    });
    if let Some(l) = lin {
        v["linear"] = json!({
            "time": l.time,
            "lean": l.state.iter().map(|x| x[0]).collect::<Vec<_>>(),
            "steer": l.state.iter().map(|x| x[1]).collect::<Vec<_>>(),
        });
    }
    v
}

fn summary_table(run: &Trajectory) -> String {
    let mut out = String::new();
    let q = run.q.last().copied().unwrap_or([0.0; 8]);
    let u = run.u.last().copied().unwrap_or([0.0; 8]);
    let _ = writeln!(
        out,
        "end reason:               {} at {:.6} s",
        run.end_reason, run.end_time
    );
    let _ = writeln!(
        out,
        "steps:                    {} accepted, {} rejected, {} evaluations",
        run.steps, run.rejected_steps, run.evaluations
    );
    let _ = writeln!(out, "energy drift (relative):  {:.3e}", run.energy_drift);
    let w = run.work.last().copied().unwrap_or([0.0; 3]);
    if w.iter().any(|x| *x != 0.0) {
        let _ = writeln!(
            out,
            "work of the inputs:       lean {:.6}, steer {:.6}, drive {:.6} J",
            w[0], w[1], w[2]
        );
    }
    let _ = writeln!(
        out,
        "max constraint residual:  {:.3e}",
        run.max_constraint_residual
    );
    let _ = writeln!(
        out,
        "final lean, steer, pitch: {:.9} {:.9} {:.9} rad",
        q[LEAN], q[STEER], q[PITCH]
    );
    let _ = writeln!(
        out,
        "final yaw, x, y:          {:.9} rad, {:.6} m, {:.6} m",
        q[YAW], q[X], q[Y]
    );
    let _ = writeln!(
        out,
        "final rates:              lean {:.9}, steer {:.9}, rear wheel {:.9} rad/s",
        u[LEAN], u[STEER], u[REAR_WHEEL]
    );
    let _ = writeln!(
        out,
        "final speed:              {:.6} m/s",
        run.speed.last().copied().unwrap_or(0.0)
    );
    out
}

fn csv(run: &Trajectory, lin: Option<&LinearTrajectory>) -> String {
    let mut out = String::from("time");
    for n in NAMES {
        let _ = write!(out, ",{n}");
    }
    for n in NAMES {
        let _ = write!(out, ",{n}_rate");
    }
    out.push_str(
        ",speed,energy,lean_torque,steer_torque,drive_torque,lean_work,steer_work,drive_work",
    );
    if lin.is_some() {
        out.push_str(",linear_lean,linear_steer");
    }
    out.push('\n');
    for i in 0..run.time.len() {
        let _ = write!(out, "{}", run.time[i]);
        for v in run.q[i].iter().chain(run.u[i].iter()) {
            let _ = write!(out, ",{v}");
        }
        let _ = write!(
            out,
            ",{},{},{},{},{},{},{},{}",
            run.speed[i],
            run.energy[i],
            run.inputs[i][0],
            run.inputs[i][1],
            run.inputs[i][2],
            run.work[i][0],
            run.work[i][1],
            run.work[i][2]
        );
        if let Some(l) = lin {
            match l.time.iter().position(|t| (t - run.time[i]).abs() < 1e-9) {
                Some(j) => {
                    let _ = write!(out, ",{},{}", l.state[j][0], l.state[j][1]);
                }
                None => out.push_str(",,"),
            }
        }
        out.push('\n');
    }
    out
}
