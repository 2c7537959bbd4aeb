//! `bike support`: the riding-support study — a ride from walking pace to cruising speed
//! under the gain-scheduled steer controller, and the pushes it survives at each speed.

use super::load_nonlinear_bicycle;
use crate::Failure;
use crate::args::{BicycleArgs, Format, Output, TableJson, angle, parsed};
use crate::output::emit;
use bike_core::control::GainSchedule;
use bike_core::riding_support::{RidingSupport, RidingSupportOptions, riding_support};
use bike_core::simulate::Cruise;
use bike_core::{LinearModel, NonlinearModel, SpeedGrid};
use clap::Args;
use serde_json::{Value, json};
use std::fmt::Write;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Debug, Args)]
pub struct SupportArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// Forward speed at the start of the ride, m/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    start_speed: f64,
    /// Lean at the start of the ride, rad, or degrees with deg.
    #[arg(long, allow_hyphen_values = true, value_parser = angle, default_value_t = 0.05)]
    start_lean: f64,
    /// Cruising speed the drive brings the bicycle to and holds, m/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 5.0)]
    cruise_speed: f64,
    /// Largest drive torque, N m.
    #[arg(long, allow_negative_numbers = true, default_value_t = Cruise::new(0.0).max_torque)]
    max_drive_torque: f64,
    /// Length of the ride, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 20.0)]
    duration: f64,
    /// Speeds of the push study START:STOP:STEP, m/s.
    #[arg(long, default_value = "0.25:8:0.25", value_parser = parsed::<SpeedGrid>)]
    speeds: SpeedGrid,
    /// The lean-rate push a held speed must survive, rad/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.2)]
    hold_push: f64,
    #[command(flatten)]
    out: Output<TableJson>,
}

pub fn run(a: SupportArgs) -> Result<(), Failure> {
    let bicycle = load_nonlinear_bicycle(&a.bicycle)?;
    let p = &bicycle.parameters;
    let model = NonlinearModel::new(p)?;
    let schedule = GainSchedule::riding_support(&LinearModel::new(p)?)?;
    let opts = RidingSupportOptions {
        start_speed: a.start_speed,
        start_lean: a.start_lean,
        cruise: Cruise {
            max_torque: a.max_drive_torque,
            ..Cruise::new(a.cruise_speed)
        },
        duration: a.duration,
        speeds: a.speeds.speeds()?,
        hold_push: a.hold_push,
        ..RidingSupportOptions::default()
    };
    static INTERRUPTED: AtomicBool = AtomicBool::new(false);
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::Relaxed));
    let study = riding_support(&model, &schedule, &opts, Some(&INTERRUPTED));
    let study = study?;
    let text = match a.out.format {
        Format::Json => serde_json::to_string_pretty(&json_of(&study)).expect("finite JSON") + "\n",
        _ => table(&study, &opts),
    };
    emit(&text, a.out.output.as_deref())
}

/// The `--format json` object; its keys are an interface (docs/cli.md, "bike support").
pub fn json_of(s: &RidingSupport) -> Value {
    let ride = &s.ride;
    let tolerance: Vec<Value> = s
        .tolerance
        .iter()
        .map(|t| json!({"speed": t.speed, "controlled": t.controlled, "hands_free": t.hands_free}))
        .collect();
    json!({
        "ride": {
            "end_reason": ride.end_reason.as_str(),
            "end_time": ride.end_time,
            "final_speed": ride.speed.last(),
            "time_to_cruise": s.time_to_cruise,
            "peak_steer_torque": s.peak_steer_torque,
            "rms_steer_torque": s.rms_steer_torque,
            "peak_steer_power": s.peak_steer_power,
            "work": {"lean": s.work[0], "steer": s.work[1], "drive": s.work[2]},
            "energy_drift": ride.energy_drift,
        },
        "uncontrolled": {"end_reason": s.uncontrolled_end.reason.as_str(), "end_time": s.uncontrolled_end.time},
        "lowest_held_speed": s.lowest_held_speed,
        "lowest_hands_free_speed": s.lowest_hands_free_speed,
        "tolerance": tolerance,
    })
}

fn table(s: &RidingSupport, o: &RidingSupportOptions) -> String {
    let mut out = String::new();
    let ride = &s.ride;
    let opt =
        |v: Option<f64>, unit: &str| v.map_or("none".to_string(), |x| format!("{x:.2} {unit}"));
    let _ = writeln!(
        out,
        "ride from {} m/s (lean {} rad) to {} m/s, scheduled steer LQR:",
        o.start_speed, o.start_lean, o.cruise.speed
    );
    let _ = writeln!(
        out,
        "  ended:                 {} at {:.2} s, final speed {:.4} m/s, cruising speed (1 %) at {}",
        ride.end_reason,
        ride.end_time,
        ride.speed.last().copied().unwrap_or(0.0),
        opt(s.time_to_cruise, "s")
    );
    let _ = writeln!(
        out,
        "  steer torque:          peak {:.3} N m, rms {:.3} N m; peak steer power {:.3} W",
        s.peak_steer_torque, s.rms_steer_torque, s.peak_steer_power
    );
    let _ = writeln!(
        out,
        "  work:                  steer {:.4} J, drive {:.2} J (energy balance to {:.1e})",
        s.work[1], s.work[2], ride.energy_drift
    );
    let _ = writeln!(
        out,
        "without the controller:  {} at {:.2} s",
        s.uncontrolled_end.reason, s.uncontrolled_end.time
    );
    let _ = writeln!(
        out,
        "lowest speed held against a {} rad/s push: {} (hands free: {})",
        o.hold_push,
        opt(s.lowest_held_speed, "m/s"),
        opt(s.lowest_hands_free_speed, "m/s")
    );
    let _ = writeln!(out, "largest lean-rate push recovered from, rad/s:");
    let _ = writeln!(out, "  speed m/s  controlled  hands free");
    for t in &s.tolerance {
        let _ = writeln!(
            out,
            "  {:9.2}  {:10.4}  {:10.4}",
            t.speed, t.controlled, t.hands_free
        );
    }
    out
}
