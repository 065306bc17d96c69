//! The vehicle configuration: TOML round trip, unknown keys rejected, validation
//! naming the field, and the K_r design ratio scaling every rubber stiffness.

#![allow(clippy::unwrap_used, clippy::panic)]

use hemopt::models::ModelKind;
use hemopt::modes::{modes_with_design, FluidTreatment};
use hemopt::vehicle::config::VehicleConfig;
use hemopt::vehicle::VehicleError;
use hemopt_core::hem::{DesignRatios, HemParams, HemRaw};

#[test]
fn default_config_round_trips_through_toml() {
    let c = VehicleConfig::default();
    let text = toml::to_string(&c).unwrap();
    let back: VehicleConfig = toml::from_str(&text).unwrap();
    assert_eq!(back, c);
    let partial: VehicleConfig = toml::from_str("[body]\nmass_kg = 900.0\n").unwrap();
    assert_eq!(partial.body.mass_kg, 900.0);
    assert_eq!(partial.body.pitch_inertia_kg_m2, 920.0);
    assert_eq!(partial.powertrain, c.powertrain);
}

#[test]
fn unknown_keys_and_a_wrong_mount_count_are_rejected() {
    assert!(toml::from_str::<VehicleConfig>("[body]\nmass = 900.0\n").is_err());
    assert!(toml::from_str::<VehicleConfig>("[chassis]\nmass_kg = 900.0\n").is_err());
    let two = r#"
[[powertrain.mounts]]
position_m = [0.0, 0.3, 0.2]
stiffness_n_per_m = [1e5, 1e5, 5e5]
damping_n_s_per_m = [50.0, 50.0, 200.0]
[[powertrain.mounts]]
position_m = [0.0, -0.3, 0.2]
stiffness_n_per_m = [1e5, 1e5, 5e5]
damping_n_s_per_m = [50.0, 50.0, 200.0]
"#;
    assert!(toml::from_str::<VehicleConfig>(two).is_err());
}

#[test]
fn validation_names_the_offending_field_and_its_range() {
    let mut c = VehicleConfig::default();
    c.powertrain.mounts[1].stiffness_n_per_m[2] = -5.0;
    match c.validate() {
        Err(VehicleError::Config { field, allowed, .. }) => {
            assert_eq!(field, "powertrain.mounts[1].stiffness_n_per_m[2]");
            assert!(allowed.contains("1e9"));
        }
        other => panic!("{other:?}"),
    }
    let mut c = VehicleConfig::default();
    c.suspension.rear.tyre_n_per_m = 0.0;
    let e = c.validate().unwrap_err();
    assert!(
        e.to_string()
            .starts_with("suspension.rear.tyre_n_per_m = 0"),
        "{e}"
    );
    let mut c = VehicleConfig::default();
    c.powertrain.inertia_kg_m2[0][1] = 20.0;
    c.powertrain.inertia_kg_m2[1][0] = 20.0;
    assert!(matches!(
        c.validate(),
        Err(VehicleError::NotPositiveDefinite { .. })
    ));
}

#[test]
fn halving_k_r_lowers_the_rubber_only_engine_modes_by_root_two() {
    let hem = HemParams::new(HemRaw::baseline()).unwrap();
    let c = VehicleConfig::default();
    let base = modes_with_design(
        ModelKind::Powertrain,
        &c,
        &hem,
        &DesignRatios::baseline(),
        FluidTreatment::RubberOnly,
    )
    .unwrap();
    let half = DesignRatios::new([0.5, 1.0, 1.0, 1.0, 1.0]).unwrap();
    let soft = modes_with_design(
        ModelKind::Powertrain,
        &c,
        &hem,
        &half,
        FluidTreatment::RubberOnly,
    )
    .unwrap();
    for (a, b) in base.iter().zip(&soft) {
        assert!((b.frequency_hz * 2f64.sqrt() - a.frequency_hz).abs() < 1e-9 * a.frequency_hz);
    }
}
