//! Model No. 1 on switchable mounts (`docs/model.md` §24) and `hemopt study
//! switchable`: sealed, it is model No. 1 bit for bit at a fixed step; in the
//! drive-away the controller opens the valve at idle and closes it where the
//! engine speed crosses the band; the quick study writes its JSON.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use hemopt::config::{Config, SwitchConfig};
use hemopt::models::build::{full_model, switchable_full_model};
use hemopt::models::switched;
use hemopt::scenario::Scenario;
use hemopt::vehicle::full::FULL_STATES;
use hemopt::vehicle::switchable::{SwitchableFullSolve, SWITCHABLE_FULL_STATES};
use hemopt::vehicle::VehicleSolve;
use hemopt_core::objective::Model;
use hemopt_core::ode::{Integrator, Rosenbrock, RosenbrockMethod, StepMode};

#[test]
fn sealed_the_switchable_model_one_is_model_one_to_the_last_bit() {
    let cfg = Config::default();
    let space = cfg.design_space().unwrap();
    let design = space.point("design", &[0.8, 1.3, 0.7, 1.2, 0.9]).unwrap();
    let sc = Scenario::run_up(&cfg).unwrap();
    let plain = full_model(&cfg, &design, &sc).unwrap();
    let sw = switchable_full_model(&cfg, &design, &SwitchConfig::default(), &sc).unwrap();
    let h = 2e-5;
    let mut a = Rosenbrock::new(
        RosenbrockMethod::Ros23,
        StepMode::Fixed(h),
        VehicleSolve::default(),
    );
    let mut b = Rosenbrock::new(
        RosenbrockMethod::Ros23,
        StepMode::Fixed(h),
        SwitchableFullSolve::default(),
    );
    let (mut ta, mut ya) = (0.0, [0.0; FULL_STATES]);
    let (mut tb, mut yb) = (0.0, [0.0; SWITCHABLE_FULL_STATES]);
    for k in 1..=200 {
        let t = f64::from(k) * 5e-4;
        a.advance(&plain, &mut ta, &mut ya, t).unwrap();
        b.advance(&sw, &mut tb, &mut yb, t).unwrap();
        for i in 0..FULL_STATES {
            assert_eq!(ya[i].to_bits(), yb[i].to_bits(), "t = {t}, state {i}");
        }
        assert!(yb[FULL_STATES..].iter().all(|&v| v == 0.0));
        assert_eq!(plain.output(t, &ya).to_bits(), sw.output(t, &yb).to_bits());
    }
    // The engine moved: the comparison is not of zeros.
    assert!(ya[0].abs() > 1e-7, "{}", ya[0]);
}

#[test]
fn in_the_drive_away_the_valve_opens_at_idle_and_closes_in_the_band() {
    let cfg = Config::default();
    let space = cfg.design_space().unwrap();
    let base = space.baseline();
    let sc = Scenario::drive_away(&cfg).unwrap();
    let sw = SwitchConfig::default();
    let run = switched::run(&cfg, &base, &sw, &sc, None).unwrap();
    let sealed = SwitchConfig {
        open_below_rpm: 0.0,
        ..sw
    };
    let never = switched::run(&cfg, &base, &sealed, &sc, None).unwrap();
    let passive =
        hemopt::models::measure(&cfg, hemopt::models::ModelKind::Full, &base, &sc).unwrap();
    println!(
        "drive-away, baseline: switched W_k RMS {:.5} m/s², peak {:.5}, transient {:.5}, changes {:?}; \
         sealed {:.6} / {:.6}; passive {:.6} / {:.6}",
        run.measures.wk_rms,
        run.measures.wk_peak,
        run.transient_peak_m_s2,
        run.changes,
        never.measures.wk_rms,
        never.measures.wk_peak,
        passive.wk_rms,
        passive.wk_peak
    );
    assert!(never.changes.is_empty());
    // Idle 2 s at 800 rpm, then 800 + 600 (t − 2) rpm: at or above 1000 rpm from
    // t = 2 + 1/3 s, the control period after it 2.34 s.
    assert_eq!(run.changes.len(), 2, "{:?}", run.changes);
    assert_eq!(run.changes[0], (0.0, true));
    assert!((run.changes[1].0 - 2.34).abs() < 1e-9 && !run.changes[1].1);
    assert!(run.transient_peak_m_s2 > 0.0);
    // Sealed, the same model as the passive one, integrated with the same
    // tolerances (the error norm's mean over 53 states instead of 47 steps
    // differently): equal to the integration's accuracy.
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(never.measures.wk_rms, passive.wk_rms) < 1e-4);
    assert!(rel(never.measures.objective, passive.objective) < 1e-4);
}

