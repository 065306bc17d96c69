//! Extreme values inside the allowed ranges: every numeric field of the mount,
//! model No. 3, the run-up, the sampling and the integrator at the smallest and
//! the largest value validation accepts, each run through the binary under a
//! small work ceiling (`--work-limit 0.0005`, 1.8 CPU-seconds).
//!
//! Each ends by itself with exit status 0 (a finite objective and improvement),
//! 1 (a numerical failure told in the user's terms: model, design, time, engine
//! speed) or 2 (refused before any work: the estimated work is over the
//! ceiling), with one line on standard error when it is not 0.
//!
//! The test writes the table of outcomes into `docs/reliability.md` between
//! `<!-- extreme-table:begin -->` and `<!-- extreme-table:end -->`; it fails when
//! the committed table differs in the exit statuses, unless
//! `HEMOPT_UPDATE_DOCS=1` is set, in which case it rewrites it.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// `(table, key, smallest, largest)` accepted; `extra` is added to the file.
struct Field {
    table: &'static str,
    key: &'static str,
    values: &'static [&'static str],
    extra: &'static str,
    args: &'static [&'static str],
}

const OBJ3: &[&str] = &["objective", "--model", "3", "--json"];
const OBJ1: &[&str] = &["objective", "--model", "1", "--json"];
const ROAD1: &[&str] = &["objective", "--model", "1", "--duty", "road", "--json"];

const fn hem(key: &'static str, values: &'static [&'static str]) -> Field {
    Field {
        table: "hem",
        key,
        values,
        extra: "",
        args: OBJ3,
    }
}

fn fields() -> Vec<Field> {
    let tiny_huge = |t: &'static str, k: &'static str, v: &'static [&'static str]| Field {
        table: t,
        key: k,
        values: v,
        extra: "",
        args: OBJ3,
    };
    vec![
        hem("k_r", &["1e-300", "1e9"]),
        hem("c_r", &["0.0", "1e7"]),
        hem("a_m", &["1e-300", "1.0"]),
        hem("a_p", &["1e-300", "1.0"]),
        hem("a_b", &["0.0"]),
        hem("a_d", &["1e-300", "1.0"]),
        hem("c_1", &["1e-300", "1e-3"]),
        hem("c_2", &["1e-300", "1e-3"]),
        hem("c_b", &["1e-300", "1e-3"]),
        hem("i_i", &["1e-300", "1e12"]),
        hem("r_i", &["0.0", "1e14"]),
        hem("r_i_turb", &["0.0", "1e18"]),
        hem("i_d", &["1e-300", "1e12"]),
        hem("r_d", &["0.0", "1e14"]),
        hem("r_d_turb", &["0.0", "1e18"]),
        hem("i_b", &["1e-300", "1e12"]),
        hem("r_b", &["0.0", "1e14"]),
        hem("r_b_turb", &["0.0", "1e18"]),
        hem("x_dmax", &["1e-300", "0.1"]),
        hem("r_0", &["0.0", "1e16"]),
        hem("x_0", &["1e-300", "0.1"]),
        hem("q_0", &["1e-300", "1.0"]),
        hem("p_0", &["1e-300", "1e9"]),
        hem("x_1", &["1e-300", "0.1"]),
        tiny_huge("single", "mass_kg", &["1e-300", "1e4"]),
        tiny_huge("single", "force_fraction", &["1e-300", "1.0"]),
        tiny_huge("run_up", "rpm_start", &["1e-300", "20000.0"]),
        tiny_huge("run_up", "rpm_end", &["1e-300", "20000.0"]),
        tiny_huge("run_up", "t_settle_s", &["0.0", "3600.0"]),
        tiny_huge("run_up", "t_ramp_s", &["1e-3", "3600.0"]),
        tiny_huge("objective", "sample_rate_hz", &["445.0", "1e7"]),
        tiny_huge("objective", "cutoff_hz", &["1e-300", "900.0"]),
        Field {
            table: "integrator",
            key: "rtol",
            values: &["1e-14", "0.1"],
            extra: "atol_frac = 1e-14\n",
            args: OBJ3,
        },
        tiny_huge("integrator", "atol_frac", &["1e-14", "0.1"]),
        tiny_huge("integrator", "h_max_s", &["1e-300", "0.1"]),
        Field {
            table: "integrator",
            key: "rk4_step_s",
            values: &["1e-9", "1e-2"],
            extra: "method = \"rk4\"\n",
            args: OBJ3,
        },
        Field {
            table: "integrator",
            key: "rtol",
            values: &["1e-14", "0.1"],
            extra: "method = \"dopri5\"\natol_frac = 1e-14\n",
            args: OBJ3,
        },
        Field {
            table: "engine",
            key: "crank_radius_m",
            values: &["1e-300", "0.5"],
            extra: "",
            args: OBJ1,
        },
        Field {
            table: "vehicle.body",
            key: "mass_kg",
            values: &["1e-300", "1e12"],
            extra: "",
            args: OBJ1,
        },
        Field {
            table: "road",
            key: "speed_kmh",
            values: &["1e-300", "250.0"],
            extra: "class = \"E\"\n",
            args: ROAD1,
        },
        Field {
            table: "road",
            key: "coherence",
            values: &["1.0"],
            extra: "",
            args: ROAD1,
        },
        Field {
            table: "road.obstacle",
            key: "height_mm",
            values: &["-150.0", "150.0"],
            extra: "length_m = 0.05\n",
            args: ROAD1,
        },
        Field {
            table: "idle",
            key: "rpm",
            values: &["1e-300", "20000.0"],
            extra: "",
            args: &["objective", "--model", "1", "--duty", "idle", "--json"],
        },
        Field {
            table: "reproduce",
            key: "study_rpm_min",
            values: &["1e-300"],
            extra: "",
            args: &["study", "params", "--quick", "--out", "res"],
        },
        Field {
            table: "reproduce",
            key: "quick_budget",
            values: &["1000000"],
            extra: "",
            args: &["reproduce", "--quick", "--out", "res"],
        },
    ]
}

