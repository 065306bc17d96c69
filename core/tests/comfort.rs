//! The `W_k` weighting against ISO 2631-1 (1997), Table 3: the weighting factors
//! at the one-third-octave centre frequencies, which the standard tabulates
//! independently of the filter formulas; the streaming filter against its own gain.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use hemopt_core::comfort::{WeightedRms, WkWeighting};

/// ISO 2631-1 Table 3, `W_k` (factor × 1000) at the one-third-octave centres.
const TABLE_3: [(f64, f64); 37] = [
    (0.1, 31.2),
    (0.125, 48.6),
    (0.16, 79.0),
    (0.2, 121.0),
    (0.25, 182.0),
    (0.315, 263.0),
    (0.4, 352.0),
    (0.5, 418.0),
    (0.63, 459.0),
    (0.8, 477.0),
    (1.0, 482.0),
    (1.25, 484.0),
    (1.6, 494.0),
    (2.0, 531.0),
    (2.5, 631.0),
    (3.15, 804.0),
    (4.0, 967.0),
    (5.0, 1039.0),
    (6.3, 1054.0),
    (8.0, 1036.0),
    (10.0, 988.0),
    (12.5, 902.0),
    (16.0, 768.0),
    (20.0, 636.0),
    (25.0, 513.0),
    (31.5, 405.0),
    (40.0, 314.0),
    (50.0, 246.0),
    (63.0, 186.0),
    (80.0, 132.0),
    (100.0, 88.7),
    (125.0, 54.0),
    (160.0, 28.5),
    (200.0, 15.2),
    (250.0, 7.9),
    (315.0, 3.98),
    (400.0, 1.95),
];

#[test]
fn the_weighting_is_the_standard_s_table_3() {
    // Far above the band the bilinear transform is the analog filter: every
    // tabulated factor to 0.5 % (the table's rounding is up to 0.3 %).
    let fs = 40_000.0;
    let wk = WkWeighting::<f64>::new(fs).unwrap();
    for (f, w) in TABLE_3 {
        let g = 1000.0 * wk.gain(f, fs);
        assert!((g - w).abs() <= 5e-3 * w, "{f} Hz: {g:.2} against {w}");
    }
    // At the objective's 2 kHz the warping of frequency stays below 1 % up to
    // 80 Hz (it grows as tan(π f/f_s) departs from π f/f_s).
    let fs = 2000.0;
    let wk = WkWeighting::<f64>::new(fs).unwrap();
    for (f, w) in TABLE_3.iter().filter(|(f, _)| *f <= 80.0) {
        let g = 1000.0 * wk.gain(*f, fs);
        assert!(
            (g - w).abs() <= 1e-2 * w,
            "{f} Hz at 2 kHz: {g:.2} against {w}"
        );
    }
}

#[test]
fn the_streaming_filter_has_the_gain_it_states_in_f64_and_f32() {
    let fs = 2000.0;
    for f in [1.0, 6.3, 40.0] {
        let mut wk = WkWeighting::<f64>::new(fs).unwrap();
        let mut wk32 = WkWeighting::<f32>::new(fs as f32).unwrap();
        // 20 s settles the 0.4 Hz band limit; the amplitude of the last 5 s.
        let n = (20.0 * fs) as usize;
        let (mut peak, mut peak32) = (0.0f64, 0.0f32);
        for k in 0..n {
            let x = (2.0 * std::f64::consts::PI * f * k as f64 / fs).sin();
            let y = wk.push(x);
            let y32 = wk32.push(x as f32);
            if k > n - (5.0 * fs) as usize {
                peak = peak.max(y.abs());
                peak32 = peak32.max(y32.abs());
            }
        }
        let g = wk.gain(f, fs);
        // The sampled peak of a sine is within 1 − cos(π f / f_s) of its amplitude.
        assert!(
            (peak - g).abs() <= 2e-3 * g,
            "{f} Hz: peak {peak} against gain {g}"
        );
        // In f32 the band limit's poles, 1.3e-3 inside the unit circle at 2 kHz,
        // round: 0.65 % low at 1 Hz, 0.03 % high at 6.3 Hz (measured).
        println!("{f} Hz: f64 {peak:.6}, f32 {peak32:.6}, gain {g:.6}");
        assert!(
            (f64::from(peak32) - peak).abs() <= 1e-2 * g,
            "{f} Hz: f32 {peak32} against {peak}"
        );
    }
}

#[test]
fn a_sample_rate_too_low_for_the_100_hz_corner_is_refused() {
    let e = WkWeighting::<f64>::new(200.0).err().unwrap();
    assert_eq!(e.field, "comfort.sample_rate_hz");
    assert!(WkWeighting::<f64>::new(250.0).is_ok());
}

#[test]
fn the_weighted_rms_of_a_sine_is_its_amplitude_times_the_table_s_factor_over_root_2() {
    // ISO 2631-1's measure of a pure tone: a_w = A·W_k(f)/√2, with W_k(f) from the
    // standard's Table 3 (not from the filter): within the 1 % of the 2 kHz
    // warping and the 3-digit table.
    let fs = 2000.0;
    let amplitude = 0.7;
    for (f, w) in TABLE_3
        .iter()
        .filter(|(f, _)| [1.0, 4.0, 6.3, 12.5, 31.5].contains(f))
    {
        // The 0.4 Hz band limit settles in 10 s; 8 s averaged after it.
        let mut rms = WeightedRms::<f64>::new(fs, 10.0).unwrap();
        for k in 0..(18.0 * fs) as usize {
            let t = k as f64 / fs;
            rms.push(t, amplitude * (2.0 * std::f64::consts::PI * f * t).sin());
        }
        let expect = amplitude * w / 1000.0 / std::f64::consts::SQRT_2;
        assert!(
            (rms.rms() - expect).abs() <= 1.2e-2 * expect,
            "{f} Hz: {} against {expect}",
            rms.rms()
        );
        assert!(rms.peak() >= rms.rms() * 1.3 && rms.peak() <= rms.rms() * 1.5);
    }
    assert!(WeightedRms::<f64>::new(100.0, 0.0).is_err());
}
