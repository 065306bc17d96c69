//! One objective evaluation of each model through the production path
//! (`models::evaluate`: the configured integrator, the model's structured linear
//! solve, dense output) at the default configuration, and at the previous defaults
//! (settle 0.5 s, steps capped at the 0.5 ms sample interval) for comparison with
//! figures taken before. `cargo bench -p hemopt --bench objective`; the figures are in
//! `docs/performance.md`.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // benches fail loudly

use criterion::{criterion_group, criterion_main, Criterion};
use hemopt::config::Config;
use hemopt::models::{self, ModelKind};
use hemopt_core::hem::DesignRatios;

fn bench(c: &mut Criterion) {
    let default = Config::default();
    let previous = Config::default()
        .edited(|c| {
            c.run_up.t_settle_s = 0.5;
            c.integrator.h_max_s = 5e-4;
        })
        .expect("the previous defaults are valid");
    let mut g = c.benchmark_group("objective");
    g.sample_size(10);
    for (n, kind) in [
        (3, ModelKind::Single),
        (2, ModelKind::Powertrain),
        (1, ModelKind::Full),
    ] {
        for (name, cfg) in [("default", &default), ("previous_defaults", &previous)] {
            g.bench_function(format!("model{n}_{name}"), |b| {
                b.iter(|| {
                    models::evaluate(cfg, kind, &DesignRatios::baseline())
                        .unwrap()
                        .objective
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
