//! Sweeps: critical speeds against one parameter with the stable band filled (Moore 2006,
//! Figs. 10, 13, 16, 19), or a map of two with the width of the stable speed range coloured
//! and the weave and capsize speeds as contours.

use super::{Frame, Key, Legend, PALETTE, STABLE, axis_of, chart, failed, nice_levels, render};
use crate::Failure;
use bike_core::CriticalSpeeds;
use bike_core::sweep::Sweep;
use plotters::prelude::*;
use std::path::Path;

/// Draw a sweep of `label`'s bicycle to `path` (.svg or .png).
pub fn sweep(path: &Path, label: &str, s: &Sweep) -> Result<(), Failure> {
    let names: Vec<String> = s.keys.iter().map(|k| axis_of(k).0).collect();
    render!(
        path,
        &format!("Critical speeds of {label} against {}", names.join(" and ")),
        draw,
        s
    )
}

/// The speed grid of the sweep's analyses (every point uses the same one).
fn grid_ends(s: &Sweep) -> (f64, f64) {
    s.points
        .iter()
        .find_map(|p| p.result.as_ref().ok())
        .map(|(e, _)| (e.speeds[0], e.speeds[e.speeds.len() - 1]))
        .unwrap_or((0.0, 10.0))
}

fn critical(p: &bike_core::sweep::SweepPoint) -> Option<&CriticalSpeeds> {
    p.result.as_ref().ok().map(|(_, c)| c)
}

/// `name [unit]`.
fn described(key: &str) -> (String, f64) {
    let (name, unit, scale) = axis_of(key);
    (format!("{name} [{unit}]"), scale)
}

fn draw<DB: DrawingBackend>(frame: &Frame<DB>, s: &Sweep) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    if s.keys.len() == 1 {
        draw_curves(frame, s)
    } else {
        draw_map(frame, s)
    }
}

fn draw_curves<DB: DrawingBackend>(frame: &Frame<DB>, s: &Sweep) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (x_desc, scale) = described(s.keys[0]);
    let xs: Vec<f64> = s.points.iter().map(|p| p.values[0] * scale).collect();
    let (x0, x1) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        });
    let (x0, x1) = if x1 > x0 {
        (x0, x1)
    } else {
        (x0 - 0.5, x0 + 0.5)
    };
    let (v0, v1) = grid_ends(s);
    let mut chart = chart(&frame.plots, x0..x1, v0..v1, &x_desc, "forward speed [m/s]")?;
    let mut legend = Legend::default();
    // The stable band, filled between the ends of each stable range over each run of points
    // that has one (an open end drawn to the grid's end).
    let ranges = s
        .points
        .iter()
        .map(|p| critical(p).map_or(0, |c| c.stable_speed_ranges.len()))
        .max()
        .unwrap_or(0);
    for r in 0..ranges {
        let band = |i: usize| {
            critical(&s.points[i])
                .and_then(|c| c.stable_speed_ranges.get(r))
                .map(|range| range.within(v0, v1))
        };
        let mut i = 0;
        while i < s.points.len() {
            if band(i).is_none() {
                i += 1;
                continue;
            }
            let start = i;
            while i < s.points.len() && band(i).is_some() {
                i += 1;
            }
            let mut outline: Vec<(f64, f64)> = (start..i)
                .map(|j| (xs[j], band(j).expect("in the run")[0]))
                .collect();
            outline.extend(
                (start..i)
                    .rev()
                    .map(|j| (xs[j], band(j).expect("in the run")[1])),
            );
            if i - start == 1 {
                // A single point: a thin bar.
                let [a, b] = band(start).expect("in the run");
                let half = 0.004 * (x1 - x0);
                outline = vec![
                    (xs[start] - half, a),
                    (xs[start] + half, a),
                    (xs[start] + half, b),
                    (xs[start] - half, b),
                ];
            }
            chart
                .draw_series(std::iter::once(Polygon::new(outline, STABLE.filled())))
                .map_err(failed)?;
        }
    }
    if ranges > 0 {
        legend.add(Key::Band(STABLE), "stable speed range");
    }
    let open = s
        .points
        .iter()
        .any(|p| critical(p).is_some_and(|c| c.stable_speed_ranges.iter().any(|r| r.to.is_none())));
    if open {
        legend.add(
            Key::Note,
            format!(
                "where the band reaches {v1} m/s it is stable to at least the end of the speed grid"
            ),
        );
    }
    for (name, colour, pick) in [
        ("weave speed", PALETTE[0], 0usize),
        ("capsize speed", PALETTE[1], 1usize),
    ] {
        let speed = |i: usize| {
            critical(&s.points[i]).and_then(|c| {
                if pick == 0 {
                    c.weave_speed
                } else {
                    c.capsize_speed
                }
            })
        };
        // Broken where the speed is not in range.
        let mut run: Vec<(f64, f64)> = Vec::new();
        for i in 0..=s.points.len() {
            match (i < s.points.len()).then(|| speed(i)).flatten() {
                Some(v) => run.push((xs[i], v)),
                None => {
                    if run.len() > 1 {
                        chart
                            .draw_series(LineSeries::new(run.clone(), colour.stroke_width(2)))
                            .map_err(failed)?;
                    }
                    run.clear();
                }
            }
        }
        legend.add(Key::Line(colour, 2, false), name);
    }
    let failed_points = s.points.iter().filter(|p| p.result.is_err()).count();
    if failed_points > 0 {
        legend.add(
            Key::Note,
            format!(
                "{failed_points} of {} bicycles could not be analysed",
                s.points.len()
            ),
        );
    }
    legend.draw(&frame.legend)?;
    Ok(())
}

