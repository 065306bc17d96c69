//! `hemopt study fidelity` as `fidelity.json` (the table), `fidelity.csv` (the
//! same, units in the header), `fidelity.svg` (improvement against CPU time)
//! and `fidelity.md` (the table, the ratios to plain DTS, every run).

use std::fmt::Write as _;

use serde_json::json;

use crate::error::HemoptError;
use crate::output::sink::field;
use crate::plot::{render_svg, Panel, Series};
use crate::report::csv::csv_records;
use crate::report::FileSet;
use crate::study::fidelity::compare::{FidelityRow, FidelityStudy};

/// Every file name the study writes.
pub fn names() -> Vec<String> {
    [
        "fidelity.json",
        "fidelity.csv",
        "fidelity.svg",
        "fidelity.md",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

fn label(r: &FidelityRow) -> String {
    match r.strategy {
        "plain" => format!("plain DTS in model No. {}", r.model),
        "transfer" => format!("transfer from model No. {}", r.model),
        _ => format!("multi-fidelity via model No. {}", r.model),
    }
}

/// The plain row (the reference of the ratios).
fn plain(s: &FidelityStudy) -> Option<&FidelityRow> {
    s.rows.iter().find(|r| r.strategy == "plain")
}

/// `a / b` in percent.
fn share(a: f64, b: f64) -> f64 {
    100.0 * a / b
}

/// The Markdown report; `command` made it.
pub fn markdown(s: &FidelityStudy, command: &str) -> String {
    let mut m = String::new();
    let objective = s.rows.first().map_or("paper", |r| r.objective);
    let _ = writeln!(
        m,
        "# Multi-fidelity optimization against plain DTS (the {objective} objective)\n"
    );
    let _ = writeln!(
        m,
        "Made by `{command}`: seeds {}; plain DTS and each cheap search {} evaluations, \
         the multi-fidelity strategy {} model-No.-1 evaluations (transfer and refinement). \
         Improvement is model No. 1's over its baseline; CPU time is the process's \
         ({}), mean per seed.\n",
        s.seeds
            .iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(", "),
        s.budget,
        s.fidelity_budget,
        if s.wall_time {
            "wall time: the CPU time could not be read"
        } else {
            "user + system, every thread"
        }
    );
    if objective == "two-duty" {
        let _ = writeln!(
            m,
            "The two-duty objective: the run-up's improvement with neither the idle nor \
             the road duty worse than the baseline's and the static travel kept, all in \
             model No. 1 (`docs/model.md` §20–21). A design that does not meet them there \
             improves nothing (0 %: the baseline is kept) and is counted under *failed*.\n"
        );
    }
    let p = plain(s);
    let _ = writeln!(
        m,
        "| strategy | model | seeds | failed | mean improvement (%) | worst improvement (%) | mean CPU (s) | share of plain's mean improvement (%) | share of plain's CPU (%) |"
    );
    let _ = writeln!(m, "|---|---|---|---|---|---|---|---|---|");
    for r in &s.rows {
        let (qi, qc) = p.map_or((f64::NAN, f64::NAN), |p| {
            (
                share(r.mean_improvement_percent, p.mean_improvement_percent),
                share(r.mean_cpu_s, p.mean_cpu_s),
            )
        });
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} | {:.2} | {:.2} | {:.1} | {:.2} | {:.1} |",
            r.strategy,
            r.model,
            r.seeds,
            r.failed_seeds,
            r.mean_improvement_percent,
            r.worst_improvement_percent,
            r.mean_cpu_s,
            qi,
            qc
        );
    }
    if let Some(p) = p {
        let _ = writeln!(
            m,
            "\nTargets: the multi-fidelity strategy reaches ≥ 99 % of plain DTS's mean \
             improvement at ≤ 30 % of its CPU time, its worst seed no worse than plain's \
             ({:.2} %).\n",
            p.worst_improvement_percent
        );
        for r in s.rows.iter().filter(|r| r.strategy == "multi-fidelity") {
            let qi = share(r.mean_improvement_percent, p.mean_improvement_percent);
            let qc = share(r.mean_cpu_s, p.mean_cpu_s);
            let yes = |b: bool| if b { "met" } else { "not met" };
            let _ = writeln!(
                m,
                "- via model No. {}: improvement {:.2} % of plain's ({}), CPU {:.1} % of plain's ({}), worst seed {:.2} % against {:.2} % ({})",
                r.model,
                qi,
                yes(qi >= 99.0),
                qc,
                yes(qc <= 30.0),
                r.worst_improvement_percent,
                p.worst_improvement_percent,
                yes(r.worst_improvement_percent >= p.worst_improvement_percent)
            );
        }
    }
    let _ = writeln!(m, "\n## Every run\n");
    let _ = writeln!(
        m,
        "| strategy | model | seed | meets the problem | improvement (%) | CPU (s) | model-No.-1 evaluations | cheap-model evaluations |"
    );
    let _ = writeln!(m, "|---|---|---|---|---|---|---|---|");
    for r in &s.runs {
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} | {:.2} | {:.1} | {} | {} |",
            r.strategy,
            r.model,
            r.seed,
            if r.meets_problem { "yes" } else { "**no**" },
            r.improvement_percent,
            r.cpu_s,
            r.model1_evaluations,
            r.cheap_evaluations
        );
    }
    m
}

