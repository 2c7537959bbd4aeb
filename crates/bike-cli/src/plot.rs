//! Figures: the classic eigenvalues-against-speed plot of Meijaard et al. (2007), Fig. 3.

use crate::Failure;
use bike_core::steady::SpecialKind;
use bike_core::{CriticalSpeeds, EigenSweep, Mode, Parameters};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

const FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const SIZE: (u32, u32) = (1000, 700);

enum Kind {
    Svg,
    Png,
}

fn kind(path: &Path) -> Option<Kind> {
    match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
        "svg" => Some(Kind::Svg),
        "png" => Some(Kind::Png),
        _ => None,
    }
}

/// Reject a plot path whose extension is neither `.svg` nor `.png`, before any work.
pub fn check_plot_path(path: &Path) -> Result<(), Failure> {
    match kind(path) {
        Some(_) => Ok(()),
        None => Err(Failure::input(format!(
            "--plot {}: the file name must end in .svg or .png",
            path.display()
        ))),
    }
}

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The embedded font is valid; a failure here would only lose text in figures.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Draw with `$draw(area, args...)` on the backend the extension of `$path` selects, into an
/// output file written whole (`bike_core::io::output::write_with`); evaluates to a
/// `Result<(), Failure>`.
macro_rules! render {
    ($path:expr, $draw:ident, $($arg:expr),*) => {{
        let path: &Path = $path;
        register_font();
        match kind(path) {
            Some(Kind::Svg) => bike_core::io::output::write_with(path, |tmp| {
                $draw(SVGBackend::new(tmp, SIZE).into_drawing_area(), $($arg),*)
            }),
            Some(Kind::Png) => bike_core::io::output::write_with(path, |tmp| {
                $draw(BitMapBackend::new(tmp, SIZE).into_drawing_area(), $($arg),*)
            }),
            None => return check_plot_path(path),
        }
        .map_err(|e| match e {
            bike_core::OutputError::Write { source, .. } => {
                Failure::input(format!("cannot write plot {}: {source}", path.display()))
            }
            other => Failure::from(other),
        })
    }};
}

fn mode_colour(m: Mode) -> RGBColor {
    match m {
        Mode::Weave => RGBColor(31, 119, 180),
        Mode::Capsize => RGBColor(214, 39, 40),
        Mode::Caster => RGBColor(44, 160, 44),
        Mode::CapsizeCaster => RGBColor(148, 103, 189),
        Mode::WeaveCapsize => RGBColor(255, 127, 14),
        Mode::WeaveCaster => RGBColor(140, 86, 75),
    }
}