/// The width-of-stable-range colour: white (none) to deep blue (the widest).
fn shade(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    RGBColor(
        (255.0 * (1.0 - 0.85 * t)) as u8,
        (255.0 * (1.0 - 0.55 * t)) as u8,
        (255.0 * (1.0 - 0.3 * t)) as u8,
    )
}

fn draw_map<DB: DrawingBackend>(frame: &Frame<DB>, s: &Sweep) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (x_desc, sx) = described(s.keys[0]);
    let (y_desc, sy) = described(s.keys[1]);
    // The grid: the last axis varies fastest.
    let n1 = s
        .points
        .iter()
        .take_while(|p| p.values[0] == s.points[0].values[0])
        .count()
        .max(1);
    let n0 = s.points.len() / n1;
    let xs: Vec<f64> = (0..n0).map(|i| s.points[i * n1].values[0] * sx).collect();
    let ys: Vec<f64> = (0..n1).map(|j| s.points[j].values[1] * sy).collect();
    let cell = |v: &[f64]| {
        if v.len() > 1 {
            (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64
        } else {
            1.0
        }
    };
    let (dx, dy) = (cell(&xs), cell(&ys));
    let (v0, v1) = grid_ends(s);
    let width = |i: usize| -> f64 {
        critical(&s.points[i]).map_or(0.0, |c| {
            c.stable_speed_ranges
                .iter()
                .map(|r| {
                    let [a, b] = r.within(v0, v1);
                    b - a
                })
                .sum()
        })
    };
    let widths: Vec<f64> = (0..s.points.len()).map(width).collect();
    let wmax = widths.iter().copied().fold(0.0f64, f64::max).max(1e-12);
    let (xa, xb) = (
        xs[0].min(xs[n0 - 1]) - dx.abs() / 2.0,
        xs[0].max(xs[n0 - 1]) + dx.abs() / 2.0,
    );
    let (ya, yb) = (
        ys[0].min(ys[n1 - 1]) - dy.abs() / 2.0,
        ys[0].max(ys[n1 - 1]) + dy.abs() / 2.0,
    );
    let mut chart = chart(&frame.plots, xa..xb, ya..yb, &x_desc, &y_desc)?;
    chart
        .draw_series((0..s.points.len()).map(|k| {
            let (x, y) = (xs[k / n1], ys[k % n1]);
            Rectangle::new(
                [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                shade(widths[k] / wmax).filled(),
            )
        }))
        .map_err(failed)?;
    let mut legend = Legend::default();
    // Contours of the weave and capsize speeds.
    for (name, colour, dashed, pick) in [
        ("weave speed", PALETTE[0], false, 0usize),
        ("capsize speed", PALETTE[1], true, 1usize),
    ] {
        let field: Vec<Option<f64>> = s
            .points
            .iter()
            .map(|p| {
                critical(p).and_then(|c| {
                    if pick == 0 {
                        c.weave_speed
                    } else {
                        c.capsize_speed
                    }
                })
            })
            .collect();
        let present: Vec<f64> = field.iter().flatten().copied().collect();
        let lo = present.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = present.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let levels = nice_levels(lo, hi, 6);
        for level in &levels {
            let segments = contour(&xs, &ys, &field, *level);
            if segments.is_empty() {
                continue;
            }
            let style = colour.stroke_width(2);
            if dashed {
                chart
                    .draw_series(
                        segments
                            .iter()
                            .map(|seg| PathElement::new(seg.to_vec(), style))
                            .step_by(2),
                    )
                    .map_err(failed)?;
            } else {
                chart
                    .draw_series(
                        segments
                            .iter()
                            .map(|seg| PathElement::new(seg.to_vec(), style)),
                    )
                    .map_err(failed)?;
            }
            // The level's value beside the middle segment (by x) of its contour.
            let mut mids: Vec<(f64, f64)> = segments
                .iter()
                .map(|[a, b]| (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1)))
                .collect();
            mids.sort_by(|a, b| a.0.total_cmp(&b.0));
            let at = mids[mids.len() / 2];
            let text = format!("{level}");
            let wide = 8 * text.chars().count() as i32 + 4;
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at(at)
                        + Rectangle::new([(-2, -9), (wide, 8)], WHITE.mix(0.85).filled())
                        + Text::new(text, (0, -7), ("sans-serif", 14).into_font().color(&colour)),
                ))
                .map_err(failed)?;
        }
        if !levels.is_empty() {
            legend.add(
                Key::Line(colour, 2, dashed),
                format!("{name} contours [m/s]"),
            );
        }
    }
    let failed_points = s.points.iter().filter(|p| p.result.is_err()).count();
    if failed_points > 0 {
        legend.add(
            Key::Note,
            format!(
                "{failed_points} of {} bicycles could not be analysed (white)",
                s.points.len()
            ),
        );
    }
    let used = legend.draw(&frame.legend)?;
    colour_bar(&frame.legend, used + 10, wmax)?;
    Ok(())
}

