//! Passivity: with the excitation off, the total energy — kinetic, elastic
//! (rubber, suspensions, tyres) and fluid (`½ C P²` of each chamber, `½ I Q²` of each
//! passage) — never grows along a free decay from a perturbed state.

#![allow(clippy::unwrap_used, clippy::panic)]

use hemopt::engine::EngineCoefficients;
use hemopt::vehicle::config::VehicleConfig;
use hemopt::vehicle::full::{FullVehicleModel, FULL_STATES};
use hemopt::vehicle::powertrain::{PowertrainModel, POWERTRAIN_STATES};
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{Decoupler, DesignRatios, HemParams, HemRaw, P_1, P_2, Q_I};
use hemopt_core::ode::{Dopri5, Integrator, Tolerances};

fn hem(bell: bool, decoupler: Decoupler) -> HemParams<f64> {
    HemParams::new(HemRaw {
        bell,
        decoupler,
        ..HemRaw::baseline()
    })
    .unwrap()
}

fn perturb<const N: usize>(n: usize) -> [f64; N] {
    let mut y = [0.0; N];
    y[0] = -0.8e-3; // engine down
    y[1] = 0.3e-3;
    y[2] = -0.2e-3;
    y[3] = 1e-3;
    y[4] = -2e-3;
    y[5] = 1.5e-3;
    y[n] = 0.02; // engine vertical velocity
    y[n + 5] = -0.5; // engine pitch rate
    if n > 6 {
        y[6] = 1e-3; // body heave
        y[7] = 0.5e-3;
        y[8] = -0.4e-3;
        y[9] = 0.5e-3;
        y[12] = -0.5e-3;
        y[n + 6] = -0.01;
    }
    for i in 0..3 {
        let o = 2 * n + 7 * i;
        y[o + P_1] = 3e4 * (i as f64 + 1.0);
        y[o + P_2] = -2e3;
        y[o + Q_I] = 1e-5;
    }
    y
}

/// Largest relative growth of the energy between samples, and the final fraction.
fn decay<S, const N: usize>(
    m: &S,
    energy: impl Fn(&[f64; N]) -> f64,
    y0: [f64; N],
    atol: [f64; N],
) -> (f64, f64)
where
    S: hemopt_core::ode::System<f64, N>,
{
    let mut integ = Dopri5::new(Tolerances::new(1e-11, atol, 1e-16, 1e-4).unwrap());
    let (mut t, mut y) = (0.0, y0);
    let e0 = energy(&y);
    let mut prev = e0;
    let mut worst = f64::NEG_INFINITY;
    for k in 1..=800 {
        integ
            .advance(m, &mut t, &mut y, f64::from(k) * 5e-4)
            .unwrap();
        let e = energy(&y);
        worst = worst.max((e - prev) / e0);
        prev = e;
    }
    (worst, prev / e0)
}

fn powertrain(h: &HemParams<f64>) -> PowertrainModel {
    PowertrainModel::new(
        &VehicleConfig::default().powertrain,
        h,
        &DesignRatios::baseline(),
        EngineCoefficients::zero(),
        SpeedProfile::constant(1000.0).unwrap(),
    )
    .unwrap()
}

fn full(h: &HemParams<f64>) -> FullVehicleModel {
    FullVehicleModel::new(
        &VehicleConfig::default(),
        h,
        &DesignRatios::baseline(),
        EngineCoefficients::zero(),
        SpeedProfile::constant(1000.0).unwrap(),
    )
    .unwrap()
}

#[test]
fn powertrain_energy_never_grows_in_free_decay() {
    for (bell, dec) in [
        (false, Decoupler::Locked),
        (false, Decoupler::Free),
        (false, Decoupler::Nonlinear),
        (true, Decoupler::Nonlinear),
    ] {
        let m = powertrain(&hem(bell, dec));
        let (worst, last) =
            decay::<_, POWERTRAIN_STATES>(&m, |y| m.energy(y), perturb(6), m.atol(1e-3, 1e-10));
        println!("model 2, bell {bell}, {dec:?}: worst growth {worst:.3e}, E(0.4 s)/E0 {last:.3e}");
        assert!(
            worst <= 1e-9,
            "bell {bell}, {dec:?}: energy grew by {worst:e} of E0"
        );
        assert!(last < 0.5);
    }
}

#[test]
fn full_vehicle_energy_never_grows_in_free_decay() {
    for (bell, dec) in [
        (false, Decoupler::Locked),
        (false, Decoupler::Nonlinear),
        (true, Decoupler::Nonlinear),
    ] {
        let m = full(&hem(bell, dec));
        let (worst, last) =
            decay::<_, FULL_STATES>(&m, |y| m.energy(y), perturb(13), m.atol(1e-3, 1e-10));
        println!("model 1, bell {bell}, {dec:?}: worst growth {worst:.3e}, E(0.4 s)/E0 {last:.3e}");
        assert!(
            worst <= 1e-9,
            "bell {bell}, {dec:?}: energy grew by {worst:e} of E0"
        );
        assert!(last < 0.9);
    }
}
