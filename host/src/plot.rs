//! SVG line charts (plotters, SVG backend only: no system font libraries). The
//! chart is rendered to text; [`crate::output`] writes it.

use plotters::prelude::*;

use crate::error::HemoptError;

/// One named curve.
pub struct Series {
    /// Legend label.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Drawn as marks (measured points) instead of a line. Lines and marked
    /// series each go through the colours in order, so the k-th marked series
    /// has the colour of the k-th line.
    pub marks: bool,
}

/// A chart panel: axes labels and curves.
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

const COLORS: [RGBColor; 6] = [
    RGBColor(0, 0, 0),
    RGBColor(200, 30, 30),
    RGBColor(30, 90, 200),
    RGBColor(20, 150, 60),
    RGBColor(160, 80, 200),
    RGBColor(230, 140, 0),
];

fn bounds(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let mut xs = (f64::INFINITY, f64::NEG_INFINITY);
    let mut ys = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &panel.series {
        for &(x, y) in &s.points {
            if x.is_finite() && y.is_finite() {
                xs = (xs.0.min(x), xs.1.max(x));
                ys = (ys.0.min(y), ys.1.max(y));
            }
        }
    }
    if !xs.0.is_finite() {
        xs = (0.0, 1.0);
    }
    if !ys.0.is_finite() {
        ys = (0.0, 1.0);
    }
    if xs.1 <= xs.0 {
        xs.1 = xs.0 + 1.0;
    }
    let pad = 0.05 * (ys.1 - ys.0).abs().max(1e-12);
    ((xs.0, xs.1), (ys.0 - pad, ys.1 + pad))
}

fn draw_err(e: impl std::fmt::Display) -> HemoptError {
    HemoptError::Output {
        path: "svg".into(),
        message: e.to_string(),
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
) -> Result<(), HemoptError>
where
    DB::ErrorType: 'static,
{
    let ((x0, x1), (y0, y1)) = bounds(panel);
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&panel.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70);
    macro_rules! finish {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(panel.x_label.as_str())
                .y_desc(panel.y_label.as_str())
                .draw()
                .map_err(draw_err)?;
            let (mut lines, mut marked) = (0, 0);
            for s in &panel.series {
                let k = if s.marks { &mut marked } else { &mut lines };
                let color = COLORS[*k % COLORS.len()];
                *k += 1;
                let finite = s
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite());
                if s.marks {
                    chart
                        .draw_series(finite.map(|p| Circle::new(p, 3, color.stroke_width(1))))
                        .map_err(draw_err)?
                        .label(s.name.as_str())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.stroke_width(1)));
                } else {
                    chart
                        .draw_series(LineSeries::new(finite, color.stroke_width(2)))
                        .map_err(draw_err)?
                        .label(s.name.as_str())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                        });
                }
            }
            if panel.series.len() > 1 {
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .draw()
                    .map_err(draw_err)?;
            }
        }};
    }
    if panel.log_x && x0 > 0.0 {
        finish!(builder
            .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
            .map_err(draw_err)?);
    } else {
        finish!(builder
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?);
    }
    Ok(())
}

/// Render panels stacked vertically as an SVG document.
pub fn render_svg(panels: &[Panel]) -> Result<String, HemoptError> {
    let mut svg = String::new();
    {
        let h = 360 * panels.len().max(1) as u32;
        let root = SVGBackend::with_string(&mut svg, (760, h)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (area, panel) in areas.iter().zip(panels) {
            draw_panel(area, panel)?;
        }
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}
