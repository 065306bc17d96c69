//! The dynamic-stiffness sweep of `docs/performance.md` (*Dynamic stiffness*):
//! the built-in mount at 1 mm, 60 log-spaced frequencies from 1 to 250 Hz,
//! at the default settings and at tight ones (rtol 1e-10), the largest
//! differences of |K| (relative) and of the loss angle (degrees) between them,
//! and the default sweep's CPU time and periods. With a CSV from
//! `hemopt dynstiff --amplitude-mm 1 --points 60` (any build), its largest
//! differences from the tight sweep too.
//!
//! `cargo run --release -p hemopt --example dynstiff_check -- [OTHER.csv]`

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // examples fail loudly

use hemopt::cpu_time::CpuClock;
use hemopt::dynstiff::{log_frequencies, sweep, DynStiffPoint, DynStiffSettings};
use hemopt_core::hem::{HemParams, HemRaw};

fn worst(a: &[(f64, f64, f64)], b: &[DynStiffPoint]) -> (f64, f64) {
    a.iter().zip(b).fold((0.0f64, 0.0f64), |(k, l), (x, y)| {
        (
            k.max((x.1 / y.stiffness_n_per_m - 1.0).abs()),
            l.max((x.2 - y.loss_angle_deg).abs()),
        )
    })
}

fn main() {
    let hem = HemParams::new(HemRaw::<f64>::baseline()).unwrap();
    let freqs = log_frequencies(1.0, 250.0, 60);
    let clock = CpuClock::start();
    let fast = sweep(&hem, 1e-3, &freqs, &DynStiffSettings::default()).unwrap();
    let cpu = clock.seconds();
    let tight = DynStiffSettings {
        rtol: 1e-10,
        atol_frac: 1e-11,
        tolerance: 1.0,
        ..DynStiffSettings::default()
    };
    let exact = sweep(&hem, 1e-3, &freqs, &tight).unwrap();
    let periods: usize = fast.iter().map(|p| p.cycles).sum();
    let steady = fast.iter().filter(|p| p.steady).count();
    let own: Vec<_> = fast
        .iter()
        .map(|p| (p.frequency_hz, p.stiffness_n_per_m, p.loss_angle_deg))
        .collect();
    let (k, l) = worst(&own, &exact);
    println!(
        "default settings: {cpu:.3} CPU-s, {periods} periods, {steady} of {} periodic",
        fast.len()
    );
    println!("default vs tight: |K| {k:.2e} relative, loss angle {l:.2e} deg");
    if let Some(path) = std::env::args().nth(1) {
        let text = std::fs::read_to_string(path).unwrap();
        let other: Vec<_> = text
            .lines()
            .skip(1)
            .map(|l| {
                let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
                (v[0], v[1], v[2])
            })
            .collect();
        assert_eq!(other.len(), exact.len(), "a sweep of 60 points");
        let (k, l) = worst(&other, &exact);
        println!("given CSV vs tight: |K| {k:.2e} relative, loss angle {l:.2e} deg");
    }
}
