//! What the subcommands' arguments share: the output formats, the `--bicycle` and `--output`
//! help, and value parsers for anything bike-core parses (`FromStr`) or names
//! ([`bike_core::Named`]), so that every command reads a speed grid, an angle or a choice the
//! same way and `--help` lists the core's names.

use bike_core::Named;
use bike_core::human::Formulas;
use clap::Args;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use std::marker::PhantomData;
use std::path::PathBuf;

/// The help of `--bicycle`.
pub const BICYCLE_HELP: &str = "Preset name (`benchmark`, `road-bike`, `two-mass-skate`, `projection-method`), parameter file (.toml, .json, .yml, BicycleParameters .txt) or design file";

/// `--bicycle`, and a rider seated on it (`--rider`, `--rider-config`, `--rider-formulas`).
#[derive(Debug, Clone, Args)]
pub struct BicycleArgs {
    #[arg(long, default_value = "benchmark", help = BICYCLE_HELP)]
    pub bicycle: String,
    /// A rider's body measurements (a yeadon measurement file, m), seated on the bicycle and
    /// added to its rear frame; the bicycle must be a bench measurement file
    /// (BicycleParameters' `<Name>Measured.txt`), which gives the seat, handlebar and bottom
    /// bracket.
    #[arg(long, value_name = "MEASUREMENTS")]
    pub rider: Option<PathBuf>,
    /// The rider's yeadon configuration file (its `somersault`, the torso's forward lean, is
    /// kept; the seating sets the limbs).
    #[arg(long, value_name = "CFG", requires = "rider")]
    pub rider_config: Option<PathBuf>,
    /// The mass geometry of Yeadon's solids: the shapes' own (`exact`) or yeadon 2.0.1's
    /// (`yeadon`, as BicycleParameters computes riders).
    #[arg(long, value_name = "FORMULAS", default_value = "exact", value_parser = named::<Formulas>(), requires = "rider")]
    pub rider_formulas: Formulas,
}

impl BicycleArgs {
    /// A bicycle by name, without a rider.
    pub fn named(name: &str) -> Self {
        BicycleArgs {
            bicycle: name.to_string(),
            rider: None,
            rider_config: None,
            rider_formulas: Formulas::Exact,
        }
    }
}

/// An output format. Each command offers some of them ([`formats`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// A table for people.
    Table,
    /// Comma-separated values.
    Csv,
    /// JSON, whose keys are an interface (docs/cli.md).
    Json,
    /// TOML (parameter sets).
    Toml,
    /// BicycleParameters' text format, `key = value+/-sigma` (parameter sets).
    BpTxt,
}

bike_core::named!(Format, "format", [Table => "table", Csv => "csv", Json => "json", Toml => "toml", BpTxt => "bp-txt"]);

/// The parser of a `--format` that offers `allowed` (listed in `--help` in that order).
pub fn formats(allowed: &'static [Format]) -> impl TypedValueParser<Value = Format> {
    named_among(allowed)
}

/// The parser of a choice bike-core names (`--handlebar forward|reversed`): `--help` lists
/// the core's names.
pub fn named<T: Named + Clone + Send + Sync>() -> impl TypedValueParser<Value = T> {
    named_among(T::ALL)
}

/// The parser of a choice among some of the values bike-core names (`--method
/// newton-euler|lagrange` of the formulations).
pub fn named_among<T: Named + Clone + Send + Sync>(
    allowed: &'static [T],
) -> impl TypedValueParser<Value = T> {
    PossibleValuesParser::new(allowed.iter().map(|v| v.name()))
        .map(|s| T::from_name(&s).expect("a possible value"))
}

/// The parser of anything bike-core reads from text (a speed grid, a sweep axis, a torque
/// signal), its error as the message.
pub fn parsed<T>(s: &str) -> Result<T, String>
where
    T: std::str::FromStr,
    T::Err: std::fmt::Display,
{
    s.parse::<T>().map_err(|e| e.to_string())
}

/// An angle typed by a user: radians, or degrees with `deg` (`--lean 5deg`).
pub fn angle(s: &str) -> Result<f64, String> {
    bike_core::units::parse_angle(s).map_err(|e| e.to_string())
}

/// The formats a command offers, the first its default: a marker type per set, so that one
/// [`Output`] block serves every command.
pub trait Formats: std::fmt::Debug + Clone + Send + Sync + 'static {
    /// The formats offered, the default first.
    const OFFERED: &'static [Format];
    /// The default's name (clap's `default_value_t` keeps one string for every instance of
    /// a generic block, so the default is given by name).
    const DEFAULT: &'static str;
}

/// `table` (the default) or `json`.
#[derive(Debug, Clone)]
pub struct TableJson;
impl Formats for TableJson {
    const OFFERED: &'static [Format] = &[Format::Table, Format::Json];
    const DEFAULT: &'static str = "table";
}

/// `csv` (the default) or `json`.
#[derive(Debug, Clone)]
pub struct CsvJson;
impl Formats for CsvJson {
    const OFFERED: &'static [Format] = &[Format::Csv, Format::Json];
    const DEFAULT: &'static str = "csv";
}

/// `toml` (the default), `json` or `bp-txt` (parameter sets with their uncertainty).
#[derive(Debug, Clone)]
pub struct ParameterFormats;
impl Formats for ParameterFormats {
    const OFFERED: &'static [Format] = &[Format::Toml, Format::Json, Format::BpTxt];
    const DEFAULT: &'static str = "toml";
}

/// `table` (the default), `csv` or `json`.
#[derive(Debug, Clone)]
pub struct TableCsvJson;
impl Formats for TableCsvJson {
    const OFFERED: &'static [Format] = &[Format::Table, Format::Csv, Format::Json];
    const DEFAULT: &'static str = "table";
}

/// The output flags of a command that prints one result: `--format` among the formats `F`
/// offers, and `--output`.
#[derive(Debug, Args)]
pub struct Output<F: Formats> {
    /// Output format.
    #[arg(long, value_parser = formats(F::OFFERED), default_value = F::DEFAULT)]
    pub format: Format,
    /// Write the output to this file instead of stdout.
    #[arg(long)]
    pub output: Option<PathBuf>,
    #[arg(skip)]
    offered: PhantomData<F>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each set's default is its first format, and the name `--help` shows is its name.
    #[test]
    fn each_format_set_defaults_to_its_first() {
        fn check<F: Formats>() {
            assert_eq!(F::DEFAULT, F::OFFERED[0].as_str());
        }
        check::<TableJson>();
        check::<CsvJson>();
        check::<TableCsvJson>();
        check::<ParameterFormats>();
    }
}
