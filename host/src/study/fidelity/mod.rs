//! Multi-fidelity optimization: the full vehicle's optimum at the simple
//! model's price (`docs/multifidelity.md`).
//!
//! 1. **Cheap search**: DTS on the cheap model (No. 2 or 3) with its own
//!    budget (`reproduce.budget`), as `hemopt optimize` runs it.
//! 2. **Transfer**: its global optimum, then up to `reproduce.local_points` of
//!    its distinct local optima (eq. (32)), evaluated in model No. 1, as Table I
//!    puts them there.
//! 3. **Refinement**: the core's DTS in model No. 1, started from the best
//!    transferred design ([`hemopt_core::dts::Dts::starting_at`]) over a box of
//!    half-width [`REFINE_RADIUS`] of each variable's range round it (within the
//!    design box): one main iteration of [`REFINE_EXPLORATION_STEPS`]
//!    exploration steps, then Nelder–Mead from its best point, with what is left
//!    of the model-No.-1 budget.
//!
//! The budget of a run (`--budget`) is the model-No.-1 evaluations of stages 2
//! and 3 together; the cheap search's are counted apart. Each stage's cost is the
//! process CPU time ([`crate::cpu_time`]) it took, its baseline evaluation
//! included. [`compare`] runs the strategy against plain DTS and the transfer.

pub mod compare;

use serde::Serialize;

use super::{optimize, transferred_value, DesignResult, ObjectiveKind, OptimizeReport};
use crate::config::Config;
use crate::cpu_time::CpuClock;
use crate::error::HemoptError;
use crate::models::ModelKind;
use crate::plan::Plan;
use crate::progress::{Bar, Progress};
use crate::search::{search, Problem, SearchOptions, Strategy};

/// Half-width of the refinement's box, as a fraction of each design variable's
/// range (`upper − lower`): wide enough to hold model No. 1's optimum, which
/// lies about a fifth of a range from model No. 3's in R_i and C_b (the
/// measurements behind the choice are in `docs/multifidelity.md`).
pub const REFINE_RADIUS: f64 = 0.5;

/// The default model-No.-1 budget is `reproduce.budget` divided by this, rounded
/// up (50 at the default 300).
pub const BUDGET_DIVISOR: u64 = 6;

/// Exploration steps of the refinement's one main iteration (the rest of its
/// budget goes to Nelder–Mead from its best point).
pub const REFINE_EXPLORATION_STEPS: u32 = 5;

/// The default model-No.-1 budget of `cfg`.
pub fn default_budget(cfg: &Config) -> u64 {
    cfg.reproduce.budget.div_ceil(BUDGET_DIVISOR).max(1)
}

/// Settings of one multi-fidelity run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FidelityOptions {
    /// What is minimized.
    pub objective: ObjectiveKind,
    /// The cheap model (No. 2 or 3).
    pub via: ModelKind,
    /// Evaluations of the cheap search.
    pub cheap_budget: u64,
    /// Model-No.-1 evaluations: transfer and refinement together.
    pub budget: u64,
    /// Seed of both searches.
    pub seed: u64,
}

impl FidelityOptions {
    /// The defaults of `cfg` through `via`.
    pub fn new(cfg: &Config, via: ModelKind, seed: u64) -> Self {
        FidelityOptions {
            objective: ObjectiveKind::Paper,
            via,
            cheap_budget: cfg.reproduce.budget,
            budget: default_budget(cfg),
            seed,
        }
    }
}

/// The cost of one stage.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct StageCost {
    /// `"cheap search"`, `"transfer of the global optimum"`, `"transfer of the
    /// local optima"` or `"refinement"`.
    pub stage: &'static str,
    /// The model it evaluated.
    pub model: u8,
    /// Search evaluations it made (its baseline evaluation not counted).
    pub evaluations: u64,
    /// Process CPU time (s), its baseline evaluation included.
    pub cpu_s: f64,
}

/// Evaluations made in one model.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ModelEvaluations {
    /// Model number.
    pub model: u8,
    /// Search evaluations.
    pub evaluations: u64,
}

/// The outcome of a multi-fidelity run.
#[derive(Debug, Clone, Serialize)]
pub struct FidelityReport {
    /// The optimum in model No. 1, as `hemopt optimize` reports one; its
    /// `evaluations` are every search evaluation in either model.
    #[serde(flatten)]
    pub result: OptimizeReport,
    /// How it was reached.
    #[serde(flatten)]
    pub run: FidelityRun,
}

/// The stages of a multi-fidelity run.
#[derive(Debug, Clone, Serialize)]
pub struct FidelityRun {
    /// `"multi-fidelity"`.
    pub strategy: &'static str,
    /// The objective's name.
    pub objective: &'static str,
    /// The cheap model.
    pub via: u8,
    /// Evaluations allowed to the cheap search.
    pub cheap_budget: u64,
    /// Model-No.-1 evaluations allowed (transfer and refinement).
    pub budget: u64,
    /// Search evaluations per model, cheap model first.
    pub evaluations_per_model: Vec<ModelEvaluations>,
    /// Each stage's evaluations and CPU time, in order.
    pub stages: Vec<StageCost>,
    /// CPU time of all stages (s).
    pub cpu_s: f64,
    /// The cheap search's global optimum, in the cheap model.
    pub cheap_global: DesignResult,
    /// The transferred designs in model No. 1, in the order evaluated (the cheap
    /// global optimum first).
    pub transferred: Vec<DesignResult>,
}

