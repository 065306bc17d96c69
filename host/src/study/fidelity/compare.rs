//! `hemopt study fidelity`, the computing: over several seeds, plain DTS in
//! model No. 1, the transfer of each cheap model's optimum (DTS on model No. 2
//! or 3, its global optimum put into model No. 1) and the multi-fidelity
//! strategy through each cheap model; model No. 1's improvement against the
//! process CPU time of each.
//!
//! The strategies run one after the other (each evaluating its batches on the
//! thread pool), so the process CPU time of a stage is that stage's alone. The
//! transfer and the multi-fidelity strategy through the same cheap model share
//! the cheap search and the transfer of its global optimum: the transfer's cost
//! is those two stages, the strategy's all of its stages.

use serde::Serialize;

use super::{cheap_search, finish, transfer_global, FidelityOptions};
use crate::config::Config;
use crate::cpu_time::CpuClock;
use crate::error::HemoptError;
use crate::models::ModelKind;
use crate::plan::Plan;
use crate::progress::Progress;
use crate::study::{optimize, ObjectiveKind};

/// Settings of the study.
#[derive(Debug, Clone)]
pub struct FidelityStudySettings {
    /// What is minimized.
    pub objective: ObjectiveKind,
    /// Seeds `first_seed`, `first_seed + 1`, …: how many.
    pub seeds: u64,
    /// The first seed.
    pub first_seed: u64,
    /// Where the stage notes and bars go.
    pub progress: Progress,
}

/// One strategy's run with one seed.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SeedRun {
    /// `"plain"`, `"transfer"` or `"multi-fidelity"`.
    pub strategy: &'static str,
    /// The model searched (plain, transfer) or the cheap model used.
    pub model: u8,
    /// The seed.
    pub seed: u64,
    /// Improvement of the design in model No. 1 (%; 0 for a design that does
    /// not meet the objective's constraints there).
    pub improvement_percent: f64,
    /// Whether the design meets the objective's constraints in model No. 1
    /// (always, on the paper's objective).
    pub meets_problem: bool,
    /// Process CPU time (s).
    pub cpu_s: f64,
    /// Model-No.-1 search evaluations.
    pub model1_evaluations: u64,
    /// Search evaluations in the cheap model (0 for plain DTS).
    pub cheap_evaluations: u64,
}

/// One row of `fidelity.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FidelityRow {
    /// `"plain"`, `"transfer"` or `"multi-fidelity"`.
    pub strategy: &'static str,
    /// The model searched (plain, transfer) or the cheap model used.
    pub model: u8,
    /// The objective's name.
    pub objective: &'static str,
    /// Seeds averaged.
    pub seeds: usize,
    /// Mean over the seeds of model No. 1's improvement (%).
    pub mean_improvement_percent: f64,
    /// The smallest of them (%).
    pub worst_improvement_percent: f64,
    /// Mean process CPU time per seed (s).
    pub mean_cpu_s: f64,
    /// Seeds whose design does not meet the objective's constraints in model
    /// No. 1 (counted at 0 % in the mean and the worst). In `fidelity.csv` and
    /// `fidelity.md`; `fidelity.json` keeps its rows' contracted keys.
    #[serde(skip)]
    pub failed_seeds: usize,
}

/// The whole study.
#[derive(Debug, Clone, Serialize)]
pub struct FidelityStudy {
    /// The table, one row per strategy and model.
    pub rows: Vec<FidelityRow>,
    /// Every run.
    pub runs: Vec<SeedRun>,
    /// Budget of plain DTS and of each cheap search (evaluations).
    pub budget: u64,
    /// Model-No.-1 budget of the multi-fidelity strategy (evaluations).
    pub fidelity_budget: u64,
    /// The seeds used.
    pub seeds: Vec<u64>,
    /// CPU times are wall times (the process CPU time could not be read).
    pub wall_time: bool,
}

/// The rows' order: plain, then transfer and multi-fidelity through No. 2, 3.
const ROWS: [(&str, u8); 5] = [
    ("plain", 1),
    ("transfer", 2),
    ("transfer", 3),
    ("multi-fidelity", 2),
    ("multi-fidelity", 3),
];

