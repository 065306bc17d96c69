//! The Campbell diagram as SVG: one panel per linearization of the decoupler
//! (locked, then free), each with the damped modes' natural frequencies as
//! horizontal lines, each line labelled at the right (frequency, damping
//! ratio, dominant coordinate: [`crate::modes::campbell::label`]), the engine
//! orders as rays from the origin, the run-up's speed range shaded and a
//! circle where an order crosses a mode within it. The legend is below the
//! panels, with the count of the modes above the frequency range.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::HemoptError;
use crate::modes::campbell::{label, Crossing, ORDERS};
use crate::modes::damped::{DampedMode, Linearization};
use crate::plot::{draw_err, draw_legend, legend_height, LegendEntry, Sample, BAND_OPACITY};

const WIDTH: u32 = 1040;
const PANEL_HEIGHT: u32 = 520;
/// Room at the right of each panel for the modes' labels (px).
const LABEL_ROOM: u32 = 300;
/// Vertical distance between two labels (px).
const LABEL_GAP: f64 = 13.0;
const LABEL_FONT: f64 = 11.0;
/// Height of the line under the legend (px).
const NOTE_ROW: u32 = 20;

const LOCKED: RGBColor = RGBColor(30, 90, 200);
const FREE: RGBColor = RGBColor(20, 150, 60);
const ORDER_COLORS: [RGBColor; 2] = [RGBColor(0, 0, 0), RGBColor(230, 140, 0)];
const CROSSING: RGBColor = RGBColor(200, 30, 30);
const BAND: RGBColor = RGBColor(240, 170, 40);

fn color(lin: Linearization) -> RGBColor {
    match lin {
        Linearization::DecouplerLocked => LOCKED,
        Linearization::DecouplerFree => FREE,
    }
}

/// Label positions for the wanted positions `want` (px, any order) at least
/// `gap` apart and within `lo..=hi` where there is room, each as near its
/// wish as that allows (the order of the wishes is kept).
pub fn spread(want: &[f64], gap: f64, lo: f64, hi: f64) -> Vec<f64> {
    let mut order: Vec<usize> = (0..want.len()).collect();
    order.sort_by(|&a, &b| want[a].total_cmp(&want[b]));
    let n = order.len();
    let gap = if n > 1 {
        gap.min((hi - lo) / (n - 1) as f64)
    } else {
        gap
    };
    let mut y: Vec<f64> = order.iter().map(|&i| want[i].clamp(lo, hi)).collect();
    for k in 1..n {
        y[k] = y[k].max(y[k - 1] + gap);
    }
    if let Some(last) = y.last_mut() {
        *last = last.min(hi);
    }
    for k in (0..n.saturating_sub(1)).rev() {
        y[k] = y[k].min(y[k + 1] - gap);
    }
    let mut out = vec![0.0; n];
    for (k, &i) in order.iter().enumerate() {
        out[i] = y[k];
    }
    out
}

