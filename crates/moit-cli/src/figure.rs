//! Figures: the phase portraits and time series of trace files, with the jumps marked,
//! and the heat map of `moit basin`. Drawn with plotters; labels use the Ubuntu Light font
//! that egui ships (epaint_default_fonts, Ubuntu Font Licence), embedded in the binary.
//!
//! ```text
//!   lines    one polyline per trace, broken at every jump (a row whose event ends in
//!            `-` ends a piece, the next `+` row starts the next), so a reset is not
//!            drawn as motion
//!   markers  x at the state just before a jump (`guard-`), o just after (`guard+`)
//!   format   by the output's extension: .png (bitmap) or .svg
//!   files    written to a temporary file next to the output and renamed when complete
//! ```

use std::path::{Path, PathBuf};
use std::sync::Once;

use anyhow::{Context, anyhow, bail};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::output::AtomicFile;

/// Image formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// A PNG bitmap.
    Png,
    /// SVG.
    Svg,
}

impl Format {
    /// From the file's extension.
    pub fn of(path: &Path, flag: &str) -> anyhow::Result<Self> {
        match path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .as_deref()
        {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => bail!(
                "{flag} {}: unknown image format (allowed: .png, .svg)",
                path.display()
            ),
        }
    }
}

/// Register the embedded font as plotters' `sans-serif` (once).
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        );
    });
}

/// A picture that can be drawn on any plotters backend.
pub trait Figure {
    /// Draw on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>;
}

/// A plotters error as anyhow's.
pub fn plot_error<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e}")
}

/// Draw `figure` into `path` (PNG or SVG by its extension), atomically: an error leaves
/// no file behind. The format is checked before anything is drawn.
pub fn save(path: &Path, flag: &str, size: (u32, u32), figure: &impl Figure) -> anyhow::Result<()> {
    register_font();
    let shown = path.display().to_string();
    match Format::of(path, flag)? {
        Format::Svg => {
            let file = AtomicFile::create(path)?;
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
                figure.draw(&root)?;
                root.present().map_err(plot_error)?;
            }
            file.commit(|w| w.write_all(svg.as_bytes()))
        }
        Format::Png => {
            // The bitmap encoder picks the format from the name: a temporary *.png.
            let guard = AtomicFile::create(path)?;
            let tmp = temp_png(path);
            let result = (|| {
                let root = BitMapBackend::new(&tmp, size).into_drawing_area();
                figure.draw(&root)?;
                root.present().map_err(plot_error)?;
                drop(root);
                std::fs::rename(&tmp, path)
                    .with_context(|| format!("output {shown}: cannot rename into place"))
            })();
            if result.is_err() {
                let _ = std::fs::remove_file(&tmp);
            }
            drop(guard);
            result.with_context(|| format!("output {shown}"))
        }
    }
}

fn temp_png(path: &Path) -> PathBuf {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    path.with_file_name(format!(".{name}.{}.tmp.png", std::process::id()))
}

/// One trace's points, broken at jumps, and its jump markers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// The legend label (the file name).
    pub label: String,
    /// Polylines between jumps.
    pub pieces: Vec<Vec<(f64, f64)>>,
    /// States just before a jump.
    pub before: Vec<(f64, f64)>,
    /// States just after a jump.
    pub after: Vec<(f64, f64)>,
}

/// Read columns `x` and `y` of a trace CSV; the error lists the columns it has.
pub fn read_series(path: &Path, x: &str, y: &str) -> anyhow::Result<Series> {
    let shown = path.display();
    let mut reader =
        csv::Reader::from_path(path).with_context(|| format!("cannot read {shown}"))?;
    let header: Vec<String> = reader
        .headers()
        .with_context(|| format!("{shown}: no header row"))?
        .iter()
        .map(str::to_string)
        .collect();
    let col = |name: &str, flag: &str| {
        header.iter().position(|h| h == name).with_context(|| {
            format!(
                "{flag} {name}: no such column in {shown} (columns: {})",
                header.join(", ")
            )
        })
    };
    let (cx, cy) = (col(x, "--x")?, col(y, "--y")?);
    let ce = header.iter().position(|h| h == "event");
    let mut s = Series {
        label: path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        pieces: vec![Vec::new()],
        ..Series::default()
    };
    for (n, record) in reader.records().enumerate() {
        let line = n + 2;
        let record = record.with_context(|| format!("{shown} line {line}"))?;
        let value = |c: usize, name: &str| -> anyhow::Result<f64> {
            let cell = record.get(c).unwrap_or("");
            cell.trim()
                .parse::<f64>()
                .with_context(|| format!("{shown} line {line}: {name} '{cell}' is not a number"))
        };
        let p = (value(cx, x)?, value(cy, y)?);
        let event = ce.and_then(|c| record.get(c)).unwrap_or("");
        if let Some(piece) = s.pieces.last_mut() {
            piece.push(p);
        }
        if event.ends_with('-') {
            s.before.push(p);
            s.pieces.push(Vec::new());
        } else if event.ends_with('+') {
            s.after.push(p);
        }
    }
    s.pieces.retain(|p| !p.is_empty());
    if s.pieces.is_empty() {
        bail!("{shown}: no rows to plot");
    }
    Ok(s)
}

