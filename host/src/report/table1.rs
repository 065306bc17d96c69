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
            "| {} | average | {}| {:.2} |",
            a.model,
            "| ".repeat(n + 1),
            a.improvement_reference_percent
        );
    }
    s
}

/// Table I as CSV: a column per design variable, its ratio.
pub fn csv(t: &Table1) -> String {
    let mut csv = format!(
        "model,point,{},improvement_own_percent,improvement_reference_percent\n",
        t.symbols.join(",")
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
