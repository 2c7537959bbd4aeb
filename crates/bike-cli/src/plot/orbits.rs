//! The bifurcation diagram of the weave: lean amplitude of the periodic motions against
//! their mean speed, stable ones solid and unstable ones dashed, with straight running on
//! the axis (its stable range thick) and the Hopf point marked.

use super::{Frame, Key, Legend, PALETTE, chart, failed};
use crate::Failure;
use bike_core::hopf::HopfPoint;
use bike_core::periodic::PeriodicOrbit;
use plotters::prelude::*;
use std::path::Path;

/// Draw the branch of `label`'s bicycle to `path` (.svg or .png).
pub fn orbits(
    path: &Path,
    label: &str,
    hopf: &HopfPoint,
    orbits: &[PeriodicOrbit],
) -> Result<(), Failure> {
    super::render!(
        path,
        &format!(
            "Periodic weave motions of {label} ({} Hopf point)",
            hopf.criticality.as_str()
        ),
        draw,
        hopf,
        orbits
    )
}

fn draw<DB: DrawingBackend>(
    frame: &Frame<DB>,
    hopf: &HopfPoint,
    orbits: &[PeriodicOrbit],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let deg = 180.0 / std::f64::consts::PI;
    let speeds = orbits.iter().map(|o| o.mean_speed).chain([hopf.speed]);
    let (v0, v1) = speeds.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let pad = 0.1 * (v1 - v0).max(0.1);
    let top = orbits
        .iter()
        .map(|o| o.lean_amplitude * deg)
        .fold(1.0, f64::max)
        * 1.1;
    let mut chart = chart(
        &frame.plots,
        v0 - pad..v1 + pad,
        0.0..top,
        "mean forward speed [m/s]",
        "lean amplitude [°]",
    )?;
    // The branch from the Hopf point, segment by segment in the style of its stability.
    let mut points = vec![(hopf.speed, 0.0, true)];
    points.extend(
        orbits
            .iter()
            .map(|o| (o.mean_speed, o.lean_amplitude * deg, o.stable)),
    );
    for w in points.windows(2) {
        let style = PALETTE[0].stroke_width(if w[1].2 { 3 } else { 1 });
        let segment = [(w[0].0, w[0].1), (w[1].0, w[1].1)];
        if w[1].2 {
            chart
                .draw_series(LineSeries::new(segment, style))
                .map_err(failed)?;
        } else {
            chart
                .draw_series(DashedLineSeries::new(segment, 6, 4, style))
                .map_err(failed)?;
        }
    }
    chart
        .draw_series(orbits.iter().map(|o| {
            Circle::new(
                (o.mean_speed, o.lean_amplitude * deg),
                3,
                PALETTE[0].filled(),
            )
        }))
        .map_err(failed)?;
    // Straight running on the axis; the Hopf point.
    chart
        .draw_series(LineSeries::new(
            [(v0 - pad, 0.0), (v1 + pad, 0.0)],
            BLACK.stroke_width(2),
        ))
        .map_err(failed)?;
    chart
        .draw_series(std::iter::once(Circle::new(
            (hopf.speed, 0.0),
            6,
            PALETTE[1].filled(),
        )))
        .map_err(failed)?;
    let mut legend = Legend::default();
    legend.add(Key::Line(PALETTE[0], 3, false), "stable periodic weave");
    legend.add(Key::Line(PALETTE[0], 1, true), "unstable periodic weave");
    legend.add(Key::Line(BLACK, 2, false), "straight running");
    legend.add(
        Key::Band(PALETTE[1]),
        format!("Hopf point {:.4} m/s", hopf.speed),
    );
    legend.draw(&frame.legend)?;
    Ok(())
}
