//! A left–right symmetric vehicle under purely vertical forcing stays in its plane
//! of symmetry: no roll, no yaw, no lateral motion of body or engine.

#![allow(clippy::unwrap_used, clippy::panic)]

use hemopt::engine::EngineCoefficients;
use hemopt::vehicle::config::{MountConfig, VehicleConfig};
use hemopt::vehicle::full::{FullVehicleModel, FULL_STATES};
use hemopt::vehicle::powertrain::{PowertrainModel, POWERTRAIN_STATES};
use hemopt_core::excitation::{OrderCoeffs, SpeedProfile};
use hemopt_core::hem::{DesignRatios, HemParams, HemRaw};
use hemopt_core::ode::{Integrator, RosenbrockMethod, Tolerances};

fn symmetric() -> VehicleConfig {
    let mut c = VehicleConfig::default();
    c.powertrain.inertia_kg_m2 = [[8.493, 0.0, 0.0], [0.0, 3.505, 0.0], [0.0, 0.0, 7.147]];
    let side = |y: f64| MountConfig {
        name: String::new(),
        position_m: [-0.05, y, 0.2],
        stiffness_n_per_m: [91e3, 200e3, 512.95e3],
        damping_n_s_per_m: [48.3, 106.1, 198.0],
        axis_angle_deg: 80.0,
        hydraulic: true,
        hem: Default::default(),
    };
    c.powertrain.mounts = [
        side(0.4),
        side(-0.4),
        MountConfig {
            name: String::new(),
            position_m: [0.42, 0.0, -0.17],
            stiffness_n_per_m: [147e3, 61e3, 140e3],
            damping_n_s_per_m: [78.0, 32.4, 74.3],
            axis_angle_deg: 100.0,
            hydraulic: true,
            hem: Default::default(),
        },
    ];
    c.body.engine_cg_m = [-0.807, 0.0, 0.312];
    c
}

fn forcing() -> EngineCoefficients {
    EngineCoefficients::vertical(OrderCoeffs {
        a1: 0.01,
        a2: 0.02,
        a3: 0.01,
        a4: 0.0,
    })
}

#[test]
fn symmetric_vehicle_under_vertical_forcing_does_not_roll() {
    let hem = HemParams::new(HemRaw::baseline()).unwrap();
    let m = FullVehicleModel::new(
        &symmetric(),
        &hem,
        &DesignRatios::baseline(),
        forcing(),
        SpeedProfile::run_up(1000.0, 4000.0, 0.05, 0.3).unwrap(),
    )
    .unwrap();
    let atol = m.atol(1e-3, 1e-6);
    let mut integ = hemopt::vehicle::rosenbrock(
        RosenbrockMethod::Ros23,
        Tolerances::new(1e-6, atol, 1e-14, 5e-4).unwrap(),
    );
    let (mut t, mut y) = (0.0, [0.0; FULL_STATES]);
    let (mut in_plane, mut out_plane, mut wheel_asym) = (0.0f64, 0.0f64, 0.0f64);
    for k in 1..=700 {
        integ
            .advance(&m, &mut t, &mut y, f64::from(k) * 5e-4)
            .unwrap();
        // in-plane: engine x, y, θz; body heave and pitch
        for i in [0, 1, 5, 6, 8] {
            in_plane = in_plane.max(y[i].abs());
        }
        // out of plane: engine z, θx, θy; body roll
        for i in [2, 3, 4, 7] {
            out_plane = out_plane.max(y[i].abs());
        }
        wheel_asym = wheel_asym
            .max((y[9] - y[12]).abs())
            .max((y[10] - y[11]).abs());
    }
    assert!(in_plane > 1e-6, "the forcing moved the vehicle: {in_plane}");
    assert!(
        out_plane <= 1e-12 * in_plane,
        "roll/yaw/lateral {out_plane} vs {in_plane}"
    );
    assert!(
        wheel_asym <= 1e-12 * in_plane,
        "left/right wheels differ by {wheel_asym}"
    );
}

#[test]
fn symmetric_powertrain_under_vertical_forcing_does_not_roll() {
    let hem = HemParams::new(HemRaw::baseline()).unwrap();
    let m = PowertrainModel::new(
        &symmetric().powertrain,
        &hem,
        &DesignRatios::baseline(),
        forcing(),
        SpeedProfile::constant(2000.0).unwrap(),
    )
    .unwrap();
    let atol = m.atol(1e-3, 1e-6);
    let mut integ = hemopt::vehicle::rosenbrock(
        RosenbrockMethod::Ros23,
        Tolerances::new(1e-6, atol, 1e-14, 5e-4).unwrap(),
    );
    let (mut t, mut y) = (0.0, [0.0; POWERTRAIN_STATES]);
    let (mut in_plane, mut out_plane) = (0.0f64, 0.0f64);
    for k in 1..=400 {
        integ
            .advance(&m, &mut t, &mut y, f64::from(k) * 5e-4)
            .unwrap();
        for i in [0, 1, 5] {
            in_plane = in_plane.max(y[i].abs());
        }
        for i in [2, 3, 4] {
            out_plane = out_plane.max(y[i].abs());
        }
    }
    assert!(in_plane > 1e-6);
    assert!(out_plane <= 1e-12 * in_plane, "{out_plane} vs {in_plane}");
    // the two side mounts carry the same force
    let f = m.mount_forces(&y);
    assert!(
        (f[0].vertical_down_n() - f[1].vertical_down_n()).abs()
            <= 1e-9 * f[0].vertical_down_n().abs()
    );
}
