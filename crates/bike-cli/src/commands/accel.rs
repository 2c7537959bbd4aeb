//! `bike accel`: accelerations, dependent rates, contact forces and energy at one state.

use super::load_nonlinear_bicycle;
use crate::Failure;
use crate::args::{BicycleArgs, Format, Output, TableJson, angle, named_among};
use crate::output::emit;
use bike_core::kinematics::coordinate::*;
use bike_core::{Formulation, NonlinearModel, ReducedState, Torques};
use clap::Args;
use serde_json::json;

#[derive(Debug, Args)]
pub struct AccelArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// Lean angle, rad, or degrees with deg (positive to the right).
    #[arg(long, allow_hyphen_values = true, value_parser = angle, default_value_t = 0.0)]
    lean: f64,
    /// Steer angle, rad, or degrees with deg (positive to the right).
    #[arg(long, allow_hyphen_values = true, value_parser = angle, default_value_t = 0.0)]
    steer: f64,
    /// Lean rate, rad/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    lean_rate: f64,
    /// Steer rate, rad/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    steer_rate: f64,
    /// Rear wheel rate, rad/s (negative when rolling forward: speed = -rR * rate).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    rear_wheel_rate: f64,
    /// Yaw angle, rad, or degrees with deg.
    #[arg(long, allow_hyphen_values = true, value_parser = angle, default_value_t = 0.0)]
    yaw: f64,
    /// Steer torque T_delta, N m (on the front frame about the steer axis).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    steer_torque: f64,
    /// Lean torque T_phi, N m (on the rear frame about the lean axis).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    lean_torque: f64,
    /// Drive torque T_d, N m (on the rear wheel about its axle, reaction on the rear frame;
    /// positive drives forward).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    drive_torque: f64,
    /// Formulation that computes the accelerations.
    #[arg(long, value_parser = named_among(&[Formulation::NewtonEuler, Formulation::Lagrange]), default_value_t = Formulation::NewtonEuler)]
    method: Formulation,
    #[command(flatten)]
    out: Output<TableJson>,
}

pub fn run(a: AccelArgs) -> Result<(), Failure> {
    let bicycle = load_nonlinear_bicycle(&a.bicycle)?;
    let p = &bicycle.parameters;
    let bike = NonlinearModel::new(p)?;
    let state = bike.state(&ReducedState {
        yaw: a.yaw,
        lean: a.lean,
        steer: a.steer,
        lean_rate: a.lean_rate,
        steer_rate: a.steer_rate,
        rear_wheel_rate: a.rear_wheel_rate,
        ..Default::default()
    })?;
    let torques = Torques {
        lean: a.lean_torque,
        steer: a.steer_torque,
        drive: a.drive_torque,
    };
    let acc = bike.accelerations(&state, torques, a.method)?;
    // Contact forces come from Newton-Euler whichever method gave the accelerations.
    let forces = match acc.contact_forces {
        Some(f) => f,
        None => bike.contact_forces(&state, torques)?,
    };
    let energy = bike.energy(&state);
    let report = json!({
        "method": a.method,
        "pitch": state.q[PITCH],
        "lean_acceleration": acc.udot[LEAN],
        "steer_acceleration": acc.udot[STEER],
        "rear_wheel_acceleration": acc.udot[REAR_WHEEL],
        "yaw_rate": state.u[YAW],
        "pitch_rate": state.u[PITCH],
        "front_wheel_rate": state.u[FRONT_WHEEL],
        "contact_forces": { "rear": forces.rear, "front": forces.front },
        "energy": energy,
        "speeds": NAMES.iter().zip(state.u).map(|(k, v)| (k.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
        "accelerations": NAMES.iter().zip(acc.udot).map(|(k, v)| (k.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
    });
    let text = match a.out.format {
        Format::Json => serde_json::to_string_pretty(&report).expect("finite JSON") + "\n",
        _ => {
            let mut out = String::new();
            let row = |out: &mut String, k: &str, v: String, unit: &str| {
                out.push_str(&format!("{k:<26}{v:>24} {unit}\n"));
            };
            row(&mut out, "pitch", format!("{:.15e}", state.q[PITCH]), "rad");
            for (k, i, unit) in [
                ("lean_acceleration", LEAN, "rad/s^2"),
                ("steer_acceleration", STEER, "rad/s^2"),
                ("rear_wheel_acceleration", REAR_WHEEL, "rad/s^2"),
            ] {
                row(&mut out, k, format!("{:.15e}", acc.udot[i]), unit);
            }
            for (k, i) in [
                ("yaw_rate", YAW),
                ("pitch_rate", PITCH),
                ("front_wheel_rate", FRONT_WHEEL),
            ] {
                row(&mut out, k, format!("{:.15e}", state.u[i]), "rad/s");
            }
            for (k, f) in [
                ("rear contact force", forces.rear),
                ("front contact force", forces.front),
            ] {
                row(
                    &mut out,
                    k,
                    format!("[{:.6}, {:.6}, {:.6}]", f[0], f[1], f[2]),
                    "N (x fwd, y right, z down)",
                );
            }
            row(&mut out, "energy", format!("{energy:.15e}"), "J");
            out
        }
    };
    emit(&text, a.out.output.as_deref())
}
