//! The run-up objective's error over the whole design box: `N` designs drawn
//! uniformly from the box of `[design]` (seeded; the same designs for every model
//! and every setting), each evaluated through the production path
//! (`models::evaluate`) at every candidate integrator setting and against a tight
//! reference (Rodas4, rtol = atol_frac = 1e-8: its own error, printed with each
//! table, is four orders below the errors tabulated). Per model and setting it tabulates
//! the worst and mean |relative error|, the worst signed error, how many designs
//! miss 1e-3, and the cost (right-hand sides and steps per evaluation, exact; CPU
//! seconds of the evaluating threads over all designs). The reference's own error
//! is bounded by a second, tighter one (rtol = atol_frac = 1e-10) on the first
//! `REF_CHECKS` designs.
//!
//! With `--transient M` it measures instead the start-transient bias of the
//! objective at the configured settle time, on the baseline and the first `M − 1`
//! designs of the same sequence: the same run-up after 10, 25 and 50 more
//! revolutions at the start speed (so the ramp starts at the same crank angle),
//! at rtol = atol_frac = 1e-9; the bias is `J(settle)/J(settle + 50 rev) − 1`.
//!
//! `cargo run --release -p hemopt --example error_scan -- [N] [--models 3,2,1]
//! [--seed S] [--transient M] [--csv FILE]` (default N = 100, seed 24; `--csv`
//! appends each design's objectives to FILE). Designs run in
//! parallel over rayon's pool (`RAYON_NUM_THREADS`); the whole scan at N = 100
//! costs about 16 CPU-minutes (967 s on this machine). The tables of `docs/performance.md` ("The
//! objective's error over the design box") come from it.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // examples fail loudly

use hemopt::config::{Config, Method};
use hemopt::cpu_time::thread_cpu_seconds;
use hemopt::models::{self, ModelKind, MODELS};
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;

/// The objective error the default integrator must hold over the box.
const TARGET: f64 = 1e-3;
/// Designs on which the reference is checked against a tighter one.
const REF_CHECKS: usize = 3;

/// One integrator setting.
#[derive(Clone, Copy)]
struct Setting {
    method: Method,
    rtol: f64,
    atol_frac: f64,
    h_max_s: f64,
}

impl Setting {
    const fn new(method: Method, rtol: f64, atol_frac: f64, h_max_s: f64) -> Self {
        Setting {
            method,
            rtol,
            atol_frac,
            h_max_s,
        }
    }
    fn config(&self, base: &Config) -> Config {
        base.edited(|c| {
            c.integrator.method = self.method;
            c.integrator.rtol = self.rtol;
            c.integrator.atol_frac = self.atol_frac;
            c.integrator.h_max_s = self.h_max_s;
        })
        .unwrap()
    }
    fn name(&self) -> &'static str {
        match self.method {
            Method::Rosenbrock23 => "Ros23",
            Method::Rodas4 => "Rodas4",
            Method::Dopri5 => "Dopri5",
            Method::Rk4 => "RK4",
        }
    }
}

const REFERENCE: Setting = Setting::new(Method::Rodas4, 1e-8, 1e-8, 5e-4);
/// The check of the reference, and of the start-transient bias (which is resolved
/// at 1e-7 and below).
const TIGHT: Setting = Setting::new(Method::Rodas4, 1e-9, 1e-9, 5e-4);
const TIGHTER: Setting = Setting::new(Method::Rodas4, 1e-10, 1e-10, 5e-4);

/// The candidates, the former default (Ros23, 1e-4, 10 ms) first. The absolute
/// tolerance governs the error here (a pilot on two designs: rtol 3e-5 with
/// atol_frac 1e-4 errs like the former default, rtol 1e-4 with atol_frac 3e-5
/// like 3e-5 on both, at less cost), so the candidates tighten it at rtol 1e-4,
/// with one looser rtol; Rodas4 at a tolerance where its worst error over the
/// box is of the same order as the tightest of them.
const CANDIDATES: [Setting; 6] = [
    Setting::new(Method::Rosenbrock23, 1e-4, 1e-4, 1e-2),
    Setting::new(Method::Rosenbrock23, 1e-4, 5e-5, 1e-2),
    Setting::new(Method::Rosenbrock23, 1e-4, 3e-5, 1e-2),
    Setting::new(Method::Rosenbrock23, 3e-4, 3e-5, 1e-2),
    Setting::new(Method::Rosenbrock23, 1e-4, 2e-5, 1e-2),
    Setting::new(Method::Rodas4, 3e-6, 3e-6, 1e-2),
];

