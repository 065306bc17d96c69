//! Every duty of the mount at once (`hemopt study duty`): run-up isolation against
//! the low-speed duties, idle vibration and road-induced shake, in model No. 1,
//! with the static travel as a constraint.
//!
//! Each design is measured by three ratios to the baseline design, lower better:
//!
//! - **run-up**: the paper's objective `J/J₀` (the band-limited mean square of the
//!   seat acceleration over the run-up);
//! - **idle**: the driver seat's ISO 2631-1 `W_k`-weighted RMS at `[idle] rpm` on a
//!   still ground, against the baseline's;
//! - **road**: the shake, the RMS over the three mounts of each mount's RMS
//!   engine-to-body motion along its axis, under the `[road]` with the engine off,
//!   against the baseline's.
//!
//! A design is feasible when every mount's static deflection (weight and drive
//! torque, `[vehicle.static_check]`) is within its travel; an infeasible design is
//! not simulated (its static check comes first). The front is traced by the ε-constraint method
//! ([`crate::pareto`]): for each level ε, DTS minimises the run-up ratio subject to
//! the static travel and to the worse of the two low-speed ratios being at most ε
//! (feasibility first, [`crate::constrained`]); ε = ∞ is the paper's problem, and
//! the feasible design of the best run-up is the "paper-style" optimum. Every design any sub-problem evaluates is
//! kept, the distinct local optima of each are marked, and the front is the
//! non-dominated set of all of them in the three ratios.

use std::collections::HashMap;
use std::sync::Mutex;

use serde::Serialize;

use super::duty_models::{compare, ModelOutcome, PROBLEMS};
use super::duty_search::{key, search_level, Memo};
use crate::config::Config;
use crate::constrained::{decode, Decoded};
use crate::dynstiff::{DynStiffPoint, DynStiffSettings};
use crate::error::HemoptError;
pub use crate::models::shake_mm;
use crate::models::ModelKind;
use crate::pareto::{front, knee, lexicographic, Candidate};
pub use crate::plan::{duty_value, DutyBaseline, DutyDesign};
use crate::plan::{ObjectiveKind, Plan};
use crate::progress::Bar;
use crate::search::{Outcome, SearchOptions};

/// How the study runs.
#[derive(Debug, Clone, PartialEq)]
pub struct DutySettings {
    /// The ε levels of the worse low-speed ratio, ∞ (the paper's problem) included.
    pub levels: Vec<f64>,
    /// DTS evaluations per level.
    pub budget: u64,
    /// DTS seed (the same for every level).
    pub seed: u64,
}

impl DutySettings {
    /// The committed run: seven levels from 0.8 to ∞, 150 evaluations each.
    pub fn full(seed: u64) -> Self {
        DutySettings {
            levels: vec![f64::INFINITY, 2.0, 1.5, 1.25, 1.1, 1.0, 0.8],
            budget: 150,
            seed,
        }
    }
    /// A quick look: two levels, 24 evaluations each.
    pub fn quick(seed: u64) -> Self {
        DutySettings {
            levels: vec![f64::INFINITY, 1.0],
            budget: 24,
            seed,
        }
    }
}

/// The configuration of a quick look: [`Config::quick`]'s run-up, 1 s of idle and
/// 2 s of road after 1 s of settling each.
pub fn quick_config(cfg: &Config) -> Result<Config, HemoptError> {
    cfg.quick()?.edited(|c| {
        c.idle.settle_s = c.idle.settle_s.min(1.0);
        c.idle.duration_s = c.idle.duration_s.min(1.0);
        c.road.settle_s = c.road.settle_s.min(1.0);
        c.road.duration_s = c.road.duration_s.min(2.0);
    })
}

/// One ε-constraint sub-problem.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SubProblem {
    /// Its level (∞: no low-speed constraint).
    pub level: f64,
    /// The best design found (index into [`DutyStudy::designs`]), when feasible.
    pub best: Option<usize>,
    /// Its distinct local optima (indices), best first.
    pub local_optima: Vec<usize>,
    /// DTS evaluations (designs simulated or refused by the static check).
    pub evaluations: u64,
    /// Why DTS stopped.
    pub termination: &'static str,
}

/// The study's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct DutyStudy {
    /// The reference.
    pub baseline: DutyBaseline,
    /// Every distinct design evaluated, in the order of their ratios.
    pub designs: Vec<DutyDesign>,
    /// The sub-problems, in the order run.
    pub sub_problems: Vec<SubProblem>,
    /// The Pareto front (indices), in the order of the run-up ratio.
    pub front: Vec<usize>,
    /// Its knee (index).
    pub knee: Option<usize>,
    /// The paper-style optimum: the feasible design of the best run-up (index).
    pub paper: Option<usize>,
    /// Designs simulated in model No. 1 (each: run-up, idle and road).
    pub simulated: u64,
    /// Each model's answer to the paper's and the two-duty problem, checked in
    /// model No. 1 (`duty_models.rs`).
    pub models: Vec<ModelOutcome>,
}

