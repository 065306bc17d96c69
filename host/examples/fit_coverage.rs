//! The honesty of the fit's standard errors (`docs/fit.md`, *How honest are
//! the standard errors*): for each synthetic campaign of
//! `hemopt::fit::synthetic` (the default 8 parameters at 36 points, and 9
//! parameters at 70), `SETS` data sets of the same true mount with fresh
//! noise (seeds 1 … SETS), each fitted with one start from the truth (the
//! estimator's own spread, apart from the search among local minima, which
//! the fit's several starts serve);
//! per parameter, the share of data sets whose fitted value lies within one
//! and two standard errors of the truth (in the logarithm, as the fit reports
//! them: `|ln(p̂/p)| ≤ k·σ_ln p`), and the CPU time of the fits.
//!
//! `cargo run --release -p hemopt --example fit_coverage -- [SETS] [eight|nine]`

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // examples fail loudly

use hemopt::cpu_time::CpuClock;
use hemopt::dynstiff::DynStiffSettings;
use hemopt::fit::synthetic::Case;
use hemopt::fit::{fit, value_of, FitSettings};

fn main() {
    let mut args = std::env::args().skip(1);
    let sets: u64 = args.next().map_or(50, |s| s.parse().unwrap());
    let only = args.next();
    let settings = DynStiffSettings::default();
    for (key, case) in [("eight", Case::default_eight()), ("nine", Case::nine())] {
        if only.as_deref().is_some_and(|o| o != key) {
            continue;
        }
        let truth = case.truth();
        let exact = case.exact(&settings).unwrap();
        let n = case.fitted.len();
        let (mut one, mut two, mut undetermined) = (vec![0u32; n], vec![0u32; n], vec![0u32; n]);
        let mut warned = 0u32;
        let mut failed = 0u32;
        let clock = CpuClock::start();
        for seed in 1..=sets {
            let data = case.measured(&exact, seed);
            let mut fs = FitSettings::new(case.fitted.clone());
            fs.starts = 1;
            let out = match fit(&truth, &data, &fs) {
                Ok(o) => o,
                Err(e) => {
                    eprintln!("{key} seed {seed}: {e}");
                    failed += 1;
                    continue;
                }
            };
            if out
                .warnings
                .iter()
                .any(|w| w.contains("c_1") && w.contains("c_b"))
            {
                warned += 1;
            }
            for (j, p) in out.parameters.iter().enumerate() {
                let t = value_of(&truth, p.name).unwrap();
                match p.relative_std_error {
                    Some(s) if s > 0.0 => {
                        let z = (p.value / t).ln().abs() / s;
                        one[j] += u32::from(z <= 1.0);
                        two[j] += u32::from(z <= 2.0);
                    }
                    _ => undetermined[j] += 1,
                }
            }
        }
        let done = (sets as u32 - failed).max(1) as f64;
        println!(
            "{}: {} data sets ({failed} failed), {:.1} CPU-s per fit; c_1–c_b warning in {warned}",
            case.name,
            sets,
            clock.seconds() / done
        );
        println!("| parameter | within 1σ | within 2σ | no σ |");
        println!("|---|---|---|---|");
        for (j, name) in case.fitted.iter().enumerate() {
            println!(
                "| {name} | {:.0} % | {:.0} % | {} |",
                100.0 * f64::from(one[j]) / done,
                100.0 * f64::from(two[j]) / done,
                undetermined[j]
            );
        }
    }
}
