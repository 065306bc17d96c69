//! The two-duty objective (`optimize --objective two-duty`, `docs/model.md`
//! §20–21) in each model: the baseline is its own reference (value 1, feasible),
//! and the run-up's corner optimum, which shakes more at idle and on the road than
//! the baseline, does not meet the problem in model No. 1.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use common::{hemopt, stderr};

use hemopt::models::ModelKind;
use hemopt::plan::Plan;
use hemopt::study::duty::quick_config;
use hemopt::study::ObjectiveKind;

#[test]
fn the_baseline_is_each_model_s_own_reference() {
    let cfg = quick_config(&hemopt::config::Config::default()).unwrap();
    let space = cfg.design_space().unwrap();
    for kind in [ModelKind::Full, ModelKind::Powertrain, ModelKind::Single] {
        let plan = Plan::new(&cfg, kind, ObjectiveKind::TwoDuty).unwrap();
        let j = plan.value(&space.baseline()).unwrap();
        assert_eq!(plan.baseline_value(), 1.0, "model {kind:?}");
        assert!((j - 1.0).abs() < 1e-12, "model {kind:?}: {j}");
        assert!(ObjectiveKind::TwoDuty.meets(j));
        assert_eq!(ObjectiveKind::TwoDuty.improvement_percent(1.0, j), 0.0);
    }
}

#[test]
fn the_run_up_corner_fails_the_low_speed_duties_in_model_one() {
    let cfg = quick_config(&hemopt::config::Config::default()).unwrap();
    let space = cfg.design_space().unwrap();
    let corner = space.point("design", &[0.5, 2.0, 0.5, 2.0, 2.0]).unwrap();
    let two = Plan::new(&cfg, ModelKind::Full, ObjectiveKind::TwoDuty)
        .unwrap()
        .value(&corner)
        .unwrap();
    let paper_plan = Plan::new(&cfg, ModelKind::Full, ObjectiveKind::Paper).unwrap();
    let paper = paper_plan.value(&corner).unwrap();
    let base = paper_plan.value(&space.baseline()).unwrap();
    assert_eq!(base, paper_plan.baseline_value());
    assert!(
        paper < 0.5 * base,
        "the corner isolates the run-up: {paper} vs {base}"
    );
    assert!(!ObjectiveKind::TwoDuty.meets(two), "{two}");
    assert!(two > 1e100, "infeasible beats no feasible value: {two}");
    assert_eq!(ObjectiveKind::TwoDuty.improvement_percent(1.0, two), 0.0);
}

#[test]
fn objective_measures_models_two_and_three_under_the_low_speed_duties() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("short.toml"),
        "[idle]\nsettle_s = 0.5\nduration_s = 0.5\n[road]\nsettle_s = 0.5\nduration_s = 1.0\n",
    )
    .unwrap();
    let run = |model: &str, duty: &str, ratios: &str| -> serde_json::Value {
        let out = hemopt(
            dir.path(),
            &[
                "objective",
                "--model",
                model,
                "--duty",
                duty,
                "--ratios",
                ratios,
                "--json",
                "--config",
                "short.toml",
            ],
        );
        assert!(out.status.success(), "{}", stderr(&out));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    for (model, mounts) in [("2", 3), ("3", 1)] {
        for duty in ["idle", "road"] {
            let b = run(model, duty, "1,1,1,1,1");
            assert_eq!(b["improvement_percent"], 0.0, "{b}");
            assert_eq!(b["objective_unit"], "N");
            assert!(b["objective"].as_f64().unwrap() > 0.0, "{b}");
            assert_eq!(b["mounts"].as_array().unwrap().len(), mounts);
            let stiff = run(model, duty, "1.4,1,1,1,1");
            assert_eq!(stiff["baseline_objective"], b["objective"], "one baseline");
            assert_ne!(stiff["objective"], b["objective"], "the design matters");
        }
    }
}

#[test]
fn a_road_that_moves_nothing_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("smooth.toml"),
        "[road]\nclass = \"smooth\"\n",
    )
    .unwrap();
    let out = hemopt(
        dir.path(),
        &[
            "optimize",
            "--model",
            "3",
            "--objective",
            "two-duty",
            "--budget",
            "3",
            "--config",
            "smooth.toml",
        ],
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("road shake is 0 mm"), "{err}");
    assert!(out.stdout.is_empty());
}
