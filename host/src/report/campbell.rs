//! The Campbell diagram as SVG: each mode's natural frequency as a horizontal line
//! (decoupler locked and free in two colours), the engine orders as rays from the
//! origin, and a circle where an order crosses a mode within the run-up.

use plotters::prelude::*;

use crate::error::HemoptError;
use crate::modes::campbell::{Crossing, ORDERS};
use crate::modes::damped::{DampedMode, Linearization};

fn draw_err(e: impl std::fmt::Display) -> HemoptError {
    HemoptError::Output {
        path: "svg".into(),
        message: e.to_string(),
    }
}

/// The diagram of `modes` for model `model` over `0..rpm_max`, marking
/// `crossings`, up to the frequency `f_max` (Hz).
pub fn svg(
    model: u8,
    modes: &[(Linearization, Vec<DampedMode>)],
    crossings: &[Crossing],
    rpm_max: f64,
    f_max: f64,
) -> Result<String, HemoptError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let x1 = 1.05 * rpm_max;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("Campbell diagram, model No. {model}: damped modes and engine orders"),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..x1, 0.0..f_max)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("engine speed (rpm)")
            .y_desc("frequency (Hz)")
            .draw()
            .map_err(draw_err)?;
        let colors = [RGBColor(30, 90, 200), RGBColor(20, 150, 60)];
        for ((lin, list), color) in modes.iter().zip(colors) {
            let mut first = true;
            for m in list.iter().filter(|m| m.frequency_hz <= f_max) {
                let s = chart
                    .draw_series(LineSeries::new(
                        [(0.0, m.frequency_hz), (x1, m.frequency_hz)],
                        color.stroke_width(1),
                    ))
                    .map_err(draw_err)?;
                if first {
                    s.label(format!("modes, {}", lin.label()))
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                        });
                    first = false;
                }
            }
        }
        let order_colors = [RGBColor(0, 0, 0), RGBColor(230, 140, 0)];
        for (k, color) in ORDERS.iter().zip(order_colors) {
            chart
                .draw_series(LineSeries::new(
                    [(0.0, 0.0), (x1, k * x1 / 60.0)],
                    color.stroke_width(2),
                ))
                .map_err(draw_err)?
                .label(format!("engine order {k}"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        let red = RGBColor(200, 30, 30);
        chart
            .draw_series(
                crossings
                    .iter()
                    .filter(|c| c.frequency_hz <= f_max)
                    .map(|c| Circle::new((c.rpm, c.frequency_hz), 5, red.stroke_width(2))),
            )
            .map_err(draw_err)?
            .label("crossing within the run-up")
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, red.stroke_width(2)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(draw_err)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}
