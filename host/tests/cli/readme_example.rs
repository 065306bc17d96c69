//! The README's worked example ("From a mount to an optimized mount"), run as a
//! user runs it: every `sh` block of that section in one folder, in order, with
//! the built `hemopt` first on the `PATH`; the plain block right after an `sh`
//! block is what its commands print, and each of its lines other than `…` must
//! be a line of that output, in the same order. The run time of a fit (`in 7 s (9 CPU-s)`)
//! is the one figure not compared. A number in the README that the commands no
//! longer print fails this test; with `HEMOPT_UPDATE_DOCS=1` the test also writes
//! into the README, in place of each such line, the printed line of the same
//! words (the numbers apart), and a line whose words changed is left for a person.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;
use std::process::Command;

/// The section of the README that is the worked example.
const SECTION: &str = "## From a mount to an optimized mount";

/// One shell block and the output shown after it, if any (its lines, with
/// their line numbers in the README, from 0).
struct Step {
    script: String,
    shown: Option<Vec<(usize, String)>>,
}

/// The `sh` blocks of the section, each with the plain block that follows it
/// (only blank lines between).
fn steps(readme: &str) -> Vec<Step> {
    let all: Vec<&str> = readme.lines().collect();
    let start = all
        .iter()
        .position(|l| l.trim_end() == SECTION)
        .expect("the README has the worked example");
    let end = all
        .iter()
        .skip(start + 1)
        .position(|l| l.starts_with("## "))
        .map_or(all.len(), |k| start + 1 + k);
    let mut steps: Vec<Step> = Vec::new();
    // Whether only blank lines came since the last sh block closed.
    let mut after_sh = false;
    let mut i = start + 1;
    while i < end {
        let fence = all[i].trim_end();
        if fence.starts_with("```") {
            let tag = fence.trim_start_matches('`');
            let mut body = Vec::new();
            i += 1;
            while i < end && all[i].trim_end() != "```" {
                body.push((i, all[i].to_string()));
                i += 1;
            }
            if tag == "sh" {
                let script: Vec<&str> = body.iter().map(|(_, l)| l.as_str()).collect();
                steps.push(Step {
                    script: script.join("\n"),
                    shown: None,
                });
                after_sh = true;
            } else {
                if tag.is_empty() && after_sh {
                    if let Some(last) = steps.last_mut() {
                        last.shown = Some(body);
                    }
                }
                after_sh = false;
            }
        } else if !all[i].trim().is_empty() {
            after_sh = false;
        }
        i += 1;
    }
    steps
}

/// How many characters `a` and `b` share at their start.
fn common_prefix(a: &str, b: &str) -> usize {
    a.chars().zip(b.chars()).take_while(|(x, y)| x == y).count()
}

/// A line with every run of digits as `#`: what stays when the numbers change.
fn skeleton(line: &str) -> String {
    let mut out = String::new();
    let mut in_digits = false;
    for c in line.trim_end().chars() {
        if c.is_ascii_digit() {
            if !in_digits {
                out.push('#');
            }
            in_digits = true;
        } else {
            out.push(c);
            in_digits = false;
        }
    }
    out
}

/// A line with the run time of a fit made comparable.
fn comparable(line: &str) -> String {
    let line = line.trim_end();
    match (line.find(" points in "), line.find(": residual")) {
        (Some(a), Some(b)) if a < b => format!("{} points in _{}", &line[..a], &line[b..]),
        _ => line.to_string(),
    }
}

/// The lines of `shown` (without `…`) that are not found in `printed` in order,
/// each with the printed line of the same skeleton after the last one found, if
/// there is one (what `HEMOPT_UPDATE_DOCS=1` writes in its place).
fn missing(shown: &[(usize, String)], printed: &str) -> Vec<(usize, String, Option<String>)> {
    let printed: Vec<&str> = printed.lines().collect();
    let mut at = 0;
    let mut out = Vec::new();
    for (n, line) in shown {
        let want = comparable(line);
        if want.trim() == "…" || want.trim().is_empty() {
            continue;
        }
        let rest = printed.iter().skip(at);
        match rest.clone().position(|p| comparable(p) == want) {
            Some(k) => at += k + 1,
            None => {
                // Of the printed lines with its words, the one that starts most
                // like it (a table's row by its first column).
                let like = rest
                    .clone()
                    .enumerate()
                    .filter(|(_, p)| skeleton(p) == skeleton(line))
                    .max_by_key(|(k, p)| (common_prefix(p, line), std::cmp::Reverse(*k)))
                    .map(|(k, _)| at + k);
                if let Some(k) = like {
                    at = k + 1;
                }
                out.push((*n, want, like.map(|k| printed[k].trim_end().to_string())));
            }
        }
    }
    out
}

#[test]
fn the_readme_worked_example_prints_what_the_readme_shows() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let steps = steps(&readme);
    assert!(
        steps.len() >= 6,
        "{} sh blocks in the worked example",
        steps.len()
    );
    assert!(
        steps.iter().filter(|s| s.shown.is_some()).count() >= 5,
        "the worked example shows what its commands print"
    );
    let bin = Path::new(crate::common::bin())
        .parent()
        .unwrap()
        .to_path_buf();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let dir = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    let mut updates: Vec<(usize, String)> = Vec::new();
    for (k, step) in steps.iter().enumerate() {
        let out = Command::new("bash")
            .args(["-euo", "pipefail", "-c", &step.script])
            .current_dir(dir.path())
            .env("PATH", &path)
            .env_remove("RUST_BACKTRACE")
            .output()
            .unwrap();
        let printed = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "step {k} failed:\n{}\nstdout:\n{printed}\nstderr:\n{}",
            step.script,
            String::from_utf8_lossy(&out.stderr)
        );
        if let Some(shown) = &step.shown {
            let gone = missing(shown, &printed);
            if !gone.is_empty() {
                let lines: Vec<&str> = gone.iter().map(|(_, l, _)| l.as_str()).collect();
                failures.push(format!(
                    "step {k} ({}): the README shows lines it does not print:\n  {}\nit printed:\n{printed}",
                    step.script.lines().last().unwrap_or(""),
                    lines.join("\n  ")
                ));
                updates.extend(
                    gone.into_iter()
                        .filter_map(|(n, _, like)| like.map(|l| (n, l))),
                );
            }
        }
    }
    if std::env::var_os("HEMOPT_UPDATE_DOCS").is_some_and(|v| v == "1") && !updates.is_empty() {
        let mut lines: Vec<String> = readme.lines().map(str::to_string).collect();
        for (n, l) in &updates {
            lines[*n] = l.clone();
        }
        std::fs::write(root.join("README.md"), lines.join("\n") + "\n").unwrap();
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn the_comparison_finds_a_changed_digit_and_skips_the_elision() {
    let shown: Vec<(usize, String)> = ["a 1.25", "…", "c 3"]
        .iter()
        .enumerate()
        .map(|(n, s)| (n, s.to_string()))
        .collect();
    assert!(missing(&shown, "a 1.25\nb\nc 3\n").is_empty());
    assert_eq!(
        missing(&shown, "a 1.26\nc 3\n"),
        [(0, "a 1.25".to_string(), Some("a 1.26".to_string()))]
    );
    assert_eq!(
        missing(&shown, "c 3\na 1.25\n"),
        [(2, "c 3".to_string(), None)]
    );
    assert_eq!(
        comparable("fitted 4 parameters to 30 points in 7 s (9 CPU-s): residual RMS 1e-5"),
        comparable("fitted 4 parameters to 30 points in 12 s (20 CPU-s): residual RMS 1e-5")
    );
}
