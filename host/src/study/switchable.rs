//! The switchable mount against the best passive one (`hemopt study
//! switchable`, `docs/model.md` §24), in model No. 1 under every duty.
//!
//! - **passive**: the duty study's best two-duty design: DTS at ε = 1 (run-up
//!   ratio, neither idle nor road worse than the baseline's, the static travel
//!   kept; `duty_search.rs`), the same plan, budget and seed;
//! - **switchable**: the passive design's five ratios, the second track's
//!   `I_s/I_i`, `R_s/R_i` and the valve's opening speed `n_open`, searched by the
//!   same executor on the same two-duty problem, every duty run with the valve's
//!   controller in the loop (`models/switched.rs`), with one constraint more: the
//!   switch's transient in the drive-away no larger than the passive design's
//!   largest seat acceleration there. Its incumbent is the passive design with
//!   the valve never open (`n_open` below idle): the switchable row is never
//!   worse than the passive one in what the search minimizes.
//!
//! The ratios of both rows are over the same baseline references (the plan's).

use std::collections::{BTreeMap, HashMap};
use std::sync::Mutex;

use serde::Serialize;

use super::duty_search::{key, search_level, Memo};
use crate::config::{Config, SwitchConfig};
use crate::constrained::feasibility_first;
use crate::error::HemoptError;
use crate::models::switched::{self, SwitchedSample};
use crate::models::ModelKind;
use crate::pareto::{epsilon_violation, front, Candidate};
use crate::plan::{DutyBaseline, DutyDesign, ObjectiveKind, Plan, TWO_DUTY_LEVEL};
use crate::progress::Bar;
use crate::scenario::{Duty, Scenario};
use crate::search::{search, Found, Outcome, Problem, SearchOptions};

/// The switch's variables after the passive ratios: name, lower, upper.
pub const SWITCH_VARIABLES: [(&str, f64, f64); 3] = [
    ("I_s/I_i", 0.05, 1.0),
    ("R_s/R_i", 0.0, 1.0),
    ("open_below_rpm", 700.0, 1500.0),
];

/// How the study runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchSettings {
    /// DTS evaluations of each search (the passive's and the switchable's).
    pub budget: u64,
    /// DTS seed of both.
    pub seed: u64,
}

impl SwitchSettings {
    /// The committed run: the duty study's budget per level (150).
    pub fn full(seed: u64) -> Self {
        SwitchSettings { budget: 150, seed }
    }
    /// A quick look: 24 evaluations each.
    pub fn quick(seed: u64) -> Self {
        SwitchSettings { budget: 24, seed }
    }
}

/// The configuration of a quick look: the duty study's quick one, and a
/// drive-away of 1 s of idle (from 0.5 s), 1 s of ramp and 0.5 s held.
pub fn quick_config(cfg: &Config) -> Result<Config, HemoptError> {
    let mut s = cfg.switch();
    s.drive_settle_s = s.drive_settle_s.min(0.5);
    s.drive_idle_s = s.drive_idle_s.min(1.0);
    s.drive_ramp_s = s.drive_ramp_s.min(1.0);
    s.drive_hold_s = s.drive_hold_s.min(0.5);
    super::duty::quick_config(cfg)?.edited(|c| c.switch = Some(s))
}

/// One switchable design under every duty.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SwitchEval {
    /// The search's point: the passive ratios, then [`SWITCH_VARIABLES`].
    pub x: Vec<f64>,
    /// Run-up, idle and road over the baseline's (NaN: not simulated).
    pub ratios: [f64; 3],
    /// The switch's transient in the drive-away (m/s², `W_k`).
    pub transient_m_s2: f64,
    /// The largest `W_k` seat acceleration in the drive-away (m/s²).
    pub drive_peak_m_s2: f64,
    /// The largest static mount deflection (mm).
    pub static_deflection_mm: f64,
    /// Within the travel.
    pub feasible: bool,
    /// The drive-away's changes of the valve command: time (s), opened.
    pub changes: Vec<(f64, bool)>,
}

