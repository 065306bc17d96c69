//! What an output may replace: never an input of the run; a file hemopt did
//! not write, or a write-protected one, only with `--force`; a folder this user
//! cannot write is found before the work. Each command that writes a folder has
//! its own default folder.

use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::Path;
use std::process::{Command, Output, Stdio};

use super::one_line;
use crate::common::*;

const SIM: [&str; 8] = [
    "simulate",
    "--model",
    "3",
    "--rpm",
    "3000",
    "--duration",
    "0.01",
    "--out",
];

/// `simulate` (a 0.01 s series) into `out`, with `extra` arguments before it.
fn simulate(dir: &Path, extra: &[&str], out: &str) -> Output {
    let mut a: Vec<&str> = extra.to_vec();
    a.extend(SIM);
    a.push(out);
    hemopt(dir, &a)
}

/// The run refused with exit 2 and one line holding every piece of `says`.
fn refused(out: &Output, says: &[&str]) -> String {
    assert_eq!(out.status.code(), Some(2), "{}", stderr(out));
    let line = one_line(&stderr(out)).to_string();
    for s in says {
        assert!(line.contains(s), "{s:?} not in {line}");
    }
    line
}

fn default_out(args: &[&str]) -> String {
    let mut a = args.to_vec();
    a.push("--help");
    let help = String::from_utf8(hemopt(Path::new("."), &a).stdout).unwrap();
    let lines: Vec<&str> = help.lines().collect();
    let i = lines
        .iter()
        .position(|l| l.trim_start().starts_with("--out"))
        .unwrap_or_else(|| panic!("{args:?}: {help}"));
    let mut text = lines[i].to_string();
    for l in &lines[i + 1..] {
        let t = l.trim_start();
        if t.is_empty() || t.starts_with('-') {
            break;
        }
        text.push(' ');
        text.push_str(t);
    }
    let at = text
        .find("[default: ")
        .unwrap_or_else(|| panic!("{args:?}: {text}"));
    let rest = &text[at + 10..];
    rest[..rest.find(']').unwrap()].to_string()
}

#[test]
fn each_command_that_writes_a_folder_has_its_own_default_folder() {
    let commands: [&[&str]; 5] = [
        &["reproduce"],
        &["study", "params"],
        &["study", "duty"],
        &["study", "fidelity"],
        &["fit"],
    ];
    let defaults: Vec<String> = commands.iter().map(|c| default_out(c)).collect();
    assert_eq!(
        defaults,
        [
            "hemopt-out/reproduce",
            "hemopt-out/study-params",
            "hemopt-out/study-duty",
            "hemopt-out/study-fidelity",
            "hemopt-out/fit"
        ]
    );
    // Run into the default: the folder of its own, and the next command's
    // default leaves it as it was.
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "short.toml", SHORT_STUDY);
    let out = hemopt(
        dir.path(),
        &["--config", "short.toml", "study", "params", "--quick"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let params = dir.path().join("hemopt-out/study-params");
    assert!(params.join("manifest.json").is_file());
    let before = snapshot(&params);
    let out = hemopt(
        dir.path(),
        &["dynstiff", "--amplitude-mm", "1", "--points", "3"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(dir.path().join("hemopt-out/dynstiff.svg").is_file());
    assert_eq!(snapshot(&params), before);
}

#[test]
fn an_output_that_is_an_input_of_the_run_is_refused_even_with_force() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "c.toml", "[single]\nmass_kg = 100.0\n");
    std::fs::hard_link(d.join("c.toml"), d.join("hard.csv")).unwrap();
    std::os::unix::fs::symlink(".", d.join("here")).unwrap();
    let before = snapshot(d);
    for (out, force) in [
        ("c.toml", false),
        ("c.toml", true),
        ("hard.csv", false),
        ("hard.csv", true),
        ("here/c.toml", true),
        ("./c.toml", false),
    ] {
        let extra: &[&str] = if force {
            &["--config", "c.toml", "--force"]
        } else {
            &["--config", "c.toml"]
        };
        let line = refused(&simulate(d, extra, out), &["--out", "--config", "an input"]);
        assert!(line.contains(&format!("cannot write {out}")), "{line}");
        assert_eq!(snapshot(d), before, "{out}");
    }
    // `fit` into the folder that holds its --data: the data's name is one of
    // the set's (fit.csv), even though hemopt wrote it.
    let out = hemopt(
        d,
        &[
            "dynstiff",
            "--amplitude-mm",
            "1",
            "--points",
            "6",
            "--out",
            "res/fit.svg",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let before = snapshot(d);
    for force in [false, true] {
        let mut a = vec!["fit", "--data", "res/fit.csv", "--out", "res"];
        if force {
            a.push("--force");
        }
        refused(
            &hemopt(d, &a),
            &["--out", "res/fit.csv", "--data", "an input"],
        );
        assert_eq!(snapshot(d), before);
    }
}

#[test]
fn a_file_hemopt_did_not_write_is_replaced_only_with_force() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The rig data beside the plot: `dynstiff --out measured.svg` writes
    // measured.csv too.
    let rig = "frequency_hz,amplitude_mm,stiffness_n_per_m,loss_angle_deg\n10,1,5e5,10\n";
    write(d, "measured.csv", rig);
    let before = snapshot(d);
    let sweep = ["dynstiff", "--amplitude-mm", "1", "--points", "3", "--out"];
    let mut a = sweep.to_vec();
    a.push("measured.svg");
    refused(
        &hemopt(d, &a),
        &[
            "--out",
            "measured.csv",
            "hemopt did not write it",
            "--force",
        ],
    );
    assert_eq!(snapshot(d), before, "the SVG must not appear alone either");
    a.push("--force");
    let out = hemopt(d, &a);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_ne!(
        std::fs::read_to_string(d.join("measured.csv")).unwrap(),
        rig
    );
    // hemopt's own file is replaced without asking...
    let out = simulate(d, &[], "s.csv");
    assert!(out.status.success(), "{}", stderr(&out));
    let out = simulate(d, &[], "s.csv");
    assert!(out.status.success(), "{}", stderr(&out));
    // ... until someone changes it.
    let mut text = std::fs::read_to_string(d.join("s.csv")).unwrap();
    text.push_str("my note\n");
    std::fs::write(d.join("s.csv"), &text).unwrap();
    refused(&simulate(d, &[], "s.csv"), &["s.csv", "changed since"]);
    assert_eq!(std::fs::read_to_string(d.join("s.csv")).unwrap(), text);
    // A record that is not hemopt's is not trusted.
    std::fs::write(d.join(".hemopt-files.json"), "mine\n").unwrap();
    refused(
        &simulate(d, &[], "t.csv"),
        &[".hemopt-files.json", "not hemopt's record"],
    );
    let out = simulate(d, &["--force"], "t.csv");
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn a_write_protected_file_is_replaced_only_with_force_and_keeps_its_mode() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = simulate(d, &[], "s.csv");
    assert!(out.status.success(), "{}", stderr(&out));
    let p = d.join("s.csv");
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o444)).unwrap();
    let before = snapshot(d);
    refused(
        &simulate(d, &[], "s.csv"),
        &["--out", "write-protected (mode 0444)", "--force"],
    );
    assert_eq!(snapshot(d), before);
    let ino = std::fs::metadata(&p).unwrap().ino();
    let out = simulate(d, &["--force"], "s.csv");
    assert!(out.status.success(), "{}", stderr(&out));
    let m = std::fs::metadata(&p).unwrap();
    assert_ne!(m.ino(), ino, "not replaced");
    assert_eq!(m.permissions().mode() & 0o777, 0o444, "its mode was reset");
}

