//! Property: the embedded path of model No. 3 (f32, the ECU's fixed-step
//! linearly implicit formula [`hemopt_core::single::ecu_integrator`] at 20 µs, as the
//! firmware runs it) agrees with the host reference (f64, adaptive Rosenbrock 2(3)
//! at rtol = atol_frac = 1e-7) on the transmitted force and on the objective, for
//! random designs in [0.5, 2]^5 and random constant engine speeds.
//!
//! The tolerances below carry a margin of about 4× over the largest errors
//! measured in 1,600 random cases and at the 32 corners of the box (see
//! `docs/reliability.md`): objective 4.4e-4, series rms 1.1e-3, one sample
//! 1.35e-3, all at C_1 = 0.5.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::reference_config;
use hemopt::models;
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::DesignRatios;
use hemopt_core::objective::{simulate_sampled, BandLimitedMeanSquare, Model, Window};
use hemopt_core::single::SingleSolve;
use hemopt_core::single::{SINGLE_STATES, SINGLE_STATE_NAMES};
use hemopt_firmware_sim::setup;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn config(cases: u32, seed: u64) -> ProptestConfig {
    // PROPTEST_CASES and PROPTEST_RNG_SEED override the defaults here.
    let d = ProptestConfig::default();
    ProptestConfig {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            d.cases
        } else {
            cases
        },
        failure_persistence: None,
        rng_seed: match d.rng_seed {
            RngSeed::Random => RngSeed::Fixed(seed),
            s => s,
        },
        ..d
    }
}

/// Relative error of the embedded objective against the reference (measured
/// at most 4.4e-4).
const OBJECTIVE_REL_TOL: f64 = 2e-3;
/// Relative rms error of the embedded transmitted-force series over the window
/// (measured at most 1.1e-3).
const SERIES_REL_RMS_TOL: f64 = 4e-3;
/// Largest error of one sample of the embedded transmitted force, relative to the
/// largest reference force in the window (measured at most 1.35e-3).
const SAMPLE_REL_MAX_TOL: f64 = 5e-3;

/// Start and end of the averaging window (s): the constant-speed case of the
/// firmware, shortened.
const T_START: f64 = 0.1;
const T_END: f64 = 0.25;

struct Run {
    objective: f64,
    /// Transmitted force at the samples inside the window.
    series: Vec<f64>,
}

fn host(ratios: [f32; 5], rpm: f32) -> Run {
    let cfg = reference_config();
    let design = DesignRatios::new(ratios.map(f64::from)).unwrap();
    let profile = SpeedProfile::constant(f64::from(rpm)).unwrap();
    let window = Window::new(setup::SAMPLE_RATE_HZ, setup::CUTOFF_HZ, T_START, T_END).unwrap();
    let scenario = hemopt::scenario::Scenario::driven(&cfg, profile, T_END).unwrap();
    let m = models::single_model(&cfg, &design, &scenario).unwrap();
    let atol = m.atol(models::X_REF, cfg.integrator.atol_frac);
    let mut acc = BandLimitedMeanSquare::new(&window);
    let mut series = Vec::new();
    models::run_samples::<_, _, _, SINGLE_STATES>(
        &m,
        models::AnyIntegrator::<SINGLE_STATES, SingleSolve<f64>>::from_config(&cfg, atol).unwrap(),
        &window,
        &SINGLE_STATE_NAMES,
        |t, y| {
            let f = m.transmitted_force(y);
            acc.push(t, f);
            if t >= T_START - 1e-12 {
                series.push(f);
            }
        },
    )
    .unwrap();
    Run {
        objective: acc.mean_square(),
        series,
    }
}

