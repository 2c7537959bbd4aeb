//! The eigenvalues against speed (Meijaard et al. 2007, Fig. 3).

use super::{Frame, Key, Legend, STABLE, chart, failed, in_range, mode_colour, render};
use crate::Failure;
use bike_core::{CriticalSpeeds, EigenSweep, Mode};
use plotters::prelude::*;
use std::path::Path;

/// Draw the eigenvalues of `label`'s bicycle against speed to `path` (.svg or .png): real
/// parts solid and imaginary parts dashed, coloured by what each branch is at each speed
/// (merged pairs in their own colour), the stable band shaded, weave and capsize speeds
/// marked.
pub fn eigenvalues(
    path: &Path,
    label: &str,
    sweep: &EigenSweep,
    critical: &CriticalSpeeds,
) -> Result<(), Failure> {
    render!(
        path,
        &format!("Eigenvalues of {label} against forward speed"),
        draw,
        sweep,
        critical
    )
}

fn draw<DB: DrawingBackend>(
    frame: &Frame<DB>,
    sweep: &EigenSweep,
    critical: &CriticalSpeeds,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = (
        sweep.speeds.first().copied().unwrap_or(0.0),
        sweep.speeds.last().copied().unwrap_or(1.0),
    );
    let x1 = if x1 > x0 { x1 } else { x0 + 1.0 };
    // As in the benchmark paper's figure, show the band around zero that decides stability.
    let all = sweep.eigenvalues.iter().flat_map(|r| r.iter());
    let (lo, hi) = all.fold((0.0f64, 0.0f64), |(lo, hi), l| {
        (lo.min(l.re).min(-l.im.abs()), hi.max(l.re).max(l.im.abs()))
    });
    let (y0, y1) = (lo.max(-10.0) - 0.5, hi.min(10.0) + 0.5);
    let mut chart = chart(
        &frame.plots,
        x0..x1,
        y0..y1,
        "forward speed v [m/s]",
        "eigenvalue: real part (solid), imaginary part (dashed) [1/s]",
    )?;
    let mut legend = Legend::default();
    for r in &critical.stable_speed_ranges {
        let [a, b] = r.within(x0, x1);
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a, y0), (b, y1)],
                STABLE.mix(0.7).filled(),
            )))
            .map_err(failed)?;
        let text = crate::output::stable_range_text(r, x0, x1, 4);
        legend.add(Key::Band(STABLE), format!("stable from {text}"));
    }
    chart
        .draw_series(LineSeries::new(
            [(x0, 0.0), (x1, 0.0)],
            BLACK.stroke_width(1),
        ))
        .map_err(failed)?;
    let mut shown: Vec<Mode> = Vec::new();
    for k in 0..4 {
        // Runs of speeds over which the column keeps one label, each in its colour.
        let mut start = 0;
        for i in 1..=sweep.speeds.len() {
            if i < sweep.speeds.len() && sweep.labels[i][k] == sweep.labels[start][k] {
                continue;
            }
            // Join the run to the next speed so that the curve stays unbroken.
            let end = (i + 1).min(sweep.speeds.len());
            let mode = sweep.labels[start][k];
            let colour = mode_colour(mode);
            if !shown.contains(&mode) {
                shown.push(mode);
            }
            let points = |part: fn(bike_core::C64) -> f64| -> Vec<(f64, f64)> {
                (start..end)
                    .map(|j| (sweep.speeds[j], part(sweep.eigenvalues[j][k])))
                    .collect()
            };
            for run in in_range(&points(|l| l.re), y0, y1) {
                chart
                    .draw_series(LineSeries::new(run, colour.stroke_width(2)))
                    .map_err(failed)?;
            }
            // Imaginary parts: once per conjugate pair (the member with positive part).
            let imaginary = points(|l| if l.im > 0.0 { l.im } else { f64::NAN });
            for run in in_range(&imaginary, y0, y1) {
                chart
                    .draw_series(DashedLineSeries::new(run, 8, 5, colour.stroke_width(2)))
                    .map_err(failed)?;
            }
            start = i;
        }
    }
    shown.sort_by_key(|m| *m as u8);
    for mode in shown {
        legend.add(Key::Line(mode_colour(mode), 2, false), mode.as_str());
    }
    for (name, speed) in [
        ("weave speed", critical.weave_speed),
        ("capsize speed", critical.capsize_speed),
    ] {
        if let Some(v) = speed {
            chart
                .draw_series(DashedLineSeries::new(
                    [(v, y0), (v, y1)],
                    3,
                    3,
                    BLACK.stroke_width(1),
                ))
                .map_err(failed)?;
            legend.add(Key::Line(BLACK, 1, true), format!("{name} {v:.4} m/s"));
        }
    }
    legend.draw(&frame.legend)?;
    Ok(())
}
