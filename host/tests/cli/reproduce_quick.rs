//! `hemopt reproduce --quick` end to end: the files of the contract, and the
//! properties Table I must have.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code fails loudly

use std::process::Command;

#[test]
fn quick_reproduction_writes_the_contract_files_with_a_consistent_table_1() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_hemopt"))
        .args(["reproduce", "--quick", "--json", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for f in [
        "table1.json",
        "table1.csv",
        "report.md",
        "fig4.svg",
        "fig4.csv",
        "fig3.csv",
    ] {
        assert!(dir.path().join(f).is_file(), "{f} missing");
    }
    for p in [
        "K_r", "C_1", "I_i", "R_i", "C_b", "C_r", "C_2", "I_d", "R_d", "I_b", "R_b",
    ] {
        assert!(
            dir.path().join(format!("fig3-{p}.svg")).is_file(),
            "fig3-{p}.svg missing"
        );
    }
    let t: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("table1.json")).unwrap())
            .unwrap();
    assert_eq!(t, v["table1"]);
    let rows = t["rows"].as_array().unwrap();
    let ratios = |r: &serde_json::Value| -> Vec<f64> {
        r["ratios"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    for r in rows {
        let x = ratios(r);
        assert_eq!(x.len(), 5);
        assert!(x.iter().all(|v| (0.5..=2.0).contains(v)), "{x:?}");
        let m = r["model"].as_u64().unwrap();
        assert!((1..=3).contains(&m));
        assert!(r["improvement_own_percent"].as_f64().unwrap().is_finite());
        assert!(r["improvement_reference_percent"]
            .as_f64()
            .unwrap()
            .is_finite());
    }
    for m in [2u64, 3] {
        let pts: Vec<Vec<f64>> = rows
            .iter()
            .filter(|r| r["model"].as_u64() == Some(m))
            .map(ratios)
            .collect();
        assert!(
            !pts.is_empty()
                && rows
                    .iter()
                    .any(|r| r["model"].as_u64() == Some(m) && r["point"] == "G")
        );
        for (i, a) in pts.iter().enumerate() {
            for b in &pts[i + 1..] {
                let d: f64 = a
                    .iter()
                    .zip(b)
                    .map(|(x, y)| (x - y).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(
                    d >= 0.2 - 1e-12,
                    "model {m}: points {a:?} and {b:?} are {d} apart"
                );
            }
        }
        assert!(t["averages"]
            .as_array()
            .unwrap()
            .iter()
            .any(|a| a["model"].as_u64() == Some(m)));
    }
    let g1 = rows
        .iter()
        .find(|r| r["model"].as_u64() == Some(1) && r["point"] == "G")
        .unwrap()["improvement_reference_percent"]
        .as_f64()
        .unwrap();
    assert!(g1 > 0.0, "model No. 1 improvement {g1}");
    // A transferred design that beats model No. 1's own optimum must be reported.
    let best_transfer = rows
        .iter()
        .filter(|r| r["model"].as_u64() != Some(1))
        .map(|r| r["improvement_reference_percent"].as_f64().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    if best_transfer > g1 + 0.5 {
        assert!(
            report.contains("beats model No. 1's own optimum"),
            "{report}"
        );
    }
    assert!(report.contains("## Table I") && report.contains("Comparison with the paper"));
    assert!(report.contains("71.09"));
    // The CSVs behind the figures and the table agree with table1.json and
    // name their columns by quantity and unit (docs/outputs.md).
    let csv = |name: &str| -> (Vec<String>, Vec<Vec<String>>) {
        let text = std::fs::read_to_string(dir.path().join(name)).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        (header, rows)
    };
    let (h, table_rows) = csv("table1.csv");
    assert_eq!(
        h[2..7],
        [
            "k_r_ratio",
            "c_1_ratio",
            "i_i_ratio",
            "r_i_ratio",
            "c_b_ratio"
        ]
    );
    assert_eq!(table_rows.len(), rows.len());
    for (c, j) in table_rows.iter().zip(rows) {
        let x: Vec<f64> = c[2..7].iter().map(|v| v.parse().unwrap()).collect();
        // serde_json reads the last digit of a float approximately.
        for (a, b) in x.iter().zip(ratios(j)) {
            assert!((a - b).abs() <= 1e-12 * b.abs(), "{x:?} vs {j}");
        }
    }
    let (h, fig3_rows) = csv("fig3.csv");
    assert_eq!(
        h[..4],
        [
            "parameter",
            "factor",
            "engine_speed_rpm",
            "peak_seat_accel_m_s2"
        ]
    );
    let keys: std::collections::BTreeSet<&str> = fig3_rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(
        keys.into_iter().collect::<Vec<_>>(),
        ["a_b", "c_1", "c_2", "c_b", "c_r", "i_b", "i_d", "i_i", "k_r", "r_b", "r_d", "r_i"]
    );
    let (h, fig4_rows) = csv("fig4.csv");
    assert_eq!(h[0], "engine_speed_rpm");
    assert_eq!(h.len(), 1 + 2 * 4, "{h:?}");
    assert!(
        h[1..].iter().all(|c| c.ends_with("_seat_accel_m_s2")),
        "{h:?}"
    );
    assert!(!fig4_rows.is_empty() && fig4_rows.iter().all(|r| r.len() == h.len()));
}
