//! `bike linearize`: exact linearization of the nonlinear model about straight running.

use super::load_nonlinear_bicycle;
use crate::Failure;
use crate::args::{BicycleArgs, Format, Output, TableJson, named, named_among};
use crate::output::emit;
use bike_core::nalgebra::{Dim, Matrix, RawStorage};
use bike_core::{Formulation, Handlebar, NonlinearModel};
use clap::Args;
use serde_json::{Value, json};

#[derive(Debug, Args)]
pub struct LinearizeArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// Forward speed of the rear contact, m/s.
    #[arg(long, allow_negative_numbers = true)]
    speed: f64,
    /// Straight running with the handlebar forward (steer 0) or reversed (steer pi).
    #[arg(long, value_parser = named::<Handlebar>(), default_value_t = Handlebar::Forward)]
    handlebar: Handlebar,
    /// Formulation that is differentiated.
    #[arg(long, value_parser = named_among(&[Formulation::NewtonEuler, Formulation::Lagrange]), default_value_t = Formulation::NewtonEuler)]
    method: Formulation,
    #[command(flatten)]
    out: Output<TableJson>,
}

/// Rows of a matrix as nested JSON arrays.
pub fn rows<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(m: &Matrix<f64, R, C, S>) -> Value {
    json!(
        (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    )
}

pub fn run(a: LinearizeArgs) -> Result<(), Failure> {
    let bicycle = load_nonlinear_bicycle(&a.bicycle)?;
    let p = &bicycle.parameters;
    let bike = NonlinearModel::new(p)?;
    let lin = bike.linearize(a.speed, a.handlebar, a.method)?;
    let c = &lin.matrices;
    let text = match a.out.format {
        Format::Json => {
            let report = json!({
                "speed": lin.speed,
                "handlebar": lin.handlebar,
                "pitch": lin.pitch,
                "M": rows(&c.m),
                "C1": rows(&c.c1),
                "K0": rows(&c.k0),
                "K2": rows(&c.k2),
                "A": rows(&lin.a),
                "B": rows(&lin.b),
            });
            serde_json::to_string_pretty(&report).expect("finite JSON") + "\n"
        }
        _ => {
            let mut out = format!(
                "# linearization about upright straight running, handlebar {}, v = {} m/s, pitch {} rad\n",
                lin.handlebar, lin.speed, lin.pitch
            );
            for (name, m) in [("M", c.m), ("C1", c.c1), ("K0", c.k0), ("K2", c.k2)] {
                out.push_str(&format!("{name} =\n"));
                for i in 0..2 {
                    out.push_str(&format!("  {:>22.15e} {:>22.15e}\n", m[(i, 0)], m[(i, 1)]));
                }
            }
            out.push_str("A =\n");
            for i in 0..4 {
                let r: Vec<String> = (0..4)
                    .map(|j| format!("{:>22.15e}", lin.a[(i, j)]))
                    .collect();
                out.push_str(&format!("  {}\n", r.join(" ")));
            }
            out
        }
    };
    emit(&text, a.out.output.as_deref())
}
