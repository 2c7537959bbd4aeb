//! `bike sweep`: critical speeds and stable speed ranges over a grid of parameters.

use super::load_bicycle;
use crate::Failure;
use crate::args::{BicycleArgs, CsvJson, Format, Output, parsed};
use crate::output::emit;
use bike_core::SpeedGrid;
use bike_core::geometry::design::DESIGN_KEYS;
use bike_core::sweep::{ANGLE_KEYS, SweepAxis, sweep, sweep_design};
use clap::Args;
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// A varied parameter, KEY=START:STOP:STEP (SI units; angles in rad, or degrees with deg:
    /// head_angle=68deg:75deg:1deg); give it once or twice. KEY is a
    /// benchmark key (`c`, `lam`, `w`, `rF`, ...) or, with a bicycle built from its geometry
    /// (`--bicycle road-bike`), a geometric name: `trail`, `head_angle`, `wheelbase`,
    /// `front_wheel_diameter`, `fork_offset`, `chainstay`, `rider_mass`, `rider_height`.
    #[arg(long, required = true, value_parser = parsed::<SweepAxis>)]
    vary: Vec<SweepAxis>,
    /// Speeds START:STOP:STEP in m/s at which each bicycle is analysed. The grid only brackets
    /// the critical speeds, which are refined to 1e-13 m/s, so it can be coarse.
    #[arg(long, default_value = "0:10:0.1", value_parser = parsed::<SpeedGrid>)]
    speeds: SpeedGrid,
    #[command(flatten)]
    out: Output<CsvJson>,
    /// Plot: critical speeds against one parameter, or a stability map of two (.svg, .png).
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// A sweep in which no bicycle could be analysed is bad input: its first error, with a hint
/// where an angle was given in degrees as if radians.
fn every_point_failed(s: &bike_core::sweep::Sweep) -> Option<Failure> {
    let first = s.points.iter().find_map(|p| p.result.as_ref().err())?;
    if s.points.iter().any(|p| p.result.is_ok()) {
        return None;
    }
    let degrees = s.keys.iter().enumerate().find(|(i, k)| {
        ANGLE_KEYS.contains(k)
            && s.points
                .iter()
                .any(|p| p.values[*i].abs() > std::f64::consts::PI)
    });
    let hint = match degrees {
        Some((_, k)) => format!(
            " (angles are in radians; for degrees write e.g. {k}={}deg:...)",
            s.points[0].values.first().map_or(0.0, |v| v.round())
        ),
        None => String::new(),
    };
    Some(Failure::input(format!(
        "no point of the sweep could be analysed; the first: {first}{hint}"
    )))
}

/// The sweep `a` asks for around `bicycle` (its design for geometric names); `cancel` stops
/// it, `progress` hears the points done. A sweep in which no point could be analysed is an
/// error.
pub fn compute(
    bicycle: &bike_core::Bicycle,
    a: &SweepArgs,
    cancel: Option<&std::sync::atomic::AtomicBool>,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<bike_core::Sweep, Failure> {
    let speeds = a.speeds.speeds()?;
    let geometric = a.vary.iter().find(|x| DESIGN_KEYS.contains(&x.key));
    let s = match geometric {
        Some(axis) => {
            let design = bicycle.design.as_ref().ok_or_else(|| {
                Failure::input(format!(
                    "--vary {}: a geometric name needs a bicycle built from its geometry (--bicycle road-bike or a design file), not `{}`",
                    axis.key, bicycle.label
                ))
            })?;
            sweep_design(design, &a.vary, &speeds, cancel, progress)?
        }
        None => sweep(&bicycle.parameters, &a.vary, &speeds, cancel, progress)?,
    };
    match every_point_failed(&s) {
        Some(e) => Err(e),
        None => Ok(s),
    }
}

/// The number of bicycles times speeds a sweep asks for (the work of one request).
pub fn work(a: &SweepArgs) -> usize {
    let points: usize = a.vary.iter().map(|x| x.values.len()).product();
    let speeds = a.speeds.speeds().map_or(0, |v| v.len());
    points.saturating_mul(speeds)
}

pub fn run(a: SweepArgs) -> Result<(), Failure> {
    if let Some(path) = &a.plot {
        crate::plot::check_plot_path(path)?;
    }
    let bicycle = load_bicycle(&a.bicycle)?;
    let total: usize = a.vary.iter().map(|x| x.values.len()).product();
    static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, std::sync::atomic::Ordering::Relaxed));
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(total as u64),
        indicatif::ProgressDrawTarget::stderr(),
    );
    let progress = |n: usize| bar.set_position(n as u64);
    let s = compute(&bicycle, &a, Some(&INTERRUPTED), Some(&progress));
    bar.finish_and_clear();
    let s = s?;
    if let Some(path) = &a.plot {
        crate::plot::sweep(path, &bicycle.label, &s)?;
    }
    let text = match a.out.format {
        Format::Json => serde_json::to_string(&json(&s)).expect("finite JSON") + "\n",
        _ => {
            let mut out = s.keys.join(",");
            out.push_str(",weave_speed,capsize_speed,stable_from,stable_to,error\n");
            let num = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
            for pt in &s.points {
                let values: Vec<String> = pt.values.iter().map(|v| v.to_string()).collect();
                match &pt.result {
                    Ok((_, c)) => {
                        let first = c.stable_speed_ranges.first();
                        let _ = writeln!(
                            out,
                            "{},{},{},{},{},",
                            values.join(","),
                            num(c.weave_speed),
                            num(c.capsize_speed),
                            num(first.and_then(|r| r.from)),
                            num(first.and_then(|r| r.to))
                        );
                    }
                    Err(e) => {
                        let _ = writeln!(
                            out,
                            "{},,,,,\"{}\"",
                            values.join(","),
                            e.to_string().replace('"', "'")
                        );
                    }
                }
            }
            out
        }
    };
    emit(&text, a.out.output.as_deref())
}

/// The `--format json` object; its keys are an interface (docs/cli.md, "bike sweep").
pub fn json(s: &bike_core::Sweep) -> Value {
    let points: Vec<Value> = s
        .points
        .iter()
        .map(|pt| match &pt.result {
            Ok((_, c)) => json!({
                "values": pt.values,
                "weave_speed": c.weave_speed,
                "capsize_speed": c.capsize_speed,
                "stable_speed_ranges": if c.stable_speed_ranges.is_empty() { Value::Null } else { json!(c.stable_speed_ranges) },
            }),
            Err(e) => json!({
                "values": pt.values,
                "weave_speed": Value::Null,
                "capsize_speed": Value::Null,
                "stable_speed_ranges": Value::Null,
                "error": e.to_string(),
            }),
        })
        .collect();
    // `cancelled` stays for scripts that read it: an interrupted sweep is not printed.
    json!({"vary": s.keys, "points": points, "cancelled": false})
}