/// The diagram of `modes` for model `model` over `0..` the run-up's top speed,
/// the run-up `run_up = (rpm_min, rpm_max)` shaded, marking `crossings`: the
/// modes up to `f_max` (Hz), each panel's frequency axis up to a quarter above
/// its highest mode drawn (at most `f_max`).
pub fn svg(
    model: u8,
    modes: &[(Linearization, Vec<DampedMode>)],
    crossings: &[Crossing],
    run_up: (f64, f64),
    f_max: f64,
) -> Result<String, HemoptError> {
    let (rpm_min, rpm_max) = run_up;
    let mut legend: Vec<LegendEntry> = modes
        .iter()
        .map(|(lin, _)| LegendEntry {
            name: format!("damped mode, {} (labelled at the right)", lin.label()),
            sample: Sample::Line,
            color: color(*lin),
        })
        .collect();
    for (k, c) in ORDERS.iter().zip(ORDER_COLORS) {
        legend.push(LegendEntry {
            name: format!("engine order {k}"),
            sample: Sample::Line,
            color: c,
        });
    }
    legend.push(LegendEntry {
        name: format!("run-up, {rpm_min:.0}–{rpm_max:.0} rpm"),
        sample: Sample::Band,
        color: BAND,
    });
    legend.push(LegendEntry {
        name: "an order crossing a mode within the run-up".into(),
        sample: Sample::Marks,
        color: CROSSING,
    });
    // The modes above f_max, counted in a line under the legend.
    let above: Vec<String> = modes
        .iter()
        .map(|(lin, list)| {
            let n = list.iter().filter(|m| m.frequency_hz > f_max).count();
            format!("{n} with the {}", lin.label())
        })
        .collect();
    let note = format!(
        "Not drawn, above {f_max:.0} Hz: {} (hemopt modes --json lists them).",
        above.join(", ")
    );
    let legend_h = legend_height(&legend, WIDTH as i32) + NOTE_ROW;
    let panels = modes.len().max(1) as u32;
    let height = panels * PANEL_HEIGHT + legend_h + 10;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let (top, bottom) = root.split_vertically(panels * PANEL_HEIGHT);
        let areas = top.split_evenly((panels as usize, 1));
        for (area, (lin, list)) in areas.iter().zip(modes) {
            let on_lin: Vec<&Crossing> = crossings
                .iter()
                .filter(|c| c.linearization == *lin)
                .collect();
            panel(
                &root,
                area,
                model,
                *lin,
                list,
                &on_lin,
                (rpm_min, rpm_max),
                f_max,
            )?;
        }
        draw_legend(&bottom, &legend)?;
        let style = ("sans-serif", 12.0)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center));
        let y = (bottom.dim_in_pixel().1 - NOTE_ROW / 2 - 6) as i32;
        bottom
            .draw(&Text::new(note, (80, y), style))
            .map_err(draw_err)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

