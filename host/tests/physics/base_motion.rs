//! Models No. 2 and No. 3 on the base that model No. 1's body gives them on a road
//! (`docs/model.md` §21).
//!
//! Model No. 1's engine, given its body's motion, is model No. 2 on that moving
//! base: recorded from model No. 1 and replayed under model No. 2, the mounts'
//! relative motion must come out as model No. 1's own (to the integrators' error,
//! and closer when the tolerance tightens): 7e-3 at the default tolerance, 2e-5
//! at 1e-7.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use hemopt::config::Config;
use hemopt::models::base::record;
use hemopt::models::measure;
use hemopt::models::ModelKind;
use hemopt::scenario::{Duty, Scenario};

fn road_config(rtol: f64) -> Config {
    Config::default()
        .edited(|cfg| {
            cfg.road.settle_s = 0.5;
            cfg.road.duration_s = 1.0;
            // The road moves the mounts by a tenth of a millimetre: the absolute
            // tolerances (fractions of a 1 mm stroke) tighten with the relative one.
            cfg.integrator.rtol = rtol;
            cfg.integrator.atol_frac = rtol;
        })
        .unwrap()
}

fn largest_relative_gap(rtol: f64) -> (f64, Vec<f64>, Vec<f64>) {
    let cfg = road_config(rtol);
    let road = Scenario::new(&cfg, Duty::Road).unwrap();
    let base = std::sync::Arc::new(record(&cfg, &road).unwrap());
    let design = cfg.design_space().unwrap().baseline();
    let full = measure(&cfg, ModelKind::Full, &design, &road).unwrap();
    let on_body = road.with_base(base);
    let reduced = measure(&cfg, ModelKind::Powertrain, &design, &on_body).unwrap();
    let a: Vec<f64> = full.mounts.iter().map(|m| m.rms_mm).collect();
    let b: Vec<f64> = reduced.mounts.iter().map(|m| m.rms_mm).collect();
    let gap = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs() / x.abs())
        .fold(0.0, f64::max);
    (gap, a, b)
}

#[test]
fn model_two_on_model_one_s_body_moves_as_model_one_s_engine() {
    let (loose, a, b) = largest_relative_gap(1e-4);
    eprintln!("rtol 1e-4: model 1 {a:?} mm, model 2 {b:?} mm, gap {loose:e}");
    assert!(
        a.iter().all(|x| *x > 1e-3),
        "the road moves the mounts: {a:?}"
    );
    assert!(loose < 2e-2, "gap {loose:e}: {a:?} against {b:?}");
    let (tight, a, b) = largest_relative_gap(1e-7);
    eprintln!("rtol 1e-7: model 1 {a:?} mm, model 2 {b:?} mm, gap {tight:e}");
    assert!(tight < 2e-4, "gap {tight:e}: {a:?} against {b:?}");
}

#[test]
fn model_two_s_time_derivative_carries_the_body_s_jerk() {
    use hemopt::engine::EngineCoefficients;
    use hemopt::vehicle::powertrain::{PowertrainModel, POWERTRAIN_STATES};
    use hemopt_core::excitation::SpeedProfile;
    use hemopt_core::ode::System;
    let cfg = road_config(1e-4);
    let road = Scenario::new(&cfg, Duty::Road).unwrap();
    let base = record(&cfg, &road).unwrap();
    let design = cfg.design_space().unwrap().baseline();
    let m = PowertrainModel::new(
        &cfg.vehicle.powertrain,
        &cfg.hem.params().unwrap(),
        &design,
        EngineCoefficients::zero(),
        SpeedProfile::constant(800.0).unwrap(),
    )
    .unwrap()
    .on_base(base.motion.clone(), &base.maps);
    let y = [0.0; POWERTRAIN_STATES];
    let mut jac = [[0.0; POWERTRAIN_STATES]; POWERTRAIN_STATES];
    let mut dfdt = [0.0; POWERTRAIN_STATES];
    let mut checked = 0;
    // Between the record's samples (its jerk is continuous only there).
    for t in [0.600_13, 0.900_31, 1.200_27] {
        assert!(m.jacobian(t, &y, &mut jac, &mut dfdt));
        let h = 1e-6;
        let (mut fp, mut fm) = ([0.0; POWERTRAIN_STATES], [0.0; POWERTRAIN_STATES]);
        m.rhs(t + h, &y, &mut fp);
        m.rhs(t - h, &y, &mut fm);
        for r in 6..12 {
            let fd = (fp[r] - fm[r]) / (2.0 * h);
            let scale = dfdt[6..12].iter().fold(0.0f64, |a, x| a.max(x.abs()));
            assert!(scale > 0.0, "the body moves at {t}");
            assert!(
                (dfdt[r] - fd).abs() < 1e-4 * scale,
                "t {t}, row {r}: {} vs {fd}",
                dfdt[r]
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 18);
}