/// Run the study on `cfg` (already `--quick` where asked).
pub fn fidelity_study(
    cfg: &Config,
    s: &FidelityStudySettings,
) -> Result<FidelityStudy, HemoptError> {
    cfg.design_space()?.check_box(&cfg.hem)?;
    let budget = cfg.reproduce.budget;
    let seeds: Vec<u64> = (0..s.seeds)
        .map(|k| s.first_seed.saturating_add(k))
        .collect();
    let mut runs = Vec::new();
    let wall_time = CpuClock::start().is_wall();
    // The plans (the baselines' references, shared by every seed) are built
    // once; a seed's CPU time is its searches' and transfers' own.
    let full = Plan::new(cfg, ModelKind::Full, s.objective)?;
    let cheap = [ModelKind::Powertrain, ModelKind::Single]
        .map(|via| Plan::new_through(cfg, via, s.objective, full.road(), &|e| e()));
    let [p2, p3] = cheap;
    let cheap = [p2?, p3?];
    for (k, &seed) in seeds.iter().enumerate() {
        let note = |what: &str| {
            s.progress.note(&format!(
                "study fidelity: seed {seed} ({} of {}), {what}",
                k + 1,
                seeds.len()
            ))
        };
        note("plain DTS in model No. 1");
        let clock = CpuClock::start();
        let bar = s
            .progress
            .optimization(1, budget, s.objective.unit(ModelKind::Full));
        let plain = optimize(&full, budget, seed, &bar, &|e| e())?;
        drop(bar);
        runs.push(SeedRun {
            strategy: "plain",
            model: 1,
            seed,
            improvement_percent: plain.global.improvement_percent,
            meets_problem: s.objective.meets(plain.global.objective),
            cpu_s: clock.seconds(),
            model1_evaluations: plain.evaluations,
            cheap_evaluations: 0,
        });
        for cheap_plan in &cheap {
            let via = cheap_plan.kind();
            note(&format!("through model No. {}", via.number()));
            let mut o = FidelityOptions::new(cfg, via, seed);
            o.objective = s.objective;
            let (cheap, c1) = cheap_search(cheap_plan, &o, &s.progress)?;
            let (g, c2) = transfer_global(&full, &o, &cheap)?;
            runs.push(SeedRun {
                strategy: "transfer",
                model: via.number(),
                seed,
                improvement_percent: g.improvement_percent,
                meets_problem: s.objective.meets(g.objective),
                cpu_s: c1.cpu_s + c2.cpu_s,
                model1_evaluations: c2.evaluations,
                cheap_evaluations: c1.evaluations,
            });
            let r = finish(&full, &o, cheap, g, vec![c1, c2], &s.progress)?;
            let per = |m: u8| {
                r.run
                    .evaluations_per_model
                    .iter()
                    .filter(|e| e.model == m)
                    .map(|e| e.evaluations)
                    .sum()
            };
            runs.push(SeedRun {
                strategy: "multi-fidelity",
                model: via.number(),
                seed,
                improvement_percent: r.result.global.improvement_percent,
                meets_problem: s.objective.meets(r.result.global.objective),
                cpu_s: r.run.cpu_s,
                model1_evaluations: per(1),
                cheap_evaluations: per(via.number()),
            });
        }
    }
    let rows = ROWS
        .iter()
        .map(|&(strategy, model)| {
            let mine: Vec<&SeedRun> = runs
                .iter()
                .filter(|r| r.strategy == strategy && r.model == model)
                .collect();
            let n = mine.len().max(1) as f64;
            FidelityRow {
                strategy,
                model,
                objective: s.objective.name(),
                seeds: mine.len(),
                mean_improvement_percent: mine.iter().map(|r| r.improvement_percent).sum::<f64>()
                    / n,
                worst_improvement_percent: mine
                    .iter()
                    .map(|r| r.improvement_percent)
                    .fold(f64::INFINITY, f64::min),
                mean_cpu_s: mine.iter().map(|r| r.cpu_s).sum::<f64>() / n,
                failed_seeds: mine.iter().filter(|r| !r.meets_problem).count(),
            }
        })
        .collect();
    Ok(FidelityStudy {
        rows,
        runs,
        budget,
        fidelity_budget: super::default_budget(cfg),
        seeds,
        wall_time,
    })
}
