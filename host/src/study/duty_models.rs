//! The paper's question under every duty (`hemopt study duty`, `docs/model.md`
//! §21): can model No. 2 or No. 3 stand in for model No. 1 when the mount must
//! also do its low-speed duties?
//!
//! Each simplified model is optimized on two problems, each in its own terms
//! (its own run-up objective, its idle measure — the `W_k`-weighted RMS of the
//! force it transmits at idle — and its road shake on the base that model
//! No. 1's body gives it on the road, `models::reduced`), all as ratios to its own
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

use super::duty_measure::{measure, plans, value, DutyDesign, Memo, Plans};
use crate::config::{Config, DesignSpace};
use crate::constrained::{decode, Decoded};
use crate::dts_driver::{minimize_fallible_observed, DriverOptions, DtsOutcome};
use crate::error::HemoptError;
use crate::models::reduced::ReducedBase;
use crate::models::ModelKind;
use crate::progress::Bar;

/// The level of the two-duty problem: neither low-speed ratio above 1.
pub const TWO_DUTY_LEVEL: f64 = 1.0;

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

/// Whether `d` (measured in model No. 1) meets the problem of level `level`.
fn meets(d: &DutyDesign, level: f64) -> bool {
    d.feasible && (!level.is_finite() || d.low_ratio() <= level)
}

/// The run-up improvement of `d` (%).
fn runup_percent(d: &DutyDesign) -> f64 {
    d.improvements_percent()[0]
}

/// The feasible best design of a run and its feasible local optima, best first
/// (the best among them).
fn designs_of<const N: usize>(out: &DtsOutcome<N>) -> (Option<[f64; N]>, Vec<[f64; N]>) {
    let best = matches!(decode(out.best.f), Decoded::Feasible(_)).then_some(out.best.x);
    let optima = out
        .local_optima
        .iter()
        .filter(|o| matches!(decode(o.f), Decoded::Feasible(_)))
        .map(|o| o.x)
        .collect();
    (best, optima)
}

/// Run DTS on `p`'s model for every problem of [`PROBLEMS`], then put each
/// answer into model No. 1 (`full`, `full_memo`). Model No. 1's own rows come
/// from its runs, `full_runs` (one per problem, in that order).
#[allow(clippy::too_many_arguments)]
pub(super) fn compare<const N: usize>(
    cfg: &Config,
    space: &DesignSpace,
    opts: &DriverOptions,
    seed: u64,
    full: &Plans,
    full_memo: &Mutex<Memo>,
    full_runs: &[&DtsOutcome<N>],
    bar: &Bar,
) -> Result<Vec<ModelOutcome>, HemoptError> {
    let (lower, upper) = space.box_arrays::<N>();
    let limit = full.travel_limit_mm;
    let body: ReducedBase = crate::models::reduced::record_body_motion(cfg, &full.road)?;
    let in_full = |x: &[f64; N]| measure(cfg, space, full, full_memo, x);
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
            meets_problem_in_full: own.as_ref().is_some_and(|d| meets(d, level)),
            best_optimum_meets_problem_in_full: own.as_ref().is_some_and(|d| meets(d, level)),
            share_of_full_percent: if own.is_some() { 100.0 } else { f64::NAN },
            own,
            local_optima: optima.len(),
            evaluations: out.evaluations,
        });
    }
    for kind in [ModelKind::Powertrain, ModelKind::Single] {
        let p = plans(cfg, kind, Some(body.clone()))?;
        let memo = Mutex::new(Memo::default());
        for (&(problem, level), &reference) in PROBLEMS.iter().zip(&full_best) {
            let f = |x: &[f64; N]| -> Result<f64, HemoptError> {
                measure(cfg, space, &p, &memo, x).map(|d| value(&d, level, limit))
            };
            let out = minimize_fallible_observed(f, lower, upper, opts, seed, |_, _, _| bar.inc())?;
            let (best, optima) = designs_of(&out);
            let own = best
                .as_ref()
                .map(|x| measure(cfg, space, &p, &memo, x))
                .transpose()?;
            let transferred = best.as_ref().map(in_full).transpose()?;
            let mut best_in_full: Option<DutyDesign> = None;
            for x in &optima {
                let d = in_full(x)?;
                let v = value(&d, level, limit);
                if best_in_full
                    .as_ref()
                    .is_none_or(|b| v < value(b, level, limit))
                {
                    best_in_full = Some(d);
                }
            }
            rows.push(ModelOutcome {
                model: kind.number(),
                problem,
                level,
                own,
                meets_problem_in_full: transferred.as_ref().is_some_and(|d| meets(d, level)),
                share_of_full_percent: transferred
                    .as_ref()
                    .map_or(f64::NAN, |d| 100.0 * runup_percent(d) / reference),
                in_full: transferred,
                best_optimum_meets_problem_in_full: best_in_full
                    .as_ref()
                    .is_some_and(|d| meets(d, level)),
                best_optimum_in_full: best_in_full,
                local_optima: optima.len(),
                evaluations: out.evaluations,
            });
        }
    }
    Ok(rows)
}
