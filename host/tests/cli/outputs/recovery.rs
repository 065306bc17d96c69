//! What killed runs leave, taken away by the next run into the same folder
//! (only hemopt's, only when their process is gone); the signals that end a
//! process handled like SIGTERM (in `outputs.rs`); the thread count capped;
//! inputs that never end refused.

use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use super::one_line;
use crate::common::*;

/// The names in `dir` (not recursive) that contain `part`.
fn named(dir: &Path, part: &str) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(part))
        .collect();
    v.sort();
    v
}

/// A 600 s `simulate` into `out` in `dir`, started, once its own staging
/// folder holds data.
fn long_run(mut cmd: Command, dir: &Path, out: &str) -> Child {
    let child = cmd
        .args([
            "simulate",
            "--model",
            "3",
            "--rpm",
            "3000",
            "--duration",
            "600",
            "--out",
            out,
        ])
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let staging = format!(".{out}.hemopt-staging-{}-", child.id());
    assert!(
        wait_until(Duration::from_secs(20), || {
            named(dir, &staging)
                .iter()
                .any(|s| std::fs::metadata(dir.join(s).join(out)).is_ok_and(|m| m.len() > 0))
        }),
        "{out}: no staging folder with data"
    );
    child
}

fn short_run(dir: &Path, out: &str) -> std::process::Output {
    hemopt(
        dir,
        &[
            "simulate",
            "--model",
            "3",
            "--rpm",
            "3000",
            "--duration",
            "0.01",
            "--out",
            out,
        ],
    )
}

fn kill(child: &mut Child, sig: &str) -> Option<i32> {
    signal(child, sig);
    let st = wait_for(child, Duration::from_secs(20)).expect("did not end");
    std::os::unix::process::ExitStatusExt::signal(&st).or(st.code())
}

#[test]
fn what_a_killed_run_leaves_the_next_run_into_the_folder_takes_away() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut first = long_run(Command::new(bin()), d, "k.csv");
    assert_eq!(kill(&mut first, "KILL"), Some(9));
    let left = named(d, ".k.csv.hemopt-");
    assert_eq!(left.len(), 2, "a staging folder and the lock: {left:?}");
    // The next run into the same file takes the first's staging away.
    let mut second = long_run(Command::new(bin()), d, "k.csv");
    let now = named(d, ".k.csv.hemopt-");
    assert_eq!(now.len(), 2, "{now:?}");
    assert!(!now.contains(&left[1]), "{now:?}");
    assert_eq!(kill(&mut second, "KILL"), Some(9));
    assert_eq!(named(d, ".k.csv.hemopt-").len(), 2);
    // A live run into another file of the folder keeps its staging.
    let mut live = long_run(Command::new(bin()), d, "live.csv");
    let out = short_run(d, "other.csv");
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(named(d, ".k.csv.").is_empty(), "{:?}", named(d, ".k.csv."));
    assert_eq!(
        named(d, ".live.csv.hemopt-").len(),
        2,
        "the live run's staging and lock"
    );
    assert_eq!(kill(&mut live, "TERM"), Some(143));
    assert_eq!(
        names(&snapshot(d)),
        [".hemopt-files.json", "other.csv"],
        "left behind"
    );
}

/// The start time of process `pid` (field 22 of /proc/pid/stat).
fn start_of(pid: u32) -> u64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
    let after = &stat[stat.rfind(')').unwrap() + 1..];
    after.split_whitespace().nth(19).unwrap().parse().unwrap()
}

#[test]
fn only_hemopts_leftovers_of_gone_processes_are_taken_away() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut gone = Command::new("true").spawn().unwrap();
    gone.wait().unwrap();
    let init = start_of(1);
    let me = std::process::id();
    let cases = [
        // (folder, removed)
        (format!(".s.csv.hemopt-staging-{}-5-0", gone.id()), true),
        // pid 1 runs, but started at another time: a reused pid.
        (format!(".t.csv.hemopt-staging-1-{}-0", init + 1), true),
        // This process, alive (its lock is free, yet it is not gone).
        (
            format!(".u.csv.hemopt-staging-{me}-{}-0", start_of(me)),
            false,
        ),
        // The older name without a start time: only when no such pid runs.
        (".v.csv.hemopt-staging-1-0".to_string(), false),
        // Not hemopt's name.
        (".w.csv.hemopt-staging-notes".to_string(), false),
    ];
    for (f, _) in &cases {
        std::fs::create_dir(d.join(f)).unwrap();
        write(&d.join(f), "x.csv", "1,2\n");
    }
    write(d, ".s.csv.hemopt-lock", "");
    let out = short_run(d, "new.csv");
    assert!(out.status.success(), "{}", stderr(&out));
    for (f, removed) in &cases {
        assert_eq!(!d.join(f).exists(), *removed, "{f}");
    }
    assert!(!d.join(".s.csv.hemopt-lock").exists());
}