/// One row of `switchable.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SwitchRow {
    /// `passive` or `switchable`.
    pub design: &'static str,
    /// Run-up improvement over the baseline (%).
    pub runup_improvement_percent: f64,
    /// Idle improvement over the baseline (%).
    pub idle_improvement_percent: f64,
    /// Road improvement over the baseline (%).
    pub road_improvement_percent: f64,
    /// The switchable row: the largest `W_k`-weighted seat acceleration within
    /// `transient_s` after a change of the valve command in the drive-away; the
    /// passive row (no switch): its largest in the whole drive-away, the
    /// target's reference (m/s²).
    pub switch_transient_peak_m_s2: f64,
    /// The design's ratios by variable name (the switchable row's track too).
    pub ratios: BTreeMap<String, f64>,
    /// The valve's schedule (empty for the passive row).
    pub schedule: BTreeMap<String, f64>,
}

/// The study's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct SwitchStudy {
    /// The baseline's references.
    pub baseline: DutyBaseline,
    /// The passive and the switchable row.
    pub rows: Vec<SwitchRow>,
    /// The passive design under every duty.
    pub passive: DutyDesign,
    /// The switchable design found.
    pub switchable: SwitchEval,
    /// Every passive design the passive search evaluated (feasible or not).
    pub passive_designs: Vec<DutyDesign>,
    /// Their front in the three ratios (indices).
    pub passive_front: Vec<usize>,
    /// Switchable designs simulated.
    pub switchable_simulated: u64,
    /// Evaluations of the two searches.
    pub evaluations: [u64; 2],
    /// Why each search stopped.
    pub termination: [&'static str; 2],
    /// The drive-away of the passive and the switchable design, sampled.
    pub drive_away: [Vec<SwitchedSample>; 2],
}

/// The switch of the point `x` (after its passive ratios) over `base`.
pub fn switch_at(base: &SwitchConfig, x: &[f64], passive: usize) -> SwitchConfig {
    let at = |i: usize, d: f64| x.get(passive + i).copied().unwrap_or(d);
    SwitchConfig {
        i_ratio: at(0, base.i_ratio),
        r_ratio: at(1, base.r_ratio),
        open_below_rpm: at(2, base.open_below_rpm),
        ..*base
    }
}

/// The scenarios of one switchable evaluation.
struct Runs {
    run_up: Scenario,
    idle: Scenario,
    road: Scenario,
    drive: Scenario,
}

/// A switchable design's value: the run-up ratio, feasibility first (the
/// travel, then the worse low-speed ratio at most 1 and the transient at most
/// `reference`).
fn value(e: &SwitchEval, reference: f64, limit_mm: f64) -> f64 {
    if !e.feasible {
        let over = epsilon_violation(e.static_deflection_mm, limit_mm);
        return feasibility_first(f64::NAN, over.max(f64::MIN_POSITIVE));
    }
    let [r, i, s] = e.ratios;
    let v = epsilon_violation(i.max(s), TWO_DUTY_LEVEL)
        + epsilon_violation(e.transient_m_s2 / reference, 1.0);
    feasibility_first(r, v)
}

