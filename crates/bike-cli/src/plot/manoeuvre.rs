//! An optimized manoeuvre: the path of the rear contact (and the path it tracks), lean and
//! steer, and the steer (and drive) torque.

use super::{Frame, Key, Legend, PALETTE, chart, failed, render};
use crate::Failure;
use bike_core::kinematics::coordinate::{LEAN, STEER, X, Y};
use bike_core::simulate::Trajectory;
use plotters::prelude::*;
use std::path::Path;

/// Draw the manoeuvre `run` (its samples are the collocation nodes) of `label`'s bicycle,
/// with the path it tracks when given.
pub fn manoeuvre(
    path: &Path,
    label: &str,
    run: &Trajectory,
    target: Option<&bike_core::optimal::Path>,
) -> Result<(), Failure> {
    let target: Vec<(f64, f64)> = target.map(|p| p.sample(400)).unwrap_or_default();
    render!(
        path,
        &format!("Optimal manoeuvre of {label}, {:.3} s", run.end_time),
        draw,
        run,
        &target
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

fn draw<DB: DrawingBackend>(
    frame: &Frame<DB>,
    run: &Trajectory,
    target: &[(f64, f64)],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let areas = frame.plots.split_evenly((3, 1));
    let path: Vec<(f64, f64)> = run.q.iter().map(|q| (q[X], q[Y])).collect();
    let mut c = chart(
        &areas[0],
        range(path.iter().chain(target).map(|p| p.0)),
        range(path.iter().chain(target).map(|p| p.1)),
        "x [m]",
        "y [m] (right)",
    )?;
    if !target.is_empty() {
        c.draw_series(LineSeries::new(
            target.iter().copied(),
            PALETTE[3].stroke_width(1),
        ))
        .map_err(failed)?;
    }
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
    let drive: Vec<(f64, f64)> = run
        .time
        .iter()
        .zip(&run.inputs)
        .map(|(t, u)| (*t, u[2]))
        .collect();
    let driven = drive.iter().any(|p| p.1 != 0.0);
    let mut c = chart(
        &areas[2],
        0.0..t1,
        range(
            torque
                .iter()
                .chain(if driven { &drive[..] } else { &[] })
                .map(|p| p.1),
        ),
        "time [s]",
        "torque [N m]",
    )?;
    c.draw_series(LineSeries::new(torque, PALETTE[2].stroke_width(2)))
        .map_err(failed)?;
    if driven {
        c.draw_series(LineSeries::new(drive, PALETTE[4].stroke_width(2)))
            .map_err(failed)?;
    }
    let mut legend = Legend::default();
    legend.add(Key::Line(PALETTE[0], 2, false), "path; lean");
    if !target.is_empty() {
        legend.add(Key::Line(PALETTE[3], 1, false), "tracked path");
    }
    legend.add(Key::Line(PALETTE[1], 2, false), "steer");
    legend.add(Key::Line(PALETTE[2], 2, false), "steer torque");
    if driven {
        legend.add(Key::Line(PALETTE[4], 2, false), "drive torque");
    }
    legend.draw(&frame.legend)?;
    Ok(())
}
