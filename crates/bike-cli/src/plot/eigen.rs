//! The eigenvalues against speed (Meijaard et al. 2007, Fig. 3).

use super::{Frame, Key, Legend, STABLE, chart, failed, in_range, mode_colour, render};
use crate::Failure;
use bike_core::uncertainty::SweepUncertainty;
use bike_core::{CriticalSpeeds, EigenSweep, Mode};
use plotters::coord::types::RangedCoordf64;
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
    uncertainty: Option<&SweepUncertainty>,
) -> Result<(), Failure> {
    render!(
        path,
        &format!("Eigenvalues of {label} against forward speed"),
        draw,
        sweep,
        critical,
        uncertainty
    )
}

fn draw<DB: DrawingBackend>(
    frame: &Frame<DB>,
    sweep: &EigenSweep,
    critical: &CriticalSpeeds,
    uncertainty: Option<&SweepUncertainty>,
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
    if let Some(u) = uncertainty {
        draw_bands(&mut chart, sweep, u, y0, y1)?;
        let how = match u.samples {
            Some(n) => format!("Monte Carlo, {n} samples"),
            None => "first order".into(),
        };
        legend.add(
            Key::Band(RGBColor(200, 200, 200)),
            format!("real parts and critical speeds ± σ ({how})"),
        );
    }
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
    let sigma_of = |f: fn(&SweepUncertainty) -> Option<f64>| uncertainty.and_then(f);
    for (name, speed, sigma) in [
        (
            "weave speed",
            critical.weave_speed,
            sigma_of(|u| u.weave_speed_sigma),
        ),
        (
            "capsize speed",
            critical.capsize_speed,
            sigma_of(|u| u.capsize_speed_sigma),
        ),
    ] {
        if let Some(v) = speed {
            if let Some(s) = sigma {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(v - s, y0), (v + s, y1)],
                        RGBColor(120, 120, 120).mix(0.25).filled(),
                    )))
                    .map_err(failed)?;
            }
            chart
                .draw_series(DashedLineSeries::new(
                    [(v, y0), (v, y1)],
                    3,
                    3,
                    BLACK.stroke_width(1),
                ))
                .map_err(failed)?;
            let text = match sigma {
                Some(s) => format!("{name} {v:.4} ± {s:.4} m/s"),
                None => format!("{name} {v:.4} m/s"),
            };
            legend.add(Key::Line(BLACK, 1, true), text);
        }
    }
    legend.draw(&frame.legend)?;
    Ok(())
}

/// Bands `Re λ ± σ(Re λ)` of every column where its σ is finite, once per conjugate pair (the
/// member with the non-negative imaginary part), in the colour of the column's mode.
fn draw_bands<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    sweep: &EigenSweep,
    u: &SweepUncertainty,
    y0: f64,
    y1: f64,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let clamp = |y: f64| y.clamp(y0, y1);
    for k in 0..4 {
        let mut run: Vec<(f64, f64, f64)> = Vec::new();
        let mut flush = |run: &mut Vec<(f64, f64, f64)>| -> Result<(), String> {
            if run.len() > 1 {
                let mut outline: Vec<(f64, f64)> =
                    run.iter().map(|(v, lo, _)| (*v, clamp(*lo))).collect();
                outline.extend(run.iter().rev().map(|(v, _, hi)| (*v, clamp(*hi))));
                let colour = mode_colour(sweep.modes[k]).mix(0.25);
                chart
                    .draw_series(std::iter::once(Polygon::new(outline, colour.filled())))
                    .map_err(failed)?;
            }
            run.clear();
            Ok(())
        };
        for (i, v) in sweep.speeds.iter().enumerate() {
            let l = sweep.eigenvalues[i][k];
            match u.eigenvalue_sigmas.get(i).and_then(|row| row[k][0]) {
                Some(s) if l.im >= 0.0 => run.push((*v, l.re - s, l.re + s)),
                _ => flush(&mut run)?,
            }
        }
        flush(&mut run)?;
    }
    Ok(())
}
