//! `bike eig`: eigenvalues against speed, modes, critical speeds, stable speed ranges.

use super::load_bicycle;
use crate::Failure;
use crate::args::{BicycleArgs, Format, Output, TableCsvJson, named, parsed};
use crate::output::emit;
use crate::plot;
use bike_core::uncertainty::{Budget, Method, MonteCarloOptions, SweepUncertainty, Uncertainty};
use bike_core::{
    CriticalSpeeds, EigenSweep, Formulation, Handlebar, LinearModel, Mode, NonlinearModel,
    Parameters, SpeedGrid,
};
use clap::Args;
use serde_json::Value;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct EigArgs {
    #[command(flatten)]
    bicycle: BicycleArgs,
    /// Speeds START:STOP:STEP in m/s (STOP included when on the grid).
    #[arg(long, default_value = "0:10:0.01", value_parser = parsed::<SpeedGrid>)]
    speeds: SpeedGrid,
    #[command(flatten)]
    out: Output<TableCsvJson>,
    /// Draw eigenvalues against speed to this file (.svg or .png).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Straight running with the handlebar forward (closed-form canonical matrices) or
    /// reversed (steer pi; canonical matrices from the exact linearization).
    #[arg(long, value_parser = named::<Handlebar>(), default_value_t = Handlebar::Forward)]
    handlebar: Handlebar,
    /// How the uncertainty of a bicycle that carries one (a bench measurement file, a
    /// parameter file with `+/-`) is carried to the eigenvalues and critical speeds:
    /// `first-order` (exact derivatives; the default for such a bicycle), `monte-carlo`
    /// (`--samples` draws of the measurements) or `none`.
    #[arg(long, value_parser = ["first-order", "monte-carlo", "none"])]
    pub uncertainty: Option<String>,
    /// Monte Carlo samples.
    #[arg(long, default_value_t = 10_000)]
    pub samples: usize,
    /// Seed of the Monte Carlo generator (the same seed gives the same samples).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Print the uncertainty budget of the weave and capsize speeds: each measurement's
    /// share of their first-order variance, largest first.
    #[arg(long)]
    pub budget: bool,
    /// The model: `whipple` (the benchmark bicycle) or `rider-lean` (Moore's 2012 bicycle
    /// whose rider's upper body leans on a hinge; `--bicycle` a BicycleParameters
    /// `MooreRiderLean2012` YAML file).
    #[arg(long, value_parser = ["whipple", "rider-lean"], default_value = "whipple")]
    pub model: String,
}

/// The uncertainty `args` ask for, of a bicycle carrying `uncertainty`: `None` for none.
pub fn method(
    args: &EigArgs,
    label: &str,
    uncertainty: Option<&Uncertainty>,
) -> Result<Option<Method>, Failure> {
    let asked = args.uncertainty.as_deref();
    let wants = asked.is_some_and(|m| m != "none") || args.budget;
    if uncertainty.is_none() {
        if wants {
            let flag = if args.budget {
                "--budget"
            } else {
                "--uncertainty"
            };
            return Err(Failure::input(format!(
                "{flag}: the bicycle `{label}` carries no uncertainty (a bench measurement file or a parameter file with +/- does)"
            )));
        }
        return Ok(None);
    }
    if args.handlebar == Handlebar::Reversed {
        if wants {
            return Err(Failure::input(
                "--uncertainty and --budget: computed with the handlebar forward only",
            ));
        }
        return Ok(None);
    }
    Ok(match asked {
        Some("none") => None,
        Some("monte-carlo") => Some(Method::MonteCarlo(MonteCarloOptions {
            samples: args.samples,
            seed: args.seed,
        })),
        _ => Some(Method::FirstOrder),
    })
}

