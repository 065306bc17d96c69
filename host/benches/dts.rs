//! DTS benchmarks.
//!
//! - `cargo bench -p hemopt --bench dts`: criterion timings of one whole DTS run
//!   (the state machine's own cost, on cheap test functions).
//! - `DTS_TABLE=1 cargo bench -p hemopt --bench dts`: prints the results table
//!   of `docs/dts.md` (100 seeded runs per function; `DTS_RUNS`, `DTS_SEED`
//!   change that) instead.

use criterion::{black_box, Criterion};
use hemopt::dtsbench;
use hemopt::search::{search, Problem, SearchOptions};
use hemopt_core::dts::{Dts, DtsConfig, Next};
use hemopt_core::testfns;

fn whole_runs(c: &mut Criterion) {
    let branin = testfns::by_name("branin").map(|t| t.eval);
    if let Some(f) = branin {
        c.bench_function("dts_f32_branin_state_machine", |b| {
            b.iter(|| {
                let cfg = DtsConfig::<f32>::for_dimension(2);
                let Ok(mut dts) = Dts::<f32, 2>::with_seed([-5.0, 0.0], [10.0, 15.0], cfg, 1)
                else {
                    return;
                };
                while let Next::Batch(batch) = dts.next_batch() {
                    batch.evaluate(|x| testfns::branin(x));
                }
                black_box(dts.best());
            })
        });
        c.bench_function("dts_host_driver_branin", |b| {
            let g = |x: &[f64]| Ok(f(x));
            let problem = Problem {
                lower: vec![-5.0, 0.0],
                upper: vec![10.0, 15.0],
                objective: &g,
            };
            let mut options = SearchOptions::new(DtsConfig::<f64>::for_dimension(2).budget, 1);
            options.parallel = false;
            b.iter(|| black_box(search(&problem, &options, &mut |_, _, _| {}).map(|o| o.best)))
        });
    }
    if let Some(t) = testfns::by_name("hartmann6") {
        c.bench_function("dts_host_driver_hartmann6", |b| {
            let g = |x: &[f64]| Ok(t.value(x));
            let problem = Problem {
                lower: vec![0.0; 6],
                upper: vec![1.0; 6],
                objective: &g,
            };
            let mut options = SearchOptions::new(DtsConfig::<f64>::for_dimension(6).budget, 1);
            options.parallel = false;
            b.iter(|| black_box(search(&problem, &options, &mut |_, _, _| {}).map(|o| o.best)))
        });
    }
}

fn main() {
    if std::env::var_os("DTS_TABLE").is_some() {
        let env = |k: &str, d: u64| {
            std::env::var(k)
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(d)
        };
        match dtsbench::comparison_table(env("DTS_RUNS", 100) as usize, env("DTS_SEED", 1)) {
            Ok(table) => print!("{table}"),
            Err(e) => eprintln!("{e}"),
        }
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    whole_runs(&mut c);
    c.final_summary();
}
