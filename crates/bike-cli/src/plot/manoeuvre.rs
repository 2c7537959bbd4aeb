//! An optimized manoeuvre: the path of the rear contact, lean and steer, and the steer
//! torque.

use super::{Frame, Key, Legend, PALETTE, chart, failed, render};
use crate::Failure;
use bike_core::kinematics::coordinate::{LEAN, STEER, X, Y};
use bike_core::simulate::Trajectory;
use plotters::prelude::*;
use std::path::Path;

/// Draw the manoeuvre `run` (its samples are the collocation nodes) of `label`'s bicycle.
pub fn manoeuvre(path: &Path, label: &str, run: &Trajectory) -> Result<(), Failure> {
    render!(
        path,
        &format!("Optimal manoeuvre of {label}, {:.3} s", run.end_time),
        draw,
        run
    )
}

fn range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let pad = ((hi - lo) * 0.05).max(1e-6);
    (lo - pad)..(hi + pad)
}

fn draw<DB: DrawingBackend>(frame: &Frame<DB>, run: &Trajectory) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let areas = frame.plots.split_evenly((3, 1));
    let path: Vec<(f64, f64)> = run.q.iter().map(|q| (q[X], q[Y])).collect();
    let mut c = chart(
        &areas[0],
        range(path.iter().map(|p| p.0)),
        range(path.iter().map(|p| p.1)),
        "x [m]",
        "y [m] (right)",
    )?;
    c.draw_series(LineSeries::new(path, PALETTE[0].stroke_width(2)))
        .map_err(failed)?;
    let t1 = run.time.last().copied().unwrap_or(1.0).max(1e-9);
    let of = |k: usize| -> Vec<(f64, f64)> {
        run.time
            .iter()
            .zip(&run.q)
            .map(|(t, q)| (*t, q[k]))
            .collect()
    };
    let (lean, steer) = (of(LEAN), of(STEER));
    let mut c = chart(
        &areas[1],
        0.0..t1,
        range(lean.iter().chain(&steer).map(|p| p.1)),
        "time [s]",
        "angle [rad]",
    )?;
    c.draw_series(LineSeries::new(lean, PALETTE[0].stroke_width(2)))
        .map_err(failed)?;
    c.draw_series(LineSeries::new(steer, PALETTE[1].stroke_width(2)))
        .map_err(failed)?;
    let torque: Vec<(f64, f64)> = run
        .time
        .iter()
        .zip(&run.inputs)
        .map(|(t, u)| (*t, u[1]))
        .collect();
    let mut c = chart(
        &areas[2],
        0.0..t1,
        range(torque.iter().map(|p| p.1)),
        "time [s]",
        "steer torque [N m]",
    )?;
    c.draw_series(LineSeries::new(torque, PALETTE[2].stroke_width(2)))
        .map_err(failed)?;
    let mut legend = Legend::default();
    legend.add(Key::Line(PALETTE[0], 2, false), "path; lean");
    legend.add(Key::Line(PALETTE[1], 2, false), "steer");
    legend.add(Key::Line(PALETTE[2], 2, false), "steer torque");
    legend.draw(&frame.legend)?;
    Ok(())
}
