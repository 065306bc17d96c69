//! The paper's question under every duty (`hemopt study duty`, `docs/model.md`
//! §21): can model No. 2 or No. 3 stand in for model No. 1 when the mount must
//! also do its low-speed duties?
//!
//! Each simplified model is optimized on two problems, each in its own terms
//! (its own run-up objective, its idle measure — the `W_k`-weighted RMS of the
//! force it transmits at idle — and its road shake on the base that model
//! No. 1's body gives it on the road, `models::base`), all as ratios to its own
//! baseline:
//!
//! - **paper**: the run-up alone (ε = ∞, with the static travel);
//! - **two-duty**: the run-up with neither low-speed ratio above
//!   [`TWO_DUTY_LEVEL`] — no low-speed duty worse than the baseline's.
//!
//! Its best design and its distinct local optima are then put into model No. 1,
//! as in Table I, and measured there under all three duties. The share of model
//! No. 1's own improvement a simplified model delivers is its design's run-up
//! improvement in model No. 1 over model No. 1's own optimum's, on the same
//! problem; on the two-duty problem the design must also meet model No. 1's
//! low-speed constraint, or it fails the duty there.

use std::sync::Mutex;

use serde::Serialize;

use super::duty_search::{measure, search_level, Memo};
use crate::constrained::{decode, Decoded};
use crate::error::HemoptError;
use crate::models::ModelKind;
use crate::plan::{duty_value, DutyDesign, ObjectiveKind, Plan};
use crate::progress::Bar;
use crate::search::{Outcome, SearchOptions};

pub use crate::plan::TWO_DUTY_LEVEL;

/// The two problems every model is optimized on: `(name, ε)`.
pub const PROBLEMS: [(&str, f64); 2] = [("paper", f64::INFINITY), ("two-duty", TWO_DUTY_LEVEL)];

/// One model's answer to one problem, checked in model No. 1.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ModelOutcome {
    /// The model searched (1, 2 or 3).
    pub model: u8,
    /// `paper` or `two-duty`.
    pub problem: &'static str,
    /// The problem's ε (∞ for the paper's).
    pub level: f64,
    /// Its best design, measured in the model searched (none when it found no
    /// feasible design).
    pub own: Option<DutyDesign>,
    /// The same design in model No. 1.
    pub in_full: Option<DutyDesign>,
    /// The best, in model No. 1 and on the same problem, of its local optima
    /// (its best design among them).
    pub best_optimum_in_full: Option<DutyDesign>,
    /// Its distinct local optima.
    pub local_optima: usize,
    /// Whether that best of its local optima meets the problem in model No. 1.
    pub best_optimum_meets_problem_in_full: bool,
    /// Its DTS evaluations.
    pub evaluations: u64,
    /// Whether its design meets the problem in model No. 1 (static travel, and
    /// on the two-duty problem both low-speed ratios at most the level).
    pub meets_problem_in_full: bool,
    /// Its design's run-up improvement in model No. 1 over model No. 1's own
    /// optimum's on the same problem (%).
    pub share_of_full_percent: f64,
}

/// The run-up improvement of `d` (%).
fn runup_percent(d: &DutyDesign) -> f64 {
    d.improvements_percent()[0]
}

/// The feasible best design of a run and its feasible local optima, best first
/// (the best among them).
fn designs_of(out: &Outcome) -> (Option<Vec<f64>>, Vec<Vec<f64>>) {
    let best = matches!(decode(out.best.f), Decoded::Feasible(_)).then(|| out.best.x.clone());
    let optima = out
        .local_optima
        .iter()
        .filter(|o| matches!(decode(o.f), Decoded::Feasible(_)))
        .map(|o| o.x.clone())
        .collect();
    (best, optima)
}

/// Run DTS on models No. 2 and No. 3 for every problem of [`PROBLEMS`], then
/// put each answer into model No. 1 (`full`, `full_memo`). Model No. 1's own
/// rows come from its runs, `full_runs` (one per problem, in that order).
pub(super) fn compare(
    full: &Plan,
    options: &SearchOptions,
    full_memo: &Mutex<Memo>,
    full_runs: &[&Outcome],
    bar: &Bar,
) -> Result<Vec<ModelOutcome>, HemoptError> {
    let limit = full.travel_limit_mm();
    let in_full = |x: &Vec<f64>| measure(full, full_memo, x);
    let mut rows = Vec::new();
    let mut full_best = Vec::new();
    for (&(problem, level), out) in PROBLEMS.iter().zip(full_runs) {
        let (best, optima) = designs_of(out);
        let own = best.as_ref().map(in_full).transpose()?;
        full_best.push(own.as_ref().map_or(f64::NAN, runup_percent));
        rows.push(ModelOutcome {
            model: 1,
            problem,
            level,
            in_full: own.clone(),
            best_optimum_in_full: own.clone(),
            meets_problem_in_full: own.as_ref().is_some_and(|d| d.meets(level)),
            best_optimum_meets_problem_in_full: own.as_ref().is_some_and(|d| d.meets(level)),
            share_of_full_percent: if own.is_some() { 100.0 } else { f64::NAN },
            own,
            local_optima: optima.len(),
            evaluations: out.evaluations,
        });
    }
    // Model No. 2 records model No. 1's body on the road; model No. 3 stands
    // on the same record.
    let mut road = None;
    for kind in [ModelKind::Powertrain, ModelKind::Single] {
        let p = Plan::new_through(
            full.cfg(),
            kind,
            ObjectiveKind::TwoDuty,
            road.as_ref(),
            &|e| e(),
        )?;
        road = p.road().cloned();
        let memo = Mutex::new(Memo::default());
        for (&(problem, level), &reference) in PROBLEMS.iter().zip(&full_best) {
            let out = search_level(&p, &memo, level, options, bar)?;
            let (best, optima) = designs_of(&out);
            let own = best.as_ref().map(|x| measure(&p, &memo, x)).transpose()?;
            let transferred = best.as_ref().map(in_full).transpose()?;
            let mut best_in_full: Option<DutyDesign> = None;
            for x in &optima {
                let d = in_full(x)?;
                let v = duty_value(&d, level, limit);
                if best_in_full
                    .as_ref()
                    .is_none_or(|b| v < duty_value(b, level, limit))
                {
                    best_in_full = Some(d);
                }
            }
            rows.push(ModelOutcome {
                model: kind.number(),
                problem,
                level,
                own,
                meets_problem_in_full: transferred.as_ref().is_some_and(|d| d.meets(level)),
                share_of_full_percent: transferred
                    .as_ref()
                    .map_or(f64::NAN, |d| 100.0 * runup_percent(d) / reference),
                in_full: transferred,
                best_optimum_meets_problem_in_full: best_in_full
                    .as_ref()
                    .is_some_and(|d| d.meets(level)),
                best_optimum_in_full: best_in_full,
                local_optima: optima.len(),
                evaluations: out.evaluations,
            });
        }
    }
    Ok(rows)
}
