//! Properties of the configuration: random edits of `hemopt config
//! --print-default` within the allowed ranges are accepted and read back exactly;
//! one edit outside its range (beyond either end, zero where the range is open,
//! NaN, ±∞, a negative count) is refused with a one-line message that names the
//! field, and exit status 2.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use hemopt::config::Config;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use toml::Value;

fn config(cases: u32, seed: u64) -> ProptestConfig {
    // PROPTEST_CASES and PROPTEST_RNG_SEED override the defaults here.
    let d = ProptestConfig::default();
    ProptestConfig {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            d.cases
        } else {
            cases
        },
        failure_persistence: None,
        rng_seed: match d.rng_seed {
            RngSeed::Random => RngSeed::Fixed(seed),
            s => s,
        },
        ..d
    }
}

/// A field that can be edited on its own: `[table] key`, its range and whether
/// the lower end is excluded; `int` for counts.
#[derive(Debug, Clone, Copy)]
struct Field {
    table: &'static str,
    key: &'static str,
    lo: f64,
    hi: f64,
    lo_open: bool,
    int: bool,
}

const fn f(table: &'static str, key: &'static str, lo: f64, hi: f64, lo_open: bool) -> Field {
    Field {
        table,
        key,
        lo,
        hi,
        lo_open,
        int: false,
    }
}

const fn n(table: &'static str, key: &'static str, lo: f64, hi: f64) -> Field {
    Field {
        table,
        key,
        lo,
        hi,
        lo_open: false,
        int: true,
    }
}

/// The allowed ranges (`Config::validate`, `HemParams::new`). Fields whose range
/// depends on another field (the areas, the run-up's total length, the cut-off
/// against the sample rate) are held to a part of their range that is valid
/// whatever the other fields are.
const FIELDS: &[Field] = &[
    f("hem", "k_r", 0.0, 1e9, true),
    f("hem", "c_r", 0.0, 1e7, false),
    f("hem", "c_1", 0.0, 1e-3, true),
    f("hem", "c_2", 0.0, 1e-3, true),
    f("hem", "c_b", 0.0, 1e-3, true),
    f("hem", "i_i", 0.0, 1e12, true),
    f("hem", "r_i", 0.0, 1e14, false),
    f("hem", "r_i_turb", 0.0, 1e18, false),
    f("hem", "i_d", 0.0, 1e12, true),
    f("hem", "r_d", 0.0, 1e14, false),
    f("hem", "r_d_turb", 0.0, 1e18, false),
    f("hem", "i_b", 0.0, 1e12, true),
    f("hem", "r_b", 0.0, 1e14, false),
    f("hem", "r_b_turb", 0.0, 1e18, false),
    f("hem", "x_dmax", 0.0, 0.1, true),
    f("hem", "r_0", 0.0, 1e16, false),
    f("hem", "x_0", 0.0, 0.1, true),
    f("hem", "q_0", 0.0, 1.0, true),
    f("hem", "p_0", 0.0, 1e9, true),
    f("hem", "x_1", 0.0, 0.1, true),
    f("single", "mass_kg", 0.0, 1e4, true),
    f("single", "force_fraction", 0.0, 1.0, true),
    f("run_up", "rpm_start", 0.0, 20_000.0, true),
    f("run_up", "rpm_end", 0.0, 20_000.0, true),
    f("integrator", "rtol", 1e-14, 0.1, false),
    f("integrator", "atol_frac", 1e-14, 0.1, false),
    f("integrator", "h_max_s", 0.0, 0.1, true),
    f("integrator", "rk4_step_s", 1e-9, 1e-2, false),
    n("reproduce", "budget", 1.0, 1e6),
    n("reproduce", "quick_budget", 1.0, 1e6),
    n("reproduce", "study_points", 1.0, 1000.0),
    n("reproduce", "steady_revolutions", 1.0, 1000.0),
    n("reproduce", "local_points", 0.0, 7.0),
    f("reproduce", "steady_tol", 0.0, 0.5, true),
    f("reproduce", "steady_t_max_s", 0.0, 600.0, true),
    f("reproduce", "fig4_bin_rpm", 1.0, 5000.0, false),
];

/// A value inside the field's range: either end (when allowed) or a
/// log-uniform draw.
fn inside(field: Field, u: f64, pick: u8) -> Value {
    if field.int {
        let (lo, hi) = (field.lo as i64, field.hi as i64);
        let v = match pick % 4 {
            0 => lo,
            1 => hi,
            _ => lo + ((hi - lo + 1) as f64 * u) as i64,
        };
        return Value::Integer(v.min(hi));
    }
    let v = match pick % 5 {
        0 if !field.lo_open => field.lo,
        1 => field.hi,
        _ => {
            // Log-uniform over up to 12 decades below the top.
            let bottom = if field.lo > 0.0 {
                field.lo
            } else {
                field.hi * 1e-12
            };
            (bottom.ln() + (field.hi.ln() - bottom.ln()) * u)
                .exp()
                .min(field.hi)
                .max(bottom)
        }
    };
    Value::Float(v)
}

