//! A property of the whole command line: random argument vectors and random
//! configurations (inside and outside the ranges, wrong types, extreme
//! magnitudes, non-finite values, tables given twice) run against the built
//! binary with a time limit. Whatever the input:
//!
//! - the run ends by itself within the limit, with exit status 0, 1 or 2
//!   (never 101, never a signal);
//! - a failure prints exactly one line on standard error (`hemopt: …`), nothing
//!   on standard output, and leaves no file behind;
//! - a success prints nothing on standard error, and under `--json` one JSON
//!   document on standard output.
//!
//! Every run is given `--work-limit 0.0005` (1.8 CPU-seconds of estimated
//! work): what the estimate admits must finish, and what it refuses is exit 2.
//! The case count is 400 (`PROPTEST_CASES` overrides it; `PROPTEST_RNG_SEED`
//! draws another sequence); `docs/reliability.md` records its run time.
//! `HEMOPT_PROP_REPORT=1` prints every case's exit status, time and first
//! line of standard error (with `-- --nocapture`).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::RngSeed;

const CASES: u32 = 400;
const SEED: u64 = 12;
/// The longest a case may run (s): far beyond what the ceiling admits.
const TIME_LIMIT_S: u64 = 60;
const WORK_LIMIT: &str = "0.0005";

fn config() -> ProptestConfig {
    let d = ProptestConfig::default();
    ProptestConfig {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            d.cases
        } else {
            CASES
        },
        failure_persistence: None,
        max_shrink_iters: 64,
        rng_seed: match d.rng_seed {
            RngSeed::Random => RngSeed::Fixed(SEED),
            s => s,
        },
        ..d
    }
}

/// A value for an option: ordinary, edge, extreme, non-finite, not a number.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(vec![
            "1", "2", "3", "0", "-1", "0.5", "100", "1e308", "-1e308", "5e-324", "1e-300",
            "NaN", "inf", "-inf", "", "x", "1.5", "18446744073709551616", "--json",
        ])
        .prop_map(str::to_string),
        2 => (-1e4f64..1e4).prop_map(|v| format!("{v}")),
        2 => (0u64..3000).prop_map(|v| v.to_string()),
        1 => any::<u64>().prop_map(|v| v.to_string()),
        1 => "[a-z0-9,.+-]{0,10}",
    ]
}

fn ratios() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "1,1,1,1,1",
            "0.5,2,1,1,1",
            "2,2,2,2,2",
            "0.4,1,1,1,1",
            "1,1,1,1",
            "1,NaN,1,1,1",
            "1,1,1,1,1,1",
            "",
        ])
        .prop_map(str::to_string),
        prop::collection::vec(0.3f64..2.5, 5).prop_map(|v| v
            .iter()
            .map(|x| format!("{x:.3}"))
            .collect::<Vec<_>>()
            .join(",")),
    ]
}

fn out_path() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "o.csv",
        "o.svg",
        "res",
        "new/deeper/o.csv",
        "blocker/x",
        "link",
        "/dev/null",
        "folder",
        "",
        "d.csv",
    ])
    .prop_map(str::to_string)
}

/// An option's value: mostly one that is valid, else anything.
fn pick(valid: &'static [&'static str]) -> BoxedStrategy<String> {
    prop_oneof![
        3 => prop::sample::select(valid).prop_map(str::to_string),
        1 => value(),
    ]
    .boxed()
}

