//! Figures, as SVG or PNG: eigenvalues against speed (Meijaard et al. 2007, Fig. 3),
//! simulations, sweeps (Moore 2006's critical-speed curves and maps) and steady-turn
//! families (Basu-Mandal et al. 2007, Fig. 6).
//!
//! Every figure has the same [`Frame`]: a title naming the bicycle, the plots on the left
//! with a unit on every axis, and a [`Legend`] panel on the right, so that no legend covers
//! data. Files are written whole (`bike_core::io::output::write_with`).

mod basin;
mod eigen;
mod manoeuvre;
mod orbits;
pub mod period;
mod simulation;
mod sweep;
mod turns;

pub use basin::{basin, tolerance};
pub use eigen::eigenvalues;
pub use manoeuvre::manoeuvre;
pub use orbits::{evenly_spaced, orbits};
pub use simulation::simulation;
pub use sweep::sweep;
pub use turns::turns;

use crate::Failure;
use bike_core::Mode;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
/// Figure size, pixels.
pub const SIZE: (u32, u32) = (1200, 720);
/// Width of the legend panel, pixels.
pub const LEGEND_WIDTH: u32 = 280;

/// Blue, red, green, purple, orange, brown: the colours of modes, families and curves.
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
];
/// The shade of stable speed ranges.
const STABLE: RGBColor = RGBColor(190, 228, 190);

/// Whether `path` asks for SVG (`Some(true)`), PNG (`Some(false)`) or neither.
pub fn svg(path: &Path) -> Option<bool> {
    match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
        "svg" => Some(true),
        "png" => Some(false),
        _ => None,
    }
}

/// Reject a plot path whose extension is neither `.svg` nor `.png`, before any work.
pub fn check_plot_path(path: &Path) -> Result<(), Failure> {
    match svg(path) {
        Some(_) => Ok(()),
        None => Err(Failure::input(format!(
            "--plot {}: the file name must end in .svg or .png",
            path.display()
        ))),
    }
}

/// Make the embedded font the figures' sans-serif, once.
pub fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The embedded font is valid; a failure here would only lose text in figures.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Write RGB `pixels` of a [`SIZE`] figure to `path` as PNG: 8 bits per channel, adaptive
/// filtering (as plotters' own encoder did: the same filtered scanlines) and the default
/// deflate level (it used the fastest: these files are about a third the size).
pub fn write_png(path: &std::path::Path, pixels: &[u8]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), SIZE.0, SIZE.1);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Default);
    encoder.set_filter(png::FilterType::Sub);
    encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(pixels).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())
}

/// A drawing error in words.
pub fn failed<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> String {
    e.to_string()
}

/// Draw `$draw(&frame, args...)` on the backend that the extension of `$path` selects, in a
/// [`Frame`] titled `$title`, into an output file written whole; a `Result<(), Failure>`.
macro_rules! render {
    ($path:expr, $title:expr, $draw:ident $(, $arg:expr)*) => {{
        let path: &std::path::Path = $path;
        $crate::plot::register_font();
        let title: &str = $title;
        let result = match $crate::plot::svg(path) {
            Some(true) => bike_core::io::output::write_with(path, |tmp| {
                let root = plotters::prelude::SVGBackend::new(tmp, $crate::plot::SIZE)
                    .into_drawing_area();
                let frame = $crate::plot::Frame::new(root, title)?;
                $draw(&frame $(, $arg)*)?;
                frame.present()
            }),
            Some(false) => bike_core::io::output::write_with(path, |tmp| {
                let (w, h) = $crate::plot::SIZE;
                let mut pixels = vec![0u8; 3 * w as usize * h as usize];
                {
                    let root = plotters::prelude::BitMapBackend::with_buffer(
                        &mut pixels,
                        $crate::plot::SIZE,
                    )
                    .into_drawing_area();
                    let frame = $crate::plot::Frame::new(root, title)?;
                    $draw(&frame $(, $arg)*)?;
                    frame.present()?;
                }
                $crate::plot::write_png(tmp, &pixels)
            }),
            None => return $crate::plot::check_plot_path(path),
        };
        result.map_err(|e| match e {
            bike_core::OutputError::Write { source, .. } => $crate::Failure::input(format!(
                "cannot write plot {}: {source}",
                path.display()
            )),
            other => $crate::Failure::from(other),
        })
    }};
}
pub(crate) use render;

/// A figure: its title on top, the plot area on the left, the legend panel on the right.
pub struct Frame<DB: DrawingBackend> {
    root: DrawingArea<DB, Shift>,
    /// Where the plots go.
    pub plots: DrawingArea<DB, Shift>,
    /// The legend panel.
    pub legend: DrawingArea<DB, Shift>,
}

impl<DB: DrawingBackend> Frame<DB>
where
    DB::ErrorType: 'static,
{
    /// A white figure titled `title`.
    pub fn new(root: DrawingArea<DB, Shift>, title: &str) -> Result<Self, String> {
        root.fill(&WHITE).map_err(failed)?;
        let body = root.titled(title, ("sans-serif", 26)).map_err(failed)?;
        let width = body.dim_in_pixel().0;
        let (plots, legend) = body.split_horizontally(width.saturating_sub(LEGEND_WIDTH));
        Ok(Frame {
            root,
            plots,
            legend,
        })
    }

    /// Finish the figure.
    pub fn present(&self) -> Result<(), String> {
        self.root.present().map_err(failed)
    }
}

