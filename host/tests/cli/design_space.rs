//! Design variables from the configuration: a ratio on a chosen variable does
//! what changing that parameter by hand does, in every model; `optimize` and
//! `objective` follow the variables' order and bounds and name each variable.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use hemopt::config::Config;
use hemopt::models::{self, ModelKind};
use hemopt_core::hem::DesignRatios;

fn with_design(text: &str) -> Config {
    Config::from_toml(text).unwrap()
}

/// A cheap run-up: the equivalences hold on any.
fn short(cfg: Config) -> Config {
    cfg.edited(|c| {
        c.run_up.t_ramp_s = 0.5;
        c.run_up.t_settle_s = 0.2;
    })
    .unwrap()
}

#[test]
fn a_ratio_on_a_chosen_variable_is_that_parameter_changed_by_hand() {
    // C_1 alone as a variable, ratio 1.3 = the paper's space with C_1 at 1.3.
    let c1 = short(with_design("[design]\nvariables = [\"c_1\"]\n"));
    let space = c1.design_space().unwrap();
    let p = space.parse("--ratios", "1.3").unwrap();
    let paper = DesignRatios::new([1.0, 1.3, 1.0, 1.0, 1.0]).unwrap();
    for kind in [ModelKind::Single, ModelKind::Powertrain] {
        let a = models::evaluate(&c1, kind, &p).unwrap().objective;
        let b = models::evaluate(&c1, kind, &paper).unwrap().objective;
        assert_eq!(a.to_bits(), b.to_bits(), "model {kind:?}: {a} vs {b}");
    }
    // I_d, not one of the paper's variables, as a ratio = [hem] i_d changed.
    let id = short(with_design("[design]\nvariables = [\"i_d\", \"k_r\"]\n"));
    let p = id
        .design_space()
        .unwrap()
        .parse("--ratios", "1.7, 1")
        .unwrap();
    let by_hand = short(Config::default());
    let i_d = by_hand.hem.get("i_d").unwrap();
    let by_hand = by_hand.with_hem("i_d", 1.7 * i_d).unwrap();
    let base = DesignRatios::baseline();
    for kind in [ModelKind::Single, ModelKind::Powertrain] {
        let a = models::evaluate(&id, kind, &p).unwrap().objective;
        let b = models::evaluate(&by_hand, kind, &base).unwrap().objective;
        assert!(
            (a - b).abs() <= 1e-12 * b.abs(),
            "model {kind:?}: {a} vs {b}"
        );
        let b0 = models::evaluate(&id, kind, &base).unwrap().objective;
        assert!((a - b0).abs() > 1e-6 * b0, "I_d changes model {kind:?}");
    }
}

/// Model No. 2's objective for `design` under `cfg` equals that of the baseline
/// design with every mount's rubber changed by `by_hand`.
fn same_as_by_hand(
    cfg: &Config,
    design: &dyn hemopt_core::hem::Design<f64>,
    by_hand: impl Fn(&mut hemopt::vehicle::config::MountConfig),
) {
    let changed = short(Config::default())
        .edited(|c| c.vehicle.powertrain.mounts.iter_mut().for_each(by_hand))
        .unwrap();
    let a = models::evaluate(cfg, ModelKind::Powertrain, design)
        .unwrap()
        .objective;
    let b = models::evaluate(&changed, ModelKind::Powertrain, &DesignRatios::baseline())
        .unwrap()
        .objective;
    assert!((a - b).abs() <= 1e-12 * b.abs(), "{a} vs {b}");
}

#[test]
fn the_rubber_ratios_scale_every_vehicle_mount_s_rubber() {
    // C_r as a variable in model No. 2 = each mount's damping doubled by hand.
    let cr = short(with_design("[design]\nvariables = [\"c_r\"]\n"));
    let p = cr.design_space().unwrap().parse("--ratios", "2").unwrap();
    same_as_by_hand(&cr, &p, |m| {
        m.damping_n_s_per_m.iter_mut().for_each(|c| *c *= 2.0)
    });
    // And K_r as a ratio = each mount's stiffness scaled by hand.
    let p = DesignRatios::new([0.7, 1.0, 1.0, 1.0, 1.0]).unwrap();
    same_as_by_hand(&short(Config::default()), &p, |m| {
        m.stiffness_n_per_m.iter_mut().for_each(|k| *k *= 0.7)
    });
}

#[test]
fn optimize_follows_the_configured_variables_and_bounds_and_names_them() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("d.toml"),
        "[design]\nvariables = [\"i_d\", \"k_r\"]\n[design.bounds]\ni_d = [0.25, 4.0]\n\
         [run_up]\nt_ramp_s = 0.5\nt_settle_s = 0.2\n",
    )
    .unwrap();
    let out = common::hemopt(
        dir.path(),
        &[
            "--config", "d.toml", "--json", "optimize", "--model", "3", "--budget", "40",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["objective_unit"], "N^2");
    let ratios: Vec<f64> = v["global"]["ratios"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(ratios.len(), 2);
    assert!((0.25..=4.0).contains(&ratios[0]) && (0.5..=2.0).contains(&ratios[1]));
    let design = v["global"]["design"].as_array().unwrap();
    let names: Vec<&str> = design.iter().map(|d| d["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["i_d", "k_r"]);
    assert_eq!(design[0]["upper"], 4.0);
    // The physical value is the configured value times the ratio.
    let i_d = Config::default().hem.get("i_d").unwrap();
    let value = design[0]["value"].as_f64().unwrap();
    assert!((value - i_d * ratios[0]).abs() <= 1e-12 * value);
    // Every optimum on a bound is said so, and only those.
    let on_bound = design.iter().filter(|d| !d["at_bound"].is_null()).count();
    assert_eq!(v["bound_notes"].as_array().unwrap().len(), on_bound);
    // `objective` at the optimum's ratios, in the same order, gives its objective.
    let text = format!("{},{}", ratios[0], ratios[1]);
    let out = common::hemopt(
        dir.path(),
        &[
            "--config",
            "d.toml",
            "--json",
            "objective",
            "--model",
            "3",
            "--ratios",
            &text,
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let o: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let (j_opt, j) = (
        v["global"]["objective"].as_f64().unwrap(),
        o["objective"].as_f64().unwrap(),
    );
    assert!((j - j_opt).abs() <= 1e-9 * j_opt, "{j} vs {j_opt}");
}