/// Draw the eigenvalue figure to `path` (.svg or .png), written to a temporary name and
/// renamed when complete.
pub fn eigenvalues(
    path: &Path,
    p: &Parameters,
    sweep: &EigenSweep,
    critical: &CriticalSpeeds,
) -> Result<(), Failure> {
    render!(path, draw, p, sweep, critical)
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &Parameters,
    sweep: &EigenSweep,
    critical: &CriticalSpeeds,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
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
    let title = format!(
        "Eigenvalues of the {} bicycle",
        p.name.as_deref().unwrap_or("given")
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 26))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("forward speed v [m/s]")
        .y_desc("eigenvalue: real (solid), imaginary (dashed) [1/s]")
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    for r in &critical.stable_speed_ranges {
        let r = r.within(x0, x1);
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(r[0], y0), (r[1], y1)],
                RGBColor(200, 230, 200).mix(0.6).filled(),
            )))
            .map_err(err)?
            .label(format!("stable {:.3} to {:.3} m/s", r[0], r[1]))
            .legend(|(x, y)| {
                Rectangle::new(
                    [(x, y - 6), (x + 20, y + 6)],
                    RGBColor(200, 230, 200).filled(),
                )
            });
    }
    chart
        .draw_series(LineSeries::new(
            [(x0, 0.0), (x1, 0.0)],
            BLACK.stroke_width(1),
        ))
        .map_err(err)?;
    let mut labelled = Vec::new();
    for k in 0..4 {
        let mode = sweep.modes[k];
        let colour = mode_colour(mode);
        let real: Vec<(f64, f64)> = sweep
            .speeds
            .iter()
            .zip(&sweep.eigenvalues)
            .map(|(v, row)| (*v, row[k].re))
            .collect();
        for (i, s) in in_range(&real, y0, y1).into_iter().enumerate() {
            let series = chart
                .draw_series(LineSeries::new(s, colour.stroke_width(2)))
                .map_err(err)?;
            if i == 0 && !labelled.contains(&mode) {
                labelled.push(mode);
                series.label(mode.as_str()).legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            }
        }
        // Imaginary parts: once per conjugate pair (the member with positive part).
        let imaginary: Vec<(f64, f64)> = sweep
            .speeds
            .iter()
            .zip(&sweep.eigenvalues)
            .map(|(v, row)| (*v, if row[k].im > 0.0 { row[k].im } else { f64::NAN }))
            .collect();
        for s in in_range(&imaginary, y0, y1) {
            chart
                .draw_series(DashedLineSeries::new(s, 8, 5, colour.stroke_width(2)))
                .map_err(err)?;
        }
    }
    for (name, speed) in [
        ("weave", critical.weave_speed),
        ("capsize", critical.capsize_speed),
    ] {
        if let Some(v) = speed {
            chart
                .draw_series(DashedLineSeries::new(
                    [(v, y0), (v, y1)],
                    3,
                    3,
                    BLACK.stroke_width(1),
                ))
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{name} {v:.4} m/s"),
                    (v, y1 - 0.04 * (y1 - y0)),
                    ("sans-serif", 15).into_font(),
                )))
                .map_err(err)?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Split a polyline into the runs of points inside `[y0, y1]` (NaN breaks a run too), so
/// that curves leaving the frame are cut rather than flattened against its edge.
fn in_range(points: &[(f64, f64)], y0: f64, y1: f64) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for &(x, y) in points {
        if y >= y0 && y <= y1 {
            run.push((x, y));
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    runs.push(run);
    runs.retain(|r| r.len() > 1);
    runs
}

/// Draw lean, steer and forward speed against time (with the linear run dashed), to `path`
/// (.svg or .png), written to a temporary name and renamed when complete.
pub fn simulation(
    path: &Path,
    p: &Parameters,
    run: &bike_core::simulate::Trajectory,
    linear: Option<&bike_core::simulate::LinearTrajectory>,
) -> Result<(), Failure> {
    render!(path, draw_simulation, p, run, linear)
}

/// One panel of the simulation figure: axis label, nonlinear curve, linear curve.
type Panel<'a> = (&'a str, Vec<(f64, f64)>, Option<Vec<(f64, f64)>>);

