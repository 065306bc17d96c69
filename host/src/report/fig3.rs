//! Fig. 3, the parameter study: `fig3.csv` (every curve's points),
//! `fig3-ranking.csv` (parameters by influence) and one `fig3-<parameter>.svg`
//! per parameter studied. The CSVs name each parameter by its key in the
//! configuration's `[hem]` table (`k_r`, `c_1`, …); the SVGs by the paper's name.

use crate::error::HemoptError;
use crate::output::sink::field;
use crate::plot::{render_svg, Panel, Series};
use crate::report::csv::csv_records;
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
    let rows = curves.iter().flat_map(|c| {
        c.points.iter().map(|p| {
            vec![
                config_key(&c.parameter),
                field(c.factor),
                field(p.rpm),
                field(p.peak),
                p.revolutions.to_string(),
                u8::from(p.steady).to_string(),
            ]
        })
    });
    let bytes = csv_records(
        &[
            "parameter",
            "factor",
            "engine_speed_rpm",
            "peak_seat_accel_m_s2",
            "revolutions",
            "steady",
        ],
        rows,
    )?;
    out.push(("fig3.csv".into(), bytes));
    let rank = csv_records(
        &[
            "rank",
            "parameter",
            "influence_relative",
            "steady_speeds",
            "unsteady_speeds_left_out",
        ],
        ranking.iter().enumerate().map(|(k, r)| {
            vec![
                (k + 1).to_string(),
                config_key(&r.parameter),
                format!("{:.6}", r.influence),
                r.speeds.to_string(),
                r.unsteady_speeds.to_string(),
            ]
        }),
    )?;
    out.push(("fig3-ranking.csv".into(), rank));
    for p in study::STUDY_PARAMETERS {
        let mut series: Vec<Series> = curves
            .iter()
            .filter(|c| c.parameter == p)
            .map(|c| {
                Series::line(
                    format!("{p} x{}", c.factor),
                    c.points.iter().map(|q| (q.rpm, q.peak)).collect(),
                )
            })
            .collect();
        // Points that did not settle within the time limit, marked: their peak
        // is not a steady-state one (left out of the ranking).
        let unsteady: Vec<(f64, f64)> = curves
            .iter()
            .filter(|c| c.parameter == p)
            .flat_map(|c| {
                c.points
                    .iter()
                    .filter(|q| !q.steady)
                    .map(|q| (q.rpm, q.peak))
            })
            .collect();
        if !unsteady.is_empty() {
            series.push(Series::marks("not steady within the time limit", unsteady).color(5));
        }
        if series.is_empty() {
            continue;
        }
        let panel = Panel {
            title: format!("Fig. 3: effect of {p} on the driver-seat acceleration (model No. 1)"),
            x_label: "engine speed (rpm)".into(),
            y_label: "steady-state peak acceleration (m/s²)".into(),
            log_x: false,
            series,
        };
        out.push((format!("fig3-{p}.svg"), render_svg(&[panel])?.into_bytes()));
    }
    Ok(out)
}

/// A study parameter's key in the configuration's `[hem]` table
/// ([`study::study_parameter_key`]: `K_r` → `k_r`); a name outside the table
/// is kept as it is.
pub fn config_key(parameter: &str) -> String {
    study::study_parameter_key(parameter)
        .unwrap_or(parameter)
        .to_string()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn every_study_parameter_is_named_by_a_key_of_the_hem_table() {
        let toml: toml::Table = crate::config::Config::default().to_toml().parse().unwrap();
        let hem = toml["hem"].as_table().unwrap();
        for p in study::STUDY_PARAMETERS {
            let k = config_key(p);
            assert!(hem.contains_key(&k), "{p}: no key hem.{k}");
        }
    }

    #[test]
    fn the_csvs_name_each_parameter_by_its_key_and_each_column_by_its_unit() {
        use crate::study::SteadyPeak;
        let pt = |rpm: f64, peak: f64| SteadyPeak {
            rpm,
            peak,
            revolutions: 40,
            steady: true,
        };
        let curves = [
            StudyCurve {
                parameter: "K_r".into(),
                factor: 0.5,
                points: vec![pt(1000.0, 0.25)],
            },
            StudyCurve {
                parameter: "C_1".into(),
                factor: 2.0,
                points: vec![pt(1500.0, 0.125)],
            },
        ];
        let ranking = [Influence {
            parameter: "C_1".into(),
            influence: 0.5,
            speeds: 1,
            unsteady_speeds: 0,
        }];
        let files = files(&curves, &ranking).unwrap();
        let read = |name: &str| {
            let (_, b) = files.iter().find(|(n, _)| n == name).unwrap();
            let mut r = csv::Reader::from_reader(&b[..]);
            let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
            let rows: Vec<Vec<String>> = r
                .records()
                .map(|x| x.unwrap().iter().map(String::from).collect())
                .collect();
            (h, rows)
        };
        let (h, rows) = read("fig3.csv");
        assert_eq!(
            h,
            [
                "parameter",
                "factor",
                "engine_speed_rpm",
                "peak_seat_accel_m_s2",
                "revolutions",
                "steady"
            ]
        );
        assert_eq!(rows[0][0], "k_r");
        assert_eq!(rows[1][0], "c_1");
        assert_eq!(rows[1][2].parse::<f64>().unwrap(), 1500.0);
        assert_eq!(rows[1][3].parse::<f64>().unwrap(), 0.125);
        assert_eq!((&rows[1][4][..], &rows[1][5][..]), ("40", "1"));
        let (h, rows) = read("fig3-ranking.csv");
        assert_eq!(
            h,
            [
                "rank",
                "parameter",
                "influence_relative",
                "steady_speeds",
                "unsteady_speeds_left_out"
            ]
        );
        assert_eq!(rows, [["1", "c_1", "0.500000", "1", "0"]]);
    }
}
