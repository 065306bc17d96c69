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
use crate::config::design::with_dimension;
use crate::config::{Config, DesignSpace};
use crate::constrained::{decode, feasibility_first, Decoded};
use crate::dts_driver::{minimize_fallible_observed, DriverOptions};
use crate::dynstiff::{DynStiffPoint, DynStiffSettings};
use crate::error::HemoptError;
use crate::models::baseline::duty_baseline;
use crate::models::duty::{evaluate_duty, Duty, DutyPlan, MountMotion};
use crate::models::reduced::{evaluate_reduced_duty, ReducedBase};
use crate::models::{self, ModelKind};
use crate::pareto::{epsilon_violation, front, knee, lexicographic, Candidate};
use crate::progress::Bar;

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
pub fn quick_config(cfg: &Config) -> Config {
    let mut c = cfg.quick();
    c.idle.settle_s = c.idle.settle_s.min(1.0);
    c.idle.duration_s = c.idle.duration_s.min(1.0);
    c.road.settle_s = c.road.settle_s.min(1.0);
    c.road.duration_s = c.road.duration_s.min(2.0);
    c
}

/// The baseline design's measures, the reference of every ratio.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct DutyBaseline {
    /// The run-up objective `J₀` (in `objective_unit`).
    pub runup_objective: f64,
    /// Its unit.
    pub objective_unit: &'static str,
    /// Seat `W_k` RMS at idle (m/s²).
    pub idle_seat_wk_rms_m_s2: f64,
    /// The shake under the road (mm).
    pub road_shake_rms_mm: f64,
    /// The largest static mount deflection (mm).
    pub static_deflection_mm: f64,
    /// The travel limit (mm).
    pub travel_limit_mm: f64,
}

/// One design the study evaluated.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DutyDesign {
    /// Ratios, in the order of `[design] variables`.
    pub ratios: Vec<f64>,
    /// `J/J₀` of the run-up (NaN when not simulated: infeasible).
    pub runup_ratio: f64,
    /// Idle seat `W_k` RMS over the baseline's.
    pub idle_ratio: f64,
    /// Road shake over the baseline's.
    pub road_ratio: f64,
    /// The largest static mount deflection (mm).
    pub static_deflection_mm: f64,
    /// Within the travel limit.
    pub feasible: bool,
}