/// A value outside the field's range.
fn outside(field: Field, u: f64, pick: u8) -> Value {
    if field.int {
        return Value::Integer(match pick % 3 {
            0 => field.hi as i64 + 1 + (u * 1e6) as i64,
            1 => -1 - (u * 100.0) as i64,
            _ if field.lo >= 1.0 => field.lo as i64 - 1,
            _ => field.hi as i64 + 1,
        });
    }
    Value::Float(match pick % 6 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => field.hi * (1.0 + 1e-9 + 10.0 * u),
        4 if field.lo_open => field.lo,
        _ => field.lo - (field.lo.abs().max(1.0)) * (1e-9 + u),
    })
}

fn edited(edits: &[(Field, Value)]) -> String {
    let mut doc: toml::Table = toml::from_str(&Config::default().to_toml()).unwrap();
    for (field, v) in edits {
        let t = doc
            .get_mut(field.table)
            .and_then(Value::as_table_mut)
            .unwrap_or_else(|| panic!("no table [{}]", field.table));
        assert!(
            t.contains_key(field.key),
            "no key {}.{}",
            field.table,
            field.key
        );
        t.insert(field.key.to_string(), v.clone());
    }
    toml::to_string(&doc).unwrap()
}

/// The value of `table.key` in a configuration, as TOML.
fn read_back(cfg: &Config, field: Field) -> Value {
    let doc: toml::Table = toml::from_str(&cfg.to_toml()).unwrap();
    doc[field.table][field.key].clone()
}

fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Float(x), Value::Float(y)) => x.to_bits() == y.to_bits(),
        (Value::Float(x), Value::Integer(y)) | (Value::Integer(y), Value::Float(x)) => {
            *x == *y as f64
        }
        _ => a == b,
    }
}

fn edit() -> impl Strategy<Value = (usize, f64, u8)> {
    (0..FIELDS.len(), 0.0f64..1.0, any::<u8>())
}

proptest! {
    #![proptest_config(config(256, 0xc0f))]

    #[test]
    fn edits_within_the_ranges_are_accepted_and_read_back_exactly(
        edits in prop::collection::vec(edit(), 1..6),
    ) {
        let mut chosen: Vec<(Field, Value)> = Vec::new();
        for (i, u, pick) in edits {
            let field = FIELDS[i];
            if chosen.iter().any(|(g, _)| g.table == field.table && g.key == field.key) {
                continue;
            }
            chosen.push((field, inside(field, u, pick)));
        }
        let text = edited(&chosen);
        let cfg = Config::from_toml(&text);
        prop_assert!(cfg.is_ok(), "{chosen:?} refused: {}", cfg.unwrap_err());
        let cfg = cfg.unwrap();
        for (field, v) in &chosen {
            let got = read_back(&cfg, *field);
            prop_assert!(same(&got, v), "{}.{}: wrote {v}, read {got}", field.table, field.key);
        }
        // And the edited configuration prints and parses back to itself.
        prop_assert_eq!(Config::from_toml(&cfg.to_toml()).unwrap(), cfg);
    }

    #[test]
    fn an_edit_outside_its_range_is_refused_naming_the_field(
        good in prop::collection::vec(edit(), 0..4),
        bad in edit(),
    ) {
        let field = FIELDS[bad.0];
        let mut chosen: Vec<(Field, Value)> = Vec::new();
        for (i, u, pick) in good {
            let g = FIELDS[i];
            if (g.table, g.key) == (field.table, field.key)
                || chosen.iter().any(|(h, _)| (h.table, h.key) == (g.table, g.key))
            {
                continue;
            }
            chosen.push((g, inside(g, u, pick)));
        }
        let v = outside(field, bad.1, bad.2);
        chosen.push((field, v.clone()));
        let text = edited(&chosen);
        match Config::from_toml(&text) {
            Ok(_) => prop_assert!(false, "{}.{} = {v} accepted", field.table, field.key),
            Err(e) => {
                let msg = e.to_string();
                let name = format!("{}.{}", field.table, field.key);
                prop_assert!(msg.contains(&name), "{name} = {v}: message does not name it: {msg}");
                prop_assert!(!msg.contains('\n'), "{name} = {v}: not one line: {msg}");
                prop_assert_eq!(e.exit_code(), 2);
            }
        }
    }
}
