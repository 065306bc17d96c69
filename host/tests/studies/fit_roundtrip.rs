//! The fit's round trip: dynamic stiffness computed by hemopt from a known,
//! changed mount at three amplitudes, with 1 % multiplicative noise from a
//! seeded generator, is fitted back, each parameter within its stated
//! tolerance of the truth or reported as hardly determined; and
//! `hemopt dynstiff`'s CSV, read back by `hemopt fit`, gives the
//! configuration's values again.
//!
//! `cargo test -p hemopt --test fit_roundtrip -- --nocapture` prints the
//! table of `docs/fit.md`; with `HEMOPT_UPDATE_DOCS=1` it also writes the
//! plot `docs/results/fit-roundtrip.svg`.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use hemopt::dynstiff::{log_frequencies, sweep, DynStiffSettings};
use hemopt::fit::data::Measurement;
use hemopt::fit::{fit, FitSettings, RIG_PARAMETERS, WEAK_RELATIVE_ERROR};
use hemopt_core::hem::{HemParams, HemRaw};
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The changed mount: factors on the baseline of each rig parameter.
const TRUTH: [(&str, f64); 8] = [
    ("k_r", 1.3),
    ("c_r", 1.5),
    ("c_1", 0.7),
    ("c_2", 1.4),
    ("i_i", 1.2),
    ("r_i", 0.8),
    ("i_d", 0.7),
    ("r_d", 1.25),
];

const AMPLITUDES_MM: [f64; 3] = [0.1, 0.5, 1.0];

/// Relative noise of |K| and of the loss angle.
const NOISE: f64 = 0.01;

/// A determined parameter is within this many standard errors of the truth…
const K_SIGMA: f64 = 4.0;

/// …and within this relative distance of it.
const RELATIVE_TOLERANCE: f64 = 0.05;

