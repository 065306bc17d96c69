//! How each model judges the duties of the mount: the run-up, idle and road
//! ratios (to each model's own baseline, `docs/model.md` §20–21) of single-variable
//! changes of the design, in models No. 1, 2 and 3 — the sensitivities behind the
//! comparison of the simplified models under every duty.
//!
//! `cargo run --release -p hemopt --example duty_sensitivity` (the defaults; about
//! a minute of CPU). The table in `docs/model.md` §21 comes from it.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // examples fail loudly

use hemopt::config::Config;
use hemopt::models::ModelKind;
use hemopt::plan::{ObjectiveKind, Plan};

fn main() {
    let cfg = Config::default();
    let changes: [(&str, [f64; 5]); 4] = [
        ("K_r x 0.7", [0.7, 1.0, 1.0, 1.0, 1.0]),
        ("K_r x 1.4", [1.4, 1.0, 1.0, 1.0, 1.0]),
        ("C_1 x 0.6", [1.0, 0.6, 1.0, 1.0, 1.0]),
        ("C_1 x 1.6", [1.0, 1.6, 1.0, 1.0, 1.0]),
    ];
    println!("| change | model | run-up J/J0 | idle ratio | road ratio |");
    println!("|---|---|---|---|---|");
    // Each model's plan (its duties and the baseline's references), once.
    let plans: Vec<Plan> = [ModelKind::Full, ModelKind::Powertrain, ModelKind::Single]
        .iter()
        .map(|&kind| Plan::new(&cfg, kind, ObjectiveKind::TwoDuty).unwrap())
        .collect();
    for (name, x) in changes {
        for plan in &plans {
            let kind = plan.kind();
            let d = plan
                .duty_design(&plan.space().point("design", &x).unwrap())
                .unwrap();
            println!(
                "| {name} | No. {} | {:.3} | {:.3} | {:.3} |",
                kind.number(),
                d.runup_ratio,
                d.idle_ratio,
                d.road_ratio
            );
        }
    }
}
