//! The ceiling beyond which a run is refused (exit status 2) unless
//! `--work-limit` lifts it, and the watchdog that stops a run far beyond its
//! estimate.

use crate::error::{num, HemoptError};
use crate::work::{cpu_time, int, round_up, Work};

/// The default ceiling (CPU-hours of the reference machine). The estimates
/// are within a factor of 2 of the CPU time the runs take
/// (`docs/performance.md`), so one hour passes every study on the defaults (the
/// longest, the full `study fidelity`, is estimated at about half an hour) and
/// refuses a run that settings make practically endless (a nanosecond RK4
/// step, a tolerance far below the default over a whole search).
pub const DEFAULT_LIMIT_CPU_HOURS: f64 = 1.0;

/// The largest ceiling `--work-limit` takes (CPU-hours).
pub const MAX_LIMIT_CPU_HOURS: f64 = 1e6;

/// The ceiling of a run's estimated work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkLimit {
    cpu_hours: f64,
}

impl WorkLimit {
    /// From `--work-limit` (CPU-hours; default [`DEFAULT_LIMIT_CPU_HOURS`]).
    pub fn from_option(h: Option<f64>) -> Result<WorkLimit, HemoptError> {
        let cpu_hours = match h {
            None => DEFAULT_LIMIT_CPU_HOURS,
            Some(h) => super::args::open_closed("--work-limit", h, 0.0, MAX_LIMIT_CPU_HOURS)?,
        };
        Ok(WorkLimit { cpu_hours })
    }
    /// Refuse `w` when it is over the ceiling.
    pub fn check(&self, w: &Work) -> Result<(), HemoptError> {
        let limit_s = self.cpu_hours * 3600.0;
        if w.cpu_seconds.is_finite() && w.steps.is_finite() && w.cpu_seconds <= limit_s {
            return Ok(());
        }
        let need = round_up(w.cpu_seconds / 3600.0 * 1.2);
        let lift = if need.is_finite() && need <= MAX_LIMIT_CPU_HOURS {
            format!(", or pass --work-limit {} to run it anyway", num(need))
        } else {
            String::new()
        };
        Err(HemoptError::Input {
            field: "--work-limit".into(),
            message: format!(
                "the estimated work, {}, is over the ceiling of {}: {}{lift}",
                w.describe(),
                cpu_time(limit_s),
                w.what
            ),
        })
    }
}

/// The watchdog's allowance: a run may take this much wall time plus
/// [`WATCHDOG_FACTOR`] times its estimated CPU time before it is stopped.
pub const WATCHDOG_BASE_S: f64 = 120.0;

/// See [`WATCHDOG_BASE_S`].
pub const WATCHDOG_FACTOR: f64 = 20.0;

/// Stop the run (exit status 1, outputs cleaned up) if it takes far longer
/// than estimated: the last guarantee that every accepted input ends, for
/// parameters whose responses outrun the estimate.
pub fn start_watchdog(w: &Work) {
    let allowance = WATCHDOG_BASE_S + WATCHDOG_FACTOR * w.cpu_seconds;
    let Ok(limit) = std::time::Duration::try_from_secs_f64(allowance.min(1e9)) else {
        return;
    };
    let estimate = w.describe();
    // Without the thread the run goes on unwatched; nothing else to do.
    let _ = std::thread::Builder::new()
        .name("hemopt-watchdog".into())
        .spawn(move || {
            std::thread::sleep(limit);
            let mut reg = crate::output::cleanup::hold();
            reg.remove_all();
            crate::output::stdout::note(&format!(
                "stopped after {} s, more than {} times the estimated work ({estimate}): some parameter makes the response far faster than the integrator can follow (e.g. a very small hem.x_0 or single.mass_kg, or a very tight integrator.rtol); check the configuration",
                int(limit.as_secs_f64()),
                int(WATCHDOG_FACTOR)
            ));
            std::process::exit(1);
        });
}
