//! The objectives of models No. 1 and No. 2 at the baseline design over the default
//! run-up (1000 → 5000 rpm: 0.5 s settle, 4 s ramp; 2 kHz samples, 200 Hz band).

#![allow(clippy::unwrap_used, clippy::panic)]

use hemopt::engine::EngineConfig;
use hemopt::vehicle::config::VehicleConfig;
use hemopt::vehicle::full::FullVehicleModel;
use hemopt::vehicle::powertrain::PowertrainModel;
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{DesignRatios, HemParams, HemRaw};
use hemopt_core::objective::{band_limited_mean_square, Window};
use hemopt_core::ode::RosenbrockMethod;
use hemopt_core::ode::Tolerances;

fn profile() -> SpeedProfile<f64> {
    SpeedProfile::run_up(1000.0, 5000.0, 0.5, 4.0).unwrap()
}

fn window() -> Window<f64> {
    Window::new(2000.0, 200.0, 0.5, 4.5).unwrap()
}

fn hem() -> HemParams<f64> {
    HemParams::new(HemRaw::baseline()).unwrap()
}

fn full_objective(ratios: [f64; 5]) -> f64 {
    let m = FullVehicleModel::new(
        &VehicleConfig::default(),
        &hem(),
        &DesignRatios::new(ratios).unwrap(),
        EngineConfig::default().coefficients(),
        profile(),
    )
    .unwrap();
    let mut integ = hemopt::vehicle::rosenbrock(
        RosenbrockMethod::Ros23,
        Tolerances::new(1e-4, m.atol(1e-3, 1e-4), 1e-14, 5e-4).unwrap(),
    );
    band_limited_mean_square(&m, &mut integ, &window())
        .unwrap()
        .mean_square()
}

#[test]
fn model_1_objective_is_finite_and_positive_at_the_baseline() {
    let j0 = full_objective([1.0; 5]);
    println!("model No. 1 baseline J = {j0:e} (m/s²)²");
    assert!(j0.is_finite() && j0 > 0.0);
    // a softer rubber isolates the body better
    let soft = full_objective([0.5, 1.0, 1.0, 1.0, 1.0]);
    println!("model No. 1, K_r = 0.5: J = {soft:e}");
    assert!(soft.is_finite() && soft > 0.0 && soft != j0);
}

#[test]
fn model_2_objective_is_finite_and_positive_at_the_baseline() {
    let m = PowertrainModel::new(
        &VehicleConfig::default().powertrain,
        &hem(),
        &DesignRatios::baseline(),
        EngineConfig::default().coefficients(),
        profile(),
    )
    .unwrap();
    let mut integ = hemopt::vehicle::rosenbrock(
        RosenbrockMethod::Ros23,
        Tolerances::new(1e-4, m.atol(1e-3, 1e-4), 1e-14, 5e-4).unwrap(),
    );
    let acc = band_limited_mean_square(&m, &mut integ, &window()).unwrap();
    let j = acc.mean_square();
    println!("model No. 2 baseline J = {j:e} N², peak {} N", acc.peak());
    assert!(j.is_finite() && j > 0.0);
    // the transmitted force cannot exceed what the engine shakes with by orders
    let w = 5000.0 * std::f64::consts::PI / 30.0;
    let c = EngineConfig::default().coefficients().vertical_force();
    let shake = w * w * (c.a1.abs() + c.a2.abs() + c.a3.abs() + c.a4.abs());
    assert!(acc.peak() < 10.0 * shake, "{} vs {shake}", acc.peak());
}
