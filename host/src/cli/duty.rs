//! The duties of `hemopt objective --duty` and `hemopt simulate --duty`
//! (`models::duty`): model No. 1 at idle, on the road, or both, measured on the
//! driver's seat (ISO 2631-1 `W_k` RMS) and at the mounts (relative motion).

use std::fmt::Write as _;

use hemopt_core::objective::improvement_percent;
use serde_json::{json, Value};

use super::{work, Ctx};
use crate::config::{Config, DesignPoint, DesignSpace};
use crate::error::{design_context, HemoptError, SpeedAt};
use crate::models::duty::{
    evaluate_duty, Duty, DutyEvaluation, DutyMeasures, DutyPlan, MountMotion,
};
use crate::models::{self, ModelKind};
use crate::output::stdout::{emit, emit_json};

/// What the duty's objective measures, with its unit.
pub const DUTY_SIGNAL: &str =
    "driver-seat vertical acceleration, ISO 2631-1 W_k-weighted RMS (m/s^2)";
/// The unit of the duty's objective.
pub const DUTY_UNIT: &str = "m/s^2";

/// The duty's conditions in words.
pub fn conditions(cfg: &Config, plan: &DutyPlan) -> String {
    let mut parts = Vec::new();
    if plan.duty.idle() {
        parts.push(format!("engine at {} rpm", cfg.idle.rpm));
    } else {
        parts.push("engine off".to_string());
    }
    if plan.duty.road() {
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
        plan.window.t_start(),
        plan.window.t_end()
    )
}

/// The failure of a duty run in the user's terms.
pub fn in_run(
    cfg: &Config,
    plan: &DutyPlan,
    space: &DesignSpace,
    d: &DesignPoint,
    e: HemoptError,
) -> HemoptError {
    e.in_run(
        format!(
            "model No. 1, duty {}, {}",
            plan.duty.name(),
            design_context(space, &d.ratios())
        ),
        plan.engine_on.then_some(SpeedAt(plan.profile)),
        crate::reproduce::hint(cfg),
    )
}

/// The plan of `duty`, its work admitted for `runs` runs.
pub fn admitted_plan(ctx: &Ctx, duty: Duty, runs: f64) -> Result<DutyPlan, HemoptError> {
    let plan = DutyPlan::new(&ctx.cfg, duty)?;
    ctx.admit(&work::simulations(
        &ctx.cfg,
        ModelKind::Full,
        runs,
        plan.seconds(),
        "shorten the duty's duration_s or settle_s or change that setting",
    ))?;
    Ok(plan)
}

