//! Structure of models No. 1 and No. 2: the analytic Jacobian, the structured
//! Rosenbrock solve against the core's dense one, and the passive sign convention
//! of the mounts.

#![allow(clippy::unwrap_used, clippy::panic)]

use hemopt::engine::{EngineCoefficients, EngineConfig};
use hemopt::vehicle::config::VehicleConfig;
use hemopt::vehicle::full::{FullVehicleModel, FULL_STATES, FULL_STATE_NAMES};
use hemopt::vehicle::powertrain::{PowertrainModel, POWERTRAIN_STATES};
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{DesignRatios, HemParams, HemRaw, P_1};
use hemopt_core::ode::{Integrator, Rosenbrock, RosenbrockMethod, System, Tolerances, Work};

fn hem() -> HemParams<f64> {
    HemParams::new(HemRaw::baseline()).unwrap()
}

fn full(forcing: EngineCoefficients, rpm: f64) -> FullVehicleModel {
    FullVehicleModel::new(
        &VehicleConfig::default(),
        &hem(),
        &DesignRatios::baseline(),
        forcing,
        SpeedProfile::constant(rpm).unwrap(),
    )
    .unwrap()
}

fn powertrain(rpm: f64) -> PowertrainModel {
    PowertrainModel::new(
        &VehicleConfig::default().powertrain,
        &hem(),
        &DesignRatios::baseline(),
        EngineConfig::default().coefficients(),
        SpeedProfile::constant(rpm).unwrap(),
    )
    .unwrap()
}

#[test]
fn analytic_jacobian_matches_central_differences_of_the_rhs() {
    let m = full(EngineConfig::default().coefficients(), 2500.0);
    let atol = m.atol(1e-3, 1e-4);
    let mut y = [0.0; FULL_STATES];
    let mut t = 0.0;
    let mut integ = hemopt::vehicle::rosenbrock(
        RosenbrockMethod::Ros23,
        Tolerances::new(1e-5, atol, 1e-14, 5e-4).unwrap(),
    );
    integ.advance(&m, &mut t, &mut y, 0.137).unwrap();
    let mut ja = [[0.0; FULL_STATES]; FULL_STATES];
    let mut dt = [0.0; FULL_STATES];
    assert!(m.jacobian(t, &y, &mut ja, &mut dt));
    let scale = m.atol(1e-3, 1.0);
    let mut jf = [[0.0; FULL_STATES]; FULL_STATES];
    for j in 0..FULL_STATES {
        let d = 1e-6 * y[j].abs().max(scale[j]);
        let (mut yp, mut ym) = (y, y);
        yp[j] += d;
        ym[j] -= d;
        let (mut fp, mut fm) = ([0.0; FULL_STATES], [0.0; FULL_STATES]);
        m.rhs(t, &yp, &mut fp);
        m.rhs(t, &ym, &mut fm);
        for i in 0..FULL_STATES {
            jf[i][j] = (fp[i] - fm[i]) / (2.0 * d);
        }
    }
    for i in 0..FULL_STATES {
        let row: f64 = (0..FULL_STATES)
            .map(|j| (jf[i][j] * scale[j]).abs())
            .fold(0.0, f64::max);
        for j in 0..FULL_STATES {
            let e = (ja[i][j] - jf[i][j]).abs() * scale[j] / row.max(1e-300);
            assert!(
                e < 1e-4,
                "∂{}/∂{}: analytic {} vs differences {}",
                FULL_STATE_NAMES[i],
                FULL_STATE_NAMES[j],
                ja[i][j],
                jf[i][j]
            );
        }
    }
}

