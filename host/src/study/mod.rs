//! The paper's studies: the optimization of a model (Section IV, here:
//! [`optimize`]), the steady state at constant speed ([`steady`]), the parameter
//! study of Fig. 3 (Section III, [`params`]) and the run-up curves of Fig. 4
//! (Section V, [`runup`]); beyond the paper, every duty of the mount at once
//! ([`duty`]) and the paper's question under every duty ([`duty_models`]); the
//! multi-fidelity strategy and its comparison with plain DTS and the transfer
//! ([`fidelity`]); the switchable mount against the best passive one
//! ([`switchable`]); the stages of a reproduction side by side on one pool,
//! metered ([`stages`]). What a search minimizes is a [`Plan`]
//! (`crate::plan`); every search runs through `crate::search`. Table I and the
//! whole reproduction are `reproduce`.

pub mod duty;
pub mod duty_models;
pub mod duty_search;
pub mod fidelity;
pub mod optimization;
pub mod params;
pub mod runup;
pub mod stages;
pub mod steady;
pub mod switchable;

pub use crate::plan::{Evaluation, ObjectiveKind, Through};
pub use params::{
    parameter_study, parameter_study_through, scaled_parameter, study_parameter_key, Infeasible,
    Influence, StudyCurve, StudyOutcome, StudySettings, STUDY_PARAMETERS,
};
pub use runup::{run_up_curve, RunUpCurve};
pub use steady::{steady_peak, SteadyPeak, SteadySettings};

use serde::Serialize;

use crate::config::{Config, Method};
use crate::error::{integrator_hint, HemoptError, SpeedAt};
use crate::plan::Plan;
use crate::progress::Bar;
use crate::search::{search, Found, Problem, SearchOptions};

/// What to change when an integration fails, in the configuration's words.
pub fn hint(cfg: &Config) -> Option<String> {
    let ic = &cfg.integrator;
    Some(integrator_hint(
        matches!(ic.method, Method::Rk4),
        ic.rtol,
        ic.h_max_s,
        ic.rk4_step_s,
    ))
}

/// The configured run-up, to give the engine speed of a failure.
pub fn run_up_at(cfg: &Config) -> Option<SpeedAt> {
    cfg.run_up.profile().ok().map(SpeedAt)
}

/// The value in `plan` (model No. 1's, the reference) of the design `ratios`
/// found in model No. `from`: the paper's transfer (Table I). A failure names
/// the design and where it came from.
pub fn transferred_value(plan: &Plan, from: u8, ratios: &[f64]) -> Result<f64, HemoptError> {
    plan.value_at(ratios).map_err(|e| {
        e.in_run(
            format!(
                "model No. {} with the design of model No. {from}, {}",
                plan.kind().number(),
                plan.space().context(ratios)
            ),
            run_up_at(plan.cfg()),
            hint(plan.cfg()),
        )
    })
}

/// A design with its objective and improvement over the baseline.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DesignResult {
    /// Ratios, in the order of `[design] variables` (default K_r, C_1, I_i, R_i, C_b).
    pub ratios: Vec<f64>,
    /// The objective in the model it was optimized in.
    pub objective: f64,
    /// Improvement over the baseline in that model (%).
    pub improvement_percent: f64,
    /// Each variable with its value in that model (the global optimum of a
    /// report only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub design: Option<Vec<crate::design::DesignVariable>>,
}

/// The outcome of `hemopt optimize`.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeReport {
    /// Model number.
    pub model: u8,
    /// Objective of the baseline design.
    pub baseline_objective: f64,
    /// The global optimum found: the search's best, or the baseline when the
    /// search found nothing better (`improved` false).
    pub global: DesignResult,
    /// Whether the search found a design better than the baseline.
    pub improved: bool,
    /// Distinct local optima, best first, pairwise ≥ `d_min` apart (the first is
    /// the global optimum).
    pub local_optima: Vec<DesignResult>,
    /// Objective evaluations.
    pub evaluations: u64,
    /// Why DTS stopped.
    pub termination: &'static str,
    /// Evaluations that failed (counted as worst).
    pub failed_evaluations: u64,
    /// The first failed evaluation's error (its number and message), if any
    /// failed with one.
    pub first_failure: Option<String>,
    /// Seed of the run.
    pub seed: u64,
    /// Minimum distance between reported optima (ratio units, eq. (32)).
    pub d_min: f64,
}

/// Run DTS on `plan` with `budget` evaluations from `seed`, each evaluation run
/// through `through`, telling them to `bar` (made by
/// [`Progress::optimization`](crate::progress::Progress::optimization)). The
/// baseline is the search's incumbent when it lies in the design box: the
/// optimum reported is never worse than it.
pub fn optimize(
    plan: &Plan,
    budget: u64,
    seed: u64,
    bar: &Bar,
    through: &Through<'_>,
) -> Result<OptimizeReport, HemoptError> {
    let space = plan.space();
    let base = plan.baseline_value();
    bar.baseline(base);
    let f = |x: &[f64]| through(&|| plan.value_at(x));
    let problem = Problem {
        lower: space.lower(),
        upper: space.upper(),
        objective: &f,
    };
    let mut options = SearchOptions::new(budget, seed);
    options.incumbent = plan.incumbent(crate::plan::TWO_DUTY_LEVEL);
    let out = search(&problem, &options, &mut |done, _, j| bar.evaluated(done, j))?;
    let objective = plan.objective();
    let result = |p: &Found| DesignResult {
        design: None,
        ratios: p.x.clone(),
        objective: p.f,
        improvement_percent: objective.improvement_percent(base, p.f),
    };
    Ok(OptimizeReport {
        model: plan.kind().number(),
        baseline_objective: base,
        global: result(&out.best),
        improved: out.improved,
        local_optima: out.local_optima.iter().map(result).collect(),
        evaluations: out.evaluations,
        termination: out.termination.as_str(),
        failed_evaluations: out.failed,
        first_failure: out
            .first_failure
            .map(|(k, e)| format!("evaluation {k}: {e}")),
        seed,
        d_min: out.d_min,
    })
}