fn embedded(ratios: [f32; 5], rpm: f32) -> Run {
    let case = setup::Case {
        profile: SpeedProfile::constant(rpm).unwrap(),
        window: Window::new(
            setup::SAMPLE_RATE_HZ as f32,
            setup::CUTOFF_HZ as f32,
            T_START as f32,
            T_END as f32,
        )
        .unwrap(),
    };
    let m = setup::model(&ratios, &case).unwrap();
    let mut st = setup::integrator::<f32>();
    let mut acc = BandLimitedMeanSquare::new(&case.window);
    let mut series = Vec::new();
    simulate_sampled(&m, &mut st, &case.window, |t, y| {
        let f = m.output(t, y);
        acc.push(t, f);
        if f64::from(t) >= T_START - 1e-6 {
            series.push(f64::from(f));
        }
    })
    .unwrap();
    Run {
        objective: f64::from(acc.mean_square()),
        series,
    }
}

/// (objective relative error, series relative rms error, largest sample error
/// relative to the largest reference force).
fn compare(ratios: [f32; 5], rpm: f32) -> (f64, f64, f64) {
    let h = host(ratios, rpm);
    let e = embedded(ratios, rpm);
    assert_eq!(h.series.len(), e.series.len(), "sample counts differ");
    assert!(h.objective.is_finite() && h.objective > 0.0);
    assert!(e.objective.is_finite() && e.objective > 0.0);
    let obj = (e.objective - h.objective).abs() / h.objective;
    let (mut se, mut sr, mut emax, mut rmax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (a, b) in e.series.iter().zip(h.series.iter()) {
        se += (a - b).powi(2);
        sr += b * b;
        emax = emax.max((a - b).abs());
        rmax = rmax.max(b.abs());
    }
    (obj, (se / sr).sqrt(), emax / rmax)
}

fn ratio() -> impl Strategy<Value = f32> {
    0.5f32..=2.0f32
}

proptest! {
    #![proptest_config(config(48, 0xec0))]

    #[test]
    fn embedded_f32_path_agrees_with_the_f64_adaptive_reference(
        ratios in [ratio(), ratio(), ratio(), ratio(), ratio()],
        rpm in 1000.0f32..=5000.0f32,
    ) {
        let (obj, rms, max) = compare(ratios, rpm);
        if std::env::var_os("HEMOPT_PROP_REPORT").is_some() {
            eprintln!("embedded-vs-host {ratios:?} {rpm}: objective {obj:.3e} rms {rms:.3e} max {max:.3e}");
        }
        prop_assert!(obj < OBJECTIVE_REL_TOL, "objective relative error {obj:e} at {ratios:?}, {rpm} rpm");
        prop_assert!(rms < SERIES_REL_RMS_TOL, "series relative rms error {rms:e} at {ratios:?}, {rpm} rpm");
        prop_assert!(max < SAMPLE_REL_MAX_TOL, "largest sample error {max:e} at {ratios:?}, {rpm} rpm");
    }
}

/// The corners of the design box, where the measured errors are largest, at the
/// top of the speed range.
#[test]
fn embedded_f32_path_agrees_with_the_reference_at_the_corners_of_the_box() {
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for corner in 0..32u32 {
        let ratios: [f32; 5] =
            std::array::from_fn(|i| if corner >> i & 1 == 1 { 2.0 } else { 0.5 });
        for rpm in [4000.0f32, 5000.0] {
            let (obj, rms, max) = compare(ratios, rpm);
            if std::env::var_os("HEMOPT_PROP_REPORT").is_some() {
                eprintln!(
                    "corner {ratios:?} {rpm}: objective {obj:.3e} rms {rms:.3e} max {max:.3e}"
                );
            }
            worst = (worst.0.max(obj), worst.1.max(rms), worst.2.max(max));
            assert!(
                obj < OBJECTIVE_REL_TOL,
                "objective relative error {obj:e} at {ratios:?}, {rpm} rpm"
            );
            assert!(
                rms < SERIES_REL_RMS_TOL,
                "series relative rms error {rms:e} at {ratios:?}, {rpm} rpm"
            );
            assert!(
                max < SAMPLE_REL_MAX_TOL,
                "largest sample error {max:e} at {ratios:?}, {rpm} rpm"
            );
        }
    }
    if std::env::var_os("HEMOPT_PROP_REPORT").is_some() {
        eprintln!(
            "corners: worst objective {:.3e} rms {:.3e} max {:.3e}",
            worst.0, worst.1, worst.2
        );
    }
}