/// The uncertainty of the sweep and, with `--budget`, the budget, as `args` ask.
pub fn uncertainty_of(
    p: &Parameters,
    args: &EigArgs,
    label: &str,
    uncertainty: Option<&Uncertainty>,
    sweep: &EigenSweep,
    critical: &CriticalSpeeds,
) -> Result<(Option<SweepUncertainty>, Option<Budget>), Failure> {
    let Some(method) = method(args, label, uncertainty)? else {
        return Ok((None, None));
    };
    let u = uncertainty.expect("a method only with an uncertainty");
    let report = u.sweep_uncertainty(p, sweep, critical, &method)?;
    let budget = if args.budget {
        let sigmas = u
            .critical_speed_sigmas(p, critical)
            .map_err(bike_core::BikeError::from)?;
        Some(u.budget(&sigmas))
    } else {
        None
    };
    Ok((Some(report), budget))
}

pub fn run(args: EigArgs) -> Result<(), Failure> {
    if args.model == "rider-lean" {
        return run_rider_lean(&args);
    }
    if let Some(path) = &args.plot {
        plot::check_plot_path(path)?;
    }
    let bicycle = load_bicycle(&args.bicycle)?;
    let p = &bicycle.parameters;
    let (sweep, critical) = analyse(p, &args, None)?;
    let (uncertainty, budget) = uncertainty_of(
        p,
        &args,
        &bicycle.label,
        bicycle.uncertainty.as_ref(),
        &sweep,
        &critical,
    )?;
    let text = match args.out.format {
        Format::Table => {
            table(&bicycle.label, &sweep, &critical, uncertainty.as_ref())
                + &budget.as_ref().map(budget_table).unwrap_or_default()
        }
        Format::Csv => csv(&sweep),
        _ => {
            let mut report = json_report(p, &sweep, &critical);
            report.uncertainty = uncertainty.as_ref();
            report.budget = budget.as_ref();
            serde_json::to_string(&report).expect("finite JSON") + "\n"
        }
    };
    if let Some(path) = &args.plot {
        plot::eigenvalues(
            path,
            &bicycle.label,
            &sweep,
            &critical,
            uncertainty.as_ref(),
        )?;
    }
    emit(&text, args.out.output.as_deref())
}

/// The eigenvalue sweep and critical speeds of `p` as `args` ask (speeds, handlebar);
/// `cancel` stops the sweep with `Interrupted` (the server sets it when a client goes away).
pub fn analyse(
    p: &Parameters,
    args: &EigArgs,
    cancel: Option<&std::sync::atomic::AtomicBool>,
) -> Result<(EigenSweep, CriticalSpeeds), Failure> {
    let model = match args.handlebar {
        Handlebar::Forward => LinearModel::new(p)?,
        Handlebar::Reversed => NonlinearModel::new(p)?
            .linearize(0.0, Handlebar::Reversed, Formulation::NewtonEuler)?
            .model(p.g),
    };
    let speeds = args.speeds.speeds()?;
    let sweep = model.eigen_sweep_with(&speeds, cancel)?;
    let critical = sweep.critical_speeds()?;
    Ok((sweep, critical))
}

/// The number of speeds `args` asks for (the work of one request).
pub fn speed_count(args: &EigArgs) -> usize {
    args.speeds.speeds().map_or(0, |v| v.len())
}

/// Column names: the mode label, with a/b for the two members of a pair.
fn column_names(sweep: &EigenSweep) -> [String; 4] {
    std::array::from_fn(|k| {
        let label = sweep.modes[k].as_str();
        let same = sweep.modes.iter().filter(|m| **m == sweep.modes[k]).count();
        if same > 1 {
            let index = sweep.modes[..k]
                .iter()
                .filter(|m| **m == sweep.modes[k])
                .count();
            format!("{label}_{}", (b'a' + index as u8) as char)
        } else {
            label.to_string()
        }
    })
}

fn table(
    label: &str,
    sweep: &EigenSweep,
    critical: &CriticalSpeeds,
    uncertainty: Option<&SweepUncertainty>,
) -> String {
    let mut out = String::new();
    let names = column_names(sweep);
    let _ = writeln!(
        out,
        "# eigenvalues of {label} [1/s] (re, im) against forward speed"
    );
    let _ = write!(out, "{:>9}", "v [m/s]");
    for n in &names {
        let _ = write!(out, "  {n:>23}");
    }
    out.push('\n');
    for ((v, row), labels) in sweep
        .speeds
        .iter()
        .zip(&sweep.eigenvalues)
        .zip(&sweep.labels)
    {
        let _ = write!(out, "{v:>9.4}");
        for l in row {
            let _ = write!(out, "  {:>11.6} {:>+10.6}i", l.re, l.im);
        }
        out.push_str(&merged_note(&sweep.modes, labels));
        out.push('\n');
    }
    out.push('\n');
    out.push_str(&summary(sweep, critical, uncertainty));
    out
}

