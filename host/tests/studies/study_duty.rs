//! `hemopt study duty --quick`: the front it writes is a front (feasible, no member
//! dominated by another), the baseline row is the reference, the paper-style
//! optimum has the best run-up, and the JSON agrees with the CSV.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use common::*;

#[test]
fn the_quick_duty_study_writes_a_front_of_feasible_non_dominated_designs() {
    let dir = tempfile::tempdir().unwrap();
    let out = hemopt(
        dir.path(),
        &["study", "duty", "--quick", "--out", "duty", "--json"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let subs = json["sub_problems"].as_array().unwrap();
    assert_eq!(subs.len(), 2);
    for s in subs {
        assert!(s["evaluations"].as_u64().unwrap() <= 24, "{s}");
    }

    let text = std::fs::read_to_string(dir.path().join("duty/pareto.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "k_r",
            "c_1",
            "i_i",
            "r_i",
            "c_b",
            "runup_improvement_percent",
            "idle_improvement_percent",
            "road_improvement_percent",
            "static_deflection_mm",
            "feasible",
            "role"
        ]
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let num = |r: &[&str], k: usize| -> f64 { r[k].parse().unwrap() };
    let base = &rows[0];
    assert_eq!(base[10], "baseline");
    for k in 0..5 {
        assert_eq!(num(base, k), 1.0);
    }
    for k in 5..8 {
        assert_eq!(num(base, k), 0.0);
    }
    let front: Vec<&Vec<&str>> = rows
        .iter()
        .filter(|r| r[10] == "front" || r[10] == "knee")
        .collect();
    assert!(!front.is_empty());
    assert_eq!(rows.iter().filter(|r| r[10] == "knee").count(), 1);
    assert_eq!(front.len(), json["front"].as_array().unwrap().len());
    let imp = |r: &[&str]| [num(r, 5), num(r, 6), num(r, 7)];
    for a in &front {
        assert_eq!(a[9], "true");
        for k in 0..5 {
            let x = num(a, k);
            assert!((0.5..=2.0).contains(&x), "ratio {x} outside the box");
        }
        // Improvements are maximised: no member is beaten in all three by another
        // design; and one design found by two searches (the same ratios to the
        // CSV's ten digits) is on the front once.
        for b in &front {
            if std::ptr::eq(*a, *b) {
                continue;
            }
            assert!((0..5).any(|k| a[k] != b[k]), "one design twice: {a:?}");
            let (ia, ib) = (imp(a), imp(b));
            let dominated =
                ib.iter().zip(&ia).all(|(y, x)| y >= x) && ib.iter().zip(&ia).any(|(y, x)| y > x);
            assert!(!dominated, "{a:?} dominated by {b:?}");
        }
    }
    let paper = rows.iter().find(|r| r[10] == "paper").unwrap();
    for a in &front {
        assert!(num(paper, 5) >= num(a, 5), "{paper:?} against {a:?}");
    }
    let report = std::fs::read_to_string(dir.path().join("duty/report.md")).unwrap();
    assert!(report.contains("### knee") && report.contains("### paper"));
    let svg = std::fs::read_to_string(dir.path().join("duty/pareto.svg")).unwrap();
    assert!(svg.contains("Pareto front"));
    let stiff = std::fs::read_to_string(dir.path().join("duty/stiffness.csv")).unwrap();
    assert!(stiff.lines().any(|l| l.starts_with("knee,")));
    models_csv_answers_the_paper_s_question(
        &std::fs::read_to_string(dir.path().join("duty/models.csv")).unwrap(),
    );
    assert!(report.contains("The paper's question under every duty"));
}

/// `models.csv`: every model on both problems; model No. 1's own rows are the
/// reference of the shares; each flag agrees with the numbers beside it.
fn models_csv_answers_the_paper_s_question(text: &str) {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let pairs: Vec<(&str, &str)> = rows.iter().map(|r| (r[0], r[1])).collect();
    assert_eq!(
        pairs,
        [
            ("1", "paper"),
            ("1", "two-duty"),
            ("2", "paper"),
            ("2", "two-duty"),
            ("3", "paper"),
            ("3", "two-duty")
        ]
    );
    let num = |r: &[&str], name: &str| -> f64 { r[col(name)].parse().unwrap() };
    let own_runup = |problem: &str| {
        num(
            rows.iter()
                .find(|r| r[0] == "1" && r[1] == problem)
                .unwrap(),
            "runup_improvement_percent",
        )
    };
    for r in &rows {
        let found = !r[col("k_r")].is_empty();
        if !found {
            assert_eq!(r[col("meets_problem_in_model_1")], "false", "{r:?}");
            continue;
        }
        let runup = num(r, "runup_improvement_percent");
        let share = num(r, "share_of_model_1_percent");
        assert!(
            (share - 100.0 * runup / own_runup(r[1])).abs() < 1e-6 * share.abs().max(1.0),
            "{r:?}"
        );
        if r[0] == "1" {
            assert_eq!(runup, num(r, "own_runup_improvement_percent"));
            assert_eq!(r[col("meets_problem_in_model_1")], "true");
        }
        if r[1] == "two-duty" {
            // Neither low-speed ratio above 1 in model No. 1: neither improvement below 0.
            let low_ok = num(r, "idle_improvement_percent") >= 0.0
                && num(r, "road_improvement_percent") >= 0.0;
            assert_eq!(
                r[col("meets_problem_in_model_1")] == "true",
                low_ok,
                "{r:?}"
            );
        }
    }
}