fn draw_simulation<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &Parameters,
    run: &bike_core::simulate::Trajectory,
    linear: Option<&bike_core::simulate::LinearTrajectory>,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    use bike_core::kinematics::coordinate::{LEAN, STEER};
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(
            &format!(
                "Simulation of the {} bicycle ({:?} at {:.3} s)",
                p.name.as_deref().unwrap_or("given"),
                run.end_reason,
                run.end_time
            ),
            ("sans-serif", 22),
        )
        .map_err(err)?;
    let panels = root.split_evenly((3, 1));
    let t1 = run.time.last().copied().unwrap_or(1.0).max(1e-9);
    let series: [Panel; 3] = [
        (
            "lean [rad]",
            run.time
                .iter()
                .zip(&run.q)
                .map(|(t, q)| (*t, q[LEAN]))
                .collect(),
            linear.map(|l| {
                l.time
                    .iter()
                    .zip(&l.state)
                    .map(|(t, x)| (*t, x[0]))
                    .collect()
            }),
        ),
        (
            "steer [rad]",
            run.time
                .iter()
                .zip(&run.q)
                .map(|(t, q)| (*t, q[STEER]))
                .collect(),
            linear.map(|l| {
                l.time
                    .iter()
                    .zip(&l.state)
                    .map(|(t, x)| (*t, x[1]))
                    .collect()
            }),
        ),
        (
            "speed [m/s]",
            run.time
                .iter()
                .zip(&run.speed)
                .map(|(t, v)| (*t, *v))
                .collect(),
            None,
        ),
    ];
    for (area, (label, data, lin)) in panels.iter().zip(series) {
        let all = data.iter().chain(lin.iter().flatten()).map(|(_, y)| *y);
        let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
        let pad = ((hi - lo) * 0.05).max(1e-6);
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t1, (lo - pad)..(hi + pad))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(label)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                data,
                RGBColor(31, 119, 180).stroke_width(2),
            ))
            .map_err(err)?
            .label("nonlinear")
            .legend(|(x, y)| {
                PathElement::new(
                    [(x, y), (x + 20, y)],
                    RGBColor(31, 119, 180).stroke_width(2),
                )
            });
        if let Some(l) = lin {
            chart
                .draw_series(DashedLineSeries::new(
                    l,
                    8,
                    5,
                    RGBColor(214, 39, 40).stroke_width(2),
                ))
                .map_err(err)?
                .label("linear")
                .legend(|(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], RGBColor(214, 39, 40).stroke_width(2))
                });
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Draw a sweep: for one parameter, weave and capsize speeds against it with the stable band
/// shaded (Moore 2006, Figs. 10, 13, 16, 19); for two, a map of the stable speed range width.
pub fn sweep(path: &Path, s: &bike_core::sweep::Sweep) -> Result<(), Failure> {
    render!(path, draw_sweep, s)
}