/// A vertical colour bar of the stable range's width from 0 to `max` m/s, with its unit.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    top: i32,
    max: f64,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (left, height, steps) = (16, 220, 44);
    let font = ("sans-serif", 15).into_font();
    area.draw(&Text::new(
        "width of the stable",
        (left - 8, top),
        font.clone(),
    ))
    .map_err(failed)?;
    area.draw(&Text::new(
        "speed range [m/s]",
        (left - 8, top + 18),
        font.clone(),
    ))
    .map_err(failed)?;
    let bar_top = top + 44;
    for k in 0..steps {
        // Top is the widest.
        let t = 1.0 - k as f64 / (steps - 1) as f64;
        let y = bar_top + k * height / steps;
        area.draw(&Rectangle::new(
            [(left, y), (left + 28, y + height / steps + 1)],
            shade(t).filled(),
        ))
        .map_err(failed)?;
    }
    area.draw(&Rectangle::new(
        [(left, bar_top), (left + 28, bar_top + height)],
        BLACK.stroke_width(1),
    ))
    .map_err(failed)?;
    for (t, value) in [(1.0, max), (0.5, max / 2.0), (0.0, 0.0)] {
        let y = bar_top + ((1.0 - t) * height as f64) as i32;
        area.draw(&PathElement::new([(left + 28, y), (left + 34, y)], BLACK))
            .map_err(failed)?;
        area.draw(&Text::new(
            format!("{value:.3}"),
            (left + 38, y - 7),
            font.clone(),
        ))
        .map_err(failed)?;
    }
    Ok(())
}

