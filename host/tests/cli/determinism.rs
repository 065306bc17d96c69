//! `hemopt optimize` is bit-identical across runs and thread counts: the same
//! seed gives the same JSON document, every number to the last bit, with rayon's
//! default pool, with one thread and with two — all but the CPU time the run
//! measured of itself (`work.cpu_s`), which no two runs share.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

/// The JSON document of the run, without the CPU time it measured.
fn optimize(threads: Option<&str>) -> Vec<u8> {
    let out = run(threads);
    let mut v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    let work = v["work"].as_object_mut().expect("the JSON has its work");
    assert!(work.remove("cpu_s").is_some_and(|c| c.as_f64().is_some()));
    serde_json::to_vec_pretty(&v).unwrap()
}

fn run(threads: Option<&str>) -> Vec<u8> {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_hemopt"));
    cmd.args([
        "optimize", "--model", "3", "--seed", "7", "--budget", "40", "--json",
    ]);
    match threads {
        Some(n) => cmd.env("RAYON_NUM_THREADS", n),
        None => cmd.env_remove("RAYON_NUM_THREADS"),
    };
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "threads {threads:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

#[test]
fn optimize_is_bit_identical_across_runs_and_thread_counts() {
    let a = optimize(None);
    let v: serde_json::Value = serde_json::from_slice(&a).unwrap();
    assert_eq!(v["evaluations"].as_u64(), Some(40));
    assert_eq!(v["seed"].as_u64(), Some(7));
    assert!(v["global"]["objective"].as_f64().unwrap().is_finite());
    for (what, b) in [
        ("a second run", optimize(None)),
        ("RAYON_NUM_THREADS=1", optimize(Some("1"))),
        ("RAYON_NUM_THREADS=2", optimize(Some("2"))),
    ] {
        assert!(
            a == b,
            "{what} differs:\n{}\n---\n{}",
            String::from_utf8_lossy(&a),
            String::from_utf8_lossy(&b)
        );
    }
}
