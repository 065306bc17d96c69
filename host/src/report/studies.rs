//! What the study commands print once their folder is published: a typed
//! summary of each study (`--json` serializes it) and its text for people —
//! `study params`, `study duty`, `study fidelity` and `reproduce`.

use std::fmt::Write as _;

use serde::Serialize;

use crate::cpu_time::WorkFigures;
use crate::plan::{DutyBaseline, DutyDesign};
use crate::reproduce::{Reproduction, Table1};
use crate::study::duty::{DutyStudy, SubProblem};
use crate::study::duty_models::ModelOutcome;
use crate::study::fidelity::compare::{FidelityRow, FidelityStudy};
use crate::study::{Infeasible, Influence, StudyCurve, StudyOutcome};

/// `hemopt study params`.
#[derive(Debug, Serialize)]
pub struct ParamsSummary<'a> {
    /// The folder written.
    pub out: String,
    /// The parameters by influence, largest first.
    pub ranking: &'a [Influence],
    /// The curves of Fig. 3.
    pub curves: &'a [StudyCurve],
    /// The variations the mount cannot take.
    pub infeasible: &'a [Infeasible],
    /// The estimated and the measured work.
    pub work: WorkFigures,
}

impl<'a> ParamsSummary<'a> {
    /// The summary of `o`, written to `out`.
    pub fn of(o: &'a StudyOutcome, out: &std::path::Path, work: WorkFigures) -> Self {
        ParamsSummary {
            out: out.display().to_string(),
            ranking: &o.ranking,
            curves: &o.curves,
            infeasible: &o.infeasible,
            work,
        }
    }

    /// For people.
    pub fn text(&self) -> String {
        let mut s = String::new();
        for i in self.infeasible {
            let _ = writeln!(s, "left out: {} x{}: {}", i.parameter, i.factor, i.reason);
        }
        let _ = writeln!(
            s,
            "parameter ranking (influence on the steady-state peak seat acceleration):"
        );
        for (k, r) in self.ranking.iter().enumerate() {
            let _ = writeln!(s, "  {:>2}. {:<4} {:.3}", k + 1, r.parameter, r.influence);
        }
        let _ = writeln!(
            s,
            "wrote fig3-*.svg, fig3.csv, fig3-ranking.csv to {} ({})",
            self.out,
            work_text(&self.work)
        );
        s
    }
}

/// A named design of the duty study in its three improvements.
#[derive(Debug, Serialize)]
pub struct DutyRow {
    /// Ratios, in the order of `[design] variables`.
    pub ratios: Vec<f64>,
    /// Run-up improvement (%).
    pub runup_improvement_percent: f64,
    /// Idle improvement (%).
    pub idle_improvement_percent: f64,
    /// Road improvement (%).
    pub road_improvement_percent: f64,
    /// The largest static mount deflection (mm).
    pub static_deflection_mm: f64,
}

impl DutyRow {
    fn of(d: &DutyDesign) -> Self {
        let [r, i, o] = d.improvements_percent();
        DutyRow {
            ratios: d.ratios.clone(),
            runup_improvement_percent: r,
            idle_improvement_percent: i,
            road_improvement_percent: o,
            static_deflection_mm: d.static_deflection_mm,
        }
    }
}

/// `hemopt study duty`.
#[derive(Debug, Serialize)]
pub struct DutySummary<'a> {
    /// The folder written.
    pub out: String,
    /// The baseline's references.
    pub baseline: DutyBaseline,
    /// The knee of the front.
    pub knee: Option<DutyRow>,
    /// The paper-style optimum.
    pub paper: Option<DutyRow>,
    /// The front, in the order of the run-up ratio.
    pub front: Vec<DutyRow>,
    /// The ε-constraint sub-problems.
    pub sub_problems: &'a [SubProblem],
    /// Designs simulated in model No. 1.
    pub simulated: u64,
    /// Each model's answer to the paper's question.
    pub models: &'a [ModelOutcome],
    /// The estimated and the measured work.
    pub work: WorkFigures,
}

impl<'a> DutySummary<'a> {
    /// The summary of `s`, written to `out`.
    pub fn of(s: &'a DutyStudy, out: &std::path::Path, work: WorkFigures) -> Self {
        let row = |i: Option<usize>| i.and_then(|i| s.designs.get(i)).map(DutyRow::of);
        DutySummary {
            out: out.display().to_string(),
            baseline: s.baseline,
            knee: row(s.knee),
            paper: row(s.paper),
            front: s.front.iter().filter_map(|&i| row(Some(i))).collect(),
            sub_problems: &s.sub_problems,
            simulated: s.simulated,
            models: &s.models,
            work,
        }
    }

    /// For people.
    pub fn text(&self) -> String {
        let mut s = String::new();
        for (name, r) in [
            ("paper-style optimum:", &self.paper),
            ("knee of the front:", &self.knee),
        ] {
            if let Some(d) = r {
                let ratios: Vec<String> = d.ratios.iter().map(|v| format!("{v:.3}")).collect();
                let _ = writeln!(
                    s,
                    "{name:<28} run-up {:>6.1} %  idle {:>6.1} %  road {:>6.1} %  (ratios {})",
                    d.runup_improvement_percent,
                    d.idle_improvement_percent,
                    d.road_improvement_percent,
                    ratios.join(", ")
                );
            }
        }
        for r in self.models.iter().filter(|r| r.model != 1) {
            let _ = writeln!(
                s,
                "model No. {} on the {} problem {}",
                r.model,
                r.problem,
                super::duty_models::verdict(r)
            );
        }
        let _ = writeln!(
            s,
            "{} designs on the front of {} simulated in model No. 1; wrote {} to {} ({})",
            self.front.len(),
            self.simulated,
            super::duty::names().join(", "),
            self.out,
            work_text(&self.work)
        );
        s
    }
}