/// Stage 1: DTS on the cheap model's `plan`, with its cost.
pub fn cheap_search(
    plan: &Plan,
    o: &FidelityOptions,
    progress: &Progress,
) -> Result<(OptimizeReport, StageCost), HemoptError> {
    let clock = CpuClock::start();
    let bar = progress.optimization(o.via.number(), o.cheap_budget, o.objective.unit(o.via));
    let r = optimize(plan, o.cheap_budget, o.seed, &bar, &|e| e())?;
    drop(bar);
    let cost = StageCost {
        stage: "cheap search",
        model: o.via.number(),
        evaluations: r.evaluations,
        cpu_s: clock.seconds(),
    };
    Ok((r, cost))
}

/// Stage 2 begun: the cheap global optimum put into model No. 1's `plan` — the
/// paper's transfer, with its cost.
pub fn transfer_global(
    plan: &Plan,
    o: &FidelityOptions,
    cheap: &OptimizeReport,
) -> Result<(DesignResult, StageCost), HemoptError> {
    let clock = CpuClock::start();
    let base = plan.baseline_value();
    let j = transferred_value(plan, cheap.model, &cheap.global.ratios)?;
    let g = DesignResult {
        design: None,
        ratios: cheap.global.ratios.clone(),
        objective: j,
        improvement_percent: o.objective.improvement_percent(base, j),
    };
    let cost = StageCost {
        stage: "transfer of the global optimum",
        model: 1,
        evaluations: 1,
        cpu_s: clock.seconds(),
    };
    Ok((g, cost))
}

/// The whole strategy.
pub fn multi_fidelity(
    cfg: &Config,
    o: &FidelityOptions,
    progress: &Progress,
) -> Result<FidelityReport, HemoptError> {
    // Each stage's cost holds the references of its plan.
    let clock = CpuClock::start();
    let cheap_plan = Plan::new(cfg, o.via, o.objective)?;
    let cheap_refs = clock.seconds();
    let (cheap, mut c1) = cheap_search(&cheap_plan, o, progress)?;
    c1.cpu_s += cheap_refs;
    let clock = CpuClock::start();
    let plan = Plan::new(cfg, ModelKind::Full, o.objective)?;
    let refs = clock.seconds();
    let (g, mut c2) = transfer_global(&plan, o, &cheap)?;
    c2.cpu_s += refs;
    finish(&plan, o, cheap, g, vec![c1, c2], progress)
}

