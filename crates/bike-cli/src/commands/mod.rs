//! One module per subcommand.

pub mod accel;
pub mod eig;
pub mod linearize;
pub mod params;
pub mod sim;
pub mod sweep;
pub mod turns;

use crate::Failure;
use bike_core::Parameters;

/// Resolve `--bicycle`: a preset name or a parameter file, validated for the linear model.
pub fn load_bicycle(name: &str) -> Result<Parameters, Failure> {
    Ok(Parameters::from_preset_or_path(name)?)
}

/// Resolve `--bicycle` for the commands of the nonlinear model, validated for it (wheels of
/// positive radius and mass, positive definite frames).
pub fn load_nonlinear_bicycle(name: &str) -> Result<Parameters, Failure> {
    let p = Parameters::resolve(name)?;
    p.validate()?;
    Ok(p)
}
