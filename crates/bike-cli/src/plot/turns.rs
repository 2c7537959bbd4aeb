//! The hands-free steady-turn families (Basu-Mandal et al. 2007, Fig. 6).

use super::{Frame, Key, Legend, PALETTE, chart, failed, render};
use crate::Failure;
use bike_core::steady::{SpecialKind, TurnFamily};
use bike_core::units::wrap_angle as wrap;
use plotters::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

/// Draw lean and steer of every hands-free steady turn of `label`'s bicycle against
/// arctan(front wheel speed / 4 m/s), with all four images of each family (mirror and time
/// reversal), families coloured, stable parts thick, to `path` (.svg or .png).
pub fn turns(path: &Path, label: &str, families: &[TurnFamily]) -> Result<(), Failure> {
    render!(
        path,
        &format!("Hands-free steady turns of {label}"),
        draw,
        families
    )
}

fn draw<DB: DrawingBackend>(frame: &Frame<DB>, families: &[TurnFamily]) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let x_desc = "arctan(front wheel speed / 4 m/s) [rad]";
    for (panel, (desc, limit, pick)) in frame.plots.split_evenly((2, 1)).iter().zip([
        ("lean [rad]", FRAC_PI_2, 0usize),
        ("steer [rad]", PI, 1usize),
    ]) {
        let mut chart = chart(panel, -FRAC_PI_2..FRAC_PI_2, -limit..limit, x_desc, desc)?;
        for (k, f) in families.iter().enumerate() {
            let colour = PALETTE[k % PALETTE.len()];
            // The reported turns roll the rear wheel forward, so their direction flips where a
            // family passes through pivoting; the figure follows the motion continuously.
            let mut direction = Vec::with_capacity(f.points.len());
            let mut sign = 1.0;
            for i in 0..f.points.len() {
                direction.push(sign);
                if f.special_points
                    .iter()
                    .any(|s| s.kind == SpecialKind::Pivot && s.index == i)
                {
                    sign = -sign;
                }
            }
            // The four images: (lean, steer, speed) and its mirror, each run forwards and
            // backwards.
            for (mirror, reverse) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                let pts: Vec<(f64, f64, bool)> = f
                    .points
                    .iter()
                    .zip(&direction)
                    .map(|(t, d)| {
                        let y = if pick == 0 { t.lean } else { t.steer };
                        (
                            (reverse * d * t.front_contact_speed / 4.0).atan(),
                            wrap(mirror * y),
                            t.stable,
                        )
                    })
                    .collect();
                // Segments split where the steer wraps around or stability changes.
                let mut start = 0;
                for i in 1..=pts.len() {
                    let split = i == pts.len()
                        || (pts[i].1 - pts[i - 1].1).abs() > PI
                        || (pts[i].0 - pts[i - 1].0).abs() > 1.0
                        || pts[i].2 != pts[i - 1].2;
                    if split {
                        let seg: Vec<(f64, f64)> =
                            pts[start..i].iter().map(|&(x, y, _)| (x, y)).collect();
                        let width = if pts[start].2 { 6 } else { 2 };
                        chart
                            .draw_series(LineSeries::new(seg, colour.stroke_width(width)))
                            .map_err(failed)?;
                        start = i;
                    }
                }
            }
        }
    }
    let mut legend = Legend::default();
    for (k, f) in families.iter().enumerate() {
        legend.add(
            Key::Line(PALETTE[k % PALETTE.len()], 2, false),
            format!("{} (handlebar {})", f.label, f.handlebar),
        );
    }
    legend.add(
        Key::Line(RGBColor(120, 120, 120), 6, false),
        "stable (thick)",
    );
    legend.add(
        Key::Note,
        "each family with its mirror image and run backwards",
    );
    legend.draw(&frame.legend)?;
    Ok(())
}
