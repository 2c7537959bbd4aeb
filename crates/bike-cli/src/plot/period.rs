//! A pendulum record and the damped sine fitted to it.

use super::{Frame, Key, Legend, PALETTE, chart, failed, render};
use crate::Failure;
use bike_core::bench::PeriodFit;
use plotters::prelude::*;
use std::path::Path;

/// Draw the record `(time, rate)` (dots) and the fit (line) to `path` (.svg or .png).
pub fn period(
    path: &Path,
    name: &str,
    time: &[f64],
    rate: &[f64],
    fit: &PeriodFit,
) -> Result<(), Failure> {
    render!(
        path,
        &format!("Pendulum record {name} and its damped sine"),
        draw,
        time,
        rate,
        fit
    )
}

fn draw<DB: DrawingBackend>(
    frame: &Frame<DB>,
    time: &[f64],
    rate: &[f64],
    fit: &PeriodFit,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (t0, t1) = (time[0], time[time.len() - 1]);
    let (lo, hi) = rate
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(*r), b.max(*r))
        });
    let pad = 0.05 * (hi - lo).max(1e-300);
    let mut chart = chart(
        &frame.plots,
        t0..t1,
        (lo - pad)..(hi + pad),
        "time t [s]",
        "rate (the record's unit)",
    )?;
    // At most ~4,000 points of each: enough for the eye, light for the file.
    let stride = time.len().div_ceil(4000).max(1);
    chart
        .draw_series(
            time.iter()
                .zip(rate)
                .step_by(stride)
                .map(|(t, r)| Circle::new((*t, *r), 1, RGBColor(150, 150, 150).filled())),
        )
        .map_err(failed)?;
    let n = 4000;
    let curve: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let t = t0 + (t1 - t0) * i as f64 / n as f64;
            (t, fit.evaluate(t))
        })
        .collect();
    chart
        .draw_series(LineSeries::new(curve, PALETTE[0].stroke_width(2)))
        .map_err(failed)?;
    let mut legend = Legend::default();
    legend.add(Key::Band(RGBColor(150, 150, 150)), "record");
    legend.add(
        Key::Line(PALETTE[0], 2, false),
        format!("fit: T = {:.6} ± {:.2e} s", fit.period, fit.period_sigma),
    );
    legend.add(
        Key::Note,
        format!(
            "ζ = {:.5}, ω_n = {:.5} rad/s",
            fit.damping_ratio, fit.natural_frequency
        ),
    );
    legend.draw(&frame.legend)?;
    Ok(())
}