/// Marching squares: the segments where the field on the grid `xs × ys` (the last index
/// varying fastest; `None` where undefined) crosses `level`, by linear interpolation along
/// the cell edges. A saddle cell is resolved by its centre value.
fn contour(xs: &[f64], ys: &[f64], field: &[Option<f64>], level: f64) -> Vec<[(f64, f64); 2]> {
    let (n0, n1) = (xs.len(), ys.len());
    let mut out = Vec::new();
    if n0 < 2 || n1 < 2 {
        return out;
    }
    let at = |i: usize, j: usize| field[i * n1 + j];
    let cross = |(xa, ya, a): (f64, f64, f64), (xb, yb, b): (f64, f64, f64)| {
        let t = (level - a) / (b - a);
        (xa + t * (xb - xa), ya + t * (yb - ya))
    };
    for i in 0..n0 - 1 {
        for j in 0..n1 - 1 {
            let (Some(a), Some(b), Some(c), Some(d)) =
                (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1))
            else {
                continue;
            };
            // Corners counter-clockwise: (i, j), (i+1, j), (i+1, j+1), (i, j+1).
            let corners = [
                (xs[i], ys[j], a),
                (xs[i + 1], ys[j], b),
                (xs[i + 1], ys[j + 1], c),
                (xs[i], ys[j + 1], d),
            ];
            let above: Vec<bool> = corners.iter().map(|k| k.2 >= level).collect();
            // The crossed edges, in order around the cell.
            let edges: Vec<(f64, f64)> = (0..4)
                .filter(|&e| above[e] != above[(e + 1) % 4])
                .map(|e| cross(corners[e], corners[(e + 1) % 4]))
                .collect();
            match edges.len() {
                2 => out.push([edges[0], edges[1]]),
                4 => {
                    // Saddle: pair the crossings so that the centre's side is connected.
                    let centre = 0.25 * (a + b + c + d) >= level;
                    if centre == above[0] {
                        out.push([edges[0], edges[3]]);
                        out.push([edges[1], edges[2]]);
                    } else {
                        out.push([edges[0], edges[1]]);
                        out.push([edges[2], edges[3]]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The contour of a plane `f = x + y` at level 1 lies on the line `x + y = 1`.
    #[test]
    fn contours_of_a_plane_lie_on_its_level_line() {
        let xs: Vec<f64> = (0..11).map(|i| i as f64 * 0.1).collect();
        let ys = xs.clone();
        let field: Vec<Option<f64>> = xs
            .iter()
            .flat_map(|x| ys.iter().map(move |y| Some(x + y)))
            .collect();
        let segments = contour(&xs, &ys, &field, 1.05);
        assert!(!segments.is_empty());
        for seg in &segments {
            for (x, y) in seg {
                assert!((x + y - 1.05).abs() < 1e-12, "({x}, {y})");
            }
        }
        // Undefined corners leave their cells out.
        let mut holes = field.clone();
        for v in holes.iter_mut().take(60) {
            *v = None;
        }
        assert!(contour(&xs, &ys, &holes, 1.05).len() < segments.len());
    }

    /// A circle's contour: every crossing is within a cell's interpolation error of it.
    #[test]
    fn contours_of_a_cone_are_near_its_circle() {
        let xs: Vec<f64> = (0..41).map(|i| -1.0 + i as f64 * 0.05).collect();
        let ys = xs.clone();
        let field: Vec<Option<f64>> = xs
            .iter()
            .flat_map(|x| ys.iter().map(move |y| Some(x.hypot(*y))))
            .collect();
        let segments = contour(&xs, &ys, &field, 0.5);
        assert!(segments.len() > 40);
        for seg in &segments {
            for (x, y) in seg {
                assert!((x.hypot(*y) - 0.5).abs() < 5e-3, "({x}, {y})");
            }
        }
    }
}