/// `hemopt objective --model 1 --duty …`.
pub fn objective(
    ctx: &Ctx,
    duty: Duty,
    space: &DesignSpace,
    design: &DesignPoint,
) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    let base = space.baseline();
    let same = *design == base;
    let plan = admitted_plan(ctx, duty, if same { 1.0 } else { 2.0 })?;
    let own =
        || evaluate_duty(cfg, &plan, design).map_err(|e| in_run(cfg, &plan, space, design, e));
    let (m0, e): (DutyMeasures, DutyEvaluation) = if same {
        let e = own()?;
        (e.measures, e)
    } else {
        let (r0, r1) = rayon::join(
            || {
                models::baseline::duty_baseline(cfg, &plan)
                    .map_err(|e| in_run(cfg, &plan, space, &base, e))
            },
            own,
        );
        (r0?, r1?)
    };
    let j0 = m0.objective();
    crate::error::check_reference(
        format!("model No. 1, duty {}", duty.name()),
        "seat W_k RMS",
        j0,
        "m/s^2",
        "[idle] rpm, [road] and the engine's configuration",
    )?;
    let m = e.measures;
    let imp = improvement_percent(m0.objective(), m.objective());
    let vars = crate::design::describe(cfg, ModelKind::Full, space, &design.ratios());
    let statics = crate::modes::statics::check_model(cfg, ModelKind::Full, design)
        .map_err(HemoptError::Vehicle)?;
    let names: Vec<&str> = cfg
        .vehicle
        .powertrain
        .mounts
        .iter()
        .map(|mc| mc.name.as_str())
        .collect();
    let cond = conditions(cfg, &plan);
    if ctx.json {
        let mounts = mounts_json(&m.mounts, &m0.mounts, &names);
        emit_json(&json!({
            "model": 1,
            "duty": duty.name(),
            "conditions": cond,
            "ratios": design.ratios(),
            "design": vars,
            "objective": m.objective(),
            "objective_unit": DUTY_UNIT,
            "static_check": statics,
            "baseline_objective": m0.objective(),
            "improvement_percent": imp,
            "signal": DUTY_SIGNAL,
            "seat_wk_rms_m_s2": m.seat_wk_rms_m_s2,
            "seat_wk_peak_m_s2": m.seat_wk_peak_m_s2,
            "baseline_seat_wk_peak_m_s2": m0.seat_wk_peak_m_s2,
            "mounts": mounts,
            "window_s": [plan.window.t_start(), plan.window.t_end()],
            "steps": e.stats.steps,
            "rhs_evaluations": e.stats.rhs_evals,
        }))
    } else {
        let mut s = String::new();
        let _ = writeln!(s, "model No. 1, duty {}: {DUTY_SIGNAL}", duty.name());
        let _ = writeln!(s, "  {cond}");
        s.push_str(&crate::report::design::text(&vars));
        if let Some(c) = &statics {
            s.push_str(&crate::report::design::static_line(c));
        }
        let _ = writeln!(
            s,
            "objective (seat W_k RMS) = {:.6e} {DUTY_UNIT}",
            m.objective()
        );
        let _ = writeln!(
            s,
            "baseline objective       = {:.6e} {DUTY_UNIT}",
            m0.objective()
        );
        let _ = writeln!(s, "improvement              = {imp:.3} %");
        mounts_text(&mut s, &m.mounts, &m0.mounts, &names, "body");
        emit(&s)
    }
}

/// Change of `x` against `x0` (%).
fn change(x: f64, x0: f64) -> f64 {
    100.0 * (x - x0) / x0
}

/// Each mount's relative motion against the baseline's, as `--json` gives it.
pub fn mounts_json(m: &[MountMotion], m0: &[MountMotion], names: &[&str]) -> Vec<Value> {
    m.iter()
        .zip(m0)
        .enumerate()
        .map(|(i, (a, b))| {
            json!({
                "mount": i + 1,
                "name": names.get(i),
                "relative_motion_rms_mm": a.rms_mm,
                "relative_motion_peak_mm": a.peak_mm,
                "baseline_relative_motion_rms_mm": b.rms_mm,
                "baseline_relative_motion_peak_mm": b.peak_mm,
                "rms_change_percent": change(a.rms_mm, b.rms_mm),
                "peak_change_percent": change(a.peak_mm, b.peak_mm),
            })
        })
        .collect()
}

/// Each mount's relative motion against the baseline's, a line each, the motion
/// of the engine against its `base` (body or base).
pub fn mounts_text(
    s: &mut String,
    m: &[MountMotion],
    m0: &[MountMotion],
    names: &[&str],
    base: &str,
) {
    let _ = writeln!(
        s,
        "mount relative motion along the axis, engine against {base} (RMS, peak):"
    );
    for (i, (a, b)) in m.iter().zip(m0).enumerate() {
        let _ = writeln!(
            s,
            "  mount {} ({}): {:.4} mm, {:.4} mm (baseline {:.4} mm, {:.4} mm: {:+.1} %, {:+.1} %)",
            i + 1,
            names.get(i).copied().unwrap_or(""),
            a.rms_mm,
            a.peak_mm,
            b.rms_mm,
            b.peak_mm,
            change(a.rms_mm, b.rms_mm),
            change(a.peak_mm, b.peak_mm)
        );
    }
}
