//! Fig. 3, the parameter study: `fig3.csv` (every curve's points),
//! `fig3-ranking.csv` (parameters by influence) and one `fig3-<parameter>.svg`
//! per parameter studied.

use std::fmt::Write as _;

use crate::error::HemoptError;
use crate::plot::{render_svg, Panel, Series};
use crate::report::csv::csv_bytes;
use crate::report::FileSet;
use crate::study::{self, Influence, StudyCurve};

/// Every file name Fig. 3 may write (checked at the destination before a run).
pub fn names() -> Vec<String> {
    let mut v = vec!["fig3.csv".to_string(), "fig3-ranking.csv".to_string()];
    v.extend(
        study::STUDY_PARAMETERS
            .iter()
            .map(|p| format!("fig3-{p}.svg")),
    );
    v
}

/// The files of Fig. 3 for `curves` and `ranking`.
pub fn files(curves: &[StudyCurve], ranking: &[Influence]) -> Result<FileSet, HemoptError> {
    let mut out = FileSet::new();
    let mut rows = Vec::new();
    for c in curves {
        let pidx = study::STUDY_PARAMETERS
            .iter()
            .position(|p| *p == c.parameter)
            .unwrap_or(0) as f64;
        for p in &c.points {
            rows.push(vec![
                pidx,
                c.factor,
                p.rpm,
                p.peak,
                p.revolutions as f64,
                f64::from(u8::from(p.steady)),
            ]);
        }
    }
    let bytes = csv_bytes(
        &[
            "parameter_index",
            "factor",
            "rpm",
            "peak_seat_accel_m_s2",
            "revolutions",
            "steady",
        ],
        &rows,
    )?;
    out.push(("fig3.csv".into(), bytes));
    let mut rank = String::from("rank,parameter,influence\n");
    for (k, r) in ranking.iter().enumerate() {
        let _ = writeln!(rank, "{},{},{:.6}", k + 1, r.parameter, r.influence);
    }
    out.push(("fig3-ranking.csv".into(), rank.into_bytes()));
    for p in study::STUDY_PARAMETERS {
        let series: Vec<Series> = curves
            .iter()
            .filter(|c| c.parameter == p)
            .map(|c| Series {
                name: format!("{p} x{}", c.factor),
                points: c.points.iter().map(|q| (q.rpm, q.peak)).collect(),
                marks: false,
            })
            .collect();
        if series.is_empty() {
            continue;
        }
        let panel = Panel {
            title: format!("Fig. 3: effect of {p} on the driver-seat acceleration (model No. 1)"),
            x_label: "engine speed (rpm)".into(),
            y_label: "steady-state peak acceleration (m/s^2)".into(),
            log_x: false,
            series,
        };
        out.push((format!("fig3-{p}.svg"), render_svg(&[panel])?.into_bytes()));
    }
    Ok(out)
}
