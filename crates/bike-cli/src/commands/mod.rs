//! One module per subcommand.

pub mod accel;
pub mod eig;
pub mod linearize;
pub mod params;
pub mod sim;
pub mod sweep;
pub mod turns;

use crate::Failure;
use bike_core::{ParameterFile, ParameterWarning, Parameters};

/// Read `--bicycle` (a preset name or a parameter file), printing what the file set aside on
/// stderr as notes.
fn read_bicycle(name: &str) -> Result<Parameters, Failure> {
    let file = ParameterFile::resolve(name)?;
    for note in &file.notes {
        eprintln!("note: {name}: {note}");
    }
    Ok(file.parameters)
}

/// Print the warnings of a validation on stderr.
pub fn print_warnings(name: &str, warnings: &[ParameterWarning]) {
    for w in warnings {
        eprintln!("warning: {name}: {w}");
    }
}

/// Resolve `--bicycle`: a preset name or a parameter file, validated for the linear model;
/// notes and warnings go to stderr.
pub fn load_bicycle(name: &str) -> Result<Parameters, Failure> {
    let p = read_bicycle(name)?;
    print_warnings(name, &p.validate_linear()?);
    Ok(p)
}

/// Resolve `--bicycle` for the commands of the nonlinear model, validated for it (wheels of
/// positive radius and mass, positive definite frames).
pub fn load_nonlinear_bicycle(name: &str) -> Result<Parameters, Failure> {
    let p = read_bicycle(name)?;
    print_warnings(name, &p.validate()?);
    Ok(p)
}
