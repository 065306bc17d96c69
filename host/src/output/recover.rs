//! What runs that could not clean up left behind — SIGKILL, a CPU hard limit,
//! a power cut — taken away by the next run into the same folder.
//!
//! hemopt's leftovers are recognized by name: staging folders
//! `.<name>.hemopt-staging-<pid>-<start>-<n>` and lock files
//! `.<name>.hemopt-lock`, where `<pid>` and `<start>` identify the process that
//! made the folder (its start time in clock ticks since boot, from
//! `/proc/<pid>/stat`, so that a later process given the same pid is not taken
//! for it). Before making its own staging folder, and holding the locks of its
//! own outputs, a run looks at each output name that has such leftovers in the
//! folder and, for each:
//!
//! 1. takes that name's lock without waiting (its own outputs' it holds
//!    already): a lock held by a live process (of any user) is left alone,
//!    with everything of that name;
//! 2. removes each staging folder of the name whose process is gone (no
//!    process with that pid, or one started at another time); a staging folder
//!    of the older form `.<name>.hemopt-staging-<pid>-<n>` only when no process
//!    has that pid;
//! 3. releases the lock and removes its file.
//!
//! Both tests must pass: a staging folder is made only while its name's lock
//! is held, so a free lock already says its maker is gone; the process check
//! guards against a lock file removed by hand. Without `/proc` the lock alone
//! decides. What cannot be removed (another user's, in a folder with the
//! sticky bit) stays: it blocks nothing, since the lock itself died with its
//! process and a lock file is taken by opening it for reading.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::output::lock;

/// The marker in a staging folder's name.
pub const STAGING: &str = ".hemopt-staging-";

/// The start time of process `pid` in clock ticks since boot (field 22 of
/// `/proc/<pid>/stat`), if there is such a process and `/proc` says so.
pub fn start_ticks(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name (field 2) is in parentheses and may hold spaces.
    let after = stat.get(stat.rfind(')')? + 1..)?;
    after.split_whitespace().nth(19)?.parse().ok()
}

/// This process: its pid and start time (0 where `/proc` cannot tell).
pub fn me() -> (u32, u64) {
    static ME: OnceLock<(u32, u64)> = OnceLock::new();
    *ME.get_or_init(|| {
        let pid = std::process::id();
        (pid, start_ticks(pid).unwrap_or(0))
    })
}

/// Whether the process that made a leftover is gone: `start` is its start time
/// (`None` for the older names that do not record it).
fn gone(pid: u32, start: Option<u64>) -> bool {
    if (pid, start) == (me().0, Some(me().1)) {
        return false;
    }
    if start_ticks(std::process::id()).is_none() {
        // No /proc: the free lock decides.
        return true;
    }
    match (start_ticks(pid), start) {
        (None, _) => true,
        (Some(now), Some(then)) => now != then,
        (Some(_), None) => false,
    }
}

/// The name of a new staging folder for output `name`, the `n`th of this run.
pub fn staging_name(name: &str, n: u64) -> String {
    let (pid, start) = me();
    format!(".{name}{STAGING}{pid}-{start}-{n}")
}

/// A staging folder's output name, pid and start time, from its file name.
fn parse_staging(file: &str) -> Option<(&str, u32, Option<u64>)> {
    let at = file.rfind(STAGING)?;
    let name = file
        .get(1..at)
        .filter(|n| file.starts_with('.') && !n.is_empty())?;
    let parts: Vec<&str> = file.get(at + STAGING.len()..)?.split('-').collect();
    let pid = parts.first()?.parse().ok()?;
    match parts.as_slice() {
        [_, start, n] if n.parse::<u64>().is_ok() => Some((name, pid, Some(start.parse().ok()?))),
        [_, n] if n.parse::<u64>().is_ok() => Some((name, pid, None)),
        _ => None,
    }
}

/// A lock file's output name, from its file name.
fn parse_lock(file: &str) -> Option<&str> {
    file.strip_prefix('.')?
        .strip_suffix(lock::SUFFIX)
        .filter(|n| !n.is_empty())
}

