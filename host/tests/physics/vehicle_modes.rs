//! Natural frequencies of models No. 1 and No. 2 against baseline §5.2/§5.3, and
//! the static mount loads of §5.2; what a reader gets named and given in ISO 8855.

#![allow(clippy::unwrap_used, clippy::panic)]

use hemopt::models::ModelKind;
use hemopt::modes::{modes, static_deflection, FluidTreatment, Mode};
use hemopt::vehicle::config::VehicleConfig;
use hemopt_core::hem::{DesignRatios, HemParams, HemRaw};

fn hem() -> HemParams<f64> {
    HemParams::new(HemRaw::baseline()).unwrap()
}

fn show(m: &[Mode]) -> String {
    m.iter()
        .map(|m| format!("{:7.3} Hz  {}\n", m.frequency_hz, m.description))
        .collect()
}

fn within(f: f64, reference: f64, tol: f64) -> bool {
    (f - reference).abs() <= tol * reference
}

#[test]
fn powertrain_rubber_only_modes_match_the_baseline_within_ten_percent() {
    let m = modes(
        ModelKind::Powertrain,
        &VehicleConfig::default(),
        &hem(),
        FluidTreatment::RubberOnly,
    )
    .unwrap();
    println!("{}", show(&m));
    let reference = [7.5, 8.6, 9.9, 11.5, 19.5, 21.3];
    assert_eq!(m.len(), 6);
    for (mode, r) in m.iter().zip(reference) {
        assert!(
            within(mode.frequency_hz, r, 0.10),
            "{} vs {r}\n{}",
            mode.frequency_hz,
            show(&m)
        );
    }
}

#[test]
fn full_vehicle_rubber_only_modes_match_the_baseline_within_ten_percent() {
    let m = modes(
        ModelKind::Full,
        &VehicleConfig::default(),
        &hem(),
        FluidTreatment::RubberOnly,
    )
    .unwrap();
    println!("{}", show(&m));
    assert_eq!(m.len(), 13);
    let find = |name: &str| {
        m.iter()
            .find(|x| x.participation[0].0 == name)
            .unwrap_or_else(|| panic!("no mode dominated by {name}\n{}", show(&m)))
            .frequency_hz
    };
    assert!(within(find("body heave (z)"), 1.35, 0.10), "{}", show(&m));
    assert!(
        within(find("body pitch (about y)"), 1.87, 0.10),
        "{}",
        show(&m)
    );
    assert!(
        within(find("body roll (about x)"), 1.94, 0.10),
        "{}",
        show(&m)
    );
    let hops: Vec<f64> = m
        .iter()
        .filter(|x| x.participation[0].0.starts_with("wheel hop"))
        .map(|x| x.frequency_hz)
        .collect();
    assert_eq!(hops.len(), 4, "{}", show(&m));
    for f in hops {
        assert!(
            (13.8 * 0.9..=14.2 * 1.1).contains(&f),
            "wheel hop {f}\n{}",
            show(&m)
        );
    }
    let engine: Vec<f64> = m
        .iter()
        .filter(|x| x.participation[0].0.starts_with("engine"))
        .map(|x| x.frequency_hz)
        .collect();
    assert_eq!(engine.len(), 6, "{}", show(&m));
    assert!(within(engine[0], 7.6, 0.10), "{}", show(&m));
    assert!(within(engine[5], 21.5, 0.10), "{}", show(&m));
}

#[test]
fn locked_fluid_stiffens_the_engine_modes() {
    let cfg = VehicleConfig::default();
    let rubber = modes(
        ModelKind::Powertrain,
        &cfg,
        &hem(),
        FluidTreatment::RubberOnly,
    )
    .unwrap();
    let locked = modes(
        ModelKind::Powertrain,
        &cfg,
        &hem(),
        FluidTreatment::LockedStatic,
    )
    .unwrap();
    println!("{}\n{}", show(&rubber), show(&locked));
    for (a, b) in rubber.iter().zip(&locked) {
        assert!(b.frequency_hz >= a.frequency_hz * (1.0 - 1e-9));
    }
    assert!(locked[5].frequency_hz > rubber[5].frequency_hz * 1.05);
}