/// The chart of one panel: axes with their descriptions (each with its unit), a light grid.
pub fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_desc: &str,
    y_desc: &str,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>, String>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(x, y)
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(failed)?;
    Ok(chart)
}

/// How a legend entry is drawn.
#[derive(Clone, Copy)]
pub enum Key {
    /// A line of this colour and width, dashed or solid.
    Line(RGBColor, u32, bool),
    /// A filled box.
    Band(RGBColor),
    /// Text only.
    Note,
}

/// The entries of the legend panel, drawn top down.
#[derive(Default)]
pub struct Legend {
    entries: Vec<(Key, String)>,
}

impl Legend {
    /// Add an entry.
    pub fn add(&mut self, key: Key, text: impl Into<String>) -> &mut Self {
        self.entries.push((key, text.into()));
        self
    }

    /// Draw the entries in `area` from its top; returns the height used, pixels.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<i32, String>
    where
        DB::ErrorType: 'static,
    {
        let font = ("sans-serif", 15).into_font();
        let mut y = 24;
        for (key, text) in &self.entries {
            let text_x = match key {
                Key::Note => 8,
                _ => 46,
            };
            match *key {
                Key::Line(colour, width, dashed) => {
                    if dashed {
                        for k in 0..3 {
                            let x0 = 8 + 12 * k;
                            area.draw(&PathElement::new(
                                [(x0, y), (x0 + 7, y)],
                                colour.stroke_width(width),
                            ))
                            .map_err(failed)?;
                        }
                    } else {
                        area.draw(&PathElement::new(
                            [(8, y), (38, y)],
                            colour.stroke_width(width),
                        ))
                        .map_err(failed)?;
                    }
                }
                Key::Band(colour) => {
                    area.draw(&Rectangle::new([(8, y - 7), (38, y + 7)], colour.filled()))
                        .map_err(failed)?;
                }
                Key::Note => {}
            }
            let lines = wrap(text, 28);
            for (i, line) in lines.iter().enumerate() {
                area.draw(&Text::new(
                    line.clone(),
                    (text_x, y - 8 + 18 * i as i32),
                    font.clone(),
                ))
                .map_err(failed)?;
            }
            y += 18 * (lines.len() as i32 - 1) + 26;
        }
        Ok(y)
    }
}

/// Split text into lines of at most about `width` characters at spaces.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split(' ') {
        let last = lines.last_mut().expect("one line");
        if !last.is_empty() && last.chars().count() + 1 + word.chars().count() > width {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}

/// The colour of a mode, or of a merged pair.
pub fn mode_colour(m: Mode) -> RGBColor {
    match m {
        Mode::Weave => PALETTE[0],
        Mode::Capsize => PALETTE[1],
        Mode::Caster => PALETTE[2],
        Mode::CapsizeCaster => PALETTE[3],
        Mode::WeaveCapsize => PALETTE[4],
        Mode::WeaveCaster => PALETTE[5],
    }
}

/// Split a polyline into the runs of points inside `[y0, y1]` (NaN breaks a run too), so
/// that curves leaving the frame are cut rather than flattened against its edge.
pub fn in_range(points: &[(f64, f64)], y0: f64, y1: f64) -> Vec<Vec<(f64, f64)>> {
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

/// A varied key for people: its name in words, its unit, and the factor from its SI value to
/// the value shown (angles are shown in degrees).
pub fn axis_of(key: &str) -> (String, &'static str, f64) {
    let unit = bike_core::parameters::parameter_unit(key)
        .or_else(|| bike_core::geometry::design::design_unit(key))
        .unwrap_or("");
    let name = match key {
        "lam" => "steer axis tilt lam".to_string(),
        "c" => "trail c".to_string(),
        "w" => "wheelbase w".to_string(),
        k => k.replace('_', " "),
    };
    match unit {
        "rad" => (name, "°", 180.0 / std::f64::consts::PI),
        "m^2" | "kg m^2" => (name, "kg m²", 1.0),
        "m/s^2" => (name, "m/s²", 1.0),
        u => (name, u, 1.0),
    }
}

/// Nice round levels covering `[lo, hi]`, about `n` of them (steps of 1, 2 or 5 times a
/// power of ten).
pub fn nice_levels(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if hi <= lo || !lo.is_finite() || !hi.is_finite() {
        return Vec::new();
    }
    let raw = (hi - lo) / n.max(1) as f64;
    let base = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * base)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * base);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_are_round_and_inside() {
        assert_eq!(nice_levels(3.2, 6.1, 6), vec![3.5, 4.0, 4.5, 5.0, 5.5, 6.0]);
        assert_eq!(
            nice_levels(0.0, 10.0, 5),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
        assert!(nice_levels(1.0, 1.0, 5).is_empty());
    }

    #[test]
    fn long_legend_text_wraps_at_spaces() {
        let lines = wrap(
            "stable from 4.2924 to at least 10 m/s (the end of the grid)",
            28,
        );
        assert!(lines.iter().all(|l| l.chars().count() <= 28), "{lines:?}");
        assert_eq!(
            lines.join(" "),
            "stable from 4.2924 to at least 10 m/s (the end of the grid)"
        );
    }

    #[test]
    fn angles_are_shown_in_degrees() {
        let (name, unit, scale) = axis_of("head_angle");
        assert_eq!((name.as_str(), unit), ("head angle", "°"));
        assert!((scale * std::f64::consts::FRAC_PI_2 - 90.0).abs() < 1e-12);
        assert_eq!(axis_of("c").1, "m");
    }
}
