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
use crate::args::BicycleArgs;
use bike_core::ParameterWarning;
use bike_core::bicycles::{self, Bicycle};
use bike_core::human::HumanOptions;
use bike_core::rider::{Rider, SeatedRider};

/// Resolve `--bicycle` (a preset name, a parameter file or a design file), printing what
/// the file set aside on stderr as notes, and seat the `--rider` on it.
fn read_bicycle(args: &BicycleArgs) -> Result<Bicycle, Failure> {
    Ok(read_seated(args)?.0)
}

/// As [`read_bicycle`], with the seating of the `--rider`, if any.
pub fn read_seated(args: &BicycleArgs) -> Result<(Bicycle, Option<SeatedRider>), Failure> {
    let name = &args.bicycle;
    let bicycle = bicycles::resolve(name)?;
    for note in &bicycle.notes {
        eprintln!("note: {name}: {note}");
    }
    match &args.rider {
        None => Ok((bicycle, None)),
        Some(measurements) => {
            let options = HumanOptions {
                formulas: args.rider_formulas,
                ..HumanOptions::default()
            };
            let rider = Rider::read(measurements, args.rider_config.as_ref(), &options)?;
            let (seated_bicycle, seating) = bicycle.with_rider(&rider)?;
            Ok((seated_bicycle, Some(seating)))
        }
    }
}

/// Print the warnings of a validation on stderr.
pub fn print_warnings(name: &str, warnings: &[ParameterWarning]) {
    for w in warnings {
        eprintln!("warning: {name}: {w}");
    }
}

/// Resolve `--bicycle` (and `--rider`), validated for the linear model; notes and warnings
/// go to stderr.
pub fn load_bicycle(args: &BicycleArgs) -> Result<Bicycle, Failure> {
    let b = read_bicycle(args)?;
    print_warnings(&args.bicycle, &b.parameters.validate_linear()?);
    Ok(b)
}

/// Resolve `--bicycle` for the commands of the nonlinear model, validated for it (wheels of
/// positive radius and mass, positive definite frames).
pub fn load_nonlinear_bicycle(args: &BicycleArgs) -> Result<Bicycle, Failure> {
    let b = read_bicycle(args)?;
    print_warnings(&args.bicycle, &b.parameters.validate()?);
    Ok(b)
}