/// The command to run the binary without root's powers: directly when the
/// tests are not root, else as `nobody` through `setpriv` (when it is there
/// and `nobody` can run the binary).
fn unprivileged(dir: &Path) -> Option<Command> {
    let root = std::fs::metadata("/proc/self").unwrap().uid() == 0;
    if !root {
        return Some(Command::new(bin()));
    }
    std::fs::set_permissions(dir, std::fs::Permissions::from_mode(0o777)).unwrap();
    let as_nobody = || {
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
    let works = as_nobody()
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    works.then(as_nobody)
}

fn run(mut c: Command, dir: &Path, args: &[&str]) -> Output {
    c.args(args)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

#[test]
fn a_folder_that_cannot_be_written_is_found_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let Some(_) = unprivileged(d) else {
        eprintln!("skipped: root without setpriv (cannot test permissions)");
        return;
    };
    let user = || unprivileged(d).unwrap();
    write(d, "short.toml", SHORT_STUDY);
    std::fs::set_permissions(d.join("short.toml"), std::fs::Permissions::from_mode(0o644)).unwrap();
    let study = [
        "--config",
        "short.toml",
        "study",
        "params",
        "--quick",
        "--out",
        "res",
    ];
    let out = run(user(), d, &study);
    assert!(out.status.success(), "{}", stderr(&out));
    std::fs::set_permissions(d.join("res"), std::fs::Permissions::from_mode(0o555)).unwrap();
    std::fs::create_dir(d.join("ro")).unwrap();
    std::fs::set_permissions(d.join("ro"), std::fs::Permissions::from_mode(0o555)).unwrap();
    let before = snapshot(d);
    // An existing results folder, read-only: exit 2 before the study (it was
    // exit 1 after it). --force does not make it writable.
    for force in [false, true] {
        let mut a = study.to_vec();
        if force {
            a.push("--force");
        }
        refused(
            &run(user(), d, &a),
            &[
                "--out",
                "cannot write into the folder res",
                "Permission denied",
            ],
        );
    }
    // A file into a read-only folder, or under a folder that cannot be made.
    let mut a = SIM.to_vec();
    a.push("ro/s.csv");
    refused(&run(user(), d, &a), &["--out", "ro", "Permission denied"]);
    let mut a = SIM.to_vec();
    a.push("/proc/hemopt-none/s.csv");
    refused(
        &run(user(), d, &a),
        &["--out", "cannot create the folder /proc/hemopt-none"],
    );
    assert_eq!(snapshot(d), before);
    // A write-protected folder is refused even where permissions would let this
    // user write (root), unless --force.
    let out = hemopt(d, &study);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    if std::fs::metadata("/proc/self").unwrap().uid() == 0 {
        refused(&out, &["--out", "write-protected (mode 0555)", "--force"]);
        let mut a = study.to_vec();
        a.push("--force");
        let out = hemopt(d, &a);
        assert!(out.status.success(), "{}", stderr(&out));
    }
    std::fs::set_permissions(d.join("res"), std::fs::Permissions::from_mode(0o755)).unwrap();
}