/// The table as CSV, units in the header.
pub fn csv(s: &FidelityStudy) -> Result<Vec<u8>, HemoptError> {
    csv_records(
        &[
            "strategy",
            "model",
            "objective",
            "seeds",
            "mean_improvement_percent",
            "worst_improvement_percent",
            "mean_cpu_s",
            "failed_seeds",
        ],
        s.rows.iter().map(|r| {
            vec![
                r.strategy.to_string(),
                r.model.to_string(),
                r.objective.to_string(),
                r.seeds.to_string(),
                field(r.mean_improvement_percent),
                field(r.worst_improvement_percent),
                field(r.mean_cpu_s),
                r.failed_seeds.to_string(),
            ]
        }),
    )
}

/// Model No. 1's improvement (mean and worst seed) against the mean CPU time.
pub fn svg(s: &FidelityStudy) -> Result<String, HemoptError> {
    // One colour per strategy: the mean filled, the worst seed hollow.
    let mut series: Vec<Series> = Vec::new();
    for (k, r) in s.rows.iter().enumerate() {
        series.push(
            Series::highlight(
                format!("{}: mean", label(r)),
                vec![(r.mean_cpu_s, r.mean_improvement_percent)],
            )
            .color(k),
        );
        series.push(
            Series::marks(
                format!("{}: worst seed", label(r)),
                vec![(r.mean_cpu_s, r.worst_improvement_percent)],
            )
            .color(k),
        );
    }
    let all_positive = s.rows.iter().all(|r| r.mean_cpu_s > 0.0);
    render_svg(&[Panel {
        title: "Model No. 1's improvement against the cost".into(),
        x_label: "mean CPU time per seed (s)".into(),
        y_label: "improvement in model No. 1 (%)".into(),
        log_x: all_positive,
        series,
    }])
}

/// The four files; `command` made them.
pub fn files(s: &FidelityStudy, command: &str) -> Result<FileSet, HemoptError> {
    let json = serde_json::to_string_pretty(&json!({ "rows": s.rows })).map_err(|e| {
        HemoptError::Output {
            path: "fidelity.json".into(),
            message: e.to_string(),
        }
    })?;
    Ok(vec![
        ("fidelity.json".into(), json.into_bytes()),
        ("fidelity.csv".into(), csv(s)?),
        ("fidelity.svg".into(), svg(s)?.into_bytes()),
        ("fidelity.md".into(), markdown(s, command).into_bytes()),
    ])
}
