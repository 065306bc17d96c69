//! `hemopt objective --model 2|3 --duty idle|road|idle+road`: models No. 2 and
//! No. 3 under the low-speed duties (`models::reduced`), their base moving on the
//! road as model No. 1's body did with the baseline mounts; measured by the
//! `W_k`-weighted RMS of the force they transmit and their mounts' motion.

use std::fmt::Write as _;

use hemopt_core::objective::improvement_percent;
use serde_json::json;

use super::{work, Ctx};
use crate::config::{DesignPoint, DesignSpace};
use crate::error::HemoptError;
use crate::models::duty::{Duty, DutyPlan};
use crate::models::reduced::{evaluate_reduced_duty, record_body_motion, ReducedMeasures};
use crate::models::ModelKind;
use crate::output::stdout::{emit, emit_json};

/// What the objective measures, with its unit.
pub const REDUCED_SIGNAL: &str =
    "vertical force transmitted to the base, ISO 2631-1 W_k-weighted RMS (N)";

/// `hemopt objective --model 2|3 --duty …`.
pub fn objective(
    ctx: &Ctx,
    kind: ModelKind,
    duty: Duty,
    space: &DesignSpace,
    design: &DesignPoint,
) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    let plan = DutyPlan::new(cfg, duty)?;
    // The design, the baseline and (on the road) model No. 1's body: three runs
    // at most, each counted as model No. 1's (an upper bound).
    ctx.admit(&work::simulations(
        cfg,
        ModelKind::Full,
        3.0,
        plan.seconds(),
        "shorten the duty's duration_s or settle_s or change that setting",
    ))?;
    let base = space.baseline();
    let in_run = |d: &DesignPoint, e: HemoptError| super::duty::in_run(cfg, &plan, space, d, e);
    let body = match plan.road {
        Some(_) => Some(record_body_motion(cfg, &plan).map_err(|e| in_run(&base, e))?),
        None => None,
    };
    let eval = |d: &DesignPoint| -> Result<ReducedMeasures, HemoptError> {
        evaluate_reduced_duty(cfg, kind, &plan, body.as_ref(), d).map_err(|e| in_run(d, e))
    };
    let (m0, m) = if *design == base {
        let m = eval(design)?;
        (m.clone(), m)
    } else {
        let (a, b) = rayon::join(|| eval(&base), || eval(design));
        (a?, b?)
    };
    let j0 = m0.force_wk_rms_n;
    crate::error::check_reference(
        format!("model No. {}, duty {}", kind.number(), duty.name()),
        "transmitted force's W_k RMS",
        j0,
        "N",
        "[idle] rpm, [road] and the engine's configuration",
    )?;
    let imp = improvement_percent(j0, m.force_wk_rms_n);
    let vars = crate::design::describe(cfg, kind, space, &design.ratios());
    // Model No. 2's mounts are the vehicle's; model No. 3's one stands for them.
    let names: Vec<&str> = match kind {
        ModelKind::Single => vec!["model No. 3's mount"],
        ModelKind::Powertrain | ModelKind::Full => cfg
            .vehicle
            .powertrain
            .mounts
            .iter()
            .map(|mc| mc.name.as_str())
            .collect(),
    };
    let cond = super::duty::conditions(cfg, &plan);
    if ctx.json {
        let mounts = super::duty::mounts_json(&m.mounts, &m0.mounts, &names);
        emit_json(&json!({
            "model": kind.number(),
            "duty": duty.name(),
            "conditions": cond,
            "ratios": design.ratios(),
            "design": vars,
            "objective": m.force_wk_rms_n,
            "objective_unit": "N",
            "baseline_objective": j0,
            "improvement_percent": imp,
            "signal": REDUCED_SIGNAL,
            "shake_rms_mm": crate::study::duty::shake_mm(&m.mounts),
            "baseline_shake_rms_mm": crate::study::duty::shake_mm(&m0.mounts),
            "mounts": mounts,
            "window_s": [plan.window.t_start(), plan.window.t_end()],
            "steps": m.stats.steps,
            "rhs_evaluations": m.stats.rhs_evals,
        }))
    } else {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "model No. {}, duty {}: {REDUCED_SIGNAL}",
            kind.number(),
            duty.name()
        );
        let _ = writeln!(s, "  {cond}");
        if plan.road.is_some() {
            let _ = writeln!(
                s,
                "  the base moves as model No. 1's body on this road with the baseline mounts"
            );
        }
        s.push_str(&crate::report::design::text(&vars));
        let _ = writeln!(s, "objective (force W_k RMS) = {:.6e} N", m.force_wk_rms_n);
        let _ = writeln!(s, "baseline objective        = {j0:.6e} N");
        let _ = writeln!(s, "improvement               = {imp:.3} %");
        super::duty::mounts_text(&mut s, &m.mounts, &m0.mounts, &names, "base");
        emit(&s)
    }
}
