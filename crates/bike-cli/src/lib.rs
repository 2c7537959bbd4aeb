//! `bike`: bicycle dynamics from the shell. A thin shell over `bike-core`: it parses
//! arguments, calls the library and formats the results; it holds no physics.
//!
//! Exit codes: 0 success, 2 bad input (arguments, parameter files, output paths), 1
//! numerical failure; each failure prints one line on stderr.
//!
//! The binary is [`main`]; the library is there for the fuzz targets of the explorer's API
//! ([`serve::app`], [`serve::state`]), which drive the router in process.

// The argument structs' doc comments are clap's help text, in the shell's notation
// (`sine:AMPLITUDE:FREQUENCY[:PHASE]`), not rustdoc links.
#![allow(rustdoc::broken_intra_doc_links)]

mod args;
mod commands;
mod output;
mod plot;
pub mod serve;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Dynamics of the Whipple–Carvallo bicycle (Meijaard et al. 2007 benchmark).
#[derive(Debug, Parser)]
#[command(name = "bike", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Show or check a parameter set.
    #[command(subcommand)]
    Params(commands::params::ParamsCommand),
    /// Eigenvalues and modes against speed, weave and capsize speeds, stable speed range.
    Eig(commands::eig::EigArgs),
    /// The measuring bench: pendulum periods from rate-gyro records.
    #[command(subcommand)]
    Measure(commands::measure::MeasureCommand),
    /// Accelerations, dependent rates, contact forces and energy of the nonlinear model.
    Accel(commands::accel::AccelArgs),
    /// Exact linearization of the nonlinear model about upright straight running.
    Linearize(commands::linearize::LinearizeArgs),
    /// Simulate the nonlinear bicycle (optionally with its linear companion).
    Sim(commands::sim::SimArgs),
    /// Critical speeds and stable speed ranges over a grid of one or two parameters.
    Sweep(commands::sweep::SweepArgs),
    /// Basin of attraction of straight running over perturbations, or the disturbance
    /// tolerance against speed.
    Basin(commands::basin::BasinArgs),
    /// Optimal manoeuvres of the nonlinear bicycle by direct collocation.
    #[command(subcommand)]
    Optimize(commands::optimize::OptimizeCommand),
    /// Riding support: a ride from walking pace to cruising speed under the scheduled steer
    /// controller, its steer effort, and the pushes it survives at each speed.
    Support(commands::support::SupportArgs),
    /// The Hopf point at the weave speed and the periodic weave motions born there.
    Orbits(commands::orbits::OrbitsArgs),
    /// Hands-free steady circular motions: families, one turn by radius, steer-torque map.
    #[command(subcommand)]
    Turns(commands::turns::TurnsCommand),
    /// The design explorer: a page in the browser, over a JSON API, on loopback.
    Serve(serve::ServeArgs),
}

/// A failure, with the exit code it maps to.
#[derive(Debug)]
pub struct Failure {
    /// Process exit code: 2 for bad input, 1 for numerical failure.
    pub code: u8,
    /// One-line message.
    pub message: String,
}

impl Failure {
    /// Bad input (exit code 2).
    pub fn input(message: impl Into<String>) -> Self {
        Failure {
            code: 2,
            message: message.into(),
        }
    }
}

/// A core error as a failure: numerical failures exit 1, the rest 2; an interrupted run
/// (Ctrl-C) says that nothing was written.
impl From<bike_core::BikeError> for Failure {
    fn from(e: bike_core::BikeError) -> Self {
        match e {
            bike_core::BikeError::Interrupted => Failure::input("interrupted: nothing written"),
            bike_core::BikeError::Numerical(_) => Failure {
                code: 1,
                message: e.to_string(),
            },
            _ => Failure::input(e.to_string()),
        }
    }
}

impl From<bike_core::ParameterError> for Failure {
    fn from(e: bike_core::ParameterError) -> Self {
        Failure::from(bike_core::BikeError::from(e))
    }
}

impl From<bike_core::InputError> for Failure {
    fn from(e: bike_core::InputError) -> Self {
        Failure::from(bike_core::BikeError::from(e))
    }
}

/// The `bike` command: parse the process's arguments, run the subcommand, print a failure
/// as one line on stderr; the exit code as above.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    ExitCode::from(2)
                } else {
                    ExitCode::SUCCESS
                };
            }
            // One line: clap's first line, without its usage and help hints; a line that
            // introduces a list ("required arguments were not provided:") takes the list.
            let text = e.to_string();
            let mut lines = text
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty() && !l.starts_with("Usage:"));
            let mut line = lines.next().unwrap_or("invalid arguments").to_string();
            if line.ends_with(':') {
                let items: Vec<&str> = lines.take_while(|l| !l.starts_with("For more")).collect();
                line = format!("{line} {}", items.join(", "));
            }
            eprintln!("{line}");
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Params(c) => commands::params::run(c),
        Command::Eig(a) => commands::eig::run(a),
        Command::Measure(c) => commands::measure::run(c),
        Command::Accel(a) => commands::accel::run(a),
        Command::Linearize(a) => commands::linearize::run(a),
        Command::Sim(a) => commands::sim::run(a),
        Command::Sweep(a) => commands::sweep::run(a),
        Command::Basin(a) => commands::basin::run(a),
        Command::Support(a) => commands::support::run(a),
        Command::Optimize(c) => commands::optimize::run(c),
        Command::Orbits(a) => commands::orbits::run(a),
        Command::Turns(c) => commands::turns::run(c),
        Command::Serve(a) => serve::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message.replace('\n', " "));
            ExitCode::from(f.code)
        }
    }
}

impl From<bike_core::OutputError> for Failure {
    fn from(e: bike_core::OutputError) -> Self {
        Failure::from(bike_core::BikeError::from(e))
    }
}
