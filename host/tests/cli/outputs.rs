//! Nothing breaks, nothing is lost: the command line against a closed or full
//! standard output, a full disk, interruption, a second run into the same
//! output, and the umask; published folders and their manifest; what an
//! output may replace (`replace`); what killed runs leave and the next run
//! takes away, the signals, the thread count and endless inputs (`recovery`).
//!
//! Each test states what is left on disk; `docs/reliability.md` tabulates them.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;
mod recovery;
mod replace;

use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use common::*;

fn one_line(err: &str) -> &str {
    assert!(
        err.ends_with('\n') && err.matches('\n').count() == 1,
        "stderr is not one line: {err:?}"
    );
    assert!(err.starts_with("hemopt: "), "{err:?}");
    assert!(!err.contains("panicked"), "{err:?}");
    err.trim_end()
}

#[test]
fn a_closed_stdout_ends_the_run_quietly_with_status_141() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["objective", "--model", "3", "--json"][..],
        &[
            "dynstiff",
            "--amplitude-mm",
            "1",
            "--points",
            "3",
            "--out",
            "d.svg",
        ][..],
        &["config", "--print-default"][..],
        &["--help"][..],
    ] {
        // The reader is gone before the program starts, as in `| true` once
        // `true` has exited: every write meets a closed pipe, whatever the timing.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let child = Command::new(bin())
            .args(args)
            .current_dir(dir.path())
            .stdin(Stdio::null())
            .stdout(writer)
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(141), "{args:?}: {}", stderr(&out));
        assert!(out.stderr.is_empty(), "{args:?}: {}", stderr(&out));
    }
    // The output files of a run whose stdout closed are complete.
    let csv = std::fs::read_to_string(dir.path().join("d.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4);
}

#[test]
fn a_full_stdout_is_exit_1_naming_standard_output() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["objective", "--model", "3", "--json"][..],
        &["modes", "--model", "2"][..],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = Command::new(bin())
            .args(args)
            .current_dir(dir.path())
            .stdout(full)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let line = one_line(&stderr(&out)).to_string();
        assert!(
            line.contains("standard output") && line.contains("No space left"),
            "{line}"
        );
    }
}

/// A tmpfs of `kib` KiB at `dir/mnt`, unmounted on drop; `None` where the test
/// may not mount (not root).
struct SmallDisk(std::path::PathBuf);

impl SmallDisk {
    fn new(dir: &Path, kib: u32) -> Option<SmallDisk> {
        let m = dir.join("mnt");
        std::fs::create_dir(&m).unwrap();
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
            .arg(&m)
            .stderr(Stdio::null())
            .status()
            .map(|s| s.success())
            .unwrap_or(false);
        ok.then_some(SmallDisk(m))
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_full_disk_is_exit_1_naming_the_file_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let Some(disk) = SmallDisk::new(dir.path(), 16) else {
        eprintln!("skipped: cannot mount a tmpfs here (not root)");
        return;
    };
    let cases: [&[&str]; 3] = [
        &[
            "simulate",
            "--model",
            "3",
            "--rpm",
            "3000",
            "--duration",
            "1",
            "--out",
            "mnt/s.csv",
        ],
        &[
            "dynstiff",
            "--amplitude-mm",
            "1",
            "--points",
            "4",
            "--out",
            "mnt/d.svg",
        ],
        &[
            "study",
            "params",
            "--quick",
            "--config",
            "c.toml",
            "--out",
            "mnt/study",
        ],
    ];
    write(dir.path(), "c.toml", SHORT_STUDY);
    for args in cases {
        let out = hemopt(dir.path(), args);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
        let line = one_line(&stderr(&out)).to_string();
        assert!(
            line.contains("No space left") && line.contains("mnt/"),
            "{args:?}: {line}"
        );
        let left = snapshot(&disk.0);
        assert!(left.is_empty(), "{args:?} left {:?}", names(&left));
    }
}

/// Whether signal `n` is ignored in this process (`SigIgn` of
/// `/proc/self/status`, bit `n - 1`), as a child started from here inherits it.
fn ignored_here(n: i32) -> bool {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("SigIgn:"))
        .and_then(|m| u64::from_str_radix(m.trim(), 16).ok())
        .is_some_and(|mask| mask >> (n - 1) & 1 == 1)
}

