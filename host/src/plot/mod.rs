//! SVG charts (plotters, SVG backend only: no system font libraries). A chart is
//! rendered to text; [`crate::output`] writes it.
//!
//! # How to draw with it
//!
//! A [`Panel`] is one pair of axes: a title, the axis labels, a linear or a
//! logarithmic x axis and its [`Series`]; [`render_svg`] stacks panels into
//! one SVG document.
//!
//! - **Model curves**: [`Series::line`] draws a polyline through the points in
//!   the order given and nothing else, so a curve is only as smooth as its
//!   points: evaluate a model densely ([`log_grid`] and [`linear_grid`] give
//!   the abscissae; 200 points per panel leave no visible corner).
//! - **Measured points**: [`Series::marks`], a hollow circle at each point,
//!   without a line.
//! - **Points singled out** (a baseline, an optimum): [`Series::highlight`], a
//!   larger filled circle with a dark rim, drawn after every other series so
//!   that a cloud of marks cannot hide it.
//! - **Several series**: colours are given in order: the k-th line, the k-th
//!   marked series and the k-th highlighted series share the k-th colour of
//!   [`PALETTE`], so a model curve and the measured points it belongs to get
//!   one colour when both are given in the same order (curve of mount A, curve
//!   of mount B, points of A, points of B). [`Series::color`] sets the colour
//!   slot explicitly ([`GREY`] for a background cloud); [`Series::dashed`] draws
//!   a line dashed, e.g. a second design on the same axes (the baseline solid,
//!   the optimized mount dashed, the colour telling the amplitude).
//!
//! What every chart does, so the caller need not:
//!
//! - the legend is drawn below the axes, in as many columns as fit, never over
//!   the data; a panel with a single series has none (its title names it);
//! - the axes are padded by [`PAD`] of the data's span on every side (of its
//!   decades on a logarithmic axis), so no marker is cut by the frame and no
//!   curve ends on it; non-finite points are left out (and, on a logarithmic
//!   axis, points at `x ≤ 0`);
//! - tick labels carry as many decimals as the tick spacing needs.
//!
//! [`check_svg_path`] is the one check of an output file name for a command
//! that writes an SVG: anything not ending in `.svg` is refused before the work.
//!
//! The legend (its entries, samples and layout) is `legend.rs`; a figure that
//! lays out its own axes (the Campbell diagram) draws it through
//! [`draw_legend`].

use std::path::Path;

use plotters::prelude::*;

use crate::error::HemoptError;

mod legend;
pub use legend::{draw_legend, legend_height, text_width, LegendEntry, Sample, BAND_OPACITY};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Draw {
    /// A polyline through the points (a model curve).
    Line,
    /// A hollow circle at each point (measured points, designs evaluated).
    Marks,
    /// A larger filled circle at each point, drawn above the others.
    Highlight,
}

/// One named series of points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub draw: Draw,
    /// Colour slot in [`PALETTE`] (modulo its length); `None`: the next of
    /// its kind (module doc).
    pub color: Option<usize>,
    /// A dashed line (lines only).
    pub dashed: bool,
}

impl Series {
    fn new(name: impl Into<String>, points: Vec<(f64, f64)>, draw: Draw) -> Self {
        Series {
            name: name.into(),
            points,
            draw,
            color: None,
            dashed: false,
        }
    }
    /// A curve through `points`, in their order.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series::new(name, points, Draw::Line)
    }
    /// A hollow circle at each of `points`.
    pub fn marks(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series::new(name, points, Draw::Marks)
    }
    /// A filled circle at each of `points`, above every other series.
    pub fn highlight(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series::new(name, points, Draw::Highlight)
    }
    /// The colour slot `slot` of [`PALETTE`].
    pub fn color(mut self, slot: usize) -> Self {
        self.color = Some(slot);
        self
    }
    /// Drawn dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// A chart panel: axes labels and curves.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Title of the panel.
    pub title: String,
    /// Label of the x axis.
    pub x_label: String,
    /// Label of the y axis.
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Curves.
    pub series: Vec<Series>,
}

/// The colours, in the order series take them.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 0, 0),
    RGBColor(200, 30, 30),
    RGBColor(30, 90, 200),
    RGBColor(20, 150, 60),
    RGBColor(160, 80, 200),
    RGBColor(230, 140, 0),
    RGBColor(150, 150, 150),
];

/// The grey slot of [`PALETTE`], for a background cloud of points.
pub const GREY: usize = 6;