/// The options `cmd` knows, each with the values it may be given (`None`: a
/// flag).
fn options(cmd: &str) -> Vec<(&'static str, Option<BoxedStrategy<String>>)> {
    let model = || Some(pick(&["1", "2", "3", "3", "3"]));
    let ratios = || Some(prop_oneof![3 => ratios(), 1 => value()].boxed());
    let out = || Some(prop_oneof![3 => out_path(), 1 => value()].boxed());
    let mut v: Vec<(&'static str, Option<BoxedStrategy<String>>)> = match cmd {
        "objective" => vec![("--model", model()), ("--ratios", ratios())],
        "simulate" => vec![
            ("--model", model()),
            ("--rpm", Some(pick(&["100", "3000", "20000"]))),
            ("--run-up", None),
            ("--duration", Some(pick(&["0.01", "0.05", "0.2"]))),
            ("--ratios", ratios()),
            ("--out", out()),
        ],
        "dynstiff" => vec![
            ("--amplitude-mm", Some(pick(&["1", "0.05", "10", "3"]))),
            ("--fmin", Some(pick(&["1", "10", "100", "999"]))),
            ("--fmax", Some(pick(&["20", "250", "2000"]))),
            ("--points", Some(pick(&["1", "2", "3"]))),
            ("--out", out()),
        ],
        "modes" => vec![
            ("--model", model()),
            ("--ratios", ratios()),
            ("--rubber-only", None),
        ],
        "optimize" => vec![
            ("--model", model()),
            ("--budget", Some(pick(&["1", "2", "4", "8"]))),
            (
                "--seed",
                Some(pick(&["0", "1", "7", "18446744073709551615"])),
            ),
        ],
        "reproduce" => vec![
            ("--out", out()),
            ("--quick", None),
            ("--seed", Some(pick(&["0", "1", "7"]))),
        ],
        "study params" => vec![("--out", out()), ("--quick", None)],
        "dts-bench" => vec![
            (
                "--function",
                Some(pick(&[
                    "branin",
                    "hartmann6",
                    "rosenbrock10",
                    "shekel5",
                    "nosuch",
                ])),
            ),
            ("--runs", Some(pick(&["1", "2", "3", "100"]))),
            ("--seed", Some(pick(&["1", "5"]))),
            ("--budget", Some(pick(&["1", "50", "500"]))),
        ],
        "config" => vec![("--print-default", None)],
        _ => vec![("--model", model())],
    };
    v.push(("--json", None));
    v.push((
        "--config",
        Some(pick(&[
            "c.toml",
            "c.toml",
            "c.toml",
            "c.toml",
            "c.toml",
            "c.toml",
            "missing.toml",
        ])),
    ));
    v
}

/// Whether a command needs the option to get past parsing: such options are
/// given more often, so that many cases run.
fn needed(cmd: &str, name: &str) -> bool {
    matches!(
        (cmd, name),
        ("objective" | "simulate" | "modes" | "optimize", "--model")
            | ("simulate", "--out")
            | ("dynstiff", "--amplitude-mm")
            | ("dts-bench", "--function")
            | ("config", "--print-default")
            | (_, "--config")
    )
}

/// Some of `cmd`'s options, in random order; now and then one given twice, one
/// that does not exist, or a second `--work-limit`.
fn command_options(cmd: &'static str) -> BoxedStrategy<Vec<String>> {
    let opts = options(cmd);
    let n = opts.len();
    let each: Vec<BoxedStrategy<Option<Vec<String>>>> = opts
        .into_iter()
        .map(|(name, v)| {
            let tokens: BoxedStrategy<Vec<String>> = match v {
                Some(v) => v.prop_map(move |x| vec![name.to_string(), x]).boxed(),
                None => Just(vec![name.to_string()]).boxed(),
            };
            let p = if needed(cmd, name) { 0.9 } else { 0.35 };
            prop::option::weighted(p, tokens).boxed()
        })
        .collect();
    (each, prop::collection::vec(0..100usize, n), 0u8..40)
        .prop_map(|(chosen, order, twist)| {
            let present: Vec<Vec<String>> = chosen.into_iter().flatten().collect();
            let mut idx: Vec<usize> = (0..present.len()).collect();
            idx.sort_by_key(|&i| order.get(i).copied().unwrap_or(0));
            let mut v: Vec<String> = idx.iter().flat_map(|&i| present[i].clone()).collect();
            match twist {
                0 if !present.is_empty() => v.extend(present[0].clone()),
                1 => v.push("--frobnicate".to_string()),
                2 => v.extend(["--work-limit".to_string(), "1".to_string()]),
                _ => {}
            }
            v
        })
        .boxed()
}

fn argv() -> impl Strategy<Value = Vec<String>> {
    let cmds = vec![
        "objective",
        "objective",
        "objective",
        "simulate",
        "simulate",
        "simulate",
        "dynstiff",
        "modes",
        "optimize",
        "optimize",
        "reproduce",
        "reproduce",
        "study params",
        "study params",
        "dts-bench",
        "config",
        "frobnicate",
        "",
        "study",
    ];
    prop::sample::select(cmds).prop_flat_map(|cmd| {
        command_options(cmd).prop_map(move |opts| {
            let mut v: Vec<String> = cmd.split_whitespace().map(str::to_string).collect();
            v.extend(opts);
            v
        })
    })
}

