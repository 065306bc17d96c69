//! `hemopt reproduce` runs its stages side by side on rayon's pool: its files
//! must not depend on how the evaluations interleave. A small `--quick`
//! reproduction gives the same Table I, Fig. 3 and Fig. 4 byte for byte with one
//! thread and with two.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code fails loudly

use std::path::Path;
use std::process::Command;

const FILES: [&str; 5] = [
    "table1.json",
    "table1.csv",
    "fig3.csv",
    "fig3-ranking.csv",
    "fig4.csv",
];

fn reproduce(config: &Path, out: &Path, threads: &str) -> serde_json::Value {
    let run = Command::new(env!("CARGO_BIN_EXE_hemopt"))
        .args(["reproduce", "--quick", "--json", "--seed", "3", "--config"])
        .arg(config)
        .arg("--out")
        .arg(out)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "threads {threads}: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    serde_json::from_slice(&run.stdout).unwrap()
}

#[test]
fn reproduce_files_are_the_same_with_one_thread_and_with_two() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("small.toml");
    std::fs::write(
        &config,
        "[reproduce]\nquick_budget = 24\nquick_study_points = 2\nquick_steady_t_max_s = 1.0\n\
         quick_t_ramp_s = 0.5\nlocal_points = 2\n",
    )
    .unwrap();
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    let v1 = reproduce(&config, &one, "1");
    let v2 = reproduce(&config, &two, "2");
    assert_eq!(v1["table1"]["evaluations"], serde_json::json!([24, 24, 24]));
    for f in FILES {
        let (a, b) = (
            std::fs::read(one.join(f)).unwrap(),
            std::fs::read(two.join(f)).unwrap(),
        );
        assert!(!a.is_empty(), "{f} is empty");
        assert!(a == b, "{f} differs between one thread and two");
    }
    // Every stage was metered, and no stage's CPU time exceeds the run's (with
    // 10 ms of slack: the run's clock ticks in hundredths of a second).
    for v in [&v1, &v2] {
        let total = v["cpu_seconds"].as_f64().unwrap();
        let stages = v["stage_cpu_seconds"].as_object().unwrap();
        assert_eq!(stages.len(), 4);
        let sum: f64 = stages.values().map(|s| s.as_f64().unwrap()).sum();
        assert!(
            stages.values().all(|s| s.as_f64().unwrap() > 0.0),
            "{stages:?}"
        );
        assert!(sum <= total + 0.01 * 4.0 + 0.05, "{sum} > {total}");
    }
}

#[test]
fn a_failing_stage_ends_the_run_with_its_own_error_and_no_files() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("bad.toml");
    // A fixed step far too long for the mount: every stage's first simulation
    // fails.
    std::fs::write(
        &config,
        "[integrator]\nmethod = \"rk4\"\nrk4_step_s = 0.001\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_hemopt"))
        .args(["reproduce", "--quick", "--config"])
        .arg(&config)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success());
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("non-finite"), "{err}");
    assert!(err.contains("integrator.rk4_step_s"), "{err}");
    // The stages the failure stopped tell nothing of their own.
    assert!(!err.contains("stopped"), "{err}");
    assert!(!out.join("table1.json").exists());
}