/// The traces in `paths` (columns `x` and `y`), overlaid in one plot.
pub fn trace_plot(paths: &[PathBuf], x: &str, y: &str) -> anyhow::Result<TracePlot> {
    let series = paths
        .iter()
        .map(|p| read_series(p, x, y))
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(TracePlot {
        series,
        x: x.to_string(),
        y: y.to_string(),
        equal: false,
    })
}

/// The ranges widened so one unit spans as many pixels on both axes in a plotting area
/// of `pixels` (width, height): the range with fewer pixels per unit is kept and the other
/// widened about its centre.
pub fn equal_aspect(
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (w, h): (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
    let per_pixel = ((x1 - x0) / w).max((y1 - y0) / h);
    let widen = |a: f64, b: f64, pixels: f64| {
        let (mid, half) = (0.5 * (a + b), 0.5 * per_pixel * pixels);
        (mid - half, mid + half)
    };
    (widen(x0, x1, w), widen(y0, y1, h))
}

/// Bounds of a set of points with a 5 % margin (a unit span around a single value).
pub fn bounds(points: impl Iterator<Item = (f64, f64)>) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in points.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let pad = |a: f64, b: f64| {
        if a > b {
            (0.0, 1.0)
        } else if a == b {
            (a - 0.5, b + 0.5)
        } else {
            let m = 0.05 * (b - a);
            (a - m, b + m)
        }
    };
    (pad(x0, x1), pad(y0, y1))
}

/// Colours of overlaid traces.
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Overlaid traces with their jumps marked.
pub struct TracePlot {
    /// The traces.
    pub series: Vec<Series>,
    /// Axis labels.
    pub x: String,
    /// Axis labels.
    pub y: String,
    /// One unit the same length on both axes ([`equal_aspect`]).
    pub equal: bool,
}

/// Axes over `[x0, x1] × [y0, y1]` with a caption (text, font size), the axis labels and,
/// when `grid`, the mesh lines: what the trace plot and the heat map share.
pub fn axes<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    (caption, size): (&str, u32),
    [x, y]: [&str; 2],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    grid: bool,
) -> anyhow::Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    let mut chart = ChartBuilder::on(root)
        .caption(caption, ("sans-serif", size))
        .margin(16)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(plot_error)?;
    let mut mesh = chart.configure_mesh();
    if !grid {
        mesh.disable_mesh();
    }
    mesh.x_desc(x)
        .y_desc(y)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(plot_error)?;
    Ok(chart)
}

impl Figure for TracePlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()> {
        root.fill(&WHITE).map_err(plot_error)?;
        let all = self
            .series
            .iter()
            .flat_map(|s| s.pieces.iter().flatten().copied());
        let (mut xs, mut ys) = bounds(all);
        let caption = format!("{} vs {}", self.y, self.x);
        let labels = [self.x.as_str(), self.y.as_str()];
        if self.equal {
            // The plotting area's size is known once the axes are laid out: lay them out,
            // measure, clear and lay them out again over the widened ranges.
            let chart = axes(root, (&caption, 24), labels, xs, ys, true)?;
            (xs, ys) = equal_aspect(xs, ys, chart.plotting_area().dim_in_pixel());
            root.fill(&WHITE).map_err(plot_error)?;
        }
        let mut chart = axes(root, (&caption, 24), labels, xs, ys, true)?;
        for (k, s) in self.series.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            for (j, piece) in s.pieces.iter().enumerate() {
                let drawn = chart
                    .draw_series(LineSeries::new(
                        piece.iter().copied(),
                        color.stroke_width(2),
                    ))
                    .map_err(plot_error)?;
                if j == 0 {
                    drawn.label(s.label.clone()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                }
            }
            chart
                .draw_series(
                    s.before
                        .iter()
                        .map(|p| Cross::new(*p, 5, color.stroke_width(2))),
                )
                .map_err(plot_error)?;
            chart
                .draw_series(
                    s.after
                        .iter()
                        .map(|p| Circle::new(*p, 4, color.stroke_width(2))),
                )
                .map_err(plot_error)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(plot_error)?;
        Ok(())
    }
}