/// `4.195 ± 0.045 m/s`: the value to the decimal of σ's second significant digit.
fn with_sigma(v: f64, sigma: f64) -> String {
    if !(sigma.is_finite() && sigma > 0.0) {
        return format!("{v:.12} m/s");
    }
    let decimals = (1 - sigma.log10().floor() as i32).clamp(0, 12) as usize;
    format!("{v:.decimals$} ± {sigma:.decimals$} m/s")
}

/// The budget of `bike eig --budget`, for people.
fn budget_table(budget: &Budget) -> String {
    let mut out = String::from(
        "\n# uncertainty budget: share of each measurement in the first-order variance\n",
    );
    for (what, shares) in [
        ("weave speed", &budget.weave_speed),
        ("capsize speed", &budget.capsize_speed),
    ] {
        if shares.is_empty() {
            let _ = writeln!(out, "{what}: none in range");
            continue;
        }
        let _ = writeln!(out, "{what}:");
        for s in shares {
            let _ = writeln!(out, "  {:<12} {:>6.2} %", s.measurement, 100.0 * s.share);
        }
    }
    out
}

/// `"  (capsize-caster pair)"` where columns of two modes form one complex pair, else empty.
fn merged_note(modes: &[Mode; 4], labels: &[Mode; 4]) -> String {
    let mut merged: Vec<&str> = Vec::new();
    for (m, l) in modes.iter().zip(labels) {
        if m != l && !merged.contains(&l.as_str()) {
            merged.push(l.as_str());
        }
    }
    if merged.is_empty() {
        String::new()
    } else {
        format!("  ({} pair)", merged.join(", "))
    }
}

fn fmt_speed(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.12} m/s"))
        .unwrap_or_else(|| "none in range".into())
}

fn summary(
    sweep: &EigenSweep,
    critical: &CriticalSpeeds,
    uncertainty: Option<&SweepUncertainty>,
) -> String {
    let mut out = String::new();
    let (lo, hi) = (
        sweep.speeds.first().copied().unwrap_or(0.0),
        sweep.speeds.last().copied().unwrap_or(0.0),
    );
    let _ = writeln!(out, "speed range:        {lo} to {hi} m/s");
    let speed_of = |v: Option<f64>, sigma: Option<f64>, interval: Option<[f64; 2]>| match (v, sigma)
    {
        (Some(v), Some(s)) => {
            let mut text = with_sigma(v, s);
            if let Some([a, b]) = interval {
                let d = (1 - s.log10().floor() as i32).clamp(0, 12) as usize;
                text.push_str(&format!(" (95 % of samples: {a:.d$} to {b:.d$} m/s)"));
            }
            text
        }
        _ => fmt_speed(v),
    };
    let u = uncertainty;
    let _ = writeln!(
        out,
        "weave speed:        {}",
        speed_of(
            critical.weave_speed,
            u.and_then(|u| u.weave_speed_sigma),
            u.and_then(|u| u.weave_speed_interval)
        )
    );
    let _ = writeln!(
        out,
        "capsize speed:      {}",
        speed_of(
            critical.capsize_speed,
            u.and_then(|u| u.capsize_speed_sigma),
            u.and_then(|u| u.capsize_speed_interval)
        )
    );
    if let Some(u) = u {
        let how = match u.samples {
            Some(n) => format!("Monte Carlo, {n} samples"),
            None => "first order".to_string(),
        };
        let _ = writeln!(
            out,
            "uncertainty:        ± one standard deviation ({how}; {})",
            u.basis
        );
    }
    if critical.stable_speed_ranges.is_empty() {
        let _ = writeln!(out, "stable speed range: none in range");
    }
    for r in &critical.stable_speed_ranges {
        let text = crate::output::stable_range_text(r, lo, hi, 12);
        let _ = writeln!(out, "stable speed range: {text}");
    }
    for c in &critical.changes {
        let _ = writeln!(
            out,
            "stability change:   {:.12} m/s, {} {} ({}{})",
            c.speed,
            c.mode,
            if c.becomes_stable {
                "becomes stable"
            } else {
                "becomes unstable"
            },
            match c.crossing {
                bike_core::Crossing::Oscillatory => "complex pair crosses",
                bike_core::Crossing::Real => "real eigenvalue crosses zero",
            },
            if c.frequency > 0.0 {
                format!(", {:.9} rad/s", c.frequency)
            } else {
                String::new()
            }
        );
    }
    for c in &critical.coalescences {
        let _ = writeln!(
            out,
            "double real root:   {:.12} m/s, {:.10} 1/s ({} pair turns {})",
            c.speed,
            c.value,
            c.mode,
            if c.real_to_complex { "complex" } else { "real" }
        );
    }
    out
}

