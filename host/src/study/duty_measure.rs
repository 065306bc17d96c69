//! One design under every duty, in any of the three models (`docs/model.md`
//! §20–21): the duties' plans and the baseline references of a model
//! (`plans`), a design's three ratios and static check (`measure_design`,
//! memoized per search by `measure`; [`measure_in`] for one design), and the value
//! a search minimises at an ε level, feasibility first (`value`). The duty study (`duty.rs`), the
//! comparison of the models (`duty_models.rs`) and the two-duty objective
//! (`objective.rs`) are built on it.

use std::collections::HashMap;
use std::sync::Mutex;

use serde::Serialize;

use crate::config::{Config, DesignSpace};
use crate::constrained::feasibility_first;
use crate::error::HemoptError;
use crate::models::baseline::duty_baseline;
use crate::models::duty::{evaluate_duty, Duty, DutyPlan, MountMotion};
use crate::models::reduced::{evaluate_reduced_duty, ReducedBase};
use crate::models::{self, ModelKind};
use crate::pareto::epsilon_violation;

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

/// The two low-speed plans and the references of one model's ratios.
pub(crate) struct Plans {
    kind: ModelKind,
    idle: DutyPlan,
    pub(crate) road: DutyPlan,
    /// The base of models No. 2 and No. 3 on the road (none for model No. 1).
    body: Option<ReducedBase>,
    /// The baseline's run-up objective, idle measure and road shake in this model.
    refs: [f64; 3],
    /// The baseline's largest static mount deflection (mm).
    static_deflection_mm: f64,
    /// The static travel limit (mm).
    pub(crate) travel_limit_mm: f64,
}

impl Plans {
    /// Model No. 1's baseline in the user's terms (the plans of model No. 1: its
    /// idle measure is the seat's).
    pub(crate) fn baseline(&self) -> DutyBaseline {
        let [j0, i0, r0] = self.refs;
        DutyBaseline {
            runup_objective: j0,
            objective_unit: self.kind.objective_unit(),
            idle_seat_wk_rms_m_s2: i0,
            road_shake_rms_mm: r0,
            static_deflection_mm: self.static_deflection_mm,
            travel_limit_mm: self.travel_limit_mm,
        }
    }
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
pub(crate) fn plans(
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
    let idle_unit = match kind {
        ModelKind::Full => "m/s^2",
        ModelKind::Powertrain | ModelKind::Single => "N",
    };
    for (what, unit, v) in [
        ("run-up objective", kind.objective_unit(), j0),
        ("idle measure", idle_unit, i0),
        ("road shake", "mm", r0),
    ] {
        crate::error::check_reference(
            format!("model No. {}, the duties' baseline", kind.number()),
            what,
            v,
            unit,
            "[idle] rpm, [road] class and obstacle, and the engine's configuration",
        )?;
    }
    Ok(Plans {
        kind,
        refs: [j0, i0, r0],
        static_deflection_mm,
        travel_limit_mm,
        idle,
        road,
        body,
    })
}

/// Every design evaluated, each once.
#[derive(Default)]
pub(crate) struct Memo {
    pub(crate) seen: HashMap<Vec<u64>, DutyDesign>,
    pub(crate) simulated: u64,
}

pub(crate) fn key(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Measure the design at `x` in `p`'s model (from the memo when seen).
pub(crate) fn measure(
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
pub(crate) fn measure_design(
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
pub(crate) fn value(d: &DutyDesign, level: f64, limit_mm: f64) -> f64 {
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
