//! Model No. 2 is model No. 1 with the body held still: as the body's mass and
//! inertias grow, the forces the mounts pass to the body converge to the forces
//! model No. 2 passes to the ground.

#![allow(clippy::unwrap_used, clippy::panic)]

use hemopt::engine::EngineConfig;
use hemopt::vehicle::config::VehicleConfig;
use hemopt::vehicle::full::FullVehicleModel;
use hemopt::vehicle::powertrain::PowertrainModel;
use hemopt::vehicle::VehicleModel;
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{DesignRatios, HemParams, HemRaw};
use hemopt_core::ode::{Integrator, RosenbrockMethod, Tolerances};

const SAMPLES: u32 = 800;
const DT: f64 = 5e-4;

fn profile() -> SpeedProfile<f64> {
    SpeedProfile::run_up(1200.0, 3000.0, 0.05, 0.3).unwrap()
}

/// The vertical forces of the three mounts at each sample, from rest.
fn vertical_mount_forces<const N: usize>(m: &VehicleModel<N>) -> Vec<[f64; 3]> {
    let mut integ = hemopt::vehicle::rosenbrock(
        RosenbrockMethod::Ros23,
        Tolerances::new(1e-7, m.atol(1e-3, 1e-7), 1e-14, DT).unwrap(),
    );
    let (mut t, mut y) = (0.0, [0.0; N]);
    (1..=SAMPLES)
        .map(|k| {
            integ.advance(m, &mut t, &mut y, f64::from(k) * DT).unwrap();
            m.mount_forces(&y).map(|f| f.vertical_down_n())
        })
        .collect()
}

fn powertrain_forces() -> Vec<[f64; 3]> {
    let hem = HemParams::new(HemRaw::baseline()).unwrap();
    let m = PowertrainModel::new(
        &VehicleConfig::default().powertrain,
        &hem,
        &DesignRatios::baseline(),
        EngineConfig::default().coefficients(),
        profile(),
    )
    .unwrap();
    vertical_mount_forces(&m)
}

fn full_forces(body_scale: f64) -> Vec<[f64; 3]> {
    let hem = HemParams::new(HemRaw::baseline()).unwrap();
    let mut c = VehicleConfig::default();
    c.body.mass_kg *= body_scale;
    c.body.roll_inertia_kg_m2 *= body_scale;
    c.body.pitch_inertia_kg_m2 *= body_scale;
    let m = FullVehicleModel::new(
        &c,
        &hem,
        &DesignRatios::baseline(),
        EngineConfig::default().coefficients(),
        profile(),
    )
    .unwrap();
    vertical_mount_forces(&m)
}

/// RMS of the difference over the RMS of the reference, per mount (worst mount).
fn rel_rms(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    (0..3)
        .map(|i| {
            let d: f64 = a.iter().zip(b).map(|(x, y)| (x[i] - y[i]).powi(2)).sum();
            let r: f64 = b.iter().map(|y| y[i] * y[i]).sum();
            (d / r).sqrt()
        })
        .fold(0.0, f64::max)
}

#[test]
fn transmitted_forces_of_model_1_converge_to_model_2_as_the_body_grows_heavy() {
    let reference = powertrain_forces();
    let errs: Vec<f64> = [1.0, 1e2, 1e4]
        .iter()
        .map(|&s| rel_rms(&full_forces(s), &reference))
        .collect();
    println!("relative RMS difference, body ×1, ×1e2, ×1e4: {errs:?}");
    assert!(
        errs[0] > 1e-3,
        "the real body should make a difference: {errs:?}"
    );
    assert!(errs[1] < errs[0] / 10.0, "{errs:?}");
    assert!(errs[2] < errs[1] / 10.0, "{errs:?}");
    assert!(errs[2] < 1e-3, "{errs:?}");
}