/// Columns `speed`, then `NAME_re, NAME_im` per branch, then `NAME_mode` per branch: what
/// the branch is at that speed (its mode, or a merged pair such as `capsize-caster`).
fn csv(sweep: &EigenSweep) -> String {
    let names = column_names(sweep);
    let mut out = String::from("speed");
    for n in &names {
        let _ = write!(out, ",{n}_re,{n}_im");
    }
    for n in &names {
        let _ = write!(out, ",{n}_mode");
    }
    out.push('\n');
    for ((v, row), labels) in sweep
        .speeds
        .iter()
        .zip(&sweep.eigenvalues)
        .zip(&sweep.labels)
    {
        let _ = write!(out, "{v}");
        for l in row {
            let _ = write!(out, ",{},{}", l.re, l.im);
        }
        for m in labels {
            let _ = write!(out, ",{m}");
        }
        out.push('\n');
    }
    out
}

/// The `--format json` object; its keys are an interface (docs/cli.md, "bike eig"). Serialized
/// straight from the sweep (no intermediate JSON tree): the explorer answers it for every
/// slider move.
#[derive(serde::Serialize)]
pub struct EigReport<'a> {
    bicycle: Value,
    speeds: &'a [f64],
    eigenvalues: Vec<[[f64; 2]; 4]>,
    modes: &'a [[Mode; 4]],
    weave_speed: Option<f64>,
    capsize_speed: Option<f64>,
    stable_speed_ranges: &'a [bike_core::StableRange],
    stability_changes: &'a [bike_core::StabilityChange],
    coalescences: &'a [bike_core::Coalescence],
    /// The uncertainty (its keys flattened in: `weave_speed_sigma`, `eigenvalue_sigmas`, …).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<&'a SweepUncertainty>,
    /// The budget of `--budget`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub budget: Option<&'a Budget>,
}

/// The report of `p`'s sweep and critical speeds.
pub fn json_report<'a>(
    p: &Parameters,
    sweep: &'a EigenSweep,
    critical: &'a CriticalSpeeds,
) -> EigReport<'a> {
    EigReport {
        bicycle: p.to_json_value(),
        speeds: &sweep.speeds,
        eigenvalues: sweep
            .eigenvalues
            .iter()
            .map(|row| row.map(|l| [l.re, l.im]))
            .collect(),
        modes: &sweep.labels,
        weave_speed: critical.weave_speed,
        capsize_speed: critical.capsize_speed,
        stable_speed_ranges: &critical.stable_speed_ranges,
        stability_changes: &critical.changes,
        coalescences: &critical.coalescences,
        uncertainty: None,
        budget: None,
    }
}