#[test]
fn an_interrupted_run_removes_its_staging_and_keeps_the_earlier_set() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "short.toml", SHORT_STUDY);
    write(dir.path(), "long.toml", LONG_STUDY);
    // An earlier complete set.
    let out = hemopt(
        dir.path(),
        &[
            "study",
            "params",
            "--quick",
            "--config",
            "short.toml",
            "--out",
            "res",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    write(&dir.path().join("res"), "notes.txt", "mine\n");
    let before = snapshot(dir.path());
    assert!(before.contains_key(Path::new("res/manifest.json")));
    for (sig, code) in [
        ("INT", 130),
        ("TERM", 143),
        ("HUP", 129),
        ("QUIT", 131),
        ("USR1", 138),
        ("ALRM", 142),
    ] {
        // A signal ignored where the test runs (`nohup` ignores SIGHUP) is
        // ignored by the child too, and hemopt keeps it so: nothing to see.
        if ignored_here(code - 128) {
            continue;
        }
        let mut child = spawn(
            dir.path(),
            &[
                "study",
                "params",
                "--quick",
                "--config",
                "long.toml",
                "--out",
                "res",
            ],
        );
        // Wait until the run is under way (its staging folder exists).
        assert!(wait_until(Duration::from_secs(20), || {
            std::fs::read_dir(dir.path())
                .unwrap()
                .any(|e| e.unwrap().file_name().to_string_lossy().contains("staging"))
        }));
        std::thread::sleep(Duration::from_millis(300));
        signal(&child, sig);
        // A signal ends the run at once; the limit is for a loaded machine.
        let st = wait_for(&mut child, Duration::from_secs(60)).expect("did not end");
        let out = child.wait_with_output().unwrap();
        assert_eq!(st.code(), Some(code), "SIG{sig}");
        let line = one_line(&stderr(&out)).to_string();
        assert!(line.contains(&format!("SIG{sig}")), "{line}");
        assert_eq!(
            names(&snapshot(dir.path())),
            names(&before),
            "SIG{sig}: left behind or lost"
        );
        assert_eq!(
            snapshot(dir.path()),
            before,
            "SIG{sig}: the earlier set changed"
        );
    }
    // A streaming CSV interrupted midway: no file, no temporary file.
    let mut child = spawn(
        dir.path(),
        &[
            "simulate",
            "--model",
            "3",
            "--rpm",
            "3000",
            "--duration",
            "600",
            "--out",
            "s.csv",
        ],
    );
    std::thread::sleep(Duration::from_millis(800));
    // SIGTERM: a shell without job control starts its background commands
    // with SIGINT ignored, and hemopt keeps an ignored signal ignored.
    signal(&child, "TERM");
    assert_eq!(
        wait_for(&mut child, Duration::from_secs(20)).and_then(|s| s.code()),
        Some(143)
    );
    assert_eq!(names(&snapshot(dir.path())), names(&before));
}

#[test]
fn a_second_run_into_the_same_output_is_refused_while_the_first_runs() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "long.toml", LONG_STUDY);
    let mut first = spawn(
        dir.path(),
        &[
            "study",
            "params",
            "--quick",
            "--config",
            "long.toml",
            "--out",
            "res",
        ],
    );
    assert!(wait_until(Duration::from_secs(20), || dir
        .path()
        .join(".res.hemopt-lock")
        .exists()));
    let second = hemopt(
        dir.path(),
        &[
            "study",
            "params",
            "--quick",
            "--config",
            "long.toml",
            "--out",
            "res",
        ],
    );
    assert_eq!(second.status.code(), Some(2));
    let line = one_line(&stderr(&second)).to_string();
    assert!(
        line.contains("--out") && line.contains("another hemopt run"),
        "{line}"
    );
    // A run into another output goes ahead meanwhile.
    let other = hemopt(
        dir.path(),
        &[
            "simulate",
            "--model",
            "3",
            "--rpm",
            "3000",
            "--duration",
            "0.05",
            "--out",
            "s.csv",
        ],
    );
    assert!(other.status.success(), "{}", stderr(&other));
    signal(&first, "TERM");
    assert_eq!(
        wait_for(&mut first, Duration::from_secs(20)).and_then(|s| s.code()),
        Some(143)
    );
    let left = names(&snapshot(dir.path()));
    assert_eq!(
        left,
        [".hemopt-files.json", "long.toml", "s.csv"],
        "left behind"
    );
}

