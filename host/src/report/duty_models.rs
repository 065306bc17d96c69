//! The paper's question under every duty, as `hemopt study duty` writes it:
//! `models.csv` (one row per model and problem) and the section of `report.md`.

use std::fmt::Write as _;

use crate::config::DesignSpace;
use crate::error::HemoptError;
use crate::output::sink::field;
use crate::report::csv::csv_records;
use crate::study::duty::DutyDesign;
use crate::study::duty_models::ModelOutcome;

/// The three improvements of a design (%), NaN for none.
fn improvements(d: &Option<DutyDesign>) -> [f64; 3] {
    d.as_ref()
        .map_or([f64::NAN; 3], DutyDesign::improvements_percent)
}

/// `models.csv`.
pub fn csv(space: &DesignSpace, rows: &[ModelOutcome]) -> Result<Vec<u8>, HemoptError> {
    let mut header: Vec<String> = vec!["model".into(), "problem".into()];
    header.extend(space.variables().iter().map(|v| v.spec.name.to_string()));
    header.extend(
        [
            "own_runup_improvement_percent",
            "own_idle_improvement_percent",
            "own_road_improvement_percent",
            "runup_improvement_percent",
            "idle_improvement_percent",
            "road_improvement_percent",
            "meets_problem_in_model_1",
            "share_of_model_1_percent",
            "best_optimum_runup_improvement_percent",
            "best_optimum_meets_problem_in_model_1",
            "local_optima",
            "evaluations",
        ]
        .map(String::from),
    );
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let n = space.len();
    let records = rows.iter().map(|r| {
        let mut rec = vec![r.model.to_string(), r.problem.to_string()];
        match &r.own {
            Some(d) => rec.extend(d.ratios.iter().map(|&v| field(v))),
            None => rec.extend(std::iter::repeat_n(String::new(), n)),
        }
        rec.extend(improvements(&r.own).map(field));
        rec.extend(improvements(&r.in_full).map(field));
        rec.push(r.meets_problem_in_full.to_string());
        rec.push(field(r.share_of_full_percent));
        rec.push(field(improvements(&r.best_optimum_in_full)[0]));
        rec.push(r.best_optimum_meets_problem_in_full.to_string());
        rec.push(r.local_optima.to_string());
        rec.push(r.evaluations.to_string());
        rec
    });
    csv_records(&hdr, records)
}

/// Whether a simplified model serves on its problem, from the figures the
/// report prints: its own improvement, whether its design meets the problem
/// in model No. 1, and its share of model No. 1's improvement (≥ 90 %).
pub fn verdict(r: &ModelOutcome) -> String {
    let own = improvements(&r.own)[0];
    let share = r.share_of_full_percent;
    if r.own.is_none() {
        "fails: it found no design that meets the problem in its own terms".into()
    } else if own.is_nan() || own <= 0.0 {
        format!(
            "has nothing to give: its best design improves its own run-up by {own:.1} %, no better than its baseline"
        )
    } else if !r.meets_problem_in_full {
        "fails: its design does not meet the problem in model No. 1".into()
    } else if share.is_nan() || share.is_infinite() {
        "cannot be judged: model No. 1 found no improvement of its own on this problem".into()
    } else if share >= 90.0 {
        format!("serves ({share:.1} % of model No. 1's run-up improvement)")
    } else {
        format!("falls short ({share:.1} % of model No. 1's run-up improvement)")
    }
}

fn triple(d: &Option<DutyDesign>) -> String {
    match d {
        Some(_) => {
            let [r, i, o] = improvements(d);
            format!("{r:.1} / {i:.1} / {o:.1}")
        }
        None => "no feasible design".into(),
    }
}

/// The section of `report.md`.
pub fn markdown(rows: &[ModelOutcome]) -> String {
    let mut m = String::new();
    let _ = writeln!(m, "## The paper's question under every duty\n");
    let _ = writeln!(
        m,
        "Each model is optimized in its own terms — its run-up objective; its idle \
         measure (model No. 1: the seat's W_k RMS; models No. 2 and No. 3: the W_k RMS of \
         the force they transmit at idle); its road shake, models No. 2 and No. 3 on the \
         base that model No. 1's body gives them on the road — as ratios to its own \
         baseline, on two problems: **paper**, the run-up alone; **two-duty**, the run-up \
         with neither low-speed ratio above 1 (no low-speed duty worse than the \
         baseline's). Its design is then put into model No. 1, as in Table I. Improvements \
         are run-up / idle / road (%); the share is the design's run-up improvement in \
         model No. 1 over model No. 1's own optimum's on the same problem.\n"
    );
    let _ = writeln!(
        m,
        "| problem | model searched | its design (ratios) | in its own model (%) | in model No. 1 (%) | meets the problem in No. 1 | share of No. 1's improvement (%) | best of its local optima in No. 1: run-up (%), meets |"
    );
    let _ = writeln!(m, "|---|---|---|---|---|---|---|---|");
    for r in rows {
        let design = r.own.as_ref().map_or("—".into(), |d| {
            d.ratios
                .iter()
                .map(|v| format!("{v:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        });
        let _ = writeln!(
            m,
            "| {} | No. {} | {design} | {} | {} | {} | {:.1} | {:.1}, {} |",
            r.problem,
            r.model,
            triple(&r.own),
            triple(&r.in_full),
            if r.meets_problem_in_full {
                "yes"
            } else {
                "**no**"
            },
            r.share_of_full_percent,
            improvements(&r.best_optimum_in_full)[0],
            if r.best_optimum_meets_problem_in_full {
                "yes"
            } else {
                "no"
            },
        );
    }
    let _ = writeln!(m);
    for r in rows.iter().filter(|r| r.model != 1) {
        let _ = writeln!(m, "- {}: model No. {} {}.", r.problem, r.model, verdict(r));
    }
    let _ = writeln!(m);
    m
}
