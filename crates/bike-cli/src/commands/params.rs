//! `bike params show` and `bike params check`.

use super::load_bicycle;
use crate::Failure;
use crate::output::emit;
use bike_core::Parameters;
use clap::{Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub enum ParamsCommand {
    /// Print a parameter set (benchmark keys, SI units, radians).
    Show {
        /// Preset name (`benchmark`) or parameter file (.toml, .json, BicycleParameters .txt).
        #[arg(long, default_value = "benchmark")]
        bicycle: String,
        /// Output format.
        #[arg(long, value_enum, default_value_t = ParamsFormat::Toml)]
        format: ParamsFormat,
        /// Write to this file instead of stdout.
        #[arg(long)]
        output: Option<PathBuf>,
    },
    /// Check a parameter file; exit 2 with a message naming the field when it is invalid.
    Check {
        /// Parameter file (.toml, .json, BicycleParameters .txt).
        file: PathBuf,
    },
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ParamsFormat {
    Toml,
    Json,
}

pub fn run(command: ParamsCommand) -> Result<(), Failure> {
    match command {
        ParamsCommand::Show {
            bicycle,
            format,
            output,
        } => {
            let p = load_bicycle(&bicycle)?;
            let text = match format {
                ParamsFormat::Toml => p.to_toml_string(),
                ParamsFormat::Json => p.to_json_string() + "\n",
            };
            emit(&text, output.as_deref())
        }
        ParamsCommand::Check { file } => {
            let p = Parameters::from_path(&file)?;
            p.validate()?;
            println!(
                "{}: valid{}",
                file.display(),
                p.name.map(|n| format!(" ({n})")).unwrap_or_default()
            );
            Ok(())
        }
    }
}