fn evaluate(
    plan: &Plan,
    runs: &Runs,
    base: &SwitchConfig,
    x: &[f64],
) -> Result<SwitchEval, HemoptError> {
    let cfg = plan.cfg();
    let n = plan.space().len();
    let design = plan.space().point("design", x.get(..n).unwrap_or(x))?;
    let sw = switch_at(base, x, n);
    let statics = crate::modes::statics::check_model(cfg, ModelKind::Full, &design)
        .map_err(HemoptError::Vehicle)?;
    let deflection = statics.as_ref().map_or(0.0, |s| s.max_deflection_mm);
    let feasible = statics.as_ref().is_none_or(|s| s.feasible);
    let mut e = SwitchEval {
        x: x.to_vec(),
        ratios: [f64::NAN; 3],
        transient_m_s2: f64::NAN,
        drive_peak_m_s2: f64::NAN,
        static_deflection_mm: deflection,
        feasible,
        changes: Vec::new(),
    };
    if !feasible {
        return Ok(e);
    }
    let one = |s: &Scenario| switched::run(cfg, &design, &sw, s, None);
    let ((r, i), (s, d)) = rayon::join(
        || rayon::join(|| one(&runs.run_up), || one(&runs.idle)),
        || rayon::join(|| one(&runs.road), || one(&runs.drive)),
    );
    let b = plan.baseline();
    let d = d?;
    e.ratios = [
        r?.measures.objective / b.runup_objective,
        i?.measures.wk_rms / b.idle_seat_wk_rms_m_s2,
        s?.measures.shake_mm() / b.road_shake_rms_mm,
    ];
    e.transient_m_s2 = d.transient_peak_m_s2;
    e.drive_peak_m_s2 = d.measures.wk_peak;
    e.changes = d.changes;
    Ok(e)
}