/// A configuration field: table, key, a typical value, its range.
const FIELDS: &[(&str, &str, f64, f64)] = &[
    ("hem", "k_r", 0.0, 1e9),
    ("hem", "c_r", 0.0, 1e7),
    ("hem", "c_1", 0.0, 1e-3),
    ("hem", "c_2", 0.0, 1e-3),
    ("hem", "c_b", 0.0, 1e-3),
    ("hem", "i_i", 0.0, 1e12),
    ("hem", "r_i", 0.0, 1e14),
    ("hem", "i_d", 0.0, 1e12),
    ("hem", "r_d", 0.0, 1e14),
    ("hem", "x_dmax", 0.0, 0.1),
    ("hem", "x_0", 0.0, 0.1),
    ("hem", "a_b", 0.0, 3e-3),
    ("single", "mass_kg", 0.0, 1e4),
    ("single", "force_fraction", 0.0, 1.0),
    ("run_up", "rpm_start", 0.0, 20_000.0),
    ("run_up", "rpm_end", 0.0, 20_000.0),
    ("run_up", "t_settle_s", 0.0, 3600.0),
    ("run_up", "t_ramp_s", 0.0, 3600.0),
    ("objective", "sample_rate_hz", 0.0, 1e7),
    ("objective", "cutoff_hz", 0.0, 900.0),
    ("integrator", "rtol", 1e-14, 0.1),
    ("integrator", "atol_frac", 1e-14, 0.1),
    ("integrator", "h_max_s", 0.0, 0.1),
    ("integrator", "rk4_step_s", 1e-9, 1e-2),
    ("reproduce", "quick_budget", 1.0, 1e6),
    ("reproduce", "quick_study_points", 1.0, 1000.0),
    ("reproduce", "study_rpm_min", 0.0, 20_000.0),
    ("reproduce", "quick_steady_t_max_s", 0.0, 600.0),
    ("reproduce", "quick_t_ramp_s", 0.0, 3600.0),
    ("reproduce", "fig4_bin_rpm", 1.0, 5000.0),
    ("reproduce", "local_points", 0.0, 7.0),
    ("engine", "crank_radius_m", 0.0, 0.5),
    ("vehicle.body", "mass_kg", 0.0, 1e12),
];

/// A TOML value for a field of range `[lo, hi]`.
fn toml_value(lo: f64, hi: f64) -> impl Strategy<Value = String> {
    let lo_pos = if lo > 0.0 { lo } else { hi * 1e-12 };
    prop_oneof![
        4 => (lo_pos.ln()..hi.ln()).prop_map(|l| format!("{:e}", l.exp())),
        1 => Just(format!("{lo:e}")),
        1 => Just(format!("{hi:e}")),
        1 => Just(format!("{:e}", hi * 10.0)),
        1 => prop::sample::select(vec![
            "-1.0", "0.0", "1e308", "-1e308", "5e-324", "nan", "inf", "-inf", "\"x\"", "true",
            "[1, 2]", "1", "{}",
        ])
        .prop_map(str::to_string),
    ]
}

/// Settings that make runs cheap enough for the ceiling (short run-up, tiny
/// budgets and grids): most configurations start from them.
const CHEAP: &[(&str, &str, &str)] = &[
    ("run_up", "t_settle_s", "0.02"),
    ("run_up", "t_ramp_s", "0.08"),
    ("reproduce", "quick_t_settle_s", "0.02"),
    ("reproduce", "quick_t_ramp_s", "0.05"),
    ("reproduce", "quick_budget", "3"),
    ("reproduce", "budget", "3"),
    ("reproduce", "quick_study_points", "1"),
    ("reproduce", "quick_steady_t_max_s", "0.02"),
    ("reproduce", "study_rpm_min", "3000.0"),
    ("reproduce", "local_points", "1"),
];

/// A configuration file: often the cheap settings, then a few random fields
/// (one value per key, grouped by table); sometimes a table given twice, an
/// unknown key or broken syntax.
fn config_file() -> impl Strategy<Value = Option<String>> {
    let entry = prop::sample::select(FIELDS.to_vec())
        .prop_flat_map(|(t, k, lo, hi)| toml_value(lo, hi).prop_map(move |v| (t, k, v)));
    let method = prop::sample::select(vec!["rosenbrock23", "dopri5", "rk4", "euler"]);
    prop::option::weighted(
        0.85,
        (
            prop::sample::select(vec![0u8, 1, 1, 1, 1, 1, 1, 2, 2]),
            prop::collection::vec(entry, 0..3),
            prop::option::weighted(0.2, method),
            0u8..24,
        )
            .prop_map(|(base, entries, method, twist)| {
                let mut tables: std::collections::BTreeMap<
                    &str,
                    std::collections::BTreeMap<&str, String>,
                > = Default::default();
                // 0: the defaults; 1: cheap; 2: cheap and divergent (RK4 at 10 ms).
                if base >= 1 {
                    for (t, k, v) in CHEAP {
                        tables.entry(t).or_default().insert(k, v.to_string());
                    }
                }
                if base == 2 {
                    let i = tables.entry("integrator").or_default();
                    i.insert("method", "\"rk4\"".to_string());
                    i.insert("rk4_step_s", "1e-2".to_string());
                }
                for (t, k, v) in entries {
                    tables.entry(t).or_default().insert(k, v);
                }
                if let Some(m) = method {
                    tables
                        .entry("integrator")
                        .or_default()
                        .insert("method", format!("\"{m}\""));
                }
                let mut text = String::new();
                for (t, keys) in &tables {
                    text.push_str(&format!("[{t}]\n"));
                    for (k, v) in keys {
                        text.push_str(&format!("{k} = {v}\n"));
                    }
                }
                match twist {
                    0 => text.push_str("[hem]\nc_r = 1.0\n"),
                    1 => text.push_str("[hem]\nk_rr = 1.0\n"),
                    2 => text.push_str("garbage ]]\n"),
                    _ => {}
                }
                text
            }),
    )
}

