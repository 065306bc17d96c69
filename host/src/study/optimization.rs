//! What `hemopt optimize` does, whole: a search of one model's [`Plan`] by
//! DTS, or model No. 1's optimum through a cheap model (the multi-fidelity
//! strategy, `fidelity`), reported with the design in the user's terms, its
//! static check and the bound notes of the variables the search ran into
//! ([`optimization`]); `report::optimization` renders it.

use serde::Serialize;

use super::fidelity::{multi_fidelity, FidelityOptions, FidelityRun};
use super::{optimize, ObjectiveKind, OptimizeReport};
use crate::config::Config;
use crate::cpu_time::WorkFigures;
use crate::design::{bound_notes, describe};
use crate::error::{HemoptError, SpeedAt};
use crate::models::ModelKind;
use crate::modes::StaticCheck;
use crate::plan::Plan;
use crate::progress::Progress;

/// How to optimize.
#[derive(Debug, Clone)]
pub struct OptimizeOptions {
    /// The model whose objective is minimized.
    pub kind: ModelKind,
    /// What is minimized.
    pub objective: ObjectiveKind,
    /// The cheap model of the multi-fidelity strategy (none: DTS on `kind`).
    pub via: Option<ModelKind>,
    /// Evaluations (multi-fidelity: of model No. 1).
    pub budget: u64,
    /// Seed.
    pub seed: u64,
    /// Set by the caller to stop a plain DTS search between evaluations: it
    /// ends with `HemoptError::Interrupted` (the multi-fidelity strategy runs
    /// to its end).
    pub cancel: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

/// The outcome of `hemopt optimize`.
#[derive(Debug, Clone, Serialize)]
pub struct Optimization {
    /// The optimum and the search's figures.
    #[serde(flatten)]
    pub result: OptimizeReport,
    /// The multi-fidelity stages (none for plain DTS).
    #[serde(flatten)]
    pub fidelity: Option<FidelityRun>,
    /// What was minimized, in words with the unit.
    pub signal: &'static str,
    /// The objective's unit.
    pub objective_unit: &'static str,
    /// Whether the global optimum meets the objective's constraints.
    pub meets_objective: bool,
    /// The global optimum's static check (models No. 1 and No. 2).
    pub static_check: Option<StaticCheck>,
    /// A sentence for each variable the search left on a bound.
    pub bound_notes: Vec<String>,
    /// The estimated and the measured work.
    pub work: WorkFigures,
}

/// Optimize as `o` says under `cfg`, showing the search on `progress`;
/// `estimated_cpu_s` is the estimate the run was admitted with.
pub fn optimization(
    cfg: &Config,
    o: &OptimizeOptions,
    progress: &Progress,
    estimated_cpu_s: f64,
) -> Result<Optimization, HemoptError> {
    let clock = crate::cpu_time::CpuClock::start();
    let space = cfg.design_space()?;
    space.check_box(&cfg.hem)?;
    let context = |e: HemoptError, what: String| {
        e.in_run(
            format!(
                "{what} (baseline {})",
                space.context(&space.baseline().ratios())
            ),
            cfg.run_up.profile().ok().map(SpeedAt),
            super::hint(cfg),
        )
    };
    let (mut result, fidelity) = match o.via {
        None => {
            let what = || format!("optimizing model No. {}", o.kind.number());
            let plan = Plan::new(cfg, o.kind, o.objective).map_err(|e| context(e, what()))?;
            let bar = progress.optimization(o.kind.number(), o.budget, o.objective.unit(o.kind));
            let stop = || {
                o.cancel
                    .as_ref()
                    .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
            };
            let through = |e: &crate::plan::Evaluation<'_>| {
                if stop() {
                    Err(HemoptError::Interrupted)
                } else {
                    e()
                }
            };
            let r = optimize(&plan, o.budget, o.seed, &bar, &through)
                .map_err(|e| context(e, what()))?;
            (r, None)
        }
        Some(via) => {
            let mut f = FidelityOptions::new(cfg, via, o.seed);
            f.budget = o.budget;
            f.objective = o.objective;
            let r = multi_fidelity(cfg, &f, progress).map_err(|e| {
                context(
                    e,
                    format!("optimizing model No. 1 through model No. {}", via.number()),
                )
            })?;
            (r.result, Some(r.run))
        }
    };
    crate::error::check_baseline(result.model, result.baseline_objective)?;
    let vars = describe(cfg, o.kind, &space, &result.global.ratios);
    let static_check = crate::modes::statics::check_model(
        cfg,
        o.kind,
        &space.point("design", &result.global.ratios)?,
    )
    .map_err(HemoptError::Vehicle)?;
    // A bound the search ran into: only for an optimum it found.
    let notes = if result.improved {
        bound_notes(&vars)
    } else {
        Vec::new()
    };
    result.global.design = Some(vars);
    Ok(Optimization {
        meets_objective: o.objective.meets(result.global.objective),
        signal: o.objective.signal(o.kind),
        objective_unit: o.objective.unit(o.kind),
        result,
        fidelity,
        static_check,
        bound_notes: notes,
        work: WorkFigures {
            estimated_cpu_s,
            cpu_s: clock.seconds(),
        },
    })
}
