//! One design in one model under one scenario, against the baseline design
//! under the same: what `hemopt objective` reports ([`assess`]), whole, for
//! `report::assessment` to render.
//!
//! - **run-up** (the paper's objective): the band-limited mean square of the
//!   model's signal (model No. 1: driver-seat acceleration; models No. 2 and
//!   No. 3: the force to the ground);
//! - **idle, road, idle+road**: the signal's ISO 2631-1 `W_k`-weighted RMS, and
//!   each mount's relative motion along its axis against the baseline's; models
//!   No. 2 and No. 3 feel the road through their base, model No. 1's body on it
//!   with the baseline mounts.

use serde::Serialize;

use hemopt_core::objective::improvement_percent;

use crate::config::{Config, DesignPoint};
use crate::cpu_time::WorkFigures;
use crate::design::{describe, DesignVariable};
use crate::error::{HemoptError, SpeedAt};
use crate::models::{self, base, Measures, ModelKind, MountMotion};
use crate::modes::StaticCheck;
use crate::scenario::{Duty, Scenario};

/// One mount's relative motion against the baseline's.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MountReport {
    /// The mount's number (from 1).
    pub mount: usize,
    /// Its name in the configuration.
    pub name: String,
    /// RMS of its relative motion along its axis (mm).
    pub relative_motion_rms_mm: f64,
    /// Largest magnitude of it (mm).
    pub relative_motion_peak_mm: f64,
    /// The baseline's RMS (mm).
    pub baseline_relative_motion_rms_mm: f64,
    /// The baseline's peak (mm).
    pub baseline_relative_motion_peak_mm: f64,
    /// Change of the RMS against the baseline's (%).
    pub rms_change_percent: f64,
    /// Change of the peak against the baseline's (%).
    pub peak_change_percent: f64,
}

/// The low-speed duties' figures of an assessment.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DutyFigures {
    /// The duty in words: the engine, the road, the averaging window.
    pub conditions: String,
    /// Whether the model stands on model No. 1's body on the road (models
    /// No. 2 and No. 3 on a road).
    pub on_moving_base: bool,
    /// The signal's largest `W_k`-weighted magnitude in the window (in
    /// `objective_unit`).
    pub signal_wk_peak: f64,
    /// The baseline's.
    pub baseline_signal_wk_peak: f64,
    /// The RMS over the mounts of each one's RMS relative motion (mm).
    pub shake_rms_mm: f64,
    /// The baseline's (mm).
    pub baseline_shake_rms_mm: f64,
    /// Each mount against the baseline.
    pub mounts: Vec<MountReport>,
    /// The averaging window `[start, end]` (s).
    pub window_s: [f64; 2],
}

/// One design against the baseline.
#[derive(Debug, Clone, Serialize)]
pub struct Assessment {
    /// Model number.
    pub model: u8,
    /// The duty.
    pub duty: Duty,
    /// Ratios, in the order of `[design] variables`.
    pub ratios: Vec<f64>,
    /// Each variable with its value in this model.
    pub design: Vec<DesignVariable>,
    /// The design's objective (in `objective_unit`).
    pub objective: f64,
    /// Its unit.
    pub objective_unit: &'static str,
    /// What it measures, with the unit.
    pub signal: &'static str,
    /// The design's static check (models No. 1 and No. 2).
    pub static_check: Option<StaticCheck>,
    /// The baseline's objective.
    pub baseline_objective: f64,
    /// `100 (J₀ − J) / J₀` (%).
    pub improvement_percent: f64,
    /// The largest band-limited magnitude of the signal (run-up).
    pub peak: f64,
    /// The low-speed duties' figures (none for the run-up).
    #[serde(flatten)]
    pub duty_figures: Option<DutyFigures>,
    /// Integrator steps of the design's run.
    pub steps: u64,
    /// Right-hand sides of the design's run.
    pub rhs_evaluations: u64,
    /// The estimated and the measured work.
    pub work: WorkFigures,
}

/// The conditions of `scenario` under `cfg`, in words.
pub fn conditions(cfg: &Config, scenario: &Scenario) -> String {
    let mut parts = Vec::new();
    if scenario.engine_on() {
        parts.push(format!(
            "engine at {} rpm",
            crate::error::num(scenario.profile().rpm(scenario.window().t_start()))
        ));
    } else {
        parts.push("engine off".to_string());
    }
    if scenario.road().is_some() {
        let r = &cfg.road;
        let class = match r.class {
            crate::road::RoadClass::Smooth => "smooth road".to_string(),
            c => format!(
                "ISO 8608 class {c:?} road (seed {}, left–right coherence {})",
                r.seed, r.coherence
            ),
        };
        parts.push(format!("{class} at {} km/h", r.speed_kmh));
        if r.obstacle.height_mm != 0.0 {
            parts.push(format!(
                "obstacle {} mm high, {} m long, {:?} side(s), met at {} s",
                r.obstacle.height_mm, r.obstacle.length_m, r.obstacle.side, r.obstacle.at_s
            ));
        }
    }
    format!(
        "{}; averaged over {}–{} s",
        parts.join("; "),
        scenario.window().t_start(),
        scenario.window().t_end()
    )
}

/// Change of `x` against `x0` (%).
fn change(x: f64, x0: f64) -> f64 {
    100.0 * (x - x0) / x0
}