/// One cell of a heat map.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatCell {
    /// Centre.
    pub x: f64,
    /// Centre.
    pub y: f64,
    /// The outcome code.
    pub outcome: String,
    /// Steps to converge, for converged cells.
    pub steps: Option<usize>,
}

/// A basin heat map: converged cells shaded by steps to converge (light: few), the other
/// outcomes in fixed colours.
pub struct HeatMap {
    /// Cells, row-major (x fastest).
    pub cells: Vec<HeatCell>,
    /// Cells along x and y.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Axis labels.
    pub x: String,
    /// Axis labels.
    pub y: String,
    /// The caption.
    pub title: String,
}

/// The colour of a non-converged outcome.
pub fn outcome_color(outcome: &str) -> RGBColor {
    match outcome {
        "zeno" => RGBColor(255, 160, 60),
        "escape" => RGBColor(200, 30, 30),
        "fall" => RGBColor(120, 20, 20),
        "rest" => RGBColor(150, 90, 190),
        "not-converged" => RGBColor(170, 170, 170),
        _ => RGBColor(40, 40, 40),
    }
}

impl Figure for HeatMap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()> {
        root.fill(&WHITE).map_err(plot_error)?;
        let ((x0, x1), (y0, y1)) = bounds(self.cells.iter().map(|c| (c.x, c.y)));
        let step = |lo: f64, hi: f64, n: usize| {
            if n > 1 {
                (hi - lo) / (n - 1) as f64 / 1.1
            } else {
                (hi - lo) / 1.1
            }
        };
        // bounds() padded by 5 % each side: undo it for the cell size.
        let (dx, dy) = (step(x0, x1, self.nx), step(y0, y1, self.ny));
        let (dx, dy) = (dx.abs(), dy.abs());
        let caption = (self.title.as_str(), 22);
        let mut chart = axes(root, caption, [&self.x, &self.y], (x0, x1), (y0, y1), false)?;
        let steps = self.cells.iter().filter_map(|c| c.steps);
        let min_steps = steps.clone().min().unwrap_or(0);
        let max_steps = steps.max().unwrap_or(0);
        // Light: the fewest steps of the map, dark: the most.
        let shade = |steps: usize| {
            let span = (max_steps - min_steps).max(1) as f64;
            let f = ((steps.saturating_sub(min_steps)) as f64 / span).clamp(0.0, 1.0);
            let lerp = |a: f64, b: f64| (a + (b - a) * f) as u8;
            RGBColor(lerp(200.0, 8.0), lerp(230.0, 48.0), lerp(255.0, 107.0))
        };
        chart
            .draw_series(self.cells.iter().map(|c| {
                let color = match c.steps {
                    Some(s) if c.outcome == "converged" => shade(s),
                    _ => outcome_color(&c.outcome),
                };
                Rectangle::new(
                    [
                        (c.x - dx / 2.0, c.y - dy / 2.0),
                        (c.x + dx / 2.0, c.y + dy / 2.0),
                    ],
                    color.filled(),
                )
            }))
            .map_err(plot_error)?;
        let mut seen: Vec<&str> = Vec::new();
        for c in &self.cells {
            if !seen.contains(&c.outcome.as_str()) {
                seen.push(&c.outcome);
            }
        }
        seen.sort_unstable();
        let mut entries = Vec::new();
        for outcome in seen {
            let color = if outcome == "converged" {
                shade((min_steps + max_steps) / 2)
            } else {
                outcome_color(outcome)
            };
            let label = if outcome == "converged" {
                format!("converged in {min_steps} (light) to {max_steps} (dark) returns")
            } else {
                outcome.to_string()
            };
            entries.push((label, color));
        }
        legend(&mut chart, entries)
    }
}

/// A legend of filled squares, one per `(label, colour)`: what the heat map and the
/// motion graph's cell map draw.
pub fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    entries: Vec<(String, RGBColor)>,
) -> anyhow::Result<()> {
    for (label, color) in entries {
        chart
            .draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())
            .map_err(plot_error)?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 12, y + 6)], color.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(plot_error)?;
    Ok(())
}
