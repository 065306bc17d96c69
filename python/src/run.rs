//! Running hemopt's work from Python: on a thread of its own, with the GIL
//! released, so that other Python threads run meanwhile and a keyboard
//! interrupt is seen while it works.
//!
//! The calling thread waits for the work in slices of [`POLL`], the GIL
//! released during each, and between them asks Python whether a signal
//! arrived (`Python::check_signals`, which runs the handlers; only the main
//! thread receives signals). On one (a `KeyboardInterrupt` for Ctrl-C), a
//! call that can be stopped has its cancel flag set and is waited for (it
//! ends at its next check, between designs, evaluations or samples; a second
//! signal stops the waiting); a call that cannot is left to finish on its
//! thread, its result dropped. Either way the signal's exception is raised.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// How often the calling thread looks for a signal while the work runs.
pub const POLL: Duration = Duration::from_millis(50);

/// The most threads a call's own pool takes.
pub const MAX_THREADS: usize = 1024;

/// The work's result once it is there.
struct Slot<R> {
    value: Mutex<Option<R>>,
    ready: Condvar,
}

impl<R> Slot<R> {
    /// Wait up to `timeout` for the result; take it when there.
    fn take_within(&self, timeout: Duration) -> Option<R> {
        let guard = self.value.lock().unwrap_or_else(|p| p.into_inner());
        let (mut guard, _) = self
            .ready
            .wait_timeout_while(guard, timeout, |v| v.is_none())
            .unwrap_or_else(|p| p.into_inner());
        guard.take()
    }
}

/// How a call may be stopped.
pub enum Stop {
    /// By setting this flag: the work checks it and ends early.
    Flag(Arc<AtomicBool>),
    /// Not at all: on a signal the work is left to finish by itself.
    Never,
}

/// Run `work` on a thread of its own (on a rayon pool of `threads` threads
/// when given, else on rayon's global pool, one thread per core), with the
/// GIL released, raising the exception of a signal that arrives meanwhile.
pub fn off_gil<R, W>(py: Python<'_>, stop: Stop, threads: Option<usize>, work: W) -> PyResult<R>
where
    R: Send + 'static,
    W: FnOnce() -> R + Send + 'static,
{
    let pool = match threads {
        None => None,
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .thread_name(|i| format!("hemopt-{i}"))
                .build()
                .map_err(|e| PyRuntimeError::new_err(format!("cannot start {n} threads: {e}")))?,
        ),
    };
    let slot = Arc::new(Slot {
        value: Mutex::new(None),
        ready: Condvar::new(),
    });
    let filled = Arc::clone(&slot);
    std::thread::Builder::new()
        .name("hemopt".into())
        .spawn(move || {
            let r = match pool {
                Some(p) => p.install(work),
                None => work(),
            };
            let mut v = filled.value.lock().unwrap_or_else(|p| p.into_inner());
            *v = Some(r);
            filled.ready.notify_all();
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a thread: {e}")))?;
    loop {
        if let Some(r) = py.detach(|| slot.take_within(POLL)) {
            return Ok(r);
        }
        if let Err(signal) = py.check_signals() {
            if let Stop::Flag(flag) = &stop {
                flag.store(true, Ordering::Relaxed);
                // It ends at its next check; its result (an interruption or
                // what it had just finished) gives way to the signal. A
                // second signal meanwhile leaves it to finish by itself.
                while py.detach(|| slot.take_within(POLL)).is_none() {
                    py.check_signals()?;
                }
            }
            return Err(signal);
        }
    }
}
