//! `bike measure period`: the period of a pendulum swing from a rate-gyro record.

use crate::Failure;
use crate::args::{Format, Output, TableJson};
use crate::output::emit;
use crate::plot;
use clap::Subcommand;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub enum MeasureCommand {
    /// Fit a damped sine to a pendulum's rate record (CSV: time in s, rate in any unit;
    /// optional header): its period with the standard deviation from the fit's covariance,
    /// as BicycleParameters computes it.
    Period {
        /// The record (two columns, comma or whitespace separated).
        file: PathBuf,
        #[command(flatten)]
        out: Output<TableJson>,
        /// Draw the record and the fit to this file (.svg or .png).
        #[arg(long)]
        plot: Option<PathBuf>,
    },
}

pub fn run(command: MeasureCommand) -> Result<(), Failure> {
    match command {
        MeasureCommand::Period { file, out, plot } => {
            if let Some(path) = &plot {
                plot::check_plot_path(path)?;
            }
            let shown = file.display().to_string();
            let text = std::fs::read_to_string(&file)
                .map_err(|e| Failure::input(format!("cannot read pendulum record {shown}: {e}")))?;
            let (time, rate) = bike_core::bench::read_record(&text, &shown)?;
            let fit = bike_core::bench::fit_period(&time, &rate).map_err(|e| match e {
                bike_core::ParameterError::Record { location, reason } if location.is_empty() => {
                    bike_core::ParameterError::Record {
                        location: format!(" {shown}"),
                        reason,
                    }
                }
                other => other,
            })?;
            let report = match out.format {
                Format::Json => {
                    serde_json::to_string(&serde_json::json!({
                        "record": shown,
                        "period": fit.period,
                        "period_sigma": fit.period_sigma,
                        "natural_frequency": fit.natural_frequency,
                        "damping_ratio": fit.damping_ratio,
                        "offset": fit.offset,
                        "sin_amplitude": fit.sin_amplitude,
                        "cos_amplitude": fit.cos_amplitude,
                        "start_time": fit.start_time,
                        "residual_rms": fit.residual_rms,
                        "samples": fit.samples,
                    }))
                    .expect("finite JSON")
                        + "\n"
                }
                _ => {
                    let mut s = String::new();
                    let _ = writeln!(s, "# damped sine fitted to {shown}");
                    let _ = writeln!(
                        s,
                        "period:            {:.9} ± {:.3e} s",
                        fit.period, fit.period_sigma
                    );
                    let _ = writeln!(s, "natural frequency: {:.9} rad/s", fit.natural_frequency);
                    let _ = writeln!(s, "damping ratio:     {:.9}", fit.damping_ratio);
                    let _ = writeln!(
                        s,
                        "residual rms:      {:.6e} (the rate's unit), {} samples",
                        fit.residual_rms, fit.samples
                    );
                    s
                }
            };
            if let Some(path) = &plot {
                let name = file
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| shown.clone());
                plot::period::period(path, &name, &time, &rate, &fit)?;
            }
            emit(&report, out.output.as_deref())
        }
    }
}
