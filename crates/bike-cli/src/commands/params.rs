//! `bike params show` and `bike params check`.

use super::load_bicycle;
use crate::Failure;
use crate::args::{BICYCLE_HELP, Format, Output, TomlJson};
use crate::output::emit;
use bike_core::LinearModel;
use bike_core::geometry::files::DesignFile;
use clap::Subcommand;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub enum ParamsCommand {
    /// Print a parameter set (benchmark keys, SI units, radians).
    Show {
        #[arg(long, default_value = "benchmark", help = BICYCLE_HELP)]
        bicycle: String,
        #[command(flatten)]
        out: Output<TomlJson>,
        /// Show the dimensions of a bicycle built from its geometry (`road-bike`, a design
        /// file) instead of its benchmark parameters; in TOML, angles also in degrees.
        #[arg(long)]
        design: bool,
    },
    /// Check a parameter file: exit 2 with a message naming the field when no model can use
    /// it; warnings (a triangle inequality broken) and notes (keys set aside) on stderr.
    Check {
        /// Parameter file (.toml, .json, .yml, BicycleParameters .txt) or design file.
        file: PathBuf,
        /// Refuse inertias no rigid body can have (the triangle inequality of principal
        /// moments), which the models accept with a warning.
        #[arg(long)]
        strict: bool,
    },
}

pub fn run(command: ParamsCommand) -> Result<(), Failure> {
    match command {
        ParamsCommand::Show {
            bicycle: name,
            out,
            design,
        } => {
            let bicycle = load_bicycle(&name)?;
            let p = &bicycle.parameters;
            let text = match (design, &bicycle.design, out.format) {
                (false, _, Format::Toml) => p.to_toml_string(),
                (false, _, _) => p.to_json_string() + "\n",
                (true, None, _) => {
                    return Err(Failure::input(format!(
                        "--design: `{name}` is not built from its geometry (road-bike or a design file)"
                    )));
                }
                (true, Some(d), Format::Toml) => {
                    DesignFile::to_toml_string(d, Some(&bicycle.label))
                }
                (true, Some(d), _) => {
                    let mut v = serde_json::to_value(d).expect("a design serializes");
                    v["name"] = bicycle.label.clone().into();
                    serde_json::to_string_pretty(&v).expect("JSON") + "\n"
                }
            };
            emit(&text, out.output.as_deref())
        }
        ParamsCommand::Check { file, strict } => {
            let shown = file.display().to_string();
            let parsed = bike_core::bicycles::read(&file)?;
            for note in &parsed.notes {
                eprintln!("note: {shown}: {note}");
            }
            let p = parsed.parameters;
            // Valid for both models, or for the linear one only (which admits skates and
            // point masses); where neither takes it, the nonlinear model's reason is the one
            // that names what a bicycle needs.
            let (warnings, linear_only) = match p.validate() {
                Ok(w) => (w, None),
                Err(e) => (p.validate_linear().map_err(|_| e.clone())?, Some(e)),
            };
            LinearModel::new(&p)?;
            if let (true, Some(w)) = (strict, warnings.first()) {
                return Err(w.to_error().into());
            }
            super::print_warnings(&shown, &warnings);
            let name = p
                .name
                .as_ref()
                .map(|n| format!(" ({n})"))
                .unwrap_or_default();
            match linear_only {
                None => println!("{shown}: valid{name}"),
                Some(e) => println!(
                    "{shown}: valid for the linear model only{name}; the nonlinear model refuses it: {e}"
                ),
            }
            Ok(())
        }
    }
}
