//! A simulated run: lean, steer and forward speed against time.

use super::{Frame, Key, Legend, PALETTE, chart, failed, render};
use crate::Failure;
use bike_core::simulate::{LinearTrajectory, Trajectory};
use plotters::prelude::*;
use std::path::Path;

/// Draw lean, steer and forward speed of `label`'s bicycle against time (the linear run
/// dashed) to `path` (.svg or .png).
pub fn simulation(
    path: &Path,
    label: &str,
    run: &Trajectory,
    linear: Option<&LinearTrajectory>,
) -> Result<(), Failure> {
    render!(
        path,
        &format!(
            "Simulation of {label}, {:.3} s (ended by: {})",
            run.end_time, run.end_reason
        ),
        draw,
        run,
        linear
    )
}

/// One panel: axis description, the nonlinear curve, the linear one.
type Panel<'a> = (&'a str, Vec<(f64, f64)>, Option<Vec<(f64, f64)>>);

fn draw<DB: DrawingBackend>(
    frame: &Frame<DB>,
    run: &Trajectory,
    linear: Option<&LinearTrajectory>,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    use bike_core::kinematics::coordinate::{LEAN, STEER};
    let t1 = run.time.last().copied().unwrap_or(1.0).max(1e-9);
    let of = |k: usize| -> Vec<(f64, f64)> {
        run.time
            .iter()
            .zip(&run.q)
            .map(|(t, q)| (*t, q[k]))
            .collect()
    };
    let linear_of = |k: usize| {
        linear.map(|l| {
            l.time
                .iter()
                .zip(&l.state)
                .map(|(t, x)| (*t, x[k]))
                .collect::<Vec<_>>()
        })
    };
    let panels: [Panel; 3] = [
        ("lean [rad]", of(LEAN), linear_of(0)),
        ("steer [rad]", of(STEER), linear_of(1)),
        (
            "forward speed [m/s]",
            run.time
                .iter()
                .zip(&run.speed)
                .map(|(t, v)| (*t, *v))
                .collect(),
            None,
        ),
    ];
    let (nonlinear, dashed) = (PALETTE[0], PALETTE[1]);
    for (area, (desc, data, lin)) in frame.plots.split_evenly((3, 1)).iter().zip(panels) {
        let all = data.iter().chain(lin.iter().flatten()).map(|(_, y)| *y);
        let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
        let pad = ((hi - lo) * 0.05).max(1e-6);
        let mut chart = chart(area, 0.0..t1, (lo - pad)..(hi + pad), "time [s]", desc)?;
        chart
            .draw_series(LineSeries::new(data, nonlinear.stroke_width(2)))
            .map_err(failed)?;
        if let Some(l) = lin {
            chart
                .draw_series(DashedLineSeries::new(l, 8, 5, dashed.stroke_width(2)))
                .map_err(failed)?;
        }
    }
    let mut legend = Legend::default();
    legend.add(Key::Line(nonlinear, 2, false), "nonlinear model");
    if linear.is_some() {
        legend.add(Key::Line(dashed, 2, true), "linear model");
    }
    legend.add(
        Key::Note,
        format!("ended by: {} at {:.3} s", run.end_reason, run.end_time),
    );
    legend.draw(&frame.legend)?;
    Ok(())
}
