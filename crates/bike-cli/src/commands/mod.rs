//! One module per subcommand.

pub mod accel;
pub mod basin;
pub mod eig;
pub mod linearize;
pub mod measure;
pub mod optimize;
pub mod orbits;
pub mod params;
pub mod sim;
pub mod support;
pub mod sweep;
pub mod turns;

use crate::Failure;
use bike_core::ParameterWarning;
use bike_core::bicycles::{self, Bicycle};

/// Resolve `--bicycle` (a preset name, a parameter file or a design file), printing what
/// the file set aside on stderr as notes.
fn read_bicycle(name: &str) -> Result<Bicycle, Failure> {
    let bicycle = bicycles::resolve(name)?;
    for note in &bicycle.notes {
        eprintln!("note: {name}: {note}");
    }
    Ok(bicycle)
}

/// Print the warnings of a validation on stderr.
pub fn print_warnings(name: &str, warnings: &[ParameterWarning]) {
    for w in warnings {
        eprintln!("warning: {name}: {w}");
    }
}

/// Resolve `--bicycle`, validated for the linear model; notes and warnings go to stderr.
pub fn load_bicycle(name: &str) -> Result<Bicycle, Failure> {
    let b = read_bicycle(name)?;
    print_warnings(name, &b.parameters.validate_linear()?);
    Ok(b)
}

/// Resolve `--bicycle` for the commands of the nonlinear model, validated for it (wheels of
/// positive radius and mass, positive definite frames).
pub fn load_nonlinear_bicycle(name: &str) -> Result<Bicycle, Failure> {
    let b = read_bicycle(name)?;
    print_warnings(name, &b.parameters.validate()?);
    Ok(b)
}