/// A fresh folder with the fixtures the paths refer to.
fn fixture() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("blocker"), "a regular file\n").unwrap();
    std::fs::create_dir(dir.path().join("folder")).unwrap();
    std::os::unix::fs::symlink("blocker", dir.path().join("link")).unwrap();
    dir
}

fn check(args: &[String], cfg: &Option<String>) -> Result<(), TestCaseError> {
    let dir = fixture();
    if let Some(text) = cfg {
        std::fs::write(dir.path().join("c.toml"), text).unwrap();
    }
    let logs = tempfile::tempdir().unwrap();
    let (out_path, err_path) = (logs.path().join("out"), logs.path().join("err"));
    let mut full = vec!["--work-limit".to_string(), WORK_LIMIT.to_string()];
    full.extend(args.iter().cloned());
    let before = common::snapshot(dir.path());
    let start = Instant::now();
    let mut child = Command::new(common::bin())
        .args(&full)
        .current_dir(dir.path())
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path).unwrap())
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .unwrap();
    let status = common::wait_for(&mut child, Duration::from_secs(TIME_LIMIT_S));
    let took = start.elapsed().as_secs_f64();
    let stdout = std::fs::read(&out_path).unwrap();
    let stderr = String::from_utf8_lossy(&std::fs::read(&err_path).unwrap()).into_owned();
    let what = format!("hemopt {full:?} with c.toml {cfg:?} ({took:.1} s)");
    if std::env::var_os("HEMOPT_PROP_REPORT").is_some() {
        let first = stderr.lines().next().unwrap_or("");
        eprintln!(
            "case: exit {:?} {took:.2} s {args:?} | {}",
            status.as_ref().and_then(|s| s.code()),
            first.chars().take(140).collect::<String>()
        );
    }
    let status =
        status.ok_or_else(|| TestCaseError::fail(format!("{what}: killed by the time limit")))?;
    let code = status.code();
    prop_assert!(
        matches!(code, Some(0..=2)),
        "{what}: exit {code:?} ({status}), stderr {stderr:?}"
    );
    prop_assert!(
        !stderr.contains("panicked") && !stderr.contains("internal error"),
        "{what}: {stderr}"
    );
    let after = common::snapshot(dir.path());
    if code == Some(0) {
        prop_assert!(stderr.is_empty(), "{what}: success with stderr {stderr:?}");
        if full.iter().any(|a| a == "--json") {
            let v: Result<serde_json::Value, _> = serde_json::from_slice(&stdout);
            prop_assert!(
                v.is_ok(),
                "{what}: not one JSON document: {:?}",
                String::from_utf8_lossy(&stdout)
            );
        }
    } else {
        prop_assert!(
            stderr.starts_with("hemopt: ")
                && stderr.ends_with('\n')
                && stderr.matches('\n').count() == 1,
            "{what}: stderr is not one line: {stderr:?}"
        );
        prop_assert!(
            stdout.is_empty(),
            "{what}: failure with stdout {:?}",
            String::from_utf8_lossy(&stdout)
        );
        prop_assert_eq!(
            common::names(&after),
            common::names(&before),
            "{}: a failure left or removed files",
            what
        );
    }
    // Nothing outside the outputs is ever touched: the fixtures stay.
    prop_assert_eq!(
        &after[std::path::Path::new("blocker")],
        &before[std::path::Path::new("blocker")]
    );
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn any_command_line_ends_in_0_1_or_2_with_one_line_on_failure_and_nothing_left(
        args in argv(),
        cfg in config_file(),
    ) {
        check(&args, &cfg)?;
    }
}