fn draw_sweep<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    s: &bike_core::sweep::Sweep,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let ok: Vec<(&[f64], &bike_core::CriticalSpeeds)> = s
        .points
        .iter()
        .filter_map(|p| {
            p.result
                .as_ref()
                .ok()
                .map(|(_, c)| (p.values.as_slice(), c))
        })
        .collect();
    let range = |i: usize| {
        s.points
            .iter()
            .map(|p| p.values[i])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            })
    };
    if s.keys.len() == 1 {
        let (x0, x1) = range(0);
        let x1 = if x1 > x0 { x1 } else { x0 + 1.0 };
        let ys = ok
            .iter()
            .flat_map(|(_, c)| [c.weave_speed, c.capsize_speed])
            .flatten();
        let y1 = ys.fold(1.0f64, f64::max) * 1.1;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("Critical speeds against {}", s.keys[0]),
                ("sans-serif", 24),
            )
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, 0.0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(format!(
                "{} [{}]",
                s.keys[0],
                bike_core::parameters::parameter_unit(s.keys[0]).unwrap_or("")
            ))
            .y_desc("speed [m/s]")
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .draw()
            .map_err(err)?;
        let band = RGBColor(200, 230, 200);
        let speed_range = s
            .points
            .iter()
            .find_map(|p| p.result.as_ref().ok())
            .map(|(e, _)| (e.speeds[0], e.speeds[e.speeds.len() - 1]))
            .unwrap_or((0.0, 0.0));
        for (v, c) in &ok {
            for r in &c.stable_speed_ranges {
                let r = r.within(speed_range.0, speed_range.1);
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        [(v[0], r[0]), (v[0], r[1])],
                        band.stroke_width(4),
                    )))
                    .map_err(err)?;
            }
        }
        for (name, colour, pick) in [
            ("weave speed", RGBColor(31, 119, 180), 0usize),
            ("capsize speed", RGBColor(214, 39, 40), 1usize),
        ] {
            let pts: Vec<(f64, f64)> = ok
                .iter()
                .filter_map(|(v, c)| {
                    if pick == 0 {
                        c.weave_speed
                    } else {
                        c.capsize_speed
                    }
                    .map(|y| (v[0], y))
                })
                .collect();
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                .map_err(err)?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(err)?;
    } else {
        let ((x0, x1), (y0, y1)) = (range(0), range(1));
        let widths: Vec<f64> = s
            .points
            .iter()
            .map(|p| match &p.result {
                Ok((e, c)) => c
                    .stable_speed_ranges
                    .iter()
                    .map(|r| {
                        let r = r.within(e.speeds[0], e.speeds[e.speeds.len() - 1]);
                        r[1] - r[0]
                    })
                    .sum(),
                Err(_) => 0.0,
            })
            .collect();
        let wmax = widths.iter().copied().fold(0.0f64, f64::max).max(1e-9);
        let n1 = s
            .points
            .iter()
            .filter(|p| p.values[0] == s.points[0].values[0])
            .count()
            .max(1);
        let n0 = (s.points.len() / n1).max(1);
        let dx = if n0 > 1 {
            (x1 - x0) / (n0 - 1) as f64
        } else {
            1.0
        };
        let dy = if n1 > 1 {
            (y1 - y0) / (n1 - 1) as f64
        } else {
            1.0
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("Width of the stable speed range (max {wmax:.3} m/s)"),
                ("sans-serif", 24),
            )
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(
                (x0 - dx / 2.0)..(x1 + dx / 2.0),
                (y0 - dy / 2.0)..(y1 + dy / 2.0),
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(s.keys[0])
            .y_desc(s.keys[1])
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(s.points.iter().zip(&widths).map(|(p, w)| {
                let t = w / wmax;
                let colour = RGBColor(
                    (255.0 * (1.0 - 0.85 * t)) as u8,
                    (255.0 * (1.0 - 0.55 * t)) as u8,
                    (255.0 * (1.0 - 0.3 * t)) as u8,
                );
                let (x, y) = (p.values[0], p.values[1]);
                Rectangle::new(
                    [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                    colour.filled(),
                )
            }))
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// The paper's Figure 6 (Basu-Mandal et al. 2007): lean and steer of every hands-free steady
/// turn against arctan(front wheel speed / 4), with all four images of each family (mirror
/// and time reversal), families coloured, stable parts thick.
pub fn turns(
    path: &Path,
    p: &Parameters,
    families: &[bike_core::steady::Family],
) -> Result<(), Failure> {
    render!(path, draw_turns, p, families)
}

fn draw_turns<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &Parameters,
    families: &[bike_core::steady::Family],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    use std::f64::consts::{FRAC_PI_2, PI};
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(
            &format!(
                "Hands-free steady turns of the {} bicycle (thick: stable)",
                p.name.as_deref().unwrap_or("given")
            ),
            ("sans-serif", 22),
        )
        .map_err(err)?;
    let panels = root.split_evenly((2, 1));
    let colours = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(140, 86, 75),
    ];
    for (panel, (label, limit, pick)) in panels.iter().zip([
        ("lean [rad]", FRAC_PI_2, 0usize),
        ("steer [rad]", PI, 1usize),
    ]) {
        let mut chart = ChartBuilder::on(panel)
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(-FRAC_PI_2..FRAC_PI_2, -limit..limit)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("arctan(front wheel speed / 4 m/s) [rad]")
            .y_desc(label)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .draw()
            .map_err(err)?;
        for (k, f) in families.iter().enumerate() {
            let colour = colours[k % colours.len()];
            // The four images: (lean, steer, speed) and its mirror, each run forwards and
            // backwards.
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
            for (mirror, reverse) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                let pts: Vec<(f64, f64, bool)> = f
                    .points
                    .iter()
                    .zip(&direction)
                    .map(|(t, d)| {
                        let y = if pick == 0 { t.lean } else { t.steer };
                        (
                            (reverse * d * t.front_contact_speed / 4.0).atan(),
                            bike_core::steady::wrap(mirror * y),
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
                        // Stable segments join their neighbours at the change.
                        let seg: Vec<(f64, f64)> =
                            pts[start..i].iter().map(|&(x, y, _)| (x, y)).collect();
                        let width = if pts[start].2 { 6 } else { 2 };
                        chart
                            .draw_series(LineSeries::new(seg, colour.stroke_width(width)))
                            .map_err(err)?;
                        start = i;
                    }
                }
            }
            if pick == 0 {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        Vec::<(f64, f64)>::new(),
                        colour.stroke_width(2),
                    )))
                    .map_err(err)?
                    .label(format!("{} (handlebar {})", f.label, f.handlebar.as_str()))
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
            }
        }
        if pick == 0 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}