/// The padding of each axis, a fraction of the data's span on every side.
pub const PAD: f64 = 0.04;

/// Width of a panel (px).
const WIDTH: u32 = 800;
/// Height of a panel's axes, title and tick labels (px).
const CHART_HEIGHT: u32 = 340;
/// Legend font size and row height (px).
const LEGEND_FONT: f64 = 13.0;
const LEGEND_ROW: i32 = 18;
/// Left edge of the legend, under the plotting area (px).
const LEGEND_LEFT: i32 = 80;

/// `n ≥ 2` abscissae spaced evenly in the logarithm from `a` to `b` (both
/// positive), the ends exact.
pub fn log_grid(a: f64, b: f64, n: usize) -> Vec<f64> {
    let (la, lb) = (a.ln(), b.ln());
    (0..n.max(2))
        .map(|i| {
            let t = i as f64 / (n.max(2) - 1) as f64;
            match i {
                0 => a,
                _ if i + 1 == n.max(2) => b,
                _ => (la + t * (lb - la)).exp(),
            }
        })
        .collect()
}

/// `n ≥ 2` abscissae spaced evenly from `a` to `b`, the ends exact.
pub fn linear_grid(a: f64, b: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    (0..n)
        .map(|i| {
            if i + 1 == n {
                b
            } else {
                a + (b - a) * i as f64 / (n - 1) as f64
            }
        })
        .collect()
}

/// Refuse `path` (given by `option`) unless it ends in `.svg` (any case): the
/// commands write SVG and nothing else.
pub fn check_svg_path(option: &str, path: &Path) -> Result<(), HemoptError> {
    let ok = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if ok {
        Ok(())
    } else {
        Err(HemoptError::Input {
            field: option.into(),
            message: format!(
                "{} does not end in .svg: the plot is written as SVG only, give FILE.svg",
                path.display()
            ),
        })
    }
}

/// `lo..hi` padded by [`PAD`] of the span on each side; a zero span becomes
/// ±10 % of the value (±1 at zero).
fn pad_linear(lo: f64, hi: f64) -> (f64, f64) {
    let span = hi - lo;
    if span > 0.0 {
        (lo - PAD * span, hi + PAD * span)
    } else {
        let h = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - h, hi + h)
    }
}

/// Positive `lo..hi` padded by [`PAD`] of its decades on each side; a single
/// value becomes ±0.1 decade.
fn pad_log(lo: f64, hi: f64) -> (f64, f64) {
    let (a, b) = (lo.log10(), hi.log10());
    let h = if b > a { PAD * (b - a) } else { 0.1 };
    (10f64.powf(a - h), 10f64.powf(b + h))
}

/// The padded ranges of the panel's points, and whether the x axis is
/// logarithmic (asked for, and some point has `x > 0`).
pub fn ranges(panel: &Panel) -> ((f64, f64), (f64, f64), bool) {
    let want_log = panel.log_x;
    let pts = || {
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .copied()
            .filter(move |(x, y)| x.is_finite() && y.is_finite() && (!want_log || *x > 0.0))
    };
    let fold = |it: &mut dyn Iterator<Item = f64>| {
        it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
    };
    let xs = fold(&mut pts().map(|p| p.0));
    let ys = fold(&mut pts().map(|p| p.1));
    let empty = !xs.0.is_finite();
    let log = want_log && !empty;
    let x = if empty {
        (0.0, 1.0)
    } else if log {
        pad_log(xs.0, xs.1)
    } else {
        pad_linear(xs.0, xs.1)
    };
    let y = if empty {
        (0.0, 1.0)
    } else {
        pad_linear(ys.0, ys.1)
    };
    (x, y, log)
}

/// Decimals for ticks of an axis spanning `span` (about ten ticks).
fn decimals(span: f64) -> usize {
    if !(span.is_finite() && span > 0.0) {
        return 1;
    }
    let step = span / 10.0;
    (-step.log10().floor()).clamp(0.0, 6.0) as usize
}

