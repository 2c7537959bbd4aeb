//! `bike basin`: the basin of attraction of upright straight running over one or two
//! perturbations at a speed, or the disturbance tolerance against speed.

use super::load_bicycle;
use crate::Failure;
use crate::args::{BicycleArgs, CsvJson, Format, Output, parsed};
use crate::output::emit;
use bike_core::basin::{Basin, BasinOptions, Perturbation, basin, disturbance_tolerance};
use bike_core::{NonlinearModel, SpeedGrid};
use clap::Args;
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Debug, Args)]
pub struct BasinArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// Forward speed of the rear contact, m/s (a basin at one speed).
    #[arg(long, required_unless_present = "speeds", conflicts_with = "speeds")]
    speed: Option<f64>,
    /// Speeds START:STOP:STEP, m/s: the disturbance tolerance in the one `--vary` direction
    /// at each (the largest recoverable value up to the --vary grid's largest |value|).
    #[arg(long, value_parser = parsed::<SpeedGrid>)]
    speeds: Option<SpeedGrid>,
    /// A perturbation of upright straight running, NAME=START:STOP:STEP with NAME `lean`,
    /// `steer` (rad, or degrees with deg), `lean_rate` or `steer_rate` (rad/s); once or twice.
    #[arg(long, required = true, value_parser = parse_vary)]
    vary: Vec<(Perturbation, Vec<f64>)>,
    /// Horizon of each run, s.
    #[arg(long, default_value_t = BasinOptions::default().duration)]
    duration: f64,
    #[command(flatten)]
    out: Output<CsvJson>,
    /// Plot: the basin map (or curve), or the tolerance against speed (.svg, .png).
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// `NAME=START:STOP:STEP` (or comma-separated values), angles in rad or with `deg`.
fn parse_vary(s: &str) -> Result<(Perturbation, Vec<f64>), String> {
    let (name, values) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=START:STOP:STEP, got `{s}`"))?;
    let p: Perturbation = name
        .trim()
        .parse()
        .map_err(|e: bike_core::InputError| e.to_string())?;
    let text = values.trim();
    let degrees = text.split([':', ',']).any(bike_core::units::in_degrees);
    if degrees && p.unit() != "rad" {
        return Err(format!(
            "`{}` is a rate: give it in rad/s, without deg ({s})",
            p.as_str()
        ));
    }
    let values = if text.contains(':') {
        let [start, stop, step] =
            bike_core::units::parse_angle_grid(text).map_err(|e| e.to_string())?;
        SpeedGrid { start, stop, step }
            .speeds()
            .map_err(|e| format!("--vary {s}: {e}"))?
    } else {
        text.split(',')
            .map(bike_core::units::parse_angle)
            .collect::<Result<_, _>>()
            .map_err(|e| e.to_string())?
    };
    Ok((p, values))
}

pub fn run(a: BasinArgs) -> Result<(), Failure> {
    if let Some(path) = &a.plot {
        crate::plot::check_plot_path(path)?;
    }
    let bicycle = load_bicycle(&a.bicycle)?;
    let model = NonlinearModel::new(&bicycle.parameters)?;
    let opts = BasinOptions {
        duration: a.duration,
        ..BasinOptions::default()
    };
    static INTERRUPTED: AtomicBool = AtomicBool::new(false);
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::Relaxed));
    let text = match (a.speed, &a.speeds) {
        (Some(speed), _) => {
            let total: usize = a.vary.iter().map(|(_, v)| v.len()).product();
            let bar = indicatif::ProgressBar::with_draw_target(
                Some(total as u64),
                indicatif::ProgressDrawTarget::stderr(),
            );
            let progress = |n: usize| bar.set_position(n as u64);
            let b = basin(
                &model,
                speed,
                &a.vary,
                &opts,
                Some(&INTERRUPTED),
                Some(&progress),
            );
            bar.finish_and_clear();
            let b = b?;
            if let Some(path) = &a.plot {
                crate::plot::basin(path, &bicycle.label, &b)?;
            }
            match a.out.format {
                Format::Json => serde_json::to_string(&basin_json(&b)).expect("finite JSON") + "\n",
                _ => basin_csv(&b),
            }
        }
        (None, Some(grid)) => {
            let [(p, values)] = a.vary.as_slice() else {
                return Err(Failure::input(
                    "--speeds takes one --vary: the direction of the disturbance",
                ));
            };
            let max = values
                .iter()
                .copied()
                .max_by(|x, y| x.abs().total_cmp(&y.abs()))
                .unwrap_or(0.0);
            let speeds = grid.speeds()?;
            let t = disturbance_tolerance(&model, &speeds, *p, max, &opts, Some(&INTERRUPTED));
            let t = t?;
            if let Some(path) = &a.plot {
                crate::plot::tolerance(path, &bicycle.label, *p, &speeds, &t)?;
            }
            match a.out.format {
                Format::Json => {
                    serde_json::to_string(&tolerance_json(*p, max, &speeds, &t))
                        .expect("finite JSON")
                        + "\n"
                }
                _ => {
                    let mut out = format!("speed,{0},{0}_fails\n", p.as_str());
                    for (v, (lo, hi)) in speeds.iter().zip(&t) {
                        let hi = hi.map(|h| h.to_string()).unwrap_or_default();
                        let _ = writeln!(out, "{v},{lo},{hi}");
                    }
                    out
                }
            }
        }
        (None, None) => unreachable!("clap requires --speed or --speeds"),
    };
    emit(&text, a.out.output.as_deref())
}

/// The `--format json` object of a basin; its keys are an interface (docs/cli.md, "bike basin").
pub fn basin_json(b: &Basin) -> Value {
    serde_json::to_value(b).expect("a basin of finite numbers serializes")
}

fn basin_csv(b: &Basin) -> String {
    let mut out: String = b.vary.iter().map(|p| format!("{},", p.as_str())).collect();
    out.push_str("recovered,end_reason,end_time,detail\n");
    for p in &b.points {
        for v in &p.values {
            let _ = write!(out, "{v},");
        }
        let _ = writeln!(
            out,
            "{},{},{},{}",
            p.outcome.recovered,
            p.outcome.end_reason.as_str(),
            p.outcome.end_time,
            csv_field(p.outcome.detail.as_deref().unwrap_or(""))
        );
    }
    out
}

/// A text field of CSV: quoted (with its quotes doubled) where it holds a comma, a quote or
/// a line break (RFC 4180).
fn csv_field(text: &str) -> std::borrow::Cow<'_, str> {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\"")).into()
    } else {
        text.into()
    }
}

/// The `--speeds` JSON: per speed the largest recovering value and the smallest failing one
/// (null where even the largest tried recovers).
fn tolerance_json(p: Perturbation, max: f64, speeds: &[f64], t: &[(f64, Option<f64>)]) -> Value {
    let rows: Vec<Value> = speeds
        .iter()
        .zip(t)
        .map(|(v, (lo, hi))| json!({"speed": v, "value": lo, "fails_at": hi}))
        .collect();
    json!({"vary": p.as_str(), "max": max, "tolerance": rows})
}
