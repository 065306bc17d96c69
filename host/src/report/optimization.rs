//! `hemopt optimize`'s outcome for people: the multi-fidelity stages (when
//! there were), what was minimized, the baseline, the optimum with its design,
//! static check and bound notes, the distinct local optima, and the search's
//! figures.

use std::fmt::Write as _;

use crate::models::format_ratios;
use crate::study::fidelity::FidelityRun;
use crate::study::optimization::Optimization;

/// The optimization as text.
pub fn text(o: &Optimization) -> String {
    let r = &o.result;
    let unit = o.objective_unit;
    let mut s = String::new();
    if let Some(f) = &o.fidelity {
        s.push_str(&fidelity_text(f));
    }
    let _ = writeln!(s, "model No. {}: {}", r.model, o.signal);
    if !o.meets_objective {
        let _ = writeln!(
            s,
            "no design found meets the objective's constraints: keep the baseline"
        );
    }
    let _ = writeln!(s, "baseline objective {:.6e} {unit}", r.baseline_objective);
    if r.improved {
        let _ = writeln!(
            s,
            "best design found, ratios {}: objective {:.6e} {unit}, improvement {:.2} %",
            format_ratios(&r.global.ratios),
            r.global.objective,
            r.global.improvement_percent
        );
    } else {
        let _ = writeln!(
            s,
            "no design better than the baseline was found in {} evaluations: keep the baseline (ratios {})",
            r.evaluations,
            format_ratios(&r.global.ratios)
        );
    }
    if let Some(vars) = &r.global.design {
        s.push_str(&super::design::text(vars));
    }
    for note in &o.bound_notes {
        let _ = writeln!(s, "  note: {note}");
    }
    if let Some(c) = &o.static_check {
        s.push_str(&super::design::static_line(c));
    }
    for (k, l) in r.local_optima.iter().enumerate() {
        let _ = writeln!(
            s,
            "  optimum {}: ratios {}: objective {:.6e} {unit}, improvement {:.2} %",
            k + 1,
            format_ratios(&l.ratios),
            l.objective,
            l.improvement_percent
        );
    }
    let _ = writeln!(
        s,
        "{} evaluations, stopped: {}",
        r.evaluations, r.termination
    );
    if r.failed_evaluations > 0 {
        let _ = writeln!(
            s,
            "{} evaluations failed and counted as the worst value{}",
            r.failed_evaluations,
            r.first_failure
                .as_ref()
                .map_or(String::new(), |f| format!("; the first, {f}"))
        );
    }
    s
}

/// The stages of a multi-fidelity run, for people.
fn fidelity_text(f: &FidelityRun) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "multi-fidelity through model No. {}: its global optimum improves model No. 1 by {:.2} %, the best of its optima there by {:.2} %; {:.1} s of CPU time in all",
        f.via,
        f.transferred.first().map_or(f64::NAN, |g| g.improvement_percent),
        f.transferred
            .iter()
            .map(|t| t.improvement_percent)
            .fold(f64::NEG_INFINITY, f64::max),
        f.cpu_s
    );
    for c in &f.stages {
        let _ = writeln!(
            s,
            "  {:<31} model No. {}: {:>5} evaluations, {:>8.1} s CPU",
            c.stage, c.model, c.evaluations, c.cpu_s
        );
    }
    s
}
