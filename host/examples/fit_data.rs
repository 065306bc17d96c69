//! Rig files of the fit's benchmarks (`docs/performance.md`, *Fitting*): the
//! synthetic campaigns of `hemopt::fit::synthetic` with seed 1, one CSV per
//! amplitude, written into `DIR/eight/` (the default 8-parameter fit,
//! 36 points) and `DIR/nine/` (9 parameters, 70 points), with the command
//! that fits each.
//!
//! `cargo run --release -p hemopt --example fit_data -- DIR`

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // examples fail loudly

use hemopt::dynstiff::DynStiffSettings;
use hemopt::fit::synthetic::{csv, Case};

fn main() {
    let dir = std::env::args().nth(1).expect("give the output folder");
    let settings = DynStiffSettings::default();
    for (sub, case) in [("eight", Case::default_eight()), ("nine", Case::nine())] {
        let out = std::path::Path::new(&dir).join(sub);
        std::fs::create_dir_all(&out).unwrap();
        let exact = case.exact(&settings).unwrap();
        let data = case.measured(&exact, 1);
        let mut cmd = String::from("hemopt fit");
        for &a in &case.amplitudes_mm {
            let name = format!("rig-{a}mm.csv");
            std::fs::write(out.join(&name), csv(&data, a)).unwrap();
            cmd.push_str(&format!(" --data {sub}/{name}"));
        }
        if case.fitted != hemopt::fit::RIG_PARAMETERS {
            cmd.push_str(&format!(" --params {}", case.fitted.join(",")));
        }
        println!(
            "{}: {} points; {cmd} --out {sub}/fitted",
            case.name,
            data.len()
        );
    }
}