/// Run the study on model No. 1, ticking `bar` once per evaluation.
pub fn duty_study(
    cfg: &Config,
    settings: &DutySettings,
    bar: &Bar,
) -> Result<DutyStudy, HemoptError> {
    let plan = Plan::new(cfg, ModelKind::Full, ObjectiveKind::TwoDuty)?;
    plan.space().check_box(&cfg.hem)?;
    let memo = Mutex::new(Memo::default());
    let options = SearchOptions::new(settings.budget, settings.seed);
    let mut runs = Vec::with_capacity(settings.levels.len());
    for &level in &settings.levels {
        let out = search_level(&plan, &memo, level, &options, bar)?;
        let best = matches!(decode(out.best.f), Decoded::Feasible(_)).then(|| out.best.x.clone());
        runs.push((level, best, out));
    }
    // The paper's question: model No. 1's own answers to its problems (run here
    // when the levels lack one), then models No. 2 and No. 3's.
    let mut extra = Vec::new();
    for (_, level) in PROBLEMS {
        if !runs.iter().any(|r| same_level(r.0, level)) {
            extra.push((level, search_level(&plan, &memo, level, &options, bar)?));
        }
    }
    let own: Vec<&Outcome> = PROBLEMS
        .iter()
        .filter_map(|&(_, level)| {
            runs.iter()
                .find(|r| same_level(r.0, level))
                .map(|r| &r.2)
                .or_else(|| extra.iter().find(|e| same_level(e.0, level)).map(|e| &e.1))
        })
        .collect();
    let models = compare(&plan, &options, &memo, &own, bar)?;
    let memo = memo.into_inner().unwrap_or_default();
    let mut designs: Vec<DutyDesign> = memo.seen.into_values().collect();
    designs.sort_by(|a, b| lexicographic(&a.ratios, &b.ratios));
    let index: HashMap<Vec<u64>, usize> = designs
        .iter()
        .enumerate()
        .map(|(i, d)| (key(&d.ratios), i))
        .collect();
    let find = |x: &[f64]| index.get(&key(x)).copied();
    let sub_problems: Vec<SubProblem> = runs
        .iter()
        .map(|(level, best, out)| SubProblem {
            level: *level,
            best: best.as_ref().and_then(|x| find(x)),
            local_optima: out
                .local_optima
                .iter()
                .filter(|o| matches!(decode(o.f), Decoded::Feasible(_)))
                .filter_map(|o| find(&o.x))
                .collect(),
            evaluations: out.evaluations,
            termination: out.termination.as_str(),
        })
        .collect();
    let cands: Vec<Candidate> = designs.iter().map(DutyDesign::candidate).collect();
    let fr = front(&cands);
    let kn = knee(&cands, &fr);
    // The best run-up of all: the ε = ∞ sub-problem's optimum unless another
    // sub-problem met a better one on its way.
    let paper = designs
        .iter()
        .enumerate()
        .filter(|(_, d)| d.feasible && d.runup_ratio.is_finite())
        .min_by(|(_, a), (_, b)| a.runup_ratio.total_cmp(&b.runup_ratio))
        .map(|(i, _)| i);
    Ok(DutyStudy {
        baseline: plan.baseline(),
        designs,
        sub_problems,
        front: fr,
        knee: kn,
        paper,
        simulated: memo.simulated,
        models,
    })
}

/// Whether two ε levels are the same (∞ included).
fn same_level(a: f64, b: f64) -> bool {
    a == b || (a.is_infinite() && b.is_infinite())
}

/// A named design's dynamic stiffness at one amplitude.
#[derive(Debug, Clone, Serialize)]
pub struct StiffnessCurve {
    /// `baseline`, `knee` or `paper`.
    pub design: &'static str,
    /// Displacement amplitude (mm).
    pub amplitude_mm: f64,
    /// The points.
    pub points: Vec<DynStiffPoint>,
}

/// The dynamic stiffness on the shaker (the `[hem]` mount with each design's
/// ratios) of the baseline, the knee and the paper-style optimum, at each of
/// `amplitudes_mm`, over `frequencies_hz`.
pub fn stiffness_curves(
    cfg: &Config,
    s: &DutyStudy,
    amplitudes_mm: &[f64],
    frequencies_hz: &[f64],
) -> Result<Vec<StiffnessCurve>, HemoptError> {
    let space = cfg.design_space()?;
    let hem = cfg.hem.params()?;
    let mut named: Vec<(&'static str, Vec<f64>)> = vec![("baseline", vec![1.0; space.len()])];
    for (name, i) in [("knee", s.knee), ("paper", s.paper)] {
        if let Some(d) = i.and_then(|i| s.designs.get(i)) {
            named.push((name, d.ratios.clone()));
        }
    }
    let settings = DynStiffSettings::default();
    let mut out = Vec::new();
    for (design, ratios) in named {
        let point = space.point("design", &ratios)?;
        let h = hem.with_design(&point)?;
        for &a in amplitudes_mm {
            let points = crate::dynstiff::sweep(&h, a * 1e-3, frequencies_hz, &settings)
                .map_err(|e| HemoptError::sim(e, &hemopt_core::hem::HEM_STATE_NAMES))?;
            out.push(StiffnessCurve {
                design,
                amplitude_mm: a,
                points,
            });
        }
    }
    Ok(out)
}
