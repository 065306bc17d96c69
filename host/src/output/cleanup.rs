//! What an interrupted run must take away: staging folders, temporary files,
//! folders hemopt created for its outputs, lock files.
//!
//! Every such path is registered here while it exists. On SIGINT, SIGTERM or
//! SIGHUP a watcher thread ([`watch_signals`]) takes the registry, removes every
//! registered path (newest first), says so on one line and ends the process with
//! 128 + the signal number. Publishing holds the registry ([`hold`]) while it
//! renames files into place, so a signal waits for the few renames to finish:
//! an output set is never left half-published by an interruption.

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

/// Start the thread that cleans up and ends the process on SIGINT, SIGTERM and
/// SIGHUP; returns once the signals are taken. If the thread cannot start, the
/// signals keep their default actions.
pub fn watch_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let (ready_tx, ready_rx) = std::sync::mpsc::sync_channel::<()>(1);
    let spawned = std::thread::Builder::new()
        .name("hemopt-signals".into())
        .spawn(move || {
            let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
            else {
                let _ = ready_tx.send(());
                return;
            };
            let _ = ready_tx.send(());
            if let Some(sig) = signals.forever().next() {
                let mut reg = hold();
                reg.remove_all();
                let name = match sig {
                    SIGINT => "SIGINT",
                    SIGTERM => "SIGTERM",
                    _ => "SIGHUP",
                };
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