#[test]
fn static_mount_loads_match_the_baseline() {
    let s = static_deflection(&VehicleConfig::default(), 9.81).unwrap();
    println!("{s:?}");
    let reference = [657.0, 237.0, 474.0];
    for (l, r) in s.mount_loads_n.iter().zip(reference) {
        assert!(within(*l, r, 0.02), "{l} vs {r}");
    }
    let total: f64 = s.mount_loads_n.iter().sum();
    assert!((total - 139.5 * 9.81).abs() < 1e-6 * total);
    // ISO 8855: the sag is along z (up), negative.
    assert!(within(-s.engine[2], 2.0e-3, 0.05), "sag {}", s.engine[2]);
}

#[test]
fn modes_serialize_to_the_json_contract() {
    let m = modes(
        ModelKind::Powertrain,
        &VehicleConfig::default(),
        &hem(),
        FluidTreatment::RubberOnly,
    )
    .unwrap();
    let doc = serde_json::to_value(&m).unwrap();
    let first = &doc[0];
    assert!(first["frequency_hz"].is_f64());
    assert!(first["description"].is_string());
    assert_eq!(first.as_object().unwrap().len(), 2);
}

#[test]
fn the_static_check_is_linear_in_the_rubber_and_the_torque() {
    use hemopt::modes::static_check;
    let mut cfg = VehicleConfig::default();
    cfg.static_check.drive_torque_n_m = 500.0;
    let base = static_check(&cfg, &DesignRatios::baseline(), 9.81).unwrap();
    assert_eq!(base.cases.len(), 3);
    // Half the rubber: every deflection doubles (the structure is linear).
    let soft = static_check(
        &cfg,
        &DesignRatios::new([0.5, 1.0, 1.0, 1.0, 1.0]).unwrap(),
        9.81,
    )
    .unwrap();
    for (a, b) in base.cases.iter().zip(&soft.cases) {
        for (x, y) in a.mount_deflection_mm.iter().zip(&b.mount_deflection_mm) {
            assert!((y - 2.0 * x).abs() <= 1e-9 * y, "{x} → {y}");
        }
    }
    // The two senses of the torque average to the weight alone.
    let (w, p, m) = (
        &base.cases[0].engine,
        &base.cases[1].engine,
        &base.cases[2].engine,
    );
    for k in 0..6 {
        assert!((0.5 * (p[k] + m[k]) - w[k]).abs() <= 1e-12 + 1e-9 * w[k].abs());
    }
    // The weight case is the static deflection under gravity.
    let s = static_deflection(&cfg, 9.81).unwrap();
    assert_eq!(s.engine, base.cases[0].engine);
    // Feasibility follows the limit.
    cfg.static_check.travel_limit_mm = 0.5 * base.max_deflection_mm;
    assert!(
        !static_check(&cfg, &DesignRatios::baseline(), 9.81)
            .unwrap()
            .feasible
    );
}

/// The modes' coordinates and the static displacements in ISO 8855 (x forward,
/// y left, z up): the fore-aft and lateral rigid modes of model No. 2 named by
/// x and y, the drive torque about the crank axis (lateral: ISO y) turning the
/// engine mostly about y.
#[test]
fn what_a_reader_gets_is_in_iso_8855() {
    let m = modes(
        ModelKind::Powertrain,
        &VehicleConfig::default(),
        &hem(),
        FluidTreatment::RubberOnly,
    )
    .unwrap();
    assert_eq!(
        m[0].participation[0].0,
        "engine fore-aft (x)",
        "{}",
        show(&m)
    );
    assert_eq!(
        m[1].participation[0].0,
        "engine lateral (y)",
        "{}",
        show(&m)
    );
    let full = modes(
        ModelKind::Full,
        &VehicleConfig::default(),
        &hem(),
        FluidTreatment::RubberOnly,
    )
    .unwrap();
    for mode in m.iter().chain(&full) {
        assert!(!mode.description.contains('θ'), "{}", mode.description);
        for (name, _) in &mode.participation {
            assert!(
                name.ends_with("(x)")
                    || name.ends_with("(y)")
                    || name.ends_with("(z)")
                    || name.contains("(about ")
                    || name.starts_with("wheel hop"),
                "{name}"
            );
        }
    }
    let mut cfg = VehicleConfig::default();
    cfg.static_check.drive_torque_n_m = 500.0;
    let c = hemopt::modes::static_check(&cfg, &DesignRatios::baseline(), 9.81).unwrap();
    let turn: Vec<f64> = (3..6)
        .map(|k| (c.cases[1].engine[k] - c.cases[0].engine[k]).abs())
        .collect();
    assert!(
        turn[1] > turn[0] && turn[1] > turn[2],
        "roll, pitch, yaw {turn:?}"
    );
}