/// Stages 2 (the local optima) and 3 in model No. 1's `plan`, after
/// [`cheap_search`] and [`transfer_global`] (whose costs are `costs`).
pub fn finish(
    plan: &Plan,
    o: &FidelityOptions,
    cheap: OptimizeReport,
    global: DesignResult,
    mut costs: Vec<StageCost>,
    progress: &Progress,
) -> Result<FidelityReport, HemoptError> {
    use rayon::prelude::*;
    let cfg = plan.cfg();
    let base = plan.baseline_value();
    let bar = progress.optimization(1, o.budget, o.objective.unit(ModelKind::Full));
    bar.baseline(base);
    bar.evaluated(1, global.objective);
    // Stage 2: the local optima, as many as Table I takes and the budget allows.
    let clock = CpuClock::start();
    let room = usize::try_from(o.budget.saturating_sub(1)).unwrap_or(usize::MAX);
    let locals: Vec<&DesignResult> = cheap
        .local_optima
        .iter()
        .filter(|l| l.ratios != cheap.global.ratios)
        .take(cfg.reproduce.local_points.min(room))
        .collect();
    let values: Vec<f64> = locals
        .par_iter()
        .map(|l| transferred_value(plan, cheap.model, &l.ratios))
        .collect::<Result<_, _>>()?;
    let mut transferred = vec![global];
    transferred.extend(locals.iter().zip(&values).map(|(l, &j)| DesignResult {
        design: None,
        ratios: l.ratios.clone(),
        objective: j,
        improvement_percent: o.objective.improvement_percent(base, j),
    }));
    let used = transferred.len() as u64;
    for (k, t) in transferred.iter().enumerate() {
        bar.evaluated(k as u64 + 1, t.objective);
    }
    if !locals.is_empty() {
        costs.push(StageCost {
            stage: "transfer of the local optima",
            model: 1,
            evaluations: used - 1,
            cpu_s: clock.seconds(),
        });
    }
    // Stage 3: the refinement from the best transferred design.
    let start = transferred
        .iter()
        .min_by(|a, b| a.objective.total_cmp(&b.objective))
        .cloned()
        .unwrap_or_else(|| cheap.global.clone());
    let left = o.budget.saturating_sub(used);
    let clock = CpuClock::start();
    let refined = if left > 0 {
        let r = refine(plan, o, &start, left, used, &bar)?;
        costs.push(StageCost {
            stage: "refinement",
            model: 1,
            evaluations: r.evaluations,
            cpu_s: clock.seconds(),
        });
        Some(r)
    } else {
        None
    };
    drop(bar);
    let model1 = used + refined.as_ref().map_or(0, |r| r.evaluations);
    let (mut candidates, termination, failed, first_failure) = match refined {
        Some(r) => (r.optima, r.termination, r.failed, r.first_failure),
        None => (Vec::new(), "budget", 0, None),
    };
    candidates.extend(transferred.iter().cloned());
    let d_min = cheap.d_min;
    let local_optima = separated(candidates, d_min);
    let cpu_s = costs.iter().map(|c| c.cpu_s).sum();
    let best = local_optima.first().cloned().unwrap_or(start);
    // The baseline is the incumbent: nothing worse is reported as the optimum.
    let space = plan.space();
    let ones = space.baseline().ratios();
    let improved = best.objective < base || !space.contains(&ones);
    let best = if improved {
        best
    } else {
        DesignResult {
            design: None,
            ratios: ones,
            objective: base,
            improvement_percent: 0.0,
        }
    };
    Ok(FidelityReport {
        result: OptimizeReport {
            model: 1,
            baseline_objective: base,
            global: best,
            improved,
            local_optima,
            evaluations: cheap.evaluations + model1,
            termination,
            failed_evaluations: cheap.failed_evaluations + failed,
            first_failure: cheap.first_failure.clone().or(first_failure),
            seed: o.seed,
            d_min,
        },
        run: FidelityRun {
            strategy: "multi-fidelity",
            objective: o.objective.name(),
            via: o.via.number(),
            cheap_budget: o.cheap_budget,
            budget: o.budget,
            evaluations_per_model: vec![
                ModelEvaluations {
                    model: o.via.number(),
                    evaluations: cheap.evaluations,
                },
                ModelEvaluations {
                    model: 1,
                    evaluations: model1,
                },
            ],
            stages: costs,
            cpu_s,
            cheap_global: cheap.global,
            transferred,
        },
    })
}

/// `candidates` best first, each kept only when at least `d_min` (ratio units)
/// from every one kept before, at most 8 (as DTS reports its optima).
fn separated(mut candidates: Vec<DesignResult>, d_min: f64) -> Vec<DesignResult> {
    candidates.sort_by(|a, b| a.objective.total_cmp(&b.objective));
    let mut kept: Vec<DesignResult> = Vec::new();
    for c in candidates {
        let far = kept.iter().all(|k| {
            let d2: f64 = k
                .ratios
                .iter()
                .zip(&c.ratios)
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            d2.sqrt() >= d_min
        });
        if far && kept.len() < crate::search::HOST_OPTIMA_CAPACITY {
            kept.push(c);
        }
    }
    kept
}

/// What the refinement found.
struct Refined {
    optima: Vec<DesignResult>,
    evaluations: u64,
    termination: &'static str,
    failed: u64,
    first_failure: Option<String>,
}

/// Stage 3: DTS in model No. 1's `plan` from `start` over its small box,
/// `budget` evaluations; `done` model-No.-1 evaluations were made before (for
/// `bar`).
fn refine(
    plan: &Plan,
    o: &FidelityOptions,
    start: &DesignResult,
    budget: u64,
    done: u64,
    bar: &Bar,
) -> Result<Refined, HemoptError> {
    let space = plan.space();
    let base = plan.baseline_value();
    let (lo, hi) = (space.lower(), space.upper());
    let mut lower = Vec::with_capacity(lo.len());
    let mut upper = Vec::with_capacity(lo.len());
    for ((&x0, &l), &h) in start.ratios.iter().zip(&lo).zip(&hi) {
        let half = REFINE_RADIUS * (h - l);
        lower.push((x0 - half).max(l));
        upper.push((x0 + half).min(h));
    }
    let f = |x: &[f64]| plan.value_at(x);
    let problem = Problem {
        lower,
        upper,
        objective: &f,
    };
    let mut options = SearchOptions::new(budget, o.seed);
    options.start = Some(start.ratios.clone());
    options.strategy = Strategy::Refine {
        exploration_steps: REFINE_EXPLORATION_STEPS,
    };
    let out = search(&problem, &options, &mut |k, _, j| {
        bar.evaluated(done + k, j)
    })?;
    let result = |x: &[f64], j: f64| DesignResult {
        design: None,
        ratios: x.to_vec(),
        objective: j,
        improvement_percent: o.objective.improvement_percent(base, j),
    };
    Ok(Refined {
        optima: out.local_optima.iter().map(|p| result(&p.x, p.f)).collect(),
        evaluations: out.evaluations,
        termination: out.termination.as_str(),
        failed: out.failed,
        first_failure: out
            .first_failure
            .map(|(k, e)| format!("evaluation {k}: {e}")),
    })
}
