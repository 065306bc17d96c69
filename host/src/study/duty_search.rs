//! The searches of the duty study (`duty.rs`, `duty_models.rs`): a design under
//! every duty in a plan's model, each measured once per model (`Memo`,
//! `measure`), and DTS at one ε level with the baseline as its incumbent
//! (`search_level`).

use std::collections::HashMap;
use std::sync::Mutex;

use crate::error::HemoptError;
use crate::plan::{duty_value, DutyDesign, Plan};
use crate::progress::Bar;
use crate::search::{search, Outcome, Problem, SearchOptions};

/// Every design a study's searches evaluated in one model, each once.
#[derive(Default)]
pub(crate) struct Memo {
    pub(crate) seen: HashMap<Vec<u64>, DutyDesign>,
    /// Designs simulated (each: run-up, idle and road).
    pub(crate) simulated: u64,
}

/// The exact bit pattern of a design's ratios.
pub(crate) fn key(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// The design at `x` under every duty in `plan`'s model, from `memo` when seen.
pub(crate) fn measure(
    plan: &Plan,
    memo: &Mutex<Memo>,
    x: &[f64],
) -> Result<DutyDesign, HemoptError> {
    if let Some(d) = memo.lock().ok().and_then(|m| m.seen.get(&key(x)).cloned()) {
        return Ok(d);
    }
    let d = plan.duty_design(&plan.space().point("design", x)?)?;
    if let Ok(mut m) = memo.lock() {
        if m.seen.insert(key(x), d.clone()).is_none() && d.feasible {
            m.simulated += 1;
        }
    }
    Ok(d)
}

/// DTS on `plan`'s model at level `level` (every design through `memo`), the
/// baseline its incumbent, ticking `bar` once per evaluation.
pub(crate) fn search_level(
    plan: &Plan,
    memo: &Mutex<Memo>,
    level: f64,
    options: &SearchOptions,
    bar: &Bar,
) -> Result<Outcome, HemoptError> {
    let limit = plan.travel_limit_mm();
    let f = |x: &[f64]| measure(plan, memo, x).map(|d| duty_value(&d, level, limit));
    let problem = Problem {
        lower: plan.space().lower(),
        upper: plan.space().upper(),
        objective: &f,
    };
    // The baseline is the incumbent: a search that finds nothing better keeps it.
    let mut options = options.clone();
    options.incumbent = plan.incumbent(level);
    search(&problem, &options, &mut |_, _, _| bar.inc())
}