#[test]
fn the_quick_switchable_study_writes_its_two_rows_within_the_constraints() {
    use crate::common::{hemopt, stderr};
    let dir = tempfile::tempdir().unwrap();
    let out = hemopt(
        dir.path(),
        &["study", "switchable", "--quick", "--out", "sw", "--json"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let text = std::fs::read_to_string(dir.path().join("sw/switchable.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let top: Vec<&String> = json.as_object().unwrap().keys().collect();
    assert_eq!(top, ["rows"]);
    let rows = json["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    let keys = [
        "design",
        "idle_improvement_percent",
        "ratios",
        "road_improvement_percent",
        "runup_improvement_percent",
        "schedule",
        "switch_transient_peak_m_s2",
    ];
    for r in rows {
        let k: Vec<&String> = r.as_object().unwrap().keys().collect();
        assert_eq!(k, keys, "{r}");
    }
    let (p, s) = (&rows[0], &rows[1]);
    assert_eq!(p["design"], "passive");
    assert_eq!(s["design"], "switchable");
    let f = |r: &serde_json::Value, k: &str| r[k].as_f64().unwrap();
    // The two-duty constraint: neither low-speed duty worse than the baseline.
    for r in [p, s] {
        assert!(f(r, "idle_improvement_percent") >= 0.0, "{r}");
        assert!(f(r, "road_improvement_percent") >= 0.0, "{r}");
    }
    // The switchable search starts from the passive design (the valve never
    // open) as its incumbent: its run-up is no worse, but for the integration's
    // difference between the 47- and the 53-state runs.
    assert!(
        f(s, "runup_improvement_percent") >= f(p, "runup_improvement_percent") - 1e-2,
        "{p} {s}"
    );
    // Its transient is within the passive design's largest seat acceleration.
    assert!(f(s, "switch_transient_peak_m_s2") <= f(p, "switch_transient_peak_m_s2"));
    assert_eq!(p["ratios"].as_object().unwrap().len(), 5);
    assert_eq!(s["ratios"].as_object().unwrap().len(), 7);
    assert!(p["schedule"].as_object().unwrap().is_empty());
    let sched = s["schedule"].as_object().unwrap();
    let open = sched["open_below_rpm"].as_f64().unwrap();
    assert!((700.0..=1500.0).contains(&open), "{open}");
    assert_eq!(
        sched["close_above_rpm"].as_f64().unwrap(),
        open + sched["hysteresis_rpm"].as_f64().unwrap()
    );
    for name in ["switchable.svg", "report.md", "manifest.json"] {
        assert!(dir.path().join("sw").join(name).is_file(), "{name}");
    }
    // The summary on stdout carries the same rows.
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["rows"], json["rows"]);
}

/// The study's work estimate counts a switched run as model No. 1's times
/// `SWITCHED_RUN_FACTOR`: in steps (rejected included) it is not below what the
/// switched runs take, in the quick study's four scenarios.
#[test]
fn steps_of_switched_runs_against_model_one_s() {
    let cfg = hemopt::study::switchable::quick_config(&Config::default()).unwrap();
    let base = cfg.design_space().unwrap().baseline();
    let sw = SwitchConfig::default();
    for sc in [
        Scenario::run_up(&cfg).unwrap(),
        Scenario::new(&cfg, hemopt::scenario::Duty::Idle).unwrap(),
        Scenario::new(&cfg, hemopt::scenario::Duty::Road).unwrap(),
        Scenario::drive_away(&cfg).unwrap(),
    ] {
        let t0 = std::time::Instant::now();
        let a = switched::run(&cfg, &base, &sw, &sc, None).unwrap();
        let ta = t0.elapsed().as_secs_f64();
        let t0 = std::time::Instant::now();
        let b = hemopt::models::measure(&cfg, hemopt::models::ModelKind::Full, &base, &sc).unwrap();
        let tb = t0.elapsed().as_secs_f64();
        let w = hemopt::work::scenario_runs(&cfg, hemopt::models::ModelKind::Full, &sc, 1.0);
        println!(
            "{}: switched {} steps {:.3} s, changes {:?}; model 1 {} steps {:.3} s; estimate {} steps",
            sc.name(),
            a.measures.stats.steps + a.measures.stats.rejected,
            ta,
            a.changes,
            b.stats.steps + b.stats.rejected,
            tb,
            w.steps
        );
        let measured = (a.measures.stats.steps + a.measures.stats.rejected) as f64;
        let estimate = w.steps * hemopt::work::SWITCHED_RUN_FACTOR;
        assert!(
            estimate >= measured,
            "{}: {estimate} < {measured}",
            sc.name()
        );
    }
}

#[test]
fn a_bad_switch_table_is_refused_named_before_anything_is_written() {
    use crate::common::{hemopt, stderr};
    let dir = tempfile::tempdir().unwrap();
    for (toml, field) in [
        ("[switch]\ntau_v = -1\n", "switch.tau_v"),
        ("[switch]\ndrive_rpm = 700\n", "switch.drive_rpm"),
        ("[switch]\nopen_below_rpm = 1e9\n", "switch.open_below_rpm"),
    ] {
        std::fs::write(dir.path().join("bad.toml"), toml).unwrap();
        let out = hemopt(
            dir.path(),
            &[
                "--config",
                "bad.toml",
                "study",
                "switchable",
                "--quick",
                "--out",
                "sw",
            ],
        );
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(field), "{field}: {err}");
        assert!(!dir.path().join("sw").exists());
    }
}
