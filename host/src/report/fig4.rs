//! Fig. 4: the driver-seat acceleration of model No. 1 during the run-up for the
//! original design and each model's global optimum, per speed bin:
//! `fig4.csv` and `fig4.svg` (peak and RMS panels).

use crate::error::HemoptError;
use crate::plot::{render_svg, Panel, Series};
use crate::report::csv::csv_bytes;
use crate::report::FileSet;
use crate::reproduce::Fig4;

/// Every file name Fig. 4 writes.
pub fn names() -> Vec<String> {
    vec!["fig4.csv".into(), "fig4.svg".into()]
}

/// The files of Fig. 4.
pub fn files(f: &Fig4) -> Result<FileSet, HemoptError> {
    let mut header = vec!["rpm".to_string()];
    for (k, _) in f.designs.iter().enumerate() {
        header.push(format!("peak_{k}"));
        header.push(format!("rms_{k}"));
    }
    let bins = f.curves.first().map_or(&[][..], |c| &c.rpm[..]);
    let rows: Vec<Vec<f64>> = bins
        .iter()
        .enumerate()
        .map(|(b, &rpm)| {
            let mut r = vec![rpm];
            for c in &f.curves {
                r.push(c.peak.get(b).copied().unwrap_or(f64::NAN));
                r.push(c.rms.get(b).copied().unwrap_or(f64::NAN));
            }
            r
        })
        .collect();
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let csv = csv_bytes(&hdr, &rows)?;
    let series = |use_peak: bool| -> Vec<Series> {
        f.designs
            .iter()
            .zip(&f.curves)
            .map(|((name, _), c)| Series {
                name: name.clone(),
                points: c
                    .rpm
                    .iter()
                    .zip(if use_peak { &c.peak } else { &c.rms })
                    .map(|(a, b)| (*a, *b))
                    .collect(),
                marks: false,
            })
            .collect()
    };
    let panels = [
        Panel {
            title: "Fig. 4: driver-seat acceleration during the run-up (model No. 1), peak per bin"
                .into(),
            x_label: "engine speed (rpm)".into(),
            y_label: "peak acceleration (m/s^2)".into(),
            log_x: false,
            series: series(true),
        },
        Panel {
            title: "RMS per bin".into(),
            x_label: "engine speed (rpm)".into(),
            y_label: "RMS acceleration (m/s^2)".into(),
            log_x: false,
            series: series(false),
        },
    ];
    Ok(vec![
        ("fig4.csv".into(), csv),
        ("fig4.svg".into(), render_svg(&panels)?.into_bytes()),
    ])
}
