//! Fig. 4: the driver-seat acceleration of model No. 1 during the run-up for the
//! original design and each model's global optimum, per speed bin:
//! `fig4.csv` and `fig4.svg` (peak and RMS panels). The CSV has the bin centre
//! `engine_speed_rpm`, then per design (`original`, `optimized_in_model_no_1`,
//! …) its `<design>_peak_seat_accel_m_s2` and `<design>_rms_seat_accel_m_s2`.

use crate::error::HemoptError;
use crate::plot::{render_svg, Panel, Series};
use crate::report::csv::{column_key, csv_bytes};
use crate::report::FileSet;
use crate::reproduce::Fig4;

/// Every file name Fig. 4 writes.
pub fn names() -> Vec<String> {
    vec!["fig4.csv".into(), "fig4.svg".into()]
}

/// The files of Fig. 4.
pub fn files(f: &Fig4) -> Result<FileSet, HemoptError> {
    let mut header = vec!["engine_speed_rpm".to_string()];
    for (name, _) in &f.designs {
        let d = column_key(name);
        header.push(format!("{d}_peak_seat_accel_m_s2"));
        header.push(format!("{d}_rms_seat_accel_m_s2"));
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
            .map(|((name, _), c)| {
                Series::line(
                    name.clone(),
                    c.rpm
                        .iter()
                        .zip(if use_peak { &c.peak } else { &c.rms })
                        .map(|(a, b)| (*a, *b))
                        .collect(),
                )
            })
            .collect()
    };
    let panels = [
        Panel {
            title: "Fig. 4: driver-seat acceleration during the run-up (model No. 1), peak per bin"
                .into(),
            x_label: "engine speed (rpm)".into(),
            y_label: "peak acceleration (m/s²)".into(),
            log_x: false,
            series: series(true),
        },
        Panel {
            title: "RMS per bin".into(),
            x_label: "engine speed (rpm)".into(),
            y_label: "RMS acceleration (m/s²)".into(),
            log_x: false,
            series: series(false),
        },
    ];
    Ok(vec![
        ("fig4.csv".into(), csv),
        ("fig4.svg".into(), render_svg(&panels)?.into_bytes()),
    ])
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::study::RunUpCurve;

    fn curve(scale: f64) -> RunUpCurve {
        RunUpCurve {
            rpm: vec![1025.0, 1075.0],
            peak: vec![0.8 * scale, 0.9 * scale],
            rms: vec![0.5 * scale, 0.6 * scale],
            objective: 0.0,
        }
    }

    #[test]
    fn each_design_has_a_peak_and_an_rms_column_named_with_its_unit() {
        let f = Fig4 {
            designs: vec![
                ("original".into(), vec![1.0; 5]),
                ("optimized in model No. 2".into(), vec![0.5; 5]),
            ],
            curves: vec![curve(1.0), curve(0.5)],
        };
        let files = files(&f).unwrap();
        let (_, bytes) = files.iter().find(|(n, _)| n == "fig4.csv").unwrap();
        let mut r = csv::Reader::from_reader(&bytes[..]);
        let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
        assert_eq!(
            header,
            [
                "engine_speed_rpm",
                "original_peak_seat_accel_m_s2",
                "original_rms_seat_accel_m_s2",
                "optimized_in_model_no_2_peak_seat_accel_m_s2",
                "optimized_in_model_no_2_rms_seat_accel_m_s2",
            ]
        );
        let rows: Vec<Vec<f64>> = r
            .records()
            .map(|x| x.unwrap().iter().map(|v| v.parse().unwrap()).collect())
            .collect();
        // The second bin: its centre, then each design's peak and RMS there.
        assert_eq!(rows[1], [1075.0, 0.9, 0.6, 0.45, 0.3]);
    }
}