/// Run the study, ticking `bar` once per evaluation.
pub fn switchable_study(
    cfg: &Config,
    settings: &SwitchSettings,
    bar: &Bar,
) -> Result<SwitchStudy, HemoptError> {
    let plan = Plan::new(cfg, ModelKind::Full, ObjectiveKind::TwoDuty)?;
    plan.space().check_box(&cfg.hem)?;
    let options = SearchOptions::new(settings.budget, settings.seed);
    // The passive row: the duty study's two-duty search.
    let memo = Mutex::new(Memo::default());
    let passive_out = search_level(&plan, &memo, TWO_DUTY_LEVEL, &options, bar)?;
    let memo = memo.into_inner().unwrap_or_default();
    let passive = memo
        .seen
        .get(&key(&passive_out.best.x))
        .cloned()
        .unwrap_or_else(|| plan.baseline_design());
    let mut passive_designs: Vec<DutyDesign> = memo.seen.into_values().collect();
    passive_designs.sort_by(|a, b| crate::pareto::lexicographic(&a.ratios, &b.ratios));
    let cands: Vec<Candidate> = passive_designs.iter().map(DutyDesign::candidate).collect();
    let passive_front = front(&cands);
    let runs = Runs {
        run_up: plan.run_up().clone(),
        idle: Scenario::new(cfg, Duty::Idle)?,
        road: plan
            .road()
            .cloned()
            .map_or_else(|| Scenario::new(cfg, Duty::Road), Ok)?,
        drive: Scenario::drive_away(cfg)?,
    };
    let base = cfg.switch();
    let n = plan.space().len();
    // The passive design in the drive-away (model No. 1 as it is): the
    // transient's reference.
    let mut passive_trace = Vec::new();
    let pd = plan.space().point("design", &passive.ratios)?;
    let passive_drive = crate::models::stream(cfg, ModelKind::Full, &pd, &runs.drive, |s| {
        passive_trace.push(SwitchedSample {
            t_s: s.t_s,
            rpm: s.rpm,
            seat_m_s2: s.signal,
            seat_wk_m_s2: s.signal_wk,
            command: 0.0,
            opening: 0.0,
        });
        Ok(())
    })?;
    let reference = passive_drive.wk_peak;
    // The switchable row's search.
    let seen: Mutex<HashMap<Vec<u64>, SwitchEval>> = Mutex::new(HashMap::new());
    let limit = plan.travel_limit_mm();
    let measure = |x: &[f64]| -> Result<SwitchEval, HemoptError> {
        if let Some(e) = seen.lock().ok().and_then(|m| m.get(&key(x)).cloned()) {
            return Ok(e);
        }
        let e = evaluate(&plan, &runs, &base, x)?;
        if let Ok(mut m) = seen.lock() {
            m.insert(key(x), e.clone());
        }
        Ok(e)
    };
    let f = |x: &[f64]| measure(x).map(|e| value(&e, reference, limit));
    let mut lower = plan.space().lower();
    let mut upper = plan.space().upper();
    lower.extend(SWITCH_VARIABLES.map(|v| v.1));
    upper.extend(SWITCH_VARIABLES.map(|v| v.2));
    let mut x0 = passive.ratios.clone();
    x0.extend([base.i_ratio, base.r_ratio, SWITCH_VARIABLES[2].1]);
    let mut o = options.clone();
    o.incumbent = Some(Found {
        x: x0.clone(),
        f: f(&x0)?,
    });
    // From the passive design with the configured track and schedule.
    let mut start = passive.ratios.clone();
    start.extend([base.i_ratio, base.r_ratio, base.open_below_rpm]);
    o.start = Some(
        start
            .iter()
            .zip(lower.iter().zip(&upper))
            .map(|(v, (l, u))| v.clamp(*l, *u))
            .collect(),
    );
    let problem = Problem {
        lower,
        upper,
        objective: &f,
    };
    let out: Outcome = search(&problem, &o, &mut |_, _, _| bar.inc())?;
    let best = measure(&out.best.x)?;
    let simulated = seen
        .lock()
        .map(|m| m.values().filter(|e| e.feasible).count() as u64)
        .unwrap_or(0);
    let best_design = plan.space().point("design", &best.x[..n])?;
    let best_switch = switch_at(&base, &best.x, n);
    let mut switch_trace = Vec::new();
    switched::run(
        cfg,
        &best_design,
        &best_switch,
        &runs.drive,
        Some(&mut |s: &SwitchedSample| switch_trace.push(*s)),
    )?;
    let names: Vec<String> = plan
        .space()
        .variables()
        .iter()
        .map(|v| v.spec.symbol.to_string())
        .collect();
    let ratios_of = |x: &[f64]| -> BTreeMap<String, f64> {
        names.iter().cloned().zip(x.iter().copied()).collect()
    };
    let imp = |r: f64| 100.0 * (1.0 - r);
    let [pr, pi, ps] = passive.improvements_percent();
    let mut sw_ratios = ratios_of(&best.x);
    sw_ratios.insert("I_s/I_i".into(), best_switch.i_ratio);
    sw_ratios.insert("R_s/R_i".into(), best_switch.r_ratio);
    let s = best_switch.schedule();
    let mut schedule: BTreeMap<String, f64> = [
        ("open_below_rpm", s.open_below_rpm),
        ("close_above_rpm", s.open_below_rpm + s.hysteresis_rpm),
        ("hysteresis_rpm", s.hysteresis_rpm),
        ("dwell_s", s.dwell_s),
        ("period_s", s.period_s),
        ("valve_time_constant_s", best_switch.tau_v),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    if let Some(r) = s.road {
        schedule.insert("road_accel_m_s2".into(), r.accel_m_s2);
        schedule.insert("road_hold_s".into(), r.hold_s);
    }
    let rows = vec![
        SwitchRow {
            design: "passive",
            runup_improvement_percent: pr,
            idle_improvement_percent: pi,
            road_improvement_percent: ps,
            switch_transient_peak_m_s2: reference,
            ratios: ratios_of(&passive.ratios),
            schedule: BTreeMap::new(),
        },
        SwitchRow {
            design: "switchable",
            runup_improvement_percent: imp(best.ratios[0]),
            idle_improvement_percent: imp(best.ratios[1]),
            road_improvement_percent: imp(best.ratios[2]),
            switch_transient_peak_m_s2: best.transient_m_s2,
            ratios: sw_ratios,
            schedule,
        },
    ];
    Ok(SwitchStudy {
        baseline: plan.baseline(),
        rows,
        passive,
        switchable: best,
        passive_designs,
        passive_front,
        switchable_simulated: simulated,
        evaluations: [passive_out.evaluations, out.evaluations],
        termination: [passive_out.termination.as_str(), out.termination.as_str()],
        drive_away: [passive_trace, switch_trace],
    })
}
