//! What an interrupted run must take away: staging folders, temporary files,
//! folders hemopt created for its outputs, lock files.
//!
//! Every such path is registered here while it exists. On a signal that ends a
//! process ([`SIGNALS`]: SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2,
//! SIGALRM, SIGXCPU, SIGXFSZ) a watcher thread
//! ([`watch_signals`]) takes the registry, removes every registered path
//! (newest first), says so on one line and ends the process with 128 + the
//! signal number. A signal ignored when hemopt started (`nohup`, a shell's
//! background job) stays ignored. Publishing holds the registry ([`hold`])
//! while it renames files into place, so a signal waits for the few renames to
//! finish: an output set is never left half-published by an interruption.
//! SIGKILL (and a CPU-time hard limit, which the kernel enforces with SIGKILL)
//! cannot be handled: what such a run leaves, the next run into the same
//! folder takes away ([`crate::output::recover`]).

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

/// A path to remove when the run is interrupted.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Entry {
    /// A folder and everything in it (staging).
    Tree(PathBuf),
    /// A file (a lock file).
    File(PathBuf),
    /// A folder hemopt created for an output; removed only when empty.
    EmptyDir(PathBuf),
}

impl Entry {
    /// Remove the path, ignoring what is already gone.
    pub fn remove(&self) {
        // Best effort: a path already gone is what we want; another failure has
        // no one to report to on the way out.
        let _ = match self {
            Entry::Tree(p) => std::fs::remove_dir_all(p),
            Entry::File(p) => std::fs::remove_file(p),
            Entry::EmptyDir(p) => std::fs::remove_dir(p),
        };
    }
}

/// The registered paths, each with its token.
#[derive(Debug, Default)]
pub struct Registry {
    next: u64,
    entries: Vec<(u64, Entry)>,
}

impl Registry {
    /// Register `e`; the token takes it off again.
    pub fn add(&mut self, e: Entry) -> Token {
        self.next += 1;
        self.entries.push((self.next, e));
        Token(self.next)
    }
    /// Take the entry of `t` off the registry (it was published or removed).
    pub fn forget(&mut self, t: Token) {
        self.entries.retain(|(k, _)| *k != t.0);
    }
    /// Remove every registered path, newest first, and forget them.
    pub fn remove_all(&mut self) {
        while let Some((_, e)) = self.entries.pop() {
            e.remove();
        }
    }
}

/// The handle of a registered path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Token(u64);

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    next: 0,
    entries: Vec::new(),
});

/// The registry, held: a signal's clean-up waits until the guard is dropped.
pub fn hold() -> MutexGuard<'static, Registry> {
    REGISTRY.lock().unwrap_or_else(|p| p.into_inner())
}

/// Register `e` for removal on interruption.
pub fn register(e: Entry) -> Token {
    hold().add(e)
}

/// Take `t` off the registry.
pub fn forget(t: Token) {
    hold().forget(t);
}

/// The signals whose default action ends the process and that hemopt handles
/// by cleaning up first.
/// (SIGPROF and SIGVTALRM, the profilers' timers, are left to them.)
pub const SIGNALS: [i32; 9] = {
    use signal_hook::consts::*;
    [
        SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGXCPU, SIGXFSZ,
    ]
};

/// The signals ignored when the process started (`SigIgn` of
/// `/proc/self/status`, a bit mask of signal numbers minus one).
fn ignored_at_start() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("SigIgn:"))
                .and_then(|m| u64::from_str_radix(m.trim(), 16).ok())
        })
        .unwrap_or(0)
}

/// The signals [`watch_signals`] takes: those of [`SIGNALS`] not in the mask
/// `ignored` (bit `n - 1` for signal `n`, as `SigIgn` of `/proc/self/status`).
pub fn handled(ignored: u64) -> Vec<i32> {
    SIGNALS
        .iter()
        .copied()
        .filter(|&s| s >= 1 && ignored & (1u64 << (s - 1)) == 0)
        .collect()
}

/// Start the thread that cleans up and ends the process on the signals of
/// [`handled`]; returns once the signals are taken. If the thread cannot start,
/// the signals keep their default actions.
pub fn watch_signals() {
    let signals = handled(ignored_at_start());
    let (ready_tx, ready_rx) = std::sync::mpsc::sync_channel::<()>(1);
    let spawned = std::thread::Builder::new()
        .name("hemopt-signals".into())
        .spawn(move || {
            let Ok(mut signals) = signal_hook::iterator::Signals::new(signals) else {
                let _ = ready_tx.send(());
                return;
            };
            let _ = ready_tx.send(());
            if let Some(sig) = signals.forever().next() {
                let mut reg = hold();
                reg.remove_all();
                let name = signal_hook::low_level::signal_name(sig).unwrap_or("a signal");
                crate::output::stdout::note(&format!(
                    "interrupted by {name}: unfinished outputs removed, earlier ones left as they were"
                ));
                std::process::exit(128 + sig);
            }
        });
    if spawned.is_ok() {
        // Wait until the handlers are in place (or failed to be).
        let _ = ready_rx.recv();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_signal_ignored_at_start_stays_ignored() {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGQUIT};
        assert_eq!(handled(0), SIGNALS.to_vec());
        let nohup_in_background = (1 << (SIGHUP - 1)) | (1 << (SIGINT - 1)) | (1 << (SIGQUIT - 1));
        let h = handled(nohup_in_background);
        assert_eq!(h.len(), SIGNALS.len() - 3);
        assert!(!h.contains(&SIGHUP) && !h.contains(&SIGINT) && !h.contains(&SIGQUIT));
    }
}
