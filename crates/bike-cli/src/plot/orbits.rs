//! The bifurcation diagram of the weave: lean amplitude of the periodic motions against
//! their mean speed, stable ones solid and unstable ones dashed, with straight running on
//! the axis (its stable range thick) and the Hopf point marked; beside it, the orbits
//! themselves, steer against lean over one period.

use super::{Frame, Key, Legend, PALETTE, chart, failed};
use crate::Failure;
use bike_core::hopf::HopfPoint;
use bike_core::periodic::PeriodicOrbit;
use plotters::prelude::*;
use std::path::Path;

/// Orbits drawn in the right-hand panel at most (evenly spaced along the branch).
const DRAWN_ORBITS: usize = 8;

/// Draw the branch of `label`'s bicycle to `path` (.svg or .png): `orbits` in order along
/// it, joined to the Hopf point when `from_hopf`, over straight running with its stable
/// speed ranges `stable_ranges` (m/s).
pub fn orbits(
    path: &Path,
    label: &str,
    hopf: &HopfPoint,
    orbits: &[PeriodicOrbit],
    from_hopf: bool,
    stable_ranges: &[[f64; 2]],
) -> Result<(), Failure> {
    super::render!(
        path,
        &format!(
            "Periodic weave motions of {label} ({} Hopf point)",
            hopf.criticality.as_str()
        ),
        draw,
        hopf,
        orbits,
        from_hopf,
        stable_ranges
    )
}

fn draw<DB: DrawingBackend>(
    frame: &Frame<DB>,
    hopf: &HopfPoint,
    orbits: &[PeriodicOrbit],
    from_hopf: bool,
    stable_ranges: &[[f64; 2]],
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
    let panels = frame.plots.split_evenly((1, 2));
    let mut diagram = chart(
        &panels[0],
        v0 - pad..v1 + pad,
        0.0..top,
        "mean forward speed [m/s]",
        "lean amplitude [°]",
    )?;
    // The branch (from the Hopf point when it starts there), segment by segment in the
    // style of its stability.
    let mut points = if from_hopf {
        vec![(hopf.speed, 0.0, true)]
    } else {
        Vec::new()
    };
    points.extend(
        orbits
            .iter()
            .map(|o| (o.mean_speed, o.lean_amplitude * deg, o.stable)),
    );
    for w in points.windows(2) {
        let style = PALETTE[0].stroke_width(if w[1].2 { 3 } else { 1 });
        let segment = [(w[0].0, w[0].1), (w[1].0, w[1].1)];
        if w[1].2 {
            diagram
                .draw_series(LineSeries::new(segment, style))
                .map_err(failed)?;
        } else {
            diagram
                .draw_series(DashedLineSeries::new(segment, 6, 4, style))
                .map_err(failed)?;
        }
    }
    diagram
        .draw_series(orbits.iter().map(|o| {
            Circle::new(
                (o.mean_speed, o.lean_amplitude * deg),
                3,
                PALETTE[0].filled(),
            )
        }))
        .map_err(failed)?;
    // Straight running on the axis, thick where it is stable; the Hopf point.
    diagram
        .draw_series(DashedLineSeries::new(
            [(v0 - pad, 0.0), (v1 + pad, 0.0)],
            6,
            4,
            BLACK.stroke_width(1),
        ))
        .map_err(failed)?;
    for r in stable_ranges {
        let (a, b) = (r[0].max(v0 - pad), r[1].min(v1 + pad));
        if a < b {
            diagram
                .draw_series(LineSeries::new([(a, 0.0), (b, 0.0)], BLACK.stroke_width(4)))
                .map_err(failed)?;
        }
    }
    diagram
        .draw_series(std::iter::once(Circle::new(
            (hopf.speed, 0.0),
            6,
            PALETTE[1].filled(),
        )))
        .map_err(failed)?;
    let mut legend = Legend::default();
    legend.add(Key::Line(PALETTE[0], 3, false), "stable periodic weave");
    legend.add(Key::Line(PALETTE[0], 1, true), "unstable periodic weave");
    legend.add(Key::Line(BLACK, 4, false), "stable straight running");
    legend.add(Key::Line(BLACK, 1, true), "unstable straight running");
    legend.add(
        Key::Band(PALETTE[1]),
        format!("Hopf point {:.4} m/s", hopf.speed),
    );
    // The orbits: steer (from straight running) against lean over one period.
    let drawn = evenly_spaced(orbits.len(), DRAWN_ORBITS);
    let straight = hopf.handlebar.steer();
    let extent = drawn
        .iter()
        .map(|&i| &orbits[i])
        .flat_map(|o| o.states.iter())
        .fold(1.0f64, |m, x| {
            m.max(x[0].abs() * deg).max((x[1] - straight).abs() * deg)
        })
        * 1.1;
    let mut picture = chart(
        &panels[1],
        -extent..extent,
        -extent..extent,
        "lean [°]",
        "steer [°]",
    )?;
    legend.add(
        Key::Note,
        "Right: steer against lean over one period of orbit #i (mean speed, period):",
    );
    for (k, &i) in drawn.iter().enumerate() {
        let o = &orbits[i];
        // From orange at the start of the branch to purple at its end.
        let w = k as f64 / (drawn.len().max(2) - 1) as f64;
        let mix = |a: u8, b: u8| (a as f64 + w * (b as f64 - a as f64)).round() as u8;
        let (from, to) = (PALETTE[4], PALETTE[3]);
        let colour = RGBColor(mix(from.0, to.0), mix(from.1, to.1), mix(from.2, to.2));
        let closed = o
            .states
            .iter()
            .chain(o.states.first())
            .map(|x| (x[0] * deg, (x[1] - straight) * deg));
        let style = colour.stroke_width(if o.stable { 3 } else { 1 });
        picture
            .draw_series(LineSeries::new(closed, style))
            .map_err(failed)?;
        legend.add(
            Key::Line(colour, if o.stable { 3 } else { 1 }, false),
            format!(
                "#{i}: {:.3} m/s, {:.3} s{}",
                o.mean_speed,
                o.period,
                if o.stable { "" } else { ", unstable" }
            ),
        );
    }
    legend.draw(&frame.legend)?;
    Ok(())
}

/// `count` indices evenly spaced over `0..len`, the first and the last included (all of
/// them when `count >= len`).
pub fn evenly_spaced(len: usize, count: usize) -> Vec<usize> {
    if count >= len {
        return (0..len).collect();
    }
    if count <= 1 {
        return vec![0; count.min(len)];
    }
    let mut picked: Vec<usize> = (0..count)
        .map(|k| ((k * (len - 1)) as f64 / (count - 1) as f64).round() as usize)
        .collect();
    picked.dedup();
    picked
}
