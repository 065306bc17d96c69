//! Helpers shared by the command-line tests of the host: run a binary in a
//! folder, take a snapshot of a folder, wait with a time limit. A test binary of
//! the host crate gets them, bound to its `hemopt` binary, from
//! [`cli_helpers!`](crate::cli_helpers).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// `bin args…` in `dir`, waited for.
pub fn run(bin: &str, dir: &Path, args: &[&str]) -> Output {
    Command::new(bin)
        .args(args)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

/// `bin args…` in `dir`, started.
pub fn start(bin: &str, dir: &Path, args: &[&str]) -> Child {
    Command::new(bin)
        .args(args)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Wait for `child` at most `limit`; `None` if it had to be killed.
pub fn wait_for(child: &mut Child, limit: Duration) -> Option<std::process::ExitStatus> {
    let start = Instant::now();
    loop {
        if let Some(st) = child.try_wait().unwrap() {
            return Some(st);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Send `signal` (`INT`, `TERM`, …) to `child`.
pub fn signal(child: &Child, signal: &str) {
    let st = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(st.success(), "kill -{signal} failed");
}

/// What a folder holds: every path (relative) with its contents (folders as
/// `None`, links as their target).
pub fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Option<Vec<u8>>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(dir).unwrap().to_path_buf();
            let m = std::fs::symlink_metadata(&p).unwrap();
            if m.file_type().is_symlink() {
                let t = std::fs::read_link(&p).unwrap();
                out.insert(rel, Some(t.to_string_lossy().as_bytes().to_vec()));
            } else if m.is_dir() {
                out.insert(rel, None);
                stack.push(p);
            } else {
                out.insert(rel, Some(std::fs::read(&p).unwrap()));
            }
        }
    }
    out
}

/// The names in a snapshot.
pub fn names(s: &BTreeMap<PathBuf, Option<Vec<u8>>>) -> Vec<String> {
    s.keys().map(|p| p.display().to_string()).collect()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Poll until `cond` holds, at most `limit`.
pub fn wait_until(limit: Duration, mut cond: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        if cond() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    cond()
}

/// A configuration whose `study params --quick` takes a moment (one speed,
/// short steady-state limit).
pub const SHORT_STUDY: &str =
    "[reproduce]\nquick_study_points = 1\nquick_steady_t_max_s = 0.3\nstudy_rpm_min = 3000.0\n";

/// A configuration whose `study params --quick` runs for many seconds.
pub const LONG_STUDY: &str =
    "[reproduce]\nquick_study_points = 6\nquick_steady_t_max_s = 6.0\nsteady_tol = 1e-9\n";

/// Write `text` to `dir/name`.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Declares, in a test binary of the host crate, a module `common` with the
/// helpers of [`cli`](crate::cli) and `bin`, `hemopt` and `spawn` bound to the
/// crate's `hemopt` binary (`CARGO_BIN_EXE_hemopt` is known only there).
#[macro_export]
macro_rules! cli_helpers {
    () => {
        #[allow(dead_code)]
        mod common {
            use std::path::Path;
            use std::process::{Child, Output};
            pub use $crate::cli::*;

            /// The binary under test.
            pub fn bin() -> &'static str {
                env!("CARGO_BIN_EXE_hemopt")
            }

            /// `hemopt args…` in `dir`, waited for.
            pub fn hemopt(dir: &Path, args: &[&str]) -> Output {
                run(bin(), dir, args)
            }

            /// `hemopt args…` in `dir`, started.
            pub fn spawn(dir: &Path, args: &[&str]) -> Child {
                start(bin(), dir, args)
            }
        }
    };
}
