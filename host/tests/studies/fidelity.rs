//! The multi-fidelity strategy through the binary: `optimize --strategy
//! multi-fidelity` (its evaluation counts, its budget, its report) and `study
//! fidelity --quick` (the files and their invariants). Short run-ups and small
//! budgets keep them fast.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code fails loudly

use std::path::Path;
use std::process::Command;

use serde_json::Value;

/// A short run-up and a small cheap budget (reproduce.budget).
const SMALL: &str =
    "[run_up]\nt_ramp_s = 1.0\nt_settle_s = 0.2\n[reproduce]\nbudget = 40\nquick_budget = 16\n";

fn hemopt(dir: &Path, args: &[&str]) -> std::process::Output {
    std::fs::write(dir.join("c.toml"), SMALL).unwrap();
    Command::new(env!("CARGO_BIN_EXE_hemopt"))
        .current_dir(dir)
        .args(["--config", "c.toml"])
        .args(args)
        .output()
        .unwrap()
}

fn json_of(out: &std::process::Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn u(v: &Value) -> u64 {
    v.as_u64().unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

/// The invariants of one multi-fidelity report with model-No.-1 budget `budget`
/// through model No. `via`.
fn check_report(v: &Value, via: u64, budget: u64) {
    assert_eq!(u(&v["model"]), 1);
    assert_eq!(u(&v["via"]), via);
    assert_eq!(v["strategy"], "multi-fidelity");
    assert_eq!(v["objective"], "paper");
    assert_eq!(u(&v["budget"]), budget);
    // The counts add up: stages → models → the total.
    let per = v["evaluations_per_model"].as_array().unwrap();
    let of = |m: u64| -> u64 {
        per.iter()
            .filter(|e| u(&e["model"]) == m)
            .map(|e| u(&e["evaluations"]))
            .sum()
    };
    let stages = v["stages"].as_array().unwrap();
    for m in [via, 1] {
        let from_stages: u64 = stages
            .iter()
            .filter(|s| u(&s["model"]) == m)
            .map(|s| u(&s["evaluations"]))
            .sum();
        assert_eq!(from_stages, of(m), "model {m}: {v}");
    }
    assert_eq!(of(via) + of(1), u(&v["evaluations"]));
    assert!(of(via) <= u(&v["cheap_budget"]));
    assert!(of(via) >= 1 && of(1) >= 1);
    // Model No. 1 keeps to its budget, and the refinement to what is left.
    assert!(of(1) <= budget, "{} model-1 evaluations > {budget}", of(1));
    let transferred = v["transferred"].as_array().unwrap().len() as u64;
    let refined: u64 = stages
        .iter()
        .filter(|s| s["stage"] == "refinement")
        .map(|s| u(&s["evaluations"]))
        .sum();
    assert_eq!(transferred + refined, of(1));
    assert!(refined <= budget - transferred.min(budget));
    // CPU time: every stage's, and the total their sum.
    let cpu: f64 = stages.iter().map(|s| f(&s["cpu_s"])).sum();
    assert!(stages.iter().all(|s| f(&s["cpu_s"]) >= 0.0));
    assert!((cpu - f(&v["cpu_s"])).abs() < 1e-9);
    // The optimum: the first local optimum, no worse than any transferred design,
    // its improvement the model-No.-1 one.
    let g = &v["global"];
    assert_eq!(g["ratios"], v["local_optima"][0]["ratios"]);
    let base = f(&v["baseline_objective"]);
    let j = f(&g["objective"]);
    assert!((f(&g["improvement_percent"]) - 100.0 * (1.0 - j / base)).abs() < 1e-6);
    for t in v["transferred"].as_array().unwrap() {
        assert!(
            j <= f(&t["objective"]),
            "{j} worse than a transferred design"
        );
    }
    assert!(v["termination"].is_string());
}

#[test]
fn multi_fidelity_counts_add_up_and_keep_to_the_budget() {
    let dir = tempfile::tempdir().unwrap();
    let base = [
        "optimize",
        "--model",
        "1",
        "--strategy",
        "multi-fidelity",
        "--json",
    ];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        json_of(&hemopt(dir.path(), &a))
    };
    // Through model No. 3, budget 12: transfers and a refinement.
    let v = with(&["--via", "3", "--budget", "12", "--seed", "2"]);
    check_report(&v, 3, 12);
    assert!(v["stages"]
        .as_array()
        .unwrap()
        .iter()
        .any(|s| s["stage"] == "refinement"));
    // A budget smaller than the transfers: no refinement, the budget still kept.
    let v = with(&["--via", "3", "--budget", "2"]);
    check_report(&v, 3, 2);
    // The defaults: through model No. 2, budget reproduce.budget / 6 rounded up.
    let v = with(&[]);
    check_report(&v, 2, 40u64.div_ceil(6));
}

#[test]
fn the_default_strategy_is_plain_dts() {
    let dir = tempfile::tempdir().unwrap();
    let run = |extra: &[&str]| {
        let mut a = vec!["optimize", "--model", "3", "--budget", "20", "--json"];
        a.extend_from_slice(extra);
        json_of(&hemopt(dir.path(), &a))
    };
    // The same run but for the CPU time it measured (`work.cpu_s`).
    let without_cpu = |mut v: serde_json::Value| {
        assert!(v["work"]["cpu_s"].as_f64().is_some_and(|c| c >= 0.0));
        v["work"]["cpu_s"] = serde_json::Value::Null;
        v
    };
    let plain = without_cpu(run(&[]));
    let named = without_cpu(run(&["--strategy", "dts"]));
    assert_eq!(plain, named);
    assert_eq!(u(&plain["evaluations"]), 20);
    assert!(plain.get("via").is_none() && plain.get("stages").is_none());
}

#[test]
fn quick_fidelity_study_writes_the_table_and_its_invariants_hold() {
    let dir = tempfile::tempdir().unwrap();
    let out = hemopt(
        dir.path(),
        &["study", "fidelity", "--quick", "--out", "fid", "--json"],
    );
    let printed = json_of(&out);
    let fid = dir.path().join("fid");
    for name in [
        "fidelity.json",
        "fidelity.csv",
        "fidelity.svg",
        "fidelity.md",
        "manifest.json",
    ] {
        assert!(fid.join(name).is_file(), "{name} missing");
    }
    let t: Value =
        serde_json::from_str(&std::fs::read_to_string(fid.join("fidelity.json")).unwrap()).unwrap();
    let top: Vec<&String> = t.as_object().unwrap().keys().collect();
    assert_eq!(top, ["rows"]);
    assert_eq!(t["rows"], printed["rows"]);
    let rows = t["rows"].as_array().unwrap();
    let kinds: Vec<(String, u64)> = rows
        .iter()
        .map(|r| (r["strategy"].as_str().unwrap().to_string(), u(&r["model"])))
        .collect();
    let want: Vec<(String, u64)> = [
        ("plain", 1),
        ("transfer", 2),
        ("transfer", 3),
        ("multi-fidelity", 2),
        ("multi-fidelity", 3),
    ]
    .iter()
    .map(|(s, m)| (s.to_string(), *m))
    .collect();
    assert_eq!(kinds, want);
    let mut keys: Vec<&str> = vec![
        "strategy",
        "model",
        "objective",
        "seeds",
        "mean_improvement_percent",
        "worst_improvement_percent",
        "mean_cpu_s",
    ];
    keys.sort_unstable();
    for r in rows {
        let mut k: Vec<&str> = r.as_object().unwrap().keys().map(String::as_str).collect();
        k.sort_unstable();
        assert_eq!(k, keys);
        assert_eq!(r["objective"], "paper");
        assert_eq!(u(&r["seeds"]), 2, "--quick runs 2 seeds");
        let (mean, worst) = (
            f(&r["mean_improvement_percent"]),
            f(&r["worst_improvement_percent"]),
        );
        assert!(worst <= mean + 1e-9 && mean.is_finite(), "{r}");
        assert!(f(&r["mean_cpu_s"]) >= 0.0);
    }
    // Multi-fidelity refines the transferred optimum: never worse than it.
    for m in [2, 3] {
        let of = |s: &str| {
            rows.iter()
                .find(|r| r["strategy"] == s && u(&r["model"]) == m)
                .map(|r| f(&r["worst_improvement_percent"]))
                .unwrap()
        };
        assert!(of("multi-fidelity") >= of("transfer") - 1e-9);
    }
    let csv = std::fs::read_to_string(fid.join("fidelity.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "strategy,model,objective,seeds,mean_improvement_percent,worst_improvement_percent,mean_cpu_s,failed_seeds"
    );
    assert_eq!(csv.lines().count(), 6);
    // On the paper's objective every design meets the problem.
    for line in csv.lines().skip(1) {
        assert_eq!(line.rsplit(',').next(), Some("0"), "{line}");
    }
    assert!(std::fs::read_to_string(fid.join("fidelity.svg"))
        .unwrap()
        .starts_with("<svg"));
}