/// A tick of a logarithmic axis: up to four significant digits, no trailing
/// zeros.
fn log_tick(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let d = (3.0 - v.abs().log10().floor()).clamp(0.0, 8.0) as usize;
    let s = format!("{v:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A drawing backend's failure as an output error of the SVG.
pub fn draw_err(e: impl std::fmt::Display) -> HemoptError {
    HemoptError::Output {
        path: "svg".into(),
        message: e.to_string(),
    }
}

/// Each series' colour: its slot, or the next of its kind.
fn colors(series: &[Series]) -> Vec<RGBColor> {
    let mut next = [0usize; 3];
    series
        .iter()
        .map(|s| {
            let kind = match s.draw {
                Draw::Line => 0,
                Draw::Marks => 1,
                Draw::Highlight => 2,
            };
            let slot = s.color.unwrap_or_else(|| {
                let k = next[kind];
                next[kind] += 1;
                k
            });
            PALETTE[slot % PALETTE.len()]
        })
        .collect()
}

/// The legend of a panel (none for a single series).
fn legend_of(panel: &Panel) -> Vec<LegendEntry> {
    if panel.series.len() < 2 {
        return Vec::new();
    }
    panel
        .series
        .iter()
        .zip(colors(&panel.series))
        .map(|(s, color)| LegendEntry {
            name: s.name.clone(),
            sample: match s.draw {
                Draw::Line if s.dashed => Sample::Dashed,
                Draw::Line => Sample::Line,
                Draw::Marks => Sample::Marks,
                Draw::Highlight => Sample::Highlight,
            },
            color,
        })
        .collect()
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
) -> Result<(), HemoptError>
where
    DB::ErrorType: 'static,
{
    let ((x0, x1), (y0, y1), log) = ranges(panel);
    let legend = legend_of(panel);
    let (chart_area, legend_area) = area.split_vertically(CHART_HEIGHT);
    let mut builder = ChartBuilder::on(&chart_area);
    builder
        .caption(&panel.title, ("sans-serif", 18))
        .margin(10)
        .margin_right(24)
        .x_label_area_size(40)
        .y_label_area_size(70);
    let (xd, yd) = (decimals(x1 - x0), decimals(y1 - y0));
    let x_fmt = move |v: &f64| {
        if log {
            log_tick(*v)
        } else {
            format!("{v:.xd$}")
        }
    };
    let y_fmt = move |v: &f64| format!("{v:.yd$}");
    let colors = colors(&panel.series);
    macro_rules! finish {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(panel.x_label.as_str())
                .y_desc(panel.y_label.as_str())
                .x_label_formatter(&x_fmt)
                .y_label_formatter(&y_fmt)
                .light_line_style(RGBColor(238, 238, 238))
                .draw()
                .map_err(draw_err)?;
            // Lines and marks in the order given, then the highlights above them.
            for pass in [false, true] {
                for (s, &color) in panel.series.iter().zip(&colors) {
                    if (s.draw == Draw::Highlight) != pass {
                        continue;
                    }
                    let finite = s
                        .points
                        .iter()
                        .copied()
                        .filter(|(x, y)| x.is_finite() && y.is_finite() && (!log || *x > 0.0));
                    match s.draw {
                        Draw::Line if s.dashed => {
                            chart
                                .draw_series(DashedLineSeries::new(
                                    finite,
                                    6,
                                    4,
                                    color.stroke_width(2),
                                ))
                                .map_err(draw_err)?;
                        }
                        Draw::Line => {
                            chart
                                .draw_series(LineSeries::new(finite, color.stroke_width(2)))
                                .map_err(draw_err)?;
                        }
                        Draw::Marks => {
                            chart
                                .draw_series(
                                    finite.map(|p| Circle::new(p, 4, color.stroke_width(1))),
                                )
                                .map_err(draw_err)?;
                        }
                        Draw::Highlight => {
                            chart
                                .draw_series(
                                    finite.clone().map(|p| Circle::new(p, 6, color.filled())),
                                )
                                .map_err(draw_err)?;
                            chart
                                .draw_series(
                                    finite.map(|p| Circle::new(p, 6, BLACK.stroke_width(1))),
                                )
                                .map_err(draw_err)?;
                        }
                    }
                }
            }
        }};
    }
    if log {
        finish!(builder
            .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
            .map_err(draw_err)?);
    } else {
        finish!(builder
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?);
    }
    draw_legend(&legend_area, &legend)
}

/// Render panels stacked vertically as an SVG document.
pub fn render_svg(panels: &[Panel]) -> Result<String, HemoptError> {
    let heights: Vec<u32> = panels
        .iter()
        .map(|p| CHART_HEIGHT + legend_height(&legend_of(p), WIDTH as i32) + 10)
        .collect();
    let total: u32 = heights.iter().sum::<u32>().max(CHART_HEIGHT);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, total)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let mut rest = root.clone();
        for (panel, &h) in panels.iter().zip(&heights) {
            let (area, below) = rest.split_vertically(h);
            draw_panel(&area, panel)?;
            rest = below;
        }
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests;