/// `bike eig --model rider-lean`: the leaning-rider bicycle's eigenvalues (six: roll, steer
/// and the rider's lean, with their rates), modes and critical speeds.
fn run_rider_lean(args: &EigArgs) -> Result<(), Failure> {
    use bike_core::rider_lean::{MooreRiderLean2012, RiderLeanModel};
    let refuse = |flag: &str| {
        Failure::input(format!(
            "{flag}: not for --model rider-lean (eigenvalues and critical speeds only)"
        ))
    };
    if args.plot.is_some() {
        return Err(refuse("--plot"));
    }
    if args.bicycle.rider.is_some() {
        return Err(refuse("--rider"));
    }
    if args.uncertainty.is_some() || args.budget {
        return Err(refuse("--uncertainty, --budget"));
    }
    if args.handlebar != Handlebar::Forward {
        return Err(refuse("--handlebar"));
    }
    let name = &args.bicycle.bicycle;
    let set = MooreRiderLean2012::read(name)?;
    super::print_warnings(name, &set.validate()?);
    let model = RiderLeanModel::new(&set)?;
    let speeds = args.speeds.speeds()?;
    let sweep = model.eigen_sweep(&speeds)?;
    let critical = sweep.critical_speeds()?;
    let label = std::path::Path::new(name)
        .file_stem()
        .map_or(name.clone(), |s| s.to_string_lossy().into_owned());
    let text = match args.out.format {
        Format::Json => {
            let entries: serde_json::Map<String, Value> = set
                .entries()
                .iter()
                .map(|(k, v)| (k.to_string(), (*v).into()))
                .collect();
            let v = serde_json::json!({
                "model": "rider-lean",
                "bicycle": {"parameterization": "MooreRiderLean2012", "values": entries},
                "speeds": sweep.speeds,
                "eigenvalues": sweep.eigenvalues.iter().map(|row| row.map(|l| [l.re, l.im])).collect::<Vec<_>>(),
                "modes": sweep.labels,
                "weave_speed": critical.weave_speed,
                "capsize_speed": critical.capsize_speed,
                "stable_speed_ranges": critical.stable_speed_ranges,
                "stability_changes": critical.changes,
            });
            serde_json::to_string(&v).expect("finite JSON") + "\n"
        }
        format => {
            let names: Vec<String> = (0..6)
                .map(|k| {
                    let m = sweep.modes[k].as_str();
                    let same = sweep.modes.iter().filter(|x| x.as_str() == m).count();
                    let before = sweep.modes[..k].iter().filter(|x| x.as_str() == m).count();
                    if same > 1 {
                        format!("{m}_{}", (b'a' + before as u8) as char)
                    } else {
                        m.to_string()
                    }
                })
                .collect();
            let mut out = String::new();
            if format == Format::Csv {
                out.push('v');
                for n in &names {
                    let _ = write!(out, ",{n}_re,{n}_im");
                }
                out.push('\n');
                for (v, row) in sweep.speeds.iter().zip(&sweep.eigenvalues) {
                    let _ = write!(out, "{v}");
                    for l in row {
                        let _ = write!(out, ",{},{}", l.re, l.im);
                    }
                    out.push('\n');
                }
            } else {
                let _ = writeln!(
                    out,
                    "# eigenvalues of {label} (leaning rider) [1/s] (re, im) against forward speed"
                );
                let _ = write!(out, "  v [m/s]");
                for n in &names {
                    let _ = write!(out, " {n:>24}");
                }
                out.push('\n');
                for (v, row) in sweep.speeds.iter().zip(&sweep.eigenvalues) {
                    let _ = write!(out, " {v:8.4}");
                    for l in row {
                        let _ = write!(out, " {:12.6} {:+10.6}i", l.re, l.im);
                    }
                    out.push('\n');
                }
                let speed =
                    |s: Option<f64>| s.map_or("none".to_string(), |v| format!("{v:.6} m/s"));
                let _ = writeln!(out, "weave speed: {}", speed(critical.weave_speed));
                let _ = writeln!(out, "capsize speed: {}", speed(critical.capsize_speed));
                let ranges: Vec<String> = critical
                    .stable_speed_ranges
                    .iter()
                    .map(|r| {
                        let end = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.6}"));
                        format!("{} to {} m/s", end(r.from), end(r.to))
                    })
                    .collect();
                let _ = writeln!(
                    out,
                    "stable speeds: {}",
                    if ranges.is_empty() {
                        "none".to_string()
                    } else {
                        ranges.join(", ")
                    }
                );
            }
            out
        }
    };
    emit(&text, args.out.output.as_deref())
}
