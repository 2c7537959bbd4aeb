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

/// Resolve `--bicycle`: a preset name or a parameter file, validated.
pub fn load_bicycle(name: &str) -> Result<Parameters, Failure> {
    Ok(Parameters::from_preset_or_path(name)?)
}