#[allow(clippy::too_many_arguments)]
fn panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    area: &DrawingArea<DB, plotters::coord::Shift>,
    model: u8,
    lin: Linearization,
    list: &[DampedMode],
    crossings: &[&Crossing],
    (rpm_min, rpm_max): (f64, f64),
    f_max: f64,
) -> Result<(), HemoptError>
where
    DB::ErrorType: 'static,
{
    let x1 = 1.05 * rpm_max;
    let shown: Vec<&DampedMode> = list.iter().filter(|m| m.frequency_hz <= f_max).collect();
    // The axis ends a quarter above the highest mode drawn, at most at f_max.
    let top = shown
        .iter()
        .map(|m| 1.25 * m.frequency_hz)
        .fold(0.0, f64::max)
        .clamp(f_max.min(10.0), f_max);
    let title = format!(
        "Campbell diagram of model No. {model}, {}: damped modes and engine orders",
        lin.label()
    );
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(12)
        .margin_right(LABEL_ROOM)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..x1, 0.0..top)
        .map_err(draw_err)?;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(rpm_min, 0.0), (rpm_max, top)],
            BAND.mix(BAND_OPACITY).filled(),
        )))
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("engine speed (rpm)")
        .y_desc("frequency (Hz)")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(draw_err)?;
    let c = color(lin);
    for m in &shown {
        chart
            .draw_series(LineSeries::new(
                [(0.0, m.frequency_hz), (x1, m.frequency_hz)],
                c.stroke_width(1),
            ))
            .map_err(draw_err)?;
    }
    for (k, oc) in ORDERS.iter().zip(ORDER_COLORS) {
        // The ray to the top of the axes or to their right end.
        let end = (x1.min(60.0 * top / k), (k * x1 / 60.0).min(top));
        chart
            .draw_series(LineSeries::new([(0.0, 0.0), end], oc.stroke_width(2)))
            .map_err(draw_err)?;
        // Named beside its end: right of it and below the top when the ray
        // leaves through the top, above it and to the left at the right edge.
        let (px, py) = chart.backend_coord(&end);
        let (pos, at) = if end.1 >= top {
            (Pos::new(HPos::Left, VPos::Top), (px + 6, py + 4))
        } else {
            (Pos::new(HPos::Right, VPos::Bottom), (px - 8, py - 2))
        };
        let style = ("sans-serif", 12.0).into_font().color(&oc).pos(pos);
        root.draw(&Text::new(format!("order {k}"), at, style))
            .map_err(draw_err)?;
    }
    chart
        .draw_series(
            crossings
                .iter()
                .filter(|x| x.frequency_hz <= top)
                .map(|x| Circle::new((x.rpm, x.frequency_hz), 5, CROSSING.stroke_width(2))),
        )
        .map_err(draw_err)?;
    // The labels in the room at the right, spread apart, each joined to its line.
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let right = xr.end;
    // Wanted heights in fractional pixels (two modes a fraction of a pixel
    // apart keep their order).
    let (y_top, y_bottom) = (yr.start as f64, yr.end as f64);
    let want: Vec<f64> = shown
        .iter()
        .map(|m| y_bottom - (y_bottom - y_top) * m.frequency_hz / top)
        .collect();
    let at = spread(&want, LABEL_GAP, yr.start as f64, yr.end as f64);
    let font = ("sans-serif", LABEL_FONT)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for ((m, &w), &y) in shown.iter().zip(&want).zip(&at) {
        let (w, y) = (w.round() as i32, y.round() as i32);
        root.draw(&PathElement::new(
            vec![
                (right, w),
                (right + 10, w),
                (right + 40, y),
                (right + 46, y),
            ],
            RGBColor(150, 150, 150).stroke_width(1),
        ))
        .map_err(draw_err)?;
        root.draw(&Text::new(label(m), (right + 50, y), font.clone()))
            .map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn mode(f: f64, what: &str) -> DampedMode {
        DampedMode {
            frequency_hz: f,
            damped_frequency_hz: f,
            damping_ratio: 0.05,
            fluid_energy_share: 0.0,
            description: what.into(),
            kinetic_shares: vec![(what.into(), 1.0)],
            fluid_shares: vec![],
        }
    }

    #[test]
    fn every_mode_drawn_is_labelled_and_the_run_up_is_shaded() {
        let list = vec![
            mode(7.5, "engine fore-aft (x)"),
            mode(7.52, "engine lateral (y)"),
            mode(30.0, "engine roll (about x)"),
            mode(900.0, "fluid of mount 1"),
        ];
        let modes = vec![(Linearization::DecouplerLocked, list.clone())];
        let crossings = crate::modes::campbell::crossings(&modes, 1000.0, 5000.0);
        let svg = svg(2, &modes, &crossings, (1000.0, 5000.0), 183.0).unwrap();
        for m in &list[..3] {
            assert!(
                svg.contains(&format!("\n{}\n</text>", label(m))),
                "{}",
                label(m)
            );
        }
        assert!(!svg.contains("900.00 Hz"));
        assert!(svg.contains("Not drawn, above 183 Hz: 1 with the decoupler locked"));
        assert!(svg.contains("run-up, 1000–5000 rpm"));
        // The band: a translucent rectangle of the band's colour.
        assert!(svg.contains("<rect") && svg.contains("#F0AA28"), "no band");
        // The one crossing within the run-up (30 Hz, the first order at 1800
        // rpm) is circled, in the crossings' colour.
        assert_eq!(crossings.len(), 1);
        assert!(svg.matches("stroke=\"#C81E1E\"").count() >= 2);
    }

    #[test]
    fn labels_are_spread_apart_within_the_room_keeping_their_order() {
        let want = [100.0, 101.0, 300.0, 99.5, 495.0];
        let y = spread(&want, 13.0, 0.0, 500.0);
        let mut s: Vec<(f64, f64)> = want.iter().copied().zip(y.iter().copied()).collect();
        s.sort_by(|a, b| a.0.total_cmp(&b.0));
        for w in s.windows(2) {
            assert!(w[1].1 - w[0].1 >= 13.0 - 1e-9, "{s:?}");
        }
        assert!(y.iter().all(|&v| (0.0..=500.0).contains(&v)), "{y:?}");
        // A label with room keeps its place.
        assert_eq!(y[2], 300.0);
        // Too many for the room: evenly packed, still inside.
        let crowd = spread(&[5.0; 10], 13.0, 0.0, 90.0);
        assert!(
            crowd.iter().all(|&v| (0.0..=90.0).contains(&v)),
            "{crowd:?}"
        );
    }
}