/// One evaluation: objective, right-hand sides, steps, CPU seconds of this thread.
#[derive(Clone, Copy)]
struct Run {
    objective: f64,
    rhs: u64,
    steps: u64,
    cpu_s: f64,
}

fn run(cfg: &Config, kind: ModelKind, ratios: &[f64]) -> Result<Run, String> {
    let design = cfg
        .design_space()
        .and_then(|s| s.point("design", ratios))
        .map_err(|e| e.to_string())?;
    let c0 = thread_cpu_seconds().unwrap_or(0.0);
    let m = models::evaluate(cfg, kind, &design).map_err(|e| e.to_string())?;
    Ok(Run {
        objective: m.objective,
        rhs: m.stats.rhs_evals,
        steps: m.stats.steps,
        cpu_s: thread_cpu_seconds().unwrap_or(0.0) - c0,
    })
}

/// `n` designs uniform in the box of `cfg`'s `[design]`, from `seed`.
fn designs(cfg: &Config, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let space = cfg.design_space().unwrap();
    let (lo, hi) = (space.lower(), space.upper());
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            lo.iter()
                .zip(&hi)
                .map(|(&l, &h)| {
                    // 53 random bits: uniform on [0, 1).
                    let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                    l + (h - l) * u
                })
                .collect()
        })
        .collect()
}

fn fmt_ratios(r: &[f64]) -> String {
    let v: Vec<String> = r.iter().map(|x| format!("{x:.3}")).collect();
    v.join(",")
}