#[test]
fn structured_rosenbrock_takes_the_same_steps_as_the_core_dense_one() {
    let m = powertrain(3500.0);
    let atol = m.atol(1e-3, 1e-4);
    let tol = Tolerances::new(1e-4, atol, 1e-14, 5e-4).unwrap();
    let mut core = Rosenbrock::adaptive(RosenbrockMethod::Ros23, tol);
    // (dense LU of the model's analytic Jacobian)
    let mut ours = hemopt::vehicle::rosenbrock(RosenbrockMethod::Ros23, tol);
    let (mut ya, mut yb) = ([0.0; POWERTRAIN_STATES], [0.0; POWERTRAIN_STATES]);
    let (mut ta, mut tb) = (0.0, 0.0);
    for k in 1..=400 {
        let t_next = f64::from(k) * 5e-4;
        core.advance(&m, &mut ta, &mut ya, t_next).unwrap();
        ours.advance(&m, &mut tb, &mut yb, t_next).unwrap();
    }
    assert_eq!(core.stats().steps, ours.stats().steps);
    assert_eq!(core.stats().rejected, ours.stats().rejected);
    let scale = m.atol(1e-3, 1.0);
    for i in 0..POWERTRAIN_STATES {
        assert!(
            (ya[i] - yb[i]).abs() <= 1e-6 * scale[i],
            "state {i}: {} vs {}",
            ya[i],
            yb[i]
        );
    }
    // and the same right-hand sides: both Jacobians and ∂f/∂t are analytic
    assert_eq!(ours.stats().rhs_evals, core.stats().rhs_evals);
}

#[test]
fn pushing_the_engine_down_compresses_every_vertical_mount_and_is_resisted() {
    let m = powertrain(1000.0);
    let mut y = [0.0; POWERTRAIN_STATES];
    y[0] = -1e-3;
    for f in m.mount_forces(&y) {
        assert!((f.compression_m - 1e-3).abs() < 1e-15);
        assert!(f.vertical_down_n() > 0.0);
    }
    let mut dy = [0.0; POWERTRAIN_STATES];
    // without excitation (the default engine pushes at θ = 0 already)
    let quiet = PowertrainModel::new(
        &VehicleConfig::default().powertrain,
        &hem(),
        &DesignRatios::baseline(),
        EngineCoefficients::zero(),
        SpeedProfile::constant(1000.0).unwrap(),
    )
    .unwrap();
    quiet.rhs(0.0, &y, &mut dy);
    assert!(dy[6] > 0.0, "restoring vertical acceleration {}", dy[6]);
    // compressed fluid in mount 1 pushes the engine up and the ground down
    let mut y = [0.0; POWERTRAIN_STATES];
    y[12 + P_1] = 1e4;
    quiet.rhs(0.0, &y, &mut dy);
    assert!(dy[6] > 0.0);
    assert!(quiet.mount_forces(&y)[0].vertical_down_n() > 0.0);
    // and an upward engine velocity expands mount 1: its pressure falls
    let mut y = [0.0; POWERTRAIN_STATES];
    y[6] = 0.01;
    quiet.rhs(0.0, &y, &mut dy);
    assert!(dy[12 + P_1] < 0.0);
}

#[test]
fn seat_acceleration_equals_the_body_rows_of_the_rhs() {
    let m = full(EngineConfig::default().coefficients(), 3000.0);
    let atol = m.atol(1e-3, 1e-4);
    let mut y = [0.0; FULL_STATES];
    let mut t = 0.0;
    let mut integ = hemopt::vehicle::rosenbrock(
        RosenbrockMethod::Ros23,
        Tolerances::new(1e-5, atol, 1e-14, 5e-4).unwrap(),
    );
    integ.advance(&m, &mut t, &mut y, 0.05).unwrap();
    let mut dy = [0.0; FULL_STATES];
    m.rhs(t, &y, &mut dy);
    let c = VehicleConfig::default();
    let seat = hemopt::vehicle::nvh_to_paper(c.body.seat_m);
    let want = dy[13 + 6] + seat[2] * dy[13 + 7] - seat[1] * dy[13 + 8];
    let got = m.seat_acceleration(&y);
    assert!(
        (got - want).abs() <= 1e-12 * want.abs().max(1e-9),
        "{got} vs {want}"
    );
}
