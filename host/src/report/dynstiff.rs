//! The dynamic-stiffness sweep: an SVG (|K| and loss angle against frequency)
//! and the CSV beside it.

use crate::dynstiff::DynStiffPoint;
use crate::error::{num, HemoptError};
use crate::plot::{render_svg, Panel, Series};
use crate::report::csv::csv_bytes;

/// The chart's title.
pub fn title(amplitude_mm: f64) -> String {
    format!("HEM dynamic stiffness, amplitude {} mm", num(amplitude_mm))
}

/// The header of the sweep's CSV (what `hemopt fit` reads back).
pub const CSV_HEADER: [&str; 6] = [
    "frequency_hz",
    "stiffness_n_per_m",
    "loss_angle_deg",
    "storage_n_per_m",
    "loss_n_per_m",
    "amplitude_mm",
];

/// The CSV of a sweep at `amplitude_mm`.
pub fn csv(amplitude_mm: f64, points: &[DynStiffPoint]) -> Result<Vec<u8>, HemoptError> {
    let rows: Vec<Vec<f64>> = points
        .iter()
        .map(|p| {
            vec![
                p.frequency_hz,
                p.stiffness_n_per_m,
                p.loss_angle_deg,
                p.storage_n_per_m,
                p.loss_n_per_m,
                amplitude_mm,
            ]
        })
        .collect();
    csv_bytes(&CSV_HEADER, &rows)
}

/// The SVG of the sweep.
pub fn svg(amplitude_mm: f64, points: &[DynStiffPoint]) -> Result<Vec<u8>, HemoptError> {
    let panels = [
        Panel {
            title: title(amplitude_mm),
            x_label: "frequency (Hz)".into(),
            y_label: "|K| (kN/m)".into(),
            log_x: true,
            series: vec![Series::line(
                format!("{} mm", num(amplitude_mm)),
                points
                    .iter()
                    .map(|p| (p.frequency_hz, p.stiffness_n_per_m / 1e3))
                    .collect(),
            )],
        },
        Panel {
            title: "loss angle".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "loss angle (deg)".into(),
            log_x: true,
            series: vec![Series::line(
                format!("{} mm", num(amplitude_mm)),
                points
                    .iter()
                    .map(|p| (p.frequency_hz, p.loss_angle_deg))
                    .collect(),
            )],
        },
    ];
    Ok(render_svg(&panels)?.into_bytes())
}

/// The JSON document of `hemopt dynstiff --json`: the amplitude (mm), the points
/// and the two files written, `(svg, csv)`.
pub fn json(
    amplitude_mm: f64,
    points: &[DynStiffPoint],
    files: (&std::path::Path, &std::path::Path),
) -> serde_json::Value {
    serde_json::json!({
        "amplitude_mm": amplitude_mm,
        "points": points,
        "svg": files.0.display().to_string(),
        "csv": files.1.display().to_string(),
    })
}

/// What `hemopt dynstiff` prints: the title, a row per frequency (Hz, kN/m,
/// degrees) and the two files written, `(svg, csv)`.
pub fn text(
    amplitude_mm: f64,
    points: &[DynStiffPoint],
    files: (&std::path::Path, &std::path::Path),
) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "{}", title(amplitude_mm));
    let _ = writeln!(
        s,
        "{:>10} {:>14} {:>10}",
        "f (Hz)", "|K| (kN/m)", "loss (deg)"
    );
    for p in points {
        let _ = writeln!(
            s,
            "{:>10.2} {:>14.1} {:>10.2}",
            p.frequency_hz,
            p.stiffness_n_per_m / 1e3,
            p.loss_angle_deg
        );
    }
    let _ = writeln!(s, "wrote {} and {}", files.0.display(), files.1.display());
    s
}
