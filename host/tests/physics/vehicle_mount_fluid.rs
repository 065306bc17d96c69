//! A vehicle mount with its own fluid parameters: the same values as the shared
//! `[hem]` change nothing, the same change on all three mounts is the shared
//! table changed, a change on one mount is neither; keys the mount cannot take
//! are refused naming the field.

#![allow(clippy::unwrap_used, clippy::panic)]

use hemopt::config::{Config, RawConfig};
use hemopt::models::{self, ModelKind};
use hemopt::vehicle::VehicleError;
use hemopt_core::hem::DesignRatios;

fn short() -> RawConfig {
    let mut cfg = RawConfig::default();
    cfg.run_up.t_ramp_s = 0.5;
    cfg.run_up.t_settle_s = 0.2;
    cfg
}

fn objective(cfg: &RawConfig) -> f64 {
    let cfg = Config::new(cfg.clone()).unwrap();
    models::evaluate(&cfg, ModelKind::Powertrain, &DesignRatios::baseline())
        .unwrap()
        .objective
}

#[test]
fn a_mount_s_own_fluid_values_apply_to_that_mount_only() {
    let shared = short();
    let base = objective(&shared);
    let i_i = shared.hem.get("i_i").unwrap();
    // Its own value equal to the shared one: bit for bit the same.
    let mut same = short();
    same.vehicle.powertrain.mounts[1]
        .hem
        .insert("i_i".into(), i_i);
    assert_eq!(objective(&same).to_bits(), base.to_bits());
    // The same change on all three mounts = the shared table changed.
    let mut all = short();
    for m in all.vehicle.powertrain.mounts.iter_mut() {
        m.hem.insert("i_i".into(), 1.5 * i_i);
    }
    let mut by_shared = short();
    *by_shared.hem.get_mut("i_i").unwrap() *= 1.5;
    let (a, b) = (objective(&all), objective(&by_shared));
    assert!((a - b).abs() <= 1e-12 * b, "{a} vs {b}");
    // One mount changed: neither the baseline nor all three.
    let mut one = short();
    one.vehicle.powertrain.mounts[0]
        .hem
        .insert("i_i".into(), 1.5 * i_i);
    let j = objective(&one);
    assert!(
        (j - base).abs() > 1e-6 * base && (j - a).abs() > 1e-6 * a,
        "{j} {base} {a}"
    );
}

#[test]
fn keys_a_mount_cannot_take_are_refused_naming_the_field() {
    for (key, value, allowed) in [
        ("k_r", 1e5, "other than k_r and c_r"),
        ("c_r", 10.0, "other than k_r and c_r"),
        ("stiffness", 1.0, "a key of [hem]"),
        ("c_1", -1.0, "(0, 0.001]"),
    ] {
        let mut cfg = short();
        cfg.vehicle.powertrain.mounts[2]
            .hem
            .insert(key.into(), value);
        match cfg.vehicle.validate() {
            Err(VehicleError::Config {
                field, allowed: a, ..
            }) => {
                assert_eq!(field, format!("powertrain.mounts[2].hem.{key}"));
                assert!(a.contains(allowed), "{key}: {a}");
            }
            other => panic!("{key}: expected a refusal, got {other:?}"),
        }
    }
    // A combination valid alone but not with the shared mount: a bell plate
    // larger than the mount's area, named under the mount.
    let mut cfg = short();
    cfg.vehicle.powertrain.mounts[0]
        .hem
        .insert("a_b".into(), 2.9e-3);
    cfg.vehicle.powertrain.mounts[0]
        .hem
        .insert("a_m".into(), 2.0e-3);
    // The configuration refuses it as it is read, under its table (no model
    // can be built from a configuration that did not pass).
    match Config::new(cfg) {
        Err(e) => assert!(
            e.to_string()
                .contains("vehicle.powertrain.mounts[0].hem.a_b"),
            "{e}"
        ),
        Ok(_) => panic!("the configuration must refuse it"),
    }
}