struct Row {
    setting: String,
    command: String,
    code: i32,
    seconds: f64,
    left: String,
    message: String,
}

fn run(f: &Field, value: &str) -> Row {
    let dir = tempfile::tempdir().unwrap();
    let text = format!("[{}]\n{} = {value}\n{}", f.table, f.key, f.extra);
    std::fs::write(dir.path().join("c.toml"), &text).unwrap();
    let mut args = vec!["--work-limit", "0.0005", "--config", "c.toml"];
    args.extend(f.args);
    let start = Instant::now();
    let mut child = common::spawn(dir.path(), &args);
    let status = common::wait_for(&mut child, Duration::from_secs(90));
    let seconds = start.elapsed().as_secs_f64();
    let out = child.wait_with_output().unwrap();
    let setting = format!(
        "{}.{} = {value}{}",
        f.table,
        f.key,
        if f.extra.is_empty() {
            String::new()
        } else {
            format!(" ({})", f.extra.trim().replace('\n', ", "))
        }
    );
    let status = status.unwrap_or_else(|| panic!("{setting}: killed after {seconds:.0} s"));
    let code = status
        .code()
        .unwrap_or_else(|| panic!("{setting}: ended by a signal ({status})"));
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        (0..=2).contains(&code),
        "{setting}: exit {code}, stderr {err:?}"
    );
    assert!(!err.contains("panicked"), "{setting}: {err}");
    if code == 0 {
        assert!(err.is_empty(), "{setting}: {err}");
        if args.contains(&"objective") {
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            for k in ["objective", "baseline_objective", "improvement_percent"] {
                let x = v[k].as_f64();
                assert!(x.is_some_and(f64::is_finite), "{setting}: {k} = {:?}", v[k]);
            }
        }
    } else {
        assert!(
            err.starts_with("hemopt: ") && err.matches('\n').count() == 1,
            "{setting}: stderr is not one line: {err:?}"
        );
        assert!(out.stdout.is_empty(), "{setting}: stdout on failure");
        if code == 1 {
            assert!(
                err.contains("model No.") && !err.contains("iteration matrix"),
                "{setting}: not in the user's terms: {err}"
            );
        }
    }
    let mut left: Vec<String> = common::names(&common::snapshot(dir.path()))
        .into_iter()
        .filter(|n| n != "c.toml")
        .collect();
    if code != 0 {
        assert!(left.is_empty(), "{setting}: a failure left {left:?}");
    }
    left.retain(|n| !n.contains('/'));
    Row {
        setting,
        command: format!("hemopt {}", f.args.join(" ")),
        code,
        seconds,
        left: if left.is_empty() {
            "nothing".into()
        } else {
            left.join(", ")
        },
        message: err.trim_end().to_string(),
    }
}

const BEGIN: &str = "<!-- extreme-table:begin -->";
const END: &str = "<!-- extreme-table:end -->";

fn doc_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("docs")
        .join("reliability.md")
}

fn cell(s: &str) -> String {
    let s: String = s.chars().take(200).collect();
    s.replace('|', "\\|")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[test]
fn every_extreme_value_in_range_ends_by_itself_in_0_1_or_2() {
    let mut rows = Vec::new();
    for f in fields() {
        for v in f.values {
            rows.push(run(&f, v));
        }
    }
    let mut table = String::from(
        "| # | setting (c.toml) | command | exit | left on disk | stderr |\n|---|---|---|---|---|---|\n",
    );
    for (k, r) in rows.iter().enumerate() {
        table.push_str(&format!(
            "| {} | `{}` | `{}` | {} | {} | {} |\n",
            k + 1,
            cell(&r.setting),
            cell(&r.command),
            r.code,
            cell(&r.left),
            cell(&r.message)
        ));
    }
    let slowest = rows.iter().map(|r| r.seconds).fold(0.0, f64::max);
    eprintln!(
        "{} extreme values: {} exit 0, {} exit 1, {} exit 2; slowest {slowest:.1} s",
        rows.len(),
        rows.iter().filter(|r| r.code == 0).count(),
        rows.iter().filter(|r| r.code == 1).count(),
        rows.iter().filter(|r| r.code == 2).count()
    );
    let generated = format!("{BEGIN}\n{table}{END}");
    let path = doc_path();
    let doc = std::fs::read_to_string(&path).unwrap_or_default();
    let (Some(b), Some(e)) = (doc.find(BEGIN), doc.find(END)) else {
        panic!("{} has no {BEGIN} … {END} section", path.display());
    };
    let current = &doc[b..e + END.len()];
    // Only the exit statuses must agree: messages carry times that vary.
    let codes = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| l.starts_with("| ") && !l.starts_with("| #"))
            .map(|l| l.split(" | ").take(4).collect::<Vec<_>>().join("|"))
            .collect()
    };
    if std::env::var_os("HEMOPT_UPDATE_DOCS").is_some_and(|v| v == "1") {
        if current != generated {
            let updated = format!("{}{generated}{}", &doc[..b], &doc[e + END.len()..]);
            std::fs::write(&path, updated).unwrap();
        }
    } else {
        assert_eq!(
            codes(current),
            codes(&generated),
            "the extreme-value table in {} is out of date: rerun with HEMOPT_UPDATE_DOCS=1",
            path.display()
        );
    }
}