/// A command running the binary as `nobody`, when this test runs as root and
/// `setpriv` is there.
fn as_nobody() -> Option<Command> {
    if std::fs::metadata("/proc/self").unwrap().uid() != 0 {
        return None;
    }
    let make = || {
        let mut c = Command::new("setpriv");
        c.args([
            "--reuid",
            "65534",
            "--regid",
            "65534",
            "--clear-groups",
            bin(),
        ]);
        c
    };
    let ok = make()
        .arg("--version")
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    ok.then(make)
}

#[test]
fn another_users_lock_is_respected_while_its_process_lives_and_never_blocks_after() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let Some(_) = as_nobody() else {
        eprintln!("skipped: needs root and setpriv to run as another user");
        return;
    };
    // A shared folder: everyone writes, only owners remove (the sticky bit).
    std::fs::set_permissions(d, std::fs::Permissions::from_mode(0o1777)).unwrap();
    let mut root_run = long_run(Command::new(bin()), d, "s.csv");
    let nobody = |args: &[&str]| {
        as_nobody()
            .unwrap()
            .args(args)
            .current_dir(d)
            .stdin(Stdio::null())
            .output()
            .unwrap()
    };
    let sim = [
        "simulate",
        "--model",
        "3",
        "--rpm",
        "3000",
        "--duration",
        "0.01",
        "--out",
        "s.csv",
    ];
    let out = nobody(&sim);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(one_line(&stderr(&out)).contains("another hemopt run"));
    // Root's run killed: its lock file stays (nobody may not remove root's
    // file here), yet nobody takes the lock.
    assert_eq!(kill(&mut root_run, "KILL"), Some(9));
    let out = nobody(&sim);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(std::fs::metadata(d.join("s.csv")).unwrap().uid(), 65534);
    // Root's next run into the folder removes what only root could. Each user
    // keeps the record of the files it wrote in a folder it does not own.
    let out = short_run(d, "r.csv");
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        named(d, "hemopt-"),
        [".hemopt-files-65534.json", ".hemopt-files.json"]
    );
}

#[test]
fn a_thread_count_far_beyond_the_cores_is_lowered_and_said() {
    let cores = std::thread::available_parallelism().unwrap().get();
    let dir = tempfile::tempdir().unwrap();
    for (asked, note) in [("10000", true), ("1", false)] {
        let mut child = Command::new(bin())
            .args(["optimize", "--model", "3", "--budget", "10", "--json"])
            .env("RAYON_NUM_THREADS", asked)
            .current_dir(dir.path())
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // It took minutes with 10000 threads; a second with the cap.
        let st = wait_for(&mut child, Duration::from_secs(60)).expect("still running after 60 s");
        let out = child.wait_with_output().unwrap();
        assert!(st.success(), "{}", stderr(&out));
        if note {
            let line = one_line(&stderr(&out)).to_string();
            assert!(
                line.contains("RAYON_NUM_THREADS=10000")
                    && line.contains(&format!("using {}", 4 * cores)),
                "{line}"
            );
        } else {
            assert!(out.stderr.is_empty(), "{}", stderr(&out));
        }
    }
}

#[test]
fn an_input_that_is_not_a_bounded_regular_file_is_refused_naming_its_option() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let st = Command::new("mkfifo").arg(d.join("pipe")).status().unwrap();
    assert!(st.success());
    std::fs::write(d.join("big.toml"), vec![b'#'; 2 << 20]).unwrap();
    std::fs::create_dir(d.join("folder")).unwrap();
    let cases: [(&[&str], &str); 7] = [
        (
            &["--config", "/dev/zero", "objective", "--model", "3"],
            "--config: /dev/zero is not a regular file (a character device)",
        ),
        (
            &["--config", "pipe", "objective", "--model", "3"],
            "--config: pipe is not a regular file (a named pipe)",
        ),
        (
            &["--config", "folder", "objective", "--model", "3"],
            "--config: folder is not a regular file (a folder)",
        ),
        (
            &["--config", "big.toml", "objective", "--model", "3"],
            "--config: big.toml is 2.0 MiB: allowed up to 1.0 MiB",
        ),
        (
            &["fit", "--data", "pipe"],
            "--data: pipe is not a regular file (a named pipe)",
        ),
        (
            &["fit", "--data", "/dev/zero"],
            "--data: /dev/zero is not a regular file (a character device)",
        ),
        (
            &["fit", "--data", "/dev/stdin"],
            "--data: /dev/stdin is not a regular file",
        ),
    ];
    for (args, says) in cases {
        let mut child = spawn(d, args);
        let st = wait_for(&mut child, Duration::from_secs(20))
            .unwrap_or_else(|| panic!("{args:?}: still reading after 20 s"));
        let out = child.wait_with_output().unwrap();
        assert_eq!(st.code(), Some(2), "{args:?}: {}", stderr(&out));
        let line = one_line(&stderr(&out)).to_string();
        assert!(line.contains(says), "{args:?}: {line}");
    }
}