#[test]
fn outputs_get_the_usual_modes_under_the_umask() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "short.toml", SHORT_STUDY);
    for (umask, file_mode, dir_mode) in [("022", 0o644, 0o755), ("027", 0o640, 0o750)] {
        let sub = dir.path().join(umask);
        std::fs::create_dir(&sub).unwrap();
        let script = format!(
            "umask {umask} && \"$0\" simulate --model 3 --rpm 3000 --duration 0.05 --out new/s.csv && \"$0\" --config ../short.toml study params --quick --out res"
        );
        let st = Command::new("sh")
            .args(["-c", &script, bin()])
            .current_dir(&sub)
            .stdout(Stdio::null())
            .status()
            .unwrap();
        assert!(st.success());
        let mode = |p: &str| std::fs::metadata(sub.join(p)).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode("new/s.csv"), file_mode, "umask {umask}");
        assert_eq!(mode("new"), dir_mode, "umask {umask}");
        assert_eq!(mode("res"), dir_mode, "umask {umask}");
        assert_eq!(mode("res/fig3.csv"), file_mode, "umask {umask}");
        assert_eq!(mode("res/manifest.json"), file_mode, "umask {umask}");
    }
}

#[test]
fn a_published_folder_lists_its_complete_set_and_leaves_other_files_alone() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "short.toml", SHORT_STUDY);
    let res = dir.path().join("res");
    std::fs::create_dir(&res).unwrap();
    write(&res, "notes.txt", "mine\n");
    write(&res, "fig3.csv", "stale\n");
    let args = [
        "--config",
        "short.toml",
        "study",
        "params",
        "--quick",
        "--out",
        "res",
    ];
    // A fig3.csv hemopt did not write is the user's: refused before any work.
    let before = snapshot(dir.path());
    let out = hemopt(dir.path(), &args);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let line = one_line(&stderr(&out)).to_string();
    assert!(
        line.contains("--out") && line.contains("res/fig3.csv") && line.contains("--force"),
        "{line}"
    );
    assert_eq!(snapshot(dir.path()), before);
    // Replaced when asked, then hemopt's: a second run needs no --force.
    for force in [true, false] {
        let mut a = args.to_vec();
        if force {
            a.push("--force");
        }
        let out = hemopt(dir.path(), &a);
        assert!(out.status.success(), "{}", stderr(&out));
        let m: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(res.join("manifest.json")).unwrap())
                .unwrap();
        assert_eq!(m["complete"], true);
        assert_eq!(m["command"], "hemopt study params --quick");
        let files = m["files"].as_array().unwrap();
        assert!(files.len() >= 3);
        for f in files {
            let name = f["name"].as_str().unwrap();
            let len = std::fs::metadata(res.join(name)).unwrap().len();
            assert_eq!(f["bytes"].as_u64(), Some(len), "{name}");
            assert_ne!(name, "notes.txt");
        }
        assert_eq!(
            std::fs::read_to_string(res.join("notes.txt")).unwrap(),
            "mine\n"
        );
        assert_ne!(
            std::fs::read_to_string(res.join("fig3.csv")).unwrap(),
            "stale\n"
        );
    }
    // Nothing of the runs is left beside the folder; in it, the record of the
    // files hemopt wrote.
    assert_eq!(names(&snapshot(dir.path())).len(), snapshot(&res).len() + 2);
    assert!(res.join(".hemopt-files.json").is_file());
}

#[test]
fn dynstiff_writes_neither_file_when_the_csv_cannot_be_written() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("d.csv")).unwrap();
    let out = hemopt(
        dir.path(),
        &[
            "dynstiff",
            "--amplitude-mm",
            "1",
            "--points",
            "2",
            "--out",
            "d.svg",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let line = one_line(&stderr(&out)).to_string();
    assert!(line.contains("--out") && line.contains("d.csv"), "{line}");
    assert_eq!(names(&snapshot(dir.path())), ["d.csv"]);
}

#[test]
fn a_failed_run_removes_the_folders_it_created_for_its_output() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "div.toml",
        "[integrator]\nmethod = \"rk4\"\nrk4_step_s = 1e-2\n[run_up]\nt_ramp_s = 0.08\nt_settle_s = 0.02\n",
    );
    for args in [
        &[
            "--config",
            "div.toml",
            "simulate",
            "--model",
            "1",
            "--out",
            "new/deeper/o.csv",
        ][..],
        &[
            "--config",
            "div.toml",
            "simulate",
            "--model",
            "3",
            "--out",
            "new/deeper/o.csv",
        ][..],
        &["--config", "div.toml", "objective", "--model", "3"][..],
    ] {
        let out = hemopt(dir.path(), args);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
        let line = one_line(&stderr(&out)).to_string();
        assert!(
            line.contains("model No.") && line.contains("rk4_step_s"),
            "{line}"
        );
        assert_eq!(names(&snapshot(dir.path())), ["div.toml"], "{args:?}");
    }
}
