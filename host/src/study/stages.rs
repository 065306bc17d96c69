//! The stages of `reproduce` side by side on rayon's pool: each evaluation of
//! every stage runs in the pool (handed to it from a stage's own thread, or run
//! in place on a thread of the pool), metered — the CPU time of the thread that
//! ran it ([`crate::cpu_time::thread_cpu_seconds`]) and the span from a stage's
//! first evaluation to its last — and refused once a stage has failed, so that
//! the first failure ends the run soon.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use crate::cpu_time::thread_cpu_seconds;
use crate::error::HemoptError;

/// How many stages are metered: parameter study, optimizations, transfer, Fig. 4.
pub const STAGES: usize = 4;

/// The CPU time and the span of one stage's evaluations, metered as they run.
#[derive(Debug)]
struct StageMeter {
    /// CPU time of its evaluations (ns, each on the thread that ran it).
    cpu_ns: AtomicU64,
    /// Start of its first evaluation and end of its last (ns from the run's start).
    first_ns: AtomicU64,
    last_ns: AtomicU64,
}

impl Default for StageMeter {
    fn default() -> Self {
        StageMeter {
            cpu_ns: AtomicU64::new(0),
            first_ns: AtomicU64::new(u64::MAX),
            last_ns: AtomicU64::new(0),
        }
    }
}

/// What the stages running side by side share: their meters, and the first
/// failure (after which no stage starts another evaluation).
#[derive(Debug)]
pub struct Stages {
    start: Instant,
    meters: [StageMeter; STAGES],
    failure: Mutex<Option<HemoptError>>,
    failed: AtomicBool,
}

impl Stages {
    /// No evaluation yet; spans counted from `start`.
    pub fn new(start: Instant) -> Self {
        Stages {
            start,
            meters: Default::default(),
            failure: Mutex::new(None),
            failed: AtomicBool::new(false),
        }
    }

    /// Run `eval`, an evaluation of stage `stage` (< [`STAGES`]), on rayon's
    /// pool (where every stage's evaluations take their turns), metered;
    /// refused with [`stopped`] once a stage has failed.
    pub fn run<T: Send>(
        &self,
        stage: usize,
        eval: &(dyn Fn() -> Result<T, HemoptError> + Sync),
    ) -> Result<T, HemoptError> {
        if self.failed.load(Ordering::Relaxed) {
            return Err(stopped());
        }
        rayon::scope(|_| {
            let ns = |d: std::time::Duration| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX);
            let t0 = ns(self.start.elapsed());
            let c0 = thread_cpu_seconds();
            let r = eval();
            let t1 = ns(self.start.elapsed());
            // Where the thread's CPU time cannot be read, its wall time stands in.
            let cpu = match (c0, thread_cpu_seconds()) {
                (Some(a), Some(b)) => ((b - a).max(0.0) * 1e9) as u64,
                _ => t1.saturating_sub(t0),
            };
            if let Some(m) = self.meters.get(stage) {
                m.cpu_ns.fetch_add(cpu, Ordering::Relaxed);
                m.first_ns.fetch_min(t0, Ordering::Relaxed);
                m.last_ns.fetch_max(t1, Ordering::Relaxed);
            }
            r
        })
    }

    /// `r`, or `None` after keeping its error as the run's failure if it is the
    /// first (later ones are consequences or come second); from then on
    /// [`Stages::run`] refuses.
    pub fn keep<T>(&self, r: Result<T, HemoptError>) -> Option<T> {
        match r {
            Ok(v) => Some(v),
            Err(e) => {
                if !self.failed.swap(true, Ordering::Relaxed) {
                    if let Ok(mut f) = self.failure.lock() {
                        *f = Some(e);
                    }
                }
                None
            }
        }
    }

    /// The first failure kept by [`Stages::keep`], taken out.
    pub fn failure(&self) -> Option<HemoptError> {
        self.failure.lock().ok().and_then(|mut f| f.take())
    }

    /// Each stage's CPU time and span (s).
    pub fn seconds(&self) -> ([f64; STAGES], [f64; STAGES]) {
        let s = |ns: u64| ns as f64 * 1e-9;
        (
            self.meters
                .each_ref()
                .map(|m| s(m.cpu_ns.load(Ordering::Relaxed))),
            self.meters.each_ref().map(|m| {
                let (a, b) = (
                    m.first_ns.load(Ordering::Relaxed),
                    m.last_ns.load(Ordering::Relaxed),
                );
                s(b.saturating_sub(a))
            }),
        )
    }
}

/// The error of a stage that stopped without one of its own: never the one
/// told, since the failure that stopped it is.
pub fn stopped() -> HemoptError {
    HemoptError::Input {
        field: "reproduce".into(),
        message: "stopped: another stage failed".into(),
    }
}