/// Each mount's motion against the baseline's.
fn mounts(names: &[String], m: &[MountMotion], m0: &[MountMotion]) -> Vec<MountReport> {
    m.iter()
        .zip(m0)
        .enumerate()
        .map(|(i, (a, b))| MountReport {
            mount: i + 1,
            name: names.get(i).cloned().unwrap_or_default(),
            relative_motion_rms_mm: a.rms_mm,
            relative_motion_peak_mm: a.peak_mm,
            baseline_relative_motion_rms_mm: b.rms_mm,
            baseline_relative_motion_peak_mm: b.peak_mm,
            rms_change_percent: change(a.rms_mm, b.rms_mm),
            peak_change_percent: change(a.peak_mm, b.peak_mm),
        })
        .collect()
}

/// The scenario of `duty` for model `kind`: on a road, models No. 2 and No. 3
/// stand on model No. 1's body, recorded once for the design and the baseline.
pub fn scenario_for(cfg: &Config, kind: ModelKind, duty: Duty) -> Result<Scenario, HemoptError> {
    let s = Scenario::new(cfg, duty)?;
    if kind.feels_road_through_base() {
        base::with_body(cfg, s)
    } else {
        Ok(s)
    }
}

/// The objective of `duty` among a run's measures: the run-up's band-limited
/// mean square, the low-speed duties' `W_k` RMS.
pub fn duty_objective(duty: Duty, m: &Measures) -> f64 {
    match duty {
        Duty::RunUp => m.objective,
        Duty::Idle | Duty::Road | Duty::IdleRoad => m.wk_rms,
    }
}

/// The unit of `duty`'s objective in model `kind`, and what it measures.
pub fn duty_unit(duty: Duty, kind: ModelKind) -> (&'static str, &'static str) {
    match duty {
        Duty::RunUp => (kind.objective_unit(), kind.objective_signal()),
        Duty::Idle | Duty::Road | Duty::IdleRoad => (kind.signal_unit(), kind.duty_signal()),
    }
}

/// `design` in model `kind` under `duty`, against the baseline design under
/// the same scenario (run side by side; once when the design is the baseline).
/// `estimated_cpu_s` is the estimate the run was admitted with.
pub fn assess(
    cfg: &Config,
    kind: ModelKind,
    duty: Duty,
    design: &DesignPoint,
    estimated_cpu_s: f64,
) -> Result<Assessment, HemoptError> {
    let clock = crate::cpu_time::CpuClock::start();
    let space = cfg.design_space()?;
    let base_design = space.baseline();
    let in_run = |d: &DesignPoint, e: HemoptError, s: &Scenario| {
        e.in_run(
            format!(
                "model No. {}, duty {}, {}",
                kind.number(),
                duty.name(),
                space.context(&d.ratios())
            ),
            s.engine_on().then_some(SpeedAt(*s.profile())),
            crate::study::hint(cfg),
        )
    };
    let scenario = scenario_for(cfg, kind, duty).map_err(|e| {
        let s = Scenario::new(cfg, duty);
        match s {
            Ok(s) => in_run(&base_design, e, &s),
            Err(_) => e,
        }
    })?;
    let run = |d: &DesignPoint| -> Result<Measures, HemoptError> {
        models::measure(cfg, kind, d, &scenario).map_err(|e| in_run(d, e, &scenario))
    };
    let (m0, m) = if *design == base_design {
        let m = run(design)?;
        (m.clone(), m)
    } else {
        let (a, b) = rayon::join(|| run(&base_design), || run(design));
        (a?, b?)
    };
    let (objective, j0) = (duty_objective(duty, &m), duty_objective(duty, &m0));
    let (unit, signal) = duty_unit(duty, kind);
    let what = if duty == Duty::RunUp {
        "objective"
    } else {
        "W_k RMS"
    };
    crate::error::check_reference(
        format!("model No. {}, duty {}", kind.number(), duty.name()),
        what,
        j0,
        unit,
        "[idle] rpm, [road], single.force_fraction and the engine's configuration",
    )?;
    let duty_figures = (duty != Duty::RunUp).then(|| DutyFigures {
        conditions: conditions(cfg, &scenario),
        on_moving_base: scenario.base().is_some(),
        signal_wk_peak: m.wk_peak,
        baseline_signal_wk_peak: m0.wk_peak,
        shake_rms_mm: m.shake_mm(),
        baseline_shake_rms_mm: m0.shake_mm(),
        mounts: mounts(&kind.mount_names(cfg), &m.mounts, &m0.mounts),
        window_s: [scenario.window().t_start(), scenario.window().t_end()],
    });
    let static_check =
        crate::modes::statics::check_model(cfg, kind, design).map_err(HemoptError::Vehicle)?;
    Ok(Assessment {
        model: kind.number(),
        duty,
        ratios: design.ratios(),
        design: describe(cfg, kind, &space, &design.ratios()),
        objective,
        objective_unit: unit,
        signal,
        static_check,
        baseline_objective: j0,
        improvement_percent: improvement_percent(j0, objective),
        peak: m.peak,
        duty_figures,
        steps: m.stats.steps,
        rhs_evaluations: m.stats.rhs_evals,
        work: WorkFigures {
            estimated_cpu_s,
            cpu_s: clock.seconds(),
        },
    })
}
