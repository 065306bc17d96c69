//! The command line on the mount and model No. 3: published behaviour and
//! error paths.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code may fail loudly

use std::process::Command;

fn hemopt(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_hemopt"))
        .args(args)
        .output()
        .expect("run hemopt");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = hemopt(args);
    assert_eq!(code, 0, "hemopt {args:?} failed: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("not JSON ({e}): {out}"))
}

fn points(v: &serde_json::Value) -> Vec<(f64, f64, f64)> {
    v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                p["frequency_hz"].as_f64().unwrap(),
                p["stiffness_n_per_m"].as_f64().unwrap(),
                p["loss_angle_deg"].as_f64().unwrap(),
            )
        })
        .collect()
}

#[test]
fn loss_angle_peaks_between_8_and_15_hz_at_40_to_65_degrees_when_decoupler_locked() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("k1.svg");
    let v = json(&[
        "dynstiff",
        "--amplitude-mm",
        "1.0",
        "--points",
        "40",
        "--json",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(v["amplitude_mm"].as_f64(), Some(1.0));
    let pts = points(&v);
    let peak = pts
        .iter()
        .copied()
        .max_by(|a, b| a.2.total_cmp(&b.2))
        .unwrap();
    assert!((8.0..=15.0).contains(&peak.0), "loss peak at {} Hz", peak.0);
    assert!((40.0..=65.0).contains(&peak.2), "loss peak {}°", peak.2);
    assert!(svg.exists() && dir.path().join("k1.csv").exists());
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("loss angle"));
}

#[test]
fn decoupler_floats_at_small_amplitude_and_resonates_between_100_and_250_hz() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("k005.svg");
    let v = json(&[
        "dynstiff",
        "--amplitude-mm",
        "0.05",
        "--points",
        "40",
        "--json",
        "--out",
        svg.to_str().unwrap(),
    ]);
    let k_r = 512.95e3;
    let pts = points(&v);
    for &(f, k, _) in pts.iter().filter(|p| (20.0..=60.0).contains(&p.0)) {
        assert!((k - k_r).abs() <= 0.25 * k_r, "|K| = {k} at {f} Hz");
    }
    let top = pts
        .iter()
        .copied()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!((100.0..=250.0).contains(&top.0), "|K| max at {} Hz", top.0);
}

#[test]
fn model_3_objective_is_finite_positive_with_zero_improvement_at_the_baseline() {
    let v = json(&["objective", "--model", "3", "--json"]);
    let j = v["objective"].as_f64().unwrap();
    assert!(j.is_finite() && j > 0.0, "{v}");
    assert_eq!(v["improvement_percent"].as_f64(), Some(0.0));
    assert_eq!(v["model"].as_u64(), Some(3));
    assert_eq!(v["ratios"].as_array().unwrap().len(), 5);
    assert_eq!(v["baseline_objective"].as_f64(), Some(j));
}

#[test]
fn a_ratio_below_one_half_exits_2_naming_k_r_and_the_range() {
    let (code, out, err) = hemopt(&["objective", "--model", "3", "--ratios", "0.4,1,1,1,1"]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("K_r") && err.contains("[0.5, 2]"), "{err}");
}

#[test]
fn simulate_writes_a_time_series_of_model_3() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("ts.csv");
    let v = json(&[
        "simulate",
        "--model",
        "3",
        "--rpm",
        "2000",
        "--duration",
        "0.2",
        "--out",
        csv.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["samples"].as_u64(), Some(401));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        "t_s,engine_speed_rpm,excitation_n,transmitted_force_n,transmitted_force_wk_n,x_e_m,v_e_m_s,p_b_pa,p_1_pa,p_2_pa,q_b_m3_s,q_i_m3_s,q_d_m3_s,x_d_m"
    );
    assert_eq!(lines.count(), 401);
}

#[test]
fn config_print_default_parses_back_to_the_same_configuration() {
    let (code, out, _) = hemopt(&["config", "--print-default"]);
    assert_eq!(code, 0);
    let parsed = hemopt::config::Config::from_toml(&out).unwrap();
    assert_eq!(parsed, hemopt::config::Config::default());
}

#[test]
fn simulate_writes_seat_acceleration_mount_forces_and_speed_for_the_vehicle_models() {
    let dir = tempfile::tempdir().unwrap();
    for (model, signal) in [
        ("1", "seat_acceleration_m_s2"),
        ("2", "ground_vertical_force_n"),
    ] {
        let csv = dir.path().join(format!("m{model}.csv"));
        let v = json(&[
            "simulate",
            "--model",
            model,
            "--rpm",
            "2500",
            "--duration",
            "0.1",
            "--out",
            csv.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(v["samples"].as_u64(), Some(201));
        let text = std::fs::read_to_string(&csv).unwrap();
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        for col in [
            "t_s",
            "engine_speed_rpm",
            signal,
            "mount1_vertical_force_n",
            "mount3_vertical_force_n",
        ] {
            assert!(
                header.contains(&col),
                "model {model}: no column {col} in {header:?}"
            );
        }
        let last: Vec<f64> = text
            .lines()
            .last()
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        assert!(last.iter().all(|x| x.is_finite()));
        assert_eq!(last[1], 2500.0);
        let k = header.iter().position(|c| *c == signal).unwrap();
        assert!(
            last[k] != 0.0,
            "model {model}: {signal} is still zero at the end"
        );
    }
}
