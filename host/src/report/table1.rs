//! Table I as `table1.json`, `table1.csv` and `table1.md` (the Markdown table is
//! also part of `report.md`).

use std::fmt::Write as _;

use crate::error::HemoptError;
use crate::report::FileSet;
use crate::reproduce::Table1;

/// Every file name Table I writes.
pub fn names() -> Vec<String> {
    ["table1.json", "table1.csv", "table1.md"]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// Table I as a Markdown table.
pub fn markdown(t: &Table1) -> String {
    let mut s = String::new();
    let n = t.symbols.len();
    let _ = writeln!(
        s,
        "| model | point | {} | improvement in own model (%) | improvement in reference model No. 1 (%) |",
        t.symbols.join(" | ")
    );
    let _ = writeln!(s, "|---|---|{}---|---|", "---|".repeat(n));
    for r in &t.rows {
        let ratios: Vec<String> = r.ratios.iter().map(|x| format!("{x:.2}")).collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2} | {:.2} |",
            r.model,
            r.point,
            ratios.join(" | "),
            r.improvement_own_percent,
            r.improvement_reference_percent
        );
    }
    for a in &t.averages {
        let _ = writeln!(
            s,
            "| {} | average of {} | {}| {:.2} |",
            a.model,
            a.designs,
            "| ".repeat(n),
            a.improvement_reference_percent
        );
    }
    s
}

/// Table I as CSV: the design as ratios to the baseline value of each variable,
/// a column `<key>_ratio` per design variable in the order of
/// `[design] variables` (`k_r_ratio`, …; dimensionless), then the improvements
/// in percent.
pub fn csv(t: &Table1) -> String {
    let ratio_columns: Vec<String> = t.variables.iter().map(|k| format!("{k}_ratio")).collect();
    let mut csv = format!(
        "model,point,{},improvement_own_percent,improvement_reference_percent\n",
        ratio_columns.join(",")
    );
    for r in &t.rows {
        let ratios: Vec<String> = r.ratios.iter().map(|x| x.to_string()).collect();
        let _ = writeln!(
            csv,
            "{},{},{},{},{}",
            r.model,
            r.point,
            ratios.join(","),
            r.improvement_own_percent,
            r.improvement_reference_percent
        );
    }
    csv
}

/// The three files of Table I.
pub fn files(t: &Table1) -> Result<FileSet, HemoptError> {
    let json = serde_json::to_string_pretty(t).map_err(|e| HemoptError::Output {
        path: "table1.json".into(),
        message: e.to_string(),
    })?;
    Ok(vec![
        ("table1.json".into(), json.into_bytes()),
        ("table1.csv".into(), csv(t).into_bytes()),
        ("table1.md".into(), markdown(t).into_bytes()),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reproduce::{Average, TableRow};

    #[test]
    fn every_line_of_the_markdown_table_has_the_header_s_cells_and_the_csv_a_column_per_variable() {
        for variables in [vec!["k_r", "c_1", "i_i", "r_i", "c_b"], vec!["i_d", "k_r"]] {
            let n = variables.len();
            let t = Table1 {
                symbols: variables.iter().map(|_| "X").collect(),
                variables,
                rows: vec![TableRow {
                    model: 2,
                    point: "G".into(),
                    ratios: vec![0.5; n],
                    improvement_own_percent: 90.0,
                    improvement_reference_percent: 80.0,
                }],
                averages: vec![Average {
                    model: 2,
                    improvement_reference_percent: 80.0,
                    designs: 1,
                }],
                baseline_objectives: [1.0; 3],
                evaluations: [1; 3],
            };
            let md = markdown(&t);
            let cells = |l: &str| l.matches('|').count();
            let lines: Vec<&str> = md.lines().collect();
            assert_eq!(lines.len(), 4, "{md}");
            for l in &lines {
                assert_eq!(cells(l), n + 5, "{l}");
            }
            // The average sits in the last column, under the reference improvement.
            assert!(lines[3].ends_with("| 80.00 |"), "{}", lines[3]);
            let csv = csv(&t);
            let header: Vec<&str> = csv.lines().next().unwrap_or("").split(',').collect();
            assert_eq!(header.len(), n + 4);
            assert!(
                header[2..2 + n].iter().all(|c| c.ends_with("_ratio")),
                "{header:?}"
            );
            assert_eq!(header[2], format!("{}_ratio", t.variables[0]));
        }
    }
}