/// `hemopt study fidelity`.
#[derive(Debug, Serialize)]
pub struct FidelitySummary<'a> {
    /// The folder written.
    pub out: String,
    /// The table.
    pub rows: &'a [FidelityRow],
    /// The seeds used.
    pub seeds: &'a [u64],
    /// The estimated and the measured work.
    pub work: WorkFigures,
}

impl<'a> FidelitySummary<'a> {
    /// The summary of `s`, written to `out`.
    pub fn of(s: &'a FidelityStudy, out: &std::path::Path, work: WorkFigures) -> Self {
        FidelitySummary {
            out: out.display().to_string(),
            rows: &s.rows,
            seeds: &s.seeds,
            work,
        }
    }

    /// For people.
    pub fn text(&self) -> String {
        let mut s =
            String::from("strategy        model  mean improvement (%)  worst (%)  mean CPU (s)\n");
        for r in self.rows {
            let _ = writeln!(
                s,
                "{:<15} {:>5}  {:>20.2}  {:>9.2}  {:>12.1}",
                r.strategy,
                r.model,
                r.mean_improvement_percent,
                r.worst_improvement_percent,
                r.mean_cpu_s
            );
        }
        let _ = writeln!(
            s,
            "wrote fidelity.json, fidelity.csv, fidelity.svg and fidelity.md to {} ({})",
            self.out,
            work_text(&self.work)
        );
        s
    }
}

/// Per-stage figures (s) by stage name, in the order of
/// [`Reproduction::stage_seconds`].
#[derive(Debug, Serialize)]
pub struct StageSeconds {
    /// The parameter study of Fig. 3.
    pub parameter_study: f64,
    /// The three optimizations.
    pub optimizations: f64,
    /// The designs of models No. 2 and No. 3 put into model No. 1.
    pub transfer: f64,
    /// The run-ups of Fig. 4.
    pub fig4: f64,
}

impl StageSeconds {
    fn of(v: [f64; 4]) -> Self {
        StageSeconds {
            parameter_study: v[0],
            optimizations: v[1],
            transfer: v[2],
            fig4: v[3],
        }
    }
}

/// `hemopt reproduce`.
#[derive(Debug, Serialize)]
pub struct ReproduceSummary<'a> {
    /// The folder written.
    pub out: String,
    /// Table I.
    pub table1: &'a Table1,
    /// Fig. 3's ranking.
    pub ranking: &'a [Influence],
    /// Seed.
    pub seed: u64,
    /// Whether `--quick` settings were used.
    pub quick: bool,
    /// Wall time (s).
    pub seconds: f64,
    /// CPU time of the whole run (s).
    pub cpu_seconds: f64,
    /// Wall time of each stage (s; the stages overlap).
    pub stage_seconds: StageSeconds,
    /// CPU time of each stage's evaluations (s).
    pub stage_cpu_seconds: StageSeconds,
    /// The estimated and the measured work.
    pub work: WorkFigures,
}

impl<'a> ReproduceSummary<'a> {
    /// The summary of `r`, written to `out`.
    pub fn of(r: &'a Reproduction, out: &std::path::Path, work: WorkFigures) -> Self {
        ReproduceSummary {
            out: out.display().to_string(),
            table1: &r.table1,
            ranking: &r.ranking,
            seed: r.seed,
            quick: r.quick,
            seconds: r.seconds,
            cpu_seconds: r.cpu_seconds,
            stage_seconds: StageSeconds::of(r.stage_seconds),
            stage_cpu_seconds: StageSeconds::of(r.stage_cpu_seconds),
            work,
        }
    }

    /// For people.
    pub fn text(&self) -> String {
        let mut s = format!(
            "wrote Table I, Fig. 3, Fig. 4 and report.md to {} in {:.0} s ({})\n",
            self.out,
            self.seconds,
            work_text(&self.work)
        );
        let c = &self.stage_cpu_seconds;
        let _ = writeln!(
            s,
            "  CPU time by stage: parameter study {:.1} s, optimizations {:.1} s, \
             transfer to model No. 1 {:.1} s, Fig. 4 {:.1} s",
            c.parameter_study, c.optimizations, c.transfer, c.fig4
        );
        let _ = writeln!(
            s,
            "  model point: ratios {}; improvement in its own model, in model No. 1",
            self.table1.symbols.join(",")
        );
        for row in &self.table1.rows {
            let _ = writeln!(
                s,
                "  model {} {:>2}: {}; {:.2} %, {:.2} %",
                row.model,
                row.point,
                crate::models::format_ratios(&row.ratios),
                row.improvement_own_percent,
                row.improvement_reference_percent
            );
        }
        s
    }
}

/// `12.3 s of CPU time, estimated 15 s`.
pub fn work_text(w: &WorkFigures) -> String {
    format!(
        "{:.1} s of CPU time, estimated {} s",
        w.cpu_s,
        crate::error::num(crate::work::two_digits(w.estimated_cpu_s))
    )
}
