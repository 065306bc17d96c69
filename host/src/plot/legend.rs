//! The legend under a chart's axes: its entries, their samples, the grid of
//! columns and rows it takes, and its drawing.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{draw_err, LEGEND_FONT, LEGEND_LEFT, LEGEND_ROW};
use crate::error::HemoptError;

/// The sample of a legend entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sample {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// A hollow circle.
    Marks,
    /// A filled circle with a dark rim.
    Highlight,
    /// A shaded box (a shaded range of the axes).
    Band,
}

/// A legend entry: its sample and its text.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// The entry's text.
    pub name: String,
    /// The sample.
    pub sample: Sample,
    /// The sample's colour (a band's is drawn translucent, as on the axes).
    pub color: RGBColor,
}

/// The opacity of a shaded band.
pub const BAND_OPACITY: f64 = 0.22;

/// A rough width (px) of `text` in a sans-serif face of plotters' size `font`
/// (which the SVG gets as `font / 1.24` px): the SVG backend cannot measure
/// text; 0.6 em a character errs wide.
pub fn text_width(text: &str, font: f64) -> i32 {
    (0.6 * font / 1.24 * text.chars().count() as f64).ceil() as i32
}

/// Columns and rows of a legend of `entries` in `width` px.
fn legend_grid(entries: &[LegendEntry], width: i32) -> (usize, usize, i32) {
    let col_w = entries
        .iter()
        .map(|e| text_width(&e.name, LEGEND_FONT) + 44)
        .max()
        .unwrap_or(0);
    let room = (width - LEGEND_LEFT - 10).max(col_w);
    let most = ((room / col_w.max(1)) as usize).clamp(1, entries.len().max(1));
    // As few rows as the widest columns allow, the columns then balanced.
    let rows = entries.len().div_ceil(most);
    let cols = entries.len().div_ceil(rows.max(1)).max(1);
    (cols, rows, col_w)
}

/// The height a legend of `entries` takes under the axes (px).
pub fn legend_height(entries: &[LegendEntry], width: i32) -> u32 {
    if entries.is_empty() {
        return 0;
    }
    let (_, rows, _) = legend_grid(entries, width);
    (rows as i32 * LEGEND_ROW + 10) as u32
}

/// Draw `entries` into `area` (its top-left at the legend's first row).
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[LegendEntry],
) -> Result<(), HemoptError>
where
    DB::ErrorType: 'static,
{
    let width = area.dim_in_pixel().0 as i32;
    let (cols, _, col_w) = legend_grid(entries, width);
    let font = ("sans-serif", LEGEND_FONT)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (i, e) in entries.iter().enumerate() {
        let x = LEGEND_LEFT + (i % cols) as i32 * col_w;
        let y = 4 + (i / cols) as i32 * LEGEND_ROW + LEGEND_ROW / 2;
        let c = e.color;
        match e.sample {
            Sample::Dashed => {
                for k in 0..3 {
                    let x0 = x + 10 * k;
                    area.draw(&PathElement::new(
                        vec![(x0, y), (x0 + 6, y)],
                        c.stroke_width(2),
                    ))
                    .map_err(draw_err)?;
                }
            }
            Sample::Line => area
                .draw(&PathElement::new(
                    vec![(x, y), (x + 26, y)],
                    c.stroke_width(2),
                ))
                .map_err(draw_err)?,
            Sample::Marks => area
                .draw(&Circle::new((x + 13, y), 4, c.stroke_width(1)))
                .map_err(draw_err)?,
            Sample::Highlight => {
                area.draw(&Circle::new((x + 13, y), 6, c.filled()))
                    .map_err(draw_err)?;
                area.draw(&Circle::new((x + 13, y), 6, BLACK.stroke_width(1)))
                    .map_err(draw_err)?;
            }
            Sample::Band => area
                .draw(&Rectangle::new(
                    [(x, y - 6), (x + 26, y + 6)],
                    c.mix(BAND_OPACITY).filled(),
                ))
                .map_err(draw_err)?,
        }
        area.draw(&Text::new(e.name.clone(), (x + 34, y), font.clone()))
            .map_err(draw_err)?;
    }
    Ok(())
}