/// Take away the leftovers of gone runs in `folder` (see the module doc), where
/// this run holds the locks of the outputs `ours`; returns how many staging
/// folders were removed. Best effort: what cannot be read or removed is left.
pub fn sweep(folder: &Path, ours: &[&str]) -> usize {
    let Ok(entries) = std::fs::read_dir(folder) else {
        return 0;
    };
    let mut staging: BTreeMap<String, Vec<(PathBuf, u32, Option<u64>)>> = BTreeMap::new();
    let mut names = BTreeSet::new();
    for e in entries.flatten() {
        let file = e.file_name();
        let Some(file) = file.to_str() else { continue };
        if let Some((name, pid, start)) = parse_staging(file) {
            staging
                .entry(name.to_string())
                .or_default()
                .push((e.path(), pid, start));
            names.insert(name.to_string());
        } else if let Some(name) = parse_lock(file) {
            names.insert(name.to_string());
        }
    }
    let mut removed = 0;
    for name in names {
        // Held by a live run, or not ours to take: leave it all.
        let held = if ours.contains(&name.as_str()) {
            None
        } else {
            match lock::try_take(folder, &name) {
                Ok(Some(held)) => Some(held),
                _ => continue,
            }
        };
        for (path, pid, start) in staging.remove(&name).unwrap_or_default() {
            let is_dir = std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_dir());
            if is_dir && gone(pid, start) && std::fs::remove_dir_all(&path).is_ok() {
                removed += 1;
            }
        }
        drop(held);
    }
    removed
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn names_are_read_back() {
        let mine = staging_name("a.b-c.csv", 7);
        let (name, pid, start) = parse_staging(&mine).unwrap();
        assert_eq!((name, pid, start), ("a.b-c.csv", me().0, Some(me().1)));
        assert_eq!(
            parse_staging(".res.hemopt-staging-42-0"),
            Some(("res", 42, None))
        );
        assert_eq!(parse_staging("res.hemopt-staging-42-0"), None);
        assert_eq!(parse_staging(".res.hemopt-staging-x-0"), None);
        assert_eq!(parse_lock(".res.hemopt-lock"), Some("res"));
        assert_eq!(parse_lock(".hemopt-lock"), None);
    }

    #[test]
    fn this_process_is_alive_and_a_pid_with_another_start_is_not() {
        let (pid, start) = me();
        assert!(start > 0, "no /proc here");
        assert!(!gone(pid, Some(start)));
        assert!(!gone(1, None), "pid 1 is running");
        assert!(gone(1, Some(start_ticks(1).unwrap() + 1)));
    }

    #[test]
    fn only_the_leftovers_of_gone_processes_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        // pid 1 runs, started at its own time: a staging folder of a pid 1
        // started at another time is a leftover; one of this process is not.
        let init = start_ticks(1).unwrap();
        let dead = d.join(format!(".x.csv{STAGING}1-{}-0", init + 1));
        let live = d.join(staging_name("y.csv", 0));
        let user = d.join(".x.csv.hemopt-staging-notes");
        for p in [&dead, &live, &user] {
            std::fs::create_dir(p).unwrap();
        }
        let dead_mine = d.join(format!(".m.csv{STAGING}1-{}-0", init + 1));
        std::fs::create_dir(&dead_mine).unwrap();
        std::fs::write(d.join(".z.csv.hemopt-lock"), "").unwrap();
        let held = lock::try_take(d, "y.csv").unwrap().unwrap();
        let mine = lock::try_take(d, "m.csv").unwrap().unwrap();
        assert_eq!(sweep(d, &["m.csv"]), 2);
        assert!(!dead.exists() && !dead_mine.exists());
        assert!(live.exists() && user.exists());
        assert!(!d.join(".z.csv.hemopt-lock").exists());
        assert!(!d.join(".x.csv.hemopt-lock").exists());
        assert!(d.join(".y.csv.hemopt-lock").exists());
        assert!(d.join(".m.csv.hemopt-lock").exists());
        drop((held, mine));
    }
}