/// A standard normal draw (Box–Muller).
fn normal(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u = |r: &mut Xoshiro256PlusPlus| ((r.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let (a, b) = (u(rng), u(rng));
    (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
}

fn truth() -> HemRaw<f64> {
    let mut raw = HemRaw::<f64>::baseline();
    for (name, f) in TRUTH {
        *hemopt::fit::value_mut(&mut raw, name).unwrap() *= f;
    }
    raw
}

/// Measured points of the true mount, |K| and loss angle each with 1 %
/// multiplicative Gaussian noise.
fn measurements(points: usize, seed: u64) -> Vec<Measurement> {
    let hem = HemParams::new(truth()).unwrap();
    let freqs = log_frequencies(2.0, 200.0, points);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut out = Vec::new();
    for (file, a) in AMPLITUDES_MM.iter().enumerate() {
        let pts = sweep(&hem, a * 1e-3, &freqs, &DynStiffSettings::default()).unwrap();
        for (k, p) in pts.iter().enumerate() {
            out.push(Measurement {
                file,
                line: k as u64 + 2,
                amplitude_mm: *a,
                frequency_hz: p.frequency_hz,
                stiffness_n_per_m: p.stiffness_n_per_m * (1.0 + NOISE * normal(&mut rng)),
                loss_angle_deg: p.loss_angle_deg * (1.0 + NOISE * normal(&mut rng)),
            });
        }
    }
    out
}

#[test]
fn a_changed_mount_with_one_percent_noise_is_fitted_back() {
    let data = measurements(12, 7);
    // The default starts: from the built-in mount alone the search of this
    // data set stops at a |K| residual of 7 % (a local minimum).
    let settings = FitSettings::new(RIG_PARAMETERS.to_vec());
    let t0 = std::time::Instant::now();
    let out = fit(&HemRaw::baseline(), &data, &settings).unwrap();
    let secs = t0.elapsed().as_secs_f64();
    let truth = truth();
    println!(
        "{} points, {} evaluations, {:.1} s; residual RMS {:.4} (|K| {:.2} %, loss angle {:.3} deg)",
        data.len(),
        out.evaluations,
        secs,
        out.residual_rms,
        out.stiffness_rms_percent,
        out.loss_angle_rms_deg
    );
    println!(
        "| parameter | unit | true | fitted | standard error | (fitted − true) / standard error |"
    );
    println!("|---|---|---|---|---|---|");
    let mut failures = Vec::new();
    for p in &out.parameters {
        let t = hemopt::fit::value_of(&truth, p.name).unwrap();
        let flagged = out.warnings.iter().any(|w| w.contains(p.name));
        let z = p.std_error.map(|se| (p.value - t) / se);
        println!(
            "| {} | {} | {:.4e} | {:.4e} | {} | {} |",
            p.name,
            p.unit,
            t,
            p.value,
            p.std_error.map_or("not determined".into(), |se| format!(
                "{se:.2e} ({:.1} %)",
                100.0 * p.relative_std_error.unwrap_or(f64::NAN)
            )),
            z.map_or("–".into(), |z| format!("{z:+.2}"))
        );
        let weak = p.relative_std_error.is_none_or(|r| r > WEAK_RELATIVE_ERROR);
        if weak {
            // Reported as not or hardly determined: a warning must say so.
            if !flagged {
                failures.push(format!("{} is weakly determined but not reported", p.name));
            }
            continue;
        }
        let rel = (p.value - t).abs() / t;
        if z.is_none_or(|z| z.abs() > K_SIGMA) || rel > RELATIVE_TOLERANCE {
            failures.push(format!(
                "{}: fitted {:.4e}, true {t:.4e} ({:.1} %, {z:?} standard errors)",
                p.name,
                p.value,
                100.0 * rel
            ));
        }
    }
    for w in &out.warnings {
        println!("warning: {w}");
    }
    assert!(failures.is_empty(), "{}", failures.join("; "));
    // The fit reaches the noise: 1 % on |K|; on the loss angle 1 % of angles
    // of a few to some tens of degrees.
    assert!(
        (0.7..1.3).contains(&out.stiffness_rms_percent),
        "|K| residual RMS {} %",
        out.stiffness_rms_percent
    );
    assert!(out.loss_angle_rms_deg < 0.5, "{}", out.loss_angle_rms_deg);
    // Most parameters are determined, with the rubber's within 1 %.
    let determined = out
        .parameters
        .iter()
        .filter(|p| {
            p.relative_std_error
                .is_some_and(|r| r <= WEAK_RELATIVE_ERROR)
        })
        .count();
    assert!(determined >= 6, "only {determined} parameters determined");
    if std::env::var_os("HEMOPT_UPDATE_DOCS").is_some_and(|v| v == "1") {
        let svg = hemopt::report::fit::svg(&out).unwrap();
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../docs/results/fit-roundtrip.svg");
        std::fs::write(path, svg).unwrap();
    }
}

fn hemopt(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hemopt"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "hemopt {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// `hemopt dynstiff` under a changed configuration writes a CSV; `hemopt fit`
/// from the built-in mount reads it as it is and recovers the configuration's
/// values, and its `fit.toml`, given to `--config`, gives the measured curve.
#[test]
fn hemopt_fit_reads_back_what_hemopt_dynstiff_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let truth = [
        ("k_r", 600e3),
        ("c_r", 250.0),
        ("i_i", 8.0e6),
        ("r_i", 3.5e8),
    ];
    let toml: String = std::iter::once("[hem]\n".to_string())
        .chain(truth.iter().map(|(k, v)| format!("{k} = {v:e}\n")))
        .collect();
    std::fs::write(dir.path().join("truth.toml"), toml).unwrap();
    let sweep = [
        "dynstiff",
        "--amplitude-mm",
        "1",
        "--fmin",
        "2",
        "--fmax",
        "200",
        "--points",
        "10",
    ];
    let mut args = vec!["--config", "truth.toml"];
    args.extend(sweep);
    args.extend(["--out", "m/sweep.svg"]);
    hemopt(dir.path(), &args);
    let out = hemopt(
        dir.path(),
        &[
            "fit",
            "--data",
            "m/sweep.csv",
            "--params",
            "k_r,c_r,i_i,r_i",
            "--starts",
            "2",
            "--out",
            "fitted",
            "--json",
        ],
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let params = doc["parameters"].as_array().unwrap();
    assert_eq!(params.len(), truth.len());
    for ((name, t), p) in truth.iter().zip(params) {
        assert_eq!(p["name"], *name);
        let v = p["value"].as_f64().unwrap();
        assert!((v - t).abs() <= 1e-3 * t, "{name}: fitted {v}, true {t}");
        assert!(p["std_error"].as_f64().is_some_and(|s| s > 0.0), "{p}");
        assert!(p["unit"].as_str().is_some_and(|u| !u.is_empty()), "{p}");
    }
    assert!(doc["residual_rms"].as_f64().unwrap() < 1e-3, "{doc}");
    for f in ["fit.toml", "fit.md", "fit.csv", "fit.svg", "manifest.json"] {
        assert!(dir.path().join("fitted").join(f).is_file(), "{f}");
    }
    // The fragment is a configuration: the fitted mount measured again gives
    // the measured curve.
    let mut args = vec!["--config", "fitted/fit.toml"];
    args.extend(sweep);
    args.extend(["--out", "again/sweep.svg"]);
    hemopt(dir.path(), &args);
    let read = |p: &str| -> Vec<Vec<f64>> {
        std::fs::read_to_string(dir.path().join(p))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect()
    };
    let (measured, again) = (read("m/sweep.csv"), read("again/sweep.csv"));
    assert_eq!(measured.len(), again.len());
    for (a, b) in measured.iter().zip(&again) {
        assert!(
            (a[1] - b[1]).abs() <= 1e-4 * a[1],
            "|K| {} vs {}",
            a[1],
            b[1]
        );
        assert!(
            (a[2] - b[2]).abs() <= 0.01,
            "loss angle {} vs {}",
            a[2],
            b[2]
        );
    }
}
