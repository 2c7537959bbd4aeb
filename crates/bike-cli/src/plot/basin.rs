//! Basins of attraction: a map of two perturbations coloured by how each run ended, with the
//! refined boundary (or, for one perturbation, the end times along it), and the disturbance
//! tolerance against speed.

use super::{Frame, Key, Legend, PALETTE, STABLE, chart, failed};
use crate::Failure;
use bike_core::basin::{Basin, BasinEnd, Perturbation};
use plotters::prelude::*;
use std::path::Path;

const ENDS: [BasinEnd; 7] = [
    BasinEnd::Recovered,
    BasinEnd::Fell,
    BasinEnd::WheelLift,
    BasinEnd::NoContact,
    BasinEnd::Periodic,
    BasinEnd::TimeLimit,
    BasinEnd::Failed,
];

fn colour(e: BasinEnd) -> RGBColor {
    match e {
        BasinEnd::Recovered => STABLE,
        BasinEnd::Fell => RGBColor(240, 170, 160),
        BasinEnd::WheelLift => RGBColor(250, 205, 140),
        BasinEnd::NoContact => RGBColor(205, 150, 200),
        BasinEnd::Periodic => PALETTE[3],
        BasinEnd::TimeLimit => RGBColor(200, 200, 200),
        BasinEnd::Failed => RGBColor(90, 90, 90),
    }
}

/// A perturbation for people: its name and unit, and the factor from its SI value (shown
/// in degrees and degrees per second).
fn described(p: Perturbation) -> (String, f64) {
    let unit = if p.unit() == "rad" { "°" } else { "°/s" };
    (
        format!("{} [{unit}]", p.as_str().replace('_', " ")),
        180.0 / std::f64::consts::PI,
    )
}

/// Draw the basin of `label`'s bicycle to `path` (.svg or .png).
pub fn basin(path: &Path, label: &str, b: &Basin) -> Result<(), Failure> {
    super::render!(
        path,
        &format!("Basin of straight running of {label} at {} m/s", b.speed),
        draw,
        b
    )
}

fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), x| {
        (a.min(x), c.max(x))
    });
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    }
}

fn draw<DB: DrawingBackend>(frame: &Frame<DB>, b: &Basin) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let mut legend = Legend::default();
    let (x_desc, scale) = described(b.vary[0]);
    let xs: Vec<f64> = b.points.iter().map(|p| p.values[0] * scale).collect();
    let (x0, x1) = span(xs.iter().copied());
    let half_x = 0.5 * (x1 - x0) / (distinct(&xs).max(2) - 1) as f64;
    if b.vary.len() == 1 {
        let (t0, t1) = span(b.points.iter().map(|p| p.outcome.end_time).chain([0.0]));
        let mut chart = chart(
            &frame.plots,
            x0 - half_x..x1 + half_x,
            t0..t1 * 1.05,
            &x_desc,
            "end of the run [s]",
        )?;
        chart
            .draw_series(b.points.iter().zip(&xs).map(|(p, &x)| {
                Circle::new(
                    (x, p.outcome.end_time),
                    4,
                    colour(p.outcome.end_reason).filled(),
                )
            }))
            .map_err(failed)?;
        for e in &b.boundary {
            let x = e.values[0] * scale;
            chart
                .draw_series(LineSeries::new(
                    [(x, t0), (x, t1 * 1.05)],
                    BLACK.stroke_width(2),
                ))
                .map_err(failed)?;
        }
    } else {
        let (y_desc, _) = described(b.vary[1]);
        let ys: Vec<f64> = b.points.iter().map(|p| p.values[1] * scale).collect();
        let (y0, y1) = span(ys.iter().copied());
        let half_y = 0.5 * (y1 - y0) / (distinct(&ys).max(2) - 1) as f64;
        let mut chart = chart(
            &frame.plots,
            x0 - half_x..x1 + half_x,
            y0 - half_y..y1 + half_y,
            &x_desc,
            &y_desc,
        )?;
        chart
            .draw_series(
                b.points
                    .iter()
                    .zip(xs.iter().zip(&ys))
                    .map(|(p, (&x, &y))| {
                        Rectangle::new(
                            [(x - half_x, y - half_y), (x + half_x, y + half_y)],
                            colour(p.outcome.end_reason).filled(),
                        )
                    }),
            )
            .map_err(failed)?;
        chart
            .draw_series(b.boundary.iter().map(|e| {
                Circle::new(
                    (e.values[0] * scale, e.values[1] * scale),
                    3,
                    BLACK.filled(),
                )
            }))
            .map_err(failed)?;
    }
    for e in ENDS {
        let n = b
            .points
            .iter()
            .filter(|p| p.outcome.end_reason == e)
            .count();
        if n > 0 {
            legend.add(
                Key::Band(colour(e)),
                format!("{} ({n})", e.as_str().replace('_', " ")),
            );
        }
    }
    if !b.boundary.is_empty() {
        legend.add(
            Key::Line(BLACK, 2, false),
            "refined boundary (dots on rays, lines in 1-D)",
        );
    }
    legend.draw(&frame.legend)?;
    Ok(())
}

/// The number of distinct values (a grid axis's length).
fn distinct(xs: &[f64]) -> usize {
    let mut v: Vec<f64> = xs.to_vec();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v.len()
}

/// Draw the disturbance tolerance of `label`'s bicycle in direction `p` against speed.
pub fn tolerance(
    path: &Path,
    label: &str,
    p: Perturbation,
    speeds: &[f64],
    t: &[(f64, Option<f64>)],
) -> Result<(), Failure> {
    super::render!(
        path,
        &format!("Disturbance tolerance of {label}"),
        draw_tolerance,
        p,
        speeds,
        t
    )
}

fn draw_tolerance<DB: DrawingBackend>(
    frame: &Frame<DB>,
    p: Perturbation,
    speeds: &[f64],
    t: &[(f64, Option<f64>)],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (y_desc, scale) = described(p);
    let (v0, v1) = span(speeds.iter().copied());
    let (_, top) = span(
        t.iter()
            .map(|(lo, hi)| hi.unwrap_or(*lo).abs() * scale)
            .chain([0.0]),
    );
    let mut chart = chart(
        &frame.plots,
        v0..v1,
        0.0..top * 1.05,
        "forward speed [m/s]",
        &format!("largest recoverable |{y_desc}|"),
    )?;
    chart
        .draw_series(LineSeries::new(
            speeds
                .iter()
                .zip(t)
                .map(|(&v, (lo, _))| (v, lo.abs() * scale)),
            PALETTE[0].stroke_width(2),
        ))
        .map_err(failed)?;
    let mut legend = Legend::default();
    legend.add(
        Key::Line(PALETTE[0], 2, false),
        "largest value that recovers",
    );
    if t.iter().any(|(_, hi)| hi.is_none()) {
        legend.add(
            Key::Note,
            "at the top: recovers from the largest value tried",
        );
    }
    legend.draw(&frame.legend)?;
    Ok(())
}
