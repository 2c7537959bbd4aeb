//! `bike params show` and `bike params check`.

use super::load_bicycle;
use crate::Failure;
use crate::args::{BicycleArgs, Format, Output, ParameterFormats};
use crate::output::emit;
use bike_core::geometry::files::DesignFile;
use bike_core::human::JointAngle;
use bike_core::uncertainty::Uncertainty;
use bike_core::{LinearModel, Named};
use clap::Subcommand;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub enum ParamsCommand {
    /// Print a parameter set (benchmark keys, SI units, radians).
    Show {
        #[command(flatten)]
        bicycle: BicycleArgs,
        #[command(flatten)]
        out: Output<ParameterFormats>,
        /// Show the dimensions of a bicycle built from its geometry (`road-bike`, a design
        /// file) instead of its benchmark parameters; in TOML, angles also in degrees.
        #[arg(long)]
        design: bool,
        /// With `--format json`, add the parameters' covariance (`"covariance": {"keys",
        /// "matrix"}`, SI units) of a bicycle that carries uncertainties.
        #[arg(long)]
        covariance: bool,
        /// With `--rider`: print the seated rider alone as JSON (`rider: {mass,
        /// center_of_mass, inertia}` in the benchmark axes, kg, m, kg m² about its mass
        /// centre; `joint_angles`, rad), not the combined parameters.
        #[arg(long, requires = "rider")]
        rider_only: bool,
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

/// The JSON of a parameter set with its standard deviations (`"sigma"`), what they rest on
/// (`"uncertainty"`) and, when asked, the covariance.
fn parameters_json(p: &bike_core::Parameters, u: &Uncertainty, covariance: bool) -> String {
    let mut v = p.to_json_value();
    let keys = bike_core::PARAMETER_KEYS;
    let sigma: serde_json::Map<String, serde_json::Value> = keys
        .iter()
        .zip(u.sigma())
        .map(|(k, s)| (k.to_string(), s.into()))
        .collect();
    v["sigma"] = sigma.into();
    v["uncertainty"] = u.describe().into();
    if covariance {
        v["covariance"] = serde_json::json!({
            "keys": keys,
            "matrix": u.covariance().to_vec(),
        });
    }
    serde_json::to_string_pretty(&v).expect("finite JSON")
}

/// `bike params show --rider-only`: the seated rider's body in the benchmark axes and the
/// joint angles of the seating.
fn show_rider(args: &BicycleArgs, out: &Output<ParameterFormats>) -> Result<(), Failure> {
    if out.format != Format::Json {
        return Err(Failure::input("--rider-only: only with --format json"));
    }
    let (_, seated) = super::read_seated(args)?;
    let s = seated.expect("--rider-only requires --rider");
    let b = &s.body;
    let inertia: Vec<[f64; 3]> = (0..3)
        .map(|i| [b.inertia[(i, 0)], b.inertia[(i, 1)], b.inertia[(i, 2)]])
        .collect();
    let c = s.human.configuration();
    let angles: serde_json::Map<String, serde_json::Value> = JointAngle::ALL
        .iter()
        .map(|&a| (a.name().to_string(), c[a].into()))
        .collect();
    let v = serde_json::json!({
        "rider": {
            "mass": b.mass,
            "center_of_mass": [b.centre.x, b.centre.y, b.centre.z],
            "inertia": inertia,
        },
        "joint_angles": angles,
        "seat": [s.seating.points.seat.x, s.seating.points.seat.y, s.seating.points.seat.z],
        "frame": "benchmark: x forward, y right, z down, origin at the rear wheel contact",
    });
    emit(
        &(serde_json::to_string_pretty(&v).expect("finite JSON") + "\n"),
        out.output.as_deref(),
    )
}

pub fn run(command: ParamsCommand) -> Result<(), Failure> {
    match command {
        ParamsCommand::Show {
            bicycle: args,
            out,
            design,
            covariance,
            rider_only,
        } => {
            let name = &args.bicycle;
            if rider_only {
                return show_rider(&args, &out);
            }
            let bicycle = load_bicycle(&args)?;
            let p = &bicycle.parameters;
            let u = bicycle.uncertainty.as_ref();
            if covariance && (design || out.format != Format::Json) {
                return Err(Failure::input(
                    "--covariance: only with --format json of the benchmark parameters",
                ));
            }
            if covariance && u.is_none() {
                return Err(Failure::input(format!(
                    "--covariance: the bicycle `{name}` carries no uncertainty (a bench measurement file or a parameter file with +/- does)"
                )));
            }
            let text = match (design, &bicycle.design, out.format) {
                (false, _, Format::Toml) => p.to_toml_string(),
                (false, _, Format::BpTxt) => {
                    p.to_bicycleparameters_text(u.map(|u| u.sigma()).as_ref())
                }
                (false, _, _) => match u {
                    None => p.to_json_string() + "\n",
                    Some(u) => parameters_json(p, u, covariance) + "\n",
                },
                (true, _, Format::BpTxt) => {
                    return Err(Failure::input(
                        "--design: dimensions print as toml or json, not bp-txt",
                    ));
                }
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