/// The error scan of one model; with `csv`, each design's objectives are
/// appended to it (model, design, ratios, reference, check, each setting).
fn scan(base: &Config, kind: ModelKind, designs: &[Vec<f64>], csv: Option<&str>) {
    let reference = REFERENCE.config(base);
    let tighter = TIGHTER.config(base);
    let configs: Vec<Config> = CANDIDATES.iter().map(|s| s.config(base)).collect();
    // Per design: the reference, the tighter reference where checked, each setting.
    type Row = (Run, Option<Run>, Vec<Result<Run, String>>);
    let rows: Vec<Row> = designs
        .par_iter()
        .enumerate()
        .map(|(i, r)| {
            let reference = run(&reference, kind, r)
                .unwrap_or_else(|e| panic!("reference at design {i} ({}): {e}", fmt_ratios(r)));
            let check = (i < REF_CHECKS).then(|| run(&tighter, kind, r).unwrap());
            let runs = configs.iter().map(|c| run(c, kind, r)).collect();
            (reference, check, runs)
        })
        .collect();

    if let Some(path) = csv {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .unwrap();
        for (i, (r, c, runs)) in rows.iter().enumerate() {
            let mut line = format!(
                "{},{i},{},{:.12e},{}",
                kind.number(),
                designs[i]
                    .iter()
                    .map(|x| format!("{x:.6}"))
                    .collect::<Vec<_>>()
                    .join(","),
                r.objective,
                c.map_or(String::new(), |c| format!("{:.12e}", c.objective))
            );
            for run in runs {
                match run {
                    Ok(x) => line += &format!(",{:.12e}", x.objective),
                    Err(_) => line += ",",
                }
            }
            writeln!(f, "{line}").unwrap();
        }
    }
    let ref_err = rows
        .iter()
        .filter_map(|(r, c, _)| c.map(|c| ((r.objective - c.objective) / c.objective).abs()))
        .fold(0.0, f64::max);
    let ref_cpu: f64 = rows.iter().map(|(r, _, _)| r.cpu_s).sum();
    let ref_steps: f64 =
        rows.iter().map(|(r, _, _)| r.steps as f64).sum::<f64>() / rows.len() as f64;
    println!(
        "\n### Model No. {} ({} designs)\n\nReference: Rodas4 at rtol = atol_frac = {:.0e}, h_max 0.5 ms \
         ({ref_steps:.0} steps per evaluation, {ref_cpu:.1} CPU-s in all); its own error, against \
         rtol = atol_frac = {:.0e} on the first {REF_CHECKS} designs: at most {ref_err:.1e}.\n",
        kind.number(),
        designs.len(),
        REFERENCE.rtol,
        TIGHTER.rtol,
    );
    println!(
        "| method | rtol | atol_frac | h_max (s) | worst \\|error\\| | mean \\|error\\| | \
         worst signed | designs > {TARGET:.0e} | RHS / eval | steps / eval | CPU (s, all) | \
         RHS vs first row | worst design |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut first_rhs = None;
    for (k, s) in CANDIDATES.iter().enumerate() {
        let mut worst = (0.0f64, 0.0f64, 0usize);
        let (mut sum_abs, mut over, mut rhs, mut steps, mut cpu, mut ok) =
            (0.0, 0usize, 0u64, 0u64, 0.0, 0usize);
        let mut failed = Vec::new();
        for (i, (reference, _, runs)) in rows.iter().enumerate() {
            match &runs[k] {
                Ok(r) => {
                    let e = (r.objective - reference.objective) / reference.objective;
                    if e.abs() > worst.0 {
                        worst = (e.abs(), e, i);
                    }
                    sum_abs += e.abs();
                    over += usize::from(e.abs() > TARGET);
                    rhs += r.rhs;
                    steps += r.steps;
                    cpu += r.cpu_s;
                    ok += 1;
                }
                Err(e) => failed.push(format!("design {i}: {e}")),
            }
        }
        let n = ok.max(1) as f64;
        let mean_rhs = rhs as f64 / n;
        let first = *first_rhs.get_or_insert(mean_rhs);
        println!(
            "| {} | {:.0e} | {:.0e} | {:.0e} | {:.2e} | {:.2e} | {:+.2e} | {over} | {mean_rhs:.0} | \
             {:.0} | {cpu:.1} | {:.2} | {} |",
            s.name(),
            s.rtol,
            s.atol_frac,
            s.h_max_s,
            worst.0,
            sum_abs / n,
            worst.1,
            steps as f64 / n,
            mean_rhs / first,
            fmt_ratios(&designs[worst.2]),
        );
        for f in failed {
            println!("  failed: {f}");
        }
    }
}

/// The start-transient bias of one model at the configured settle time.
fn transient(base: &Config, kind: ModelKind, designs: &[Vec<f64>]) {
    let reference = TIGHT.config(base);
    let settle = base.run_up.t_settle_s;
    let revolution = 60.0 / base.run_up.rpm_start;
    let extra = [0u32, 10, 25, 50];
    let rows: Vec<Vec<f64>> = designs
        .par_iter()
        .map(|r| {
            extra
                .iter()
                .map(|&k| {
                    let c = reference
                        .edited(|c| c.run_up.t_settle_s = settle + f64::from(k) * revolution)
                        .unwrap();
                    run(&c, kind, r).unwrap().objective
                })
                .collect()
        })
        .collect();
    println!(
        "\n### Model No. {}: start-transient bias at settle {settle} s (Rodas4 1e-9)\n",
        kind.number()
    );
    println!("| design (ratios) | J, settle {settle} s | bias at {settle} s | +10 rev | +25 rev |");
    println!("|---|---|---|---|---|");
    let mut worst: f64 = 0.0;
    for (r, j) in designs.iter().zip(&rows) {
        let last = j[extra.len() - 1];
        let bias = |x: f64| (x - last) / last;
        worst = worst.max(bias(j[0]).abs());
        println!(
            "| {} | {:.9e} | {:+.2e} | {:+.2e} | {:+.2e} |",
            fmt_ratios(r),
            j[0],
            bias(j[0]),
            bias(j[1]),
            bias(j[2]),
        );
    }
    println!("\nworst |bias| at {settle} s: {worst:.2e}");
}

fn main() {
    let mut n = 100usize;
    let mut seed = 24u64;
    let mut transient_designs: Option<usize> = None;
    let mut numbers = vec![3u8, 2, 1];
    let mut csv: Option<String> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--seed" => seed = args.next().and_then(|s| s.parse().ok()).expect("--seed S"),
            "--transient" => {
                transient_designs = Some(
                    args.next()
                        .and_then(|s| s.parse().ok())
                        .expect("--transient M"),
                )
            }
            "--csv" => csv = Some(args.next().expect("--csv FILE")),
            "--models" => {
                numbers = args
                    .next()
                    .expect("--models 3,2,1")
                    .split(',')
                    .map(|s| s.parse().expect("--models 3,2,1"))
                    .collect()
            }
            s => n = s.parse().expect("N: designs per model"),
        }
    }
    let base = Config::default();
    let kinds: Vec<ModelKind> = numbers
        .iter()
        .map(|&k| ModelKind::from_number(k).unwrap())
        .collect();
    assert!(kinds.iter().all(|k| MODELS.contains(k)));
    match transient_designs {
        Some(m) => {
            // The baseline first, then the scan's own designs.
            let space = base.design_space().unwrap();
            let mut d = vec![vec![1.0; space.len()]];
            d.extend(designs(&base, m.saturating_sub(1), seed));
            for kind in kinds {
                transient(&base, kind, &d);
            }
        }
        None => {
            let d = designs(&base, n, seed);
            println!("{n} designs uniform in the box of [design], seed {seed}.");
            for kind in kinds {
                scan(&base, kind, &d, csv.as_deref());
            }
        }
    }
}