impl DutyDesign {
    /// The worse of the two low-speed ratios.
    pub fn low_ratio(&self) -> f64 {
        self.idle_ratio.max(self.road_ratio)
    }
    /// Improvements over the baseline (%): run-up, idle, road.
    pub fn improvements_percent(&self) -> [f64; 3] {
        [self.runup_ratio, self.idle_ratio, self.road_ratio].map(|r| 100.0 * (1.0 - r))
    }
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

/// The two low-speed plans and the references of one model's ratios.
pub(super) struct Plans {
    kind: ModelKind,
    idle: DutyPlan,
    pub(super) road: DutyPlan,
    /// The base of models No. 2 and No. 3 on the road (none for model No. 1).
    body: Option<ReducedBase>,
    /// The baseline's run-up objective, idle measure and road shake in this model.
    refs: [f64; 3],
    /// Model No. 1's baseline, in the user's terms.
    pub(super) base: DutyBaseline,
}

/// The shake of a road run: the RMS over the mounts of each one's RMS motion (mm).
pub fn shake_mm(mounts: &[MountMotion]) -> f64 {
    let n = mounts.len().max(1) as f64;
    (mounts.iter().map(|x| x.rms_mm * x.rms_mm).sum::<f64>() / n).sqrt()
}

/// The idle measure (model No. 1: the seat's `W_k` RMS, m/s²; models No. 2 and
/// No. 3: the transmitted force's, N) and the road shake (mm) of `design`.
fn low_speed(
    cfg: &Config,
    kind: ModelKind,
    idle: &DutyPlan,
    road: &DutyPlan,
    body: Option<&ReducedBase>,
    design: &(dyn hemopt_core::hem::Design<f64> + Sync),
) -> Result<(f64, f64), HemoptError> {
    match body {
        None => {
            let (i, r) = rayon::join(
                || evaluate_duty(cfg, idle, design),
                || evaluate_duty(cfg, road, design),
            );
            Ok((i?.measures.objective(), shake_mm(&r?.measures.mounts)))
        }
        Some(b) => {
            let (i, r) = rayon::join(
                || evaluate_reduced_duty(cfg, kind, idle, Some(b), design),
                || evaluate_reduced_duty(cfg, kind, road, Some(b), design),
            );
            Ok((i?.force_wk_rms_n, shake_mm(&r?.mounts)))
        }
    }
}

/// The plans of model `kind`; models No. 2 and No. 3 feel the road through
/// `body` (model No. 1's body on it), which they require.
pub(super) fn plans(
    cfg: &Config,
    kind: ModelKind,
    body: Option<ReducedBase>,
) -> Result<Plans, HemoptError> {
    let idle = DutyPlan::new(cfg, Duty::Idle)?;
    let road = DutyPlan::new(cfg, Duty::Road)?;
    let space = cfg.design_space()?;
    let baseline = space.baseline();
    let statics = crate::modes::statics::check_model(cfg, ModelKind::Full, &baseline)
        .map_err(HemoptError::Vehicle)?;
    let (static_deflection_mm, travel_limit_mm) = statics
        .map(|s| (s.max_deflection_mm, s.travel_limit_mm))
        .unwrap_or((0.0, f64::INFINITY));
    let j0 = models::baseline::baseline(cfg, kind)?.objective;
    let (i0, r0) = match kind {
        ModelKind::Full => (
            duty_baseline(cfg, &idle)?.objective(),
            shake_mm(&duty_baseline(cfg, &road)?.mounts),
        ),
        ModelKind::Powertrain | ModelKind::Single => {
            let b = body.as_ref().ok_or_else(|| HemoptError::Input {
                field: "study duty".into(),
                message: "models No. 2 and No. 3 need model No. 1's body on the road".into(),
            })?;
            low_speed(cfg, kind, &idle, &road, Some(b), &baseline)?
        }
    };
    let body = if kind == ModelKind::Full { None } else { body };
    for (what, unit, v) in [
        ("run-up objective", kind.objective_unit(), j0),
        (
            "idle measure",
            if kind == ModelKind::Full {
                "m/s^2"
            } else {
                "N"
            },
            i0,
        ),
        ("road shake", "mm", r0),
    ] {
        if !(v.is_finite() && v >= f64::MIN_POSITIVE) {
            return Err(HemoptError::Numerical {
                context: format!("model No. {}, the duties' baseline", kind.number()),
                message: format!(
                    "the baseline design's {what} is {} {unit}: nothing excites it (check [idle] rpm, [road] class and obstacle, and the engine's configuration), so no ratio to it can be formed",
                    crate::error::num(v)
                ),
            });
        }
    }
    Ok(Plans {
        kind,
        base: DutyBaseline {
            runup_objective: j0,
            objective_unit: kind.objective_unit(),
            idle_seat_wk_rms_m_s2: i0,
            road_shake_rms_mm: r0,
            static_deflection_mm,
            travel_limit_mm,
        },
        refs: [j0, i0, r0],
        idle,
        road,
        body,
    })
}

/// Every design evaluated, each once.
#[derive(Default)]
pub(super) struct Memo {
    seen: HashMap<Vec<u64>, DutyDesign>,
    simulated: u64,
}

fn key(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Measure the design at `x` in `p`'s model (from the memo when seen).
pub(super) fn measure(
    cfg: &Config,
    space: &DesignSpace,
    p: &Plans,
    memo: &Mutex<Memo>,
    x: &[f64],
) -> Result<DutyDesign, HemoptError> {
    if let Some(d) = memo.lock().ok().and_then(|m| m.seen.get(&key(x)).cloned()) {
        return Ok(d);
    }
    let d = measure_design(cfg, p, &space.point("design", x)?, x)?;
    if let Ok(mut m) = memo.lock() {
        if m.seen.insert(key(x), d.clone()).is_none() && d.feasible {
            m.simulated += 1;
        }
    }
    Ok(d)
}

/// Measure `point` (whose ratios are `x`) in `p`'s model: its static check,
/// then, when feasible, its three ratios.
pub(super) fn measure_design(
    cfg: &Config,
    p: &Plans,
    point: &(dyn hemopt_core::hem::Design<f64> + Sync),
    x: &[f64],
) -> Result<DutyDesign, HemoptError> {
    let statics =
        crate::modes::statics::check_model(cfg, p.kind, point).map_err(HemoptError::Vehicle)?;
    let deflection = statics.as_ref().map_or(0.0, |s| s.max_deflection_mm);
    let feasible = statics.as_ref().is_none_or(|s| s.feasible);
    let (mut runup, mut idle, mut road) = (f64::NAN, f64::NAN, f64::NAN);
    if feasible {
        let (r, low) = rayon::join(
            || models::evaluate(cfg, p.kind, point),
            || low_speed(cfg, p.kind, &p.idle, &p.road, p.body.as_ref(), point),
        );
        let (i, s) = low?;
        runup = r?.objective / p.refs[0];
        idle = i / p.refs[1];
        road = s / p.refs[2];
    }
    Ok(DutyDesign {
        ratios: x.to_vec(),
        runup_ratio: runup,
        idle_ratio: idle,
        road_ratio: road,
        static_deflection_mm: deflection,
        feasible,
    })
}

/// The value DTS minimises at level `level`: the run-up ratio, feasibility first
/// (the static travel `limit_mm`, then the level).
pub(super) fn value(d: &DutyDesign, level: f64, limit_mm: f64) -> f64 {
    if !d.feasible {
        let over = epsilon_violation(d.static_deflection_mm, limit_mm);
        // Beyond the travel by a rounding: still infeasible.
        return feasibility_first(f64::NAN, over.max(f64::MIN_POSITIVE));
    }
    let v = if level.is_finite() {
        epsilon_violation(d.low_ratio(), level)
    } else {
        0.0
    };
    feasibility_first(d.runup_ratio, v)
}

/// Run the study on model No. 1, ticking `bar` once per evaluation.
pub fn duty_study(
    cfg: &Config,
    settings: &DutySettings,
    bar: &Bar,
) -> Result<DutyStudy, HemoptError> {
    let space = cfg.design_space()?;
    space.check_box(&cfg.hem)?;
    with_dimension!(space.len(), study_in(cfg, &space, settings, bar))
}

fn study_in<const N: usize>(
    cfg: &Config,
    space: &DesignSpace,
    settings: &DutySettings,
    bar: &Bar,
) -> Result<DutyStudy, HemoptError> {
    let p = plans(cfg, ModelKind::Full, None)?;
    let memo = Mutex::new(Memo::default());
    let (lower, upper) = space.box_arrays::<N>();
    let mut opts = DriverOptions::for_dimension(N);
    opts.config.budget = settings.budget;
    let mut runs = Vec::with_capacity(settings.levels.len());
    for &level in &settings.levels {
        let limit = p.base.travel_limit_mm;
        let f = |x: &[f64; N]| -> Result<f64, HemoptError> {
            measure(cfg, space, &p, &memo, x).map(|d| value(&d, level, limit))
        };
        let out =
            minimize_fallible_observed(f, lower, upper, &opts, settings.seed, |_, _, _| bar.inc())?;
        let best = matches!(decode(out.best.f), Decoded::Feasible(_)).then_some(out.best.x);
        runs.push((level, best, out));
    }
    // The paper's question: model No. 1's own answers to its problems (run here
    // when the levels lack one), then models No. 2 and No. 3's.
    let mut own = Vec::new();
    for (_, level) in PROBLEMS {
        let run = runs
            .iter()
            .find(|r| r.0 == level || (r.0.is_infinite() && level.is_infinite()));
        own.push(match run {
            Some(r) => r.2.clone(),
            None => {
                let limit = p.base.travel_limit_mm;
                let f = |x: &[f64; N]| -> Result<f64, HemoptError> {
                    measure(cfg, space, &p, &memo, x).map(|d| value(&d, level, limit))
                };
                minimize_fallible_observed(f, lower, upper, &opts, settings.seed, |_, _, _| {
                    bar.inc()
                })?
            }
        });
    }
    let own_refs: Vec<_> = own.iter().collect();
    let models = compare(cfg, space, &opts, settings.seed, &p, &memo, &own_refs, bar)?;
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
            best: best.and_then(|x| find(&x)),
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
    let cands: Vec<Candidate> = designs
        .iter()
        .map(|d| Candidate {
            ratios: d.ratios.clone(),
            objectives: vec![d.runup_ratio, d.idle_ratio, d.road_ratio],
            feasible: d.feasible,
        })
        .collect();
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
        baseline: p.base,
        designs,
        sub_problems,
        front: fr,
        knee: kn,
        paper,
        simulated: memo.simulated,
        models,
    })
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
/// One design's three ratios and its static check in model `kind`, the plans
/// built for this call alone (models No. 2 and No. 3 on model No. 1's body on
/// the road): for a look at single designs; a search builds them once.
pub fn measure_in(cfg: &Config, kind: ModelKind, x: &[f64]) -> Result<DutyDesign, HemoptError> {
    let body = match kind {
        ModelKind::Full => None,
        ModelKind::Powertrain | ModelKind::Single => {
            let road = DutyPlan::new(cfg, Duty::Road)?;
            Some(crate::models::reduced::record_body_motion(cfg, &road)?)
        }
    };
    let p = plans(cfg, kind, body)?;
    let space = cfg.design_space()?;
    measure_design(cfg, &p, &space.point("design", x)?, x)
}
