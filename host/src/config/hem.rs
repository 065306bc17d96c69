//! The `[hem]` table: the mount's parameters, read and written through the core's
//! one list of them ([`HEM_PARAMETERS`]: key, symbol, unit, range, default,
//! meaning, source), and rendered with a comment on every key.

use hemopt_core::hem::{
    hem_parameter, Decoupler, HemParamSpec, HemParams, HemRaw, HEM_PARAMETERS, HEM_VALUES,
};
use hemopt_core::ParamError;
use serde::{Deserialize, Serialize};

use crate::vehicle::config::VEHICLE_RUBBER_KEYS;

/// The decoupler model, as named in the configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum DecouplerKind {
    /// Eqs. (5) and (8).
    Nonlinear,
    /// Disc held at its seat.
    Locked,
    /// Disc floating, linear.
    Free,
}

/// Mount parameters (SI units), seed eqs. (1)–(9): the `[hem]` table. Its keys,
/// units, ranges and defaults are those of the core's one list,
/// [`HEM_PARAMETERS`], plus `bell` and `decoupler`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HemConfig {
    /// The real-valued parameters, in the order of [`HEM_PARAMETERS`].
    values: [f64; HEM_VALUES],
    /// Whether the bell plate is fitted.
    pub bell: bool,
    /// Decoupler model.
    pub decoupler: DecouplerKind,
}

/// Every key of `[hem]`: the parameters of [`HEM_PARAMETERS`], `bell`, `decoupler`.
const HEM_KEYS: [&str; HEM_VALUES + 2] = {
    let mut keys = ["bell"; HEM_VALUES + 2];
    let mut rest: &[HemParamSpec] = &HEM_PARAMETERS;
    let mut slots: &mut [&str] = &mut keys;
    while let ([p, tail @ ..], [slot, more @ ..]) = (rest, slots) {
        *slot = p.name;
        rest = tail;
        slots = more;
    }
    let [.., last] = &mut keys;
    *last = "decoupler";
    keys
};

impl Default for HemConfig {
    fn default() -> Self {
        HemConfig::from_raw(&HemRaw::<f64>::baseline())
    }
}

impl HemConfig {
    /// The configuration of `raw`.
    pub fn from_raw(raw: &HemRaw<f64>) -> Self {
        HemConfig {
            values: raw.values(),
            bell: raw.bell,
            decoupler: match raw.decoupler {
                Decoupler::Nonlinear => DecouplerKind::Nonlinear,
                Decoupler::Locked => DecouplerKind::Locked,
                Decoupler::Free => DecouplerKind::Free,
            },
        }
    }
    /// The value of the parameter named `name` (a key of [`HEM_PARAMETERS`]).
    pub fn get(&self, name: &str) -> Option<f64> {
        let (i, _) = hem_parameter(name)?;
        self.values.get(i).copied()
    }
    /// The value of the parameter named `name`, for changing it; `None` for a name
    /// that is not one of [`HEM_PARAMETERS`].
    pub fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
        let (i, _) = hem_parameter(name)?;
        self.values.get_mut(i)
    }
    /// The raw core parameters.
    pub fn raw(&self) -> HemRaw<f64> {
        let mut raw = HemRaw::<f64>::baseline();
        for (slot, v) in raw.values_mut().into_iter().zip(self.values) {
            *slot = v;
        }
        raw.bell = self.bell;
        raw.decoupler = match self.decoupler {
            DecouplerKind::Nonlinear => Decoupler::Nonlinear,
            DecouplerKind::Locked => Decoupler::Locked,
            DecouplerKind::Free => Decoupler::Free,
        };
        raw
    }
    /// Validated core parameters.
    pub fn params(&self) -> Result<HemParams<f64>, ParamError> {
        HemParams::new(self.raw())
    }
}

impl Serialize for HemConfig {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(HEM_KEYS.len()))?;
        for (p, v) in HEM_PARAMETERS.iter().zip(self.values) {
            m.serialize_entry(p.name, &v)?;
        }
        m.serialize_entry("bell", &self.bell)?;
        m.serialize_entry("decoupler", &self.decoupler)?;
        m.end()
    }
}

impl<'de> Deserialize<'de> for HemConfig {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Keys;
        impl<'de> serde::de::Visitor<'de> for Keys {
            type Value = HemConfig;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of mount parameters")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<HemConfig, A::Error> {
                let mut c = HemConfig::default();
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "bell" => c.bell = map.next_value()?,
                        "decoupler" => c.decoupler = map.next_value()?,
                        name => match c.get_mut(name) {
                            Some(slot) => *slot = map.next_value()?,
                            None => return Err(serde::de::Error::unknown_field(name, &HEM_KEYS)),
                        },
                    }
                }
                Ok(c)
            }
        }
        d.deserialize_map(Keys)
    }
}

/// `x` in engineering notation as TOML reads it back to the same `f64`: the
/// shortest decimal of `x` with its exponent a multiple of three (`20.6e-12`,
/// `512.95e3`, `198.0`, `0.0`).
pub fn engineering(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x:?}");
    }
    // `{:e}` is the shortest round-trip decimal: `d.ddd` and an exponent.
    let sci = format!("{:e}", x.abs());
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let e3 = exp.div_euclid(3) * 3;
    let int_len = (exp - e3 + 1) as usize;
    let mut padded = digits.clone();
    while padded.len() < int_len {
        padded.push('0');
    }
    let (int, frac) = padded.split_at(int_len);
    let frac = if frac.is_empty() { "0" } else { frac };
    let sign = if x < 0.0 { "-" } else { "" };
    if e3 == 0 {
        format!("{sign}{int}.{frac}")
    } else {
        format!("{sign}{int}.{frac}e{e3}")
    }
}

/// The allowed range of `p` as an interval, `(0, 1e9]` or `[0, 1e7]`.
pub fn range_text(p: &HemParamSpec) -> String {
    let open = if p.min_exclusive { "(" } else { "[" };
    format!("{open}{}, {}]", engineering(p.min), engineering(p.max))
}

/// What a key of [`VEHICLE_RUBBER_KEYS`] says of where it applies.
const RUBBER_NOTE: &str = "model No. 3 and dynstiff only: models No. 1 and 2 take their rubber from [[vehicle.powertrain.mounts]]";

/// The `[hem]` parameters as the Markdown table of `docs/parameters.md`: key,
/// symbol, default, unit, allowed range, meaning, source.
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| key | symbol | default | unit | allowed | meaning | source |\n|---|---|---|---|---|---|---|\n",
    );
    for p in &HEM_PARAMETERS {
        let note = if VEHICLE_RUBBER_KEYS.contains(&p.name) {
            format!(" ({RUBBER_NOTE})")
        } else {
            String::new()
        };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {}{note} | {} |\n",
            p.name,
            p.symbol,
            engineering(p.default),
            p.unit,
            range_text(p),
            p.meaning,
            p.source
        ));
    }
    out
}

impl HemConfig {
    /// The `[hem]` table as TOML with a comment above every key: meaning and
    /// symbol, unit, allowed range, source of the default.
    pub fn to_commented_toml(&self) -> String {
        let mut out = String::from("[hem]\n");
        for (p, v) in HEM_PARAMETERS.iter().zip(self.values) {
            let note = if VEHICLE_RUBBER_KEYS.contains(&p.name) {
                format!("\n#   ({RUBBER_NOTE})")
            } else {
                String::new()
            };
            out.push_str(&format!(
                "# {} {} ({}), allowed {}; {}{note}\n{} = {}\n",
                p.meaning,
                p.symbol,
                p.unit,
                range_text(p),
                p.source,
                p.name,
                engineering(v)
            ));
        }
        out.push_str(&format!(
            "# Whether the bell plate is fitted (true or false)\nbell = {}\n",
            self.bell
        ));
        let dec = match self.decoupler {
            DecouplerKind::Nonlinear => "nonlinear",
            DecouplerKind::Locked => "locked",
            DecouplerKind::Free => "free",
        };
        out.push_str(&format!(
            "# Decoupler model: \"nonlinear\" (eqs. (5), (8)), \"locked\" (disc held) or \"free\" (linear)\ndecoupler = \"{dec}\"\n"
        ));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engineering_notation_reads_back_to_the_same_value() {
        for x in [
            2.06e-11, 512.95e3, 198.0, 1.0, 0.5e-3, 5.0e9, 4.0e10, 1.0e-12, 2.5e-5, -3.25e-7,
            123456.789, 1e300, 5e-324, 0.1, 1e-3,
        ] {
            let t = engineering(x);
            let back: f64 = t.parse().unwrap_or(f64::NAN);
            assert_eq!(back.to_bits(), x.to_bits(), "{x} -> {t}");
            let exp = t
                .split_once('e')
                .map_or(0, |(_, e)| e.parse::<i32>().unwrap_or(1));
            assert_eq!(exp % 3, 0, "{t}");
        }
        assert_eq!(engineering(2.06e-11), "20.6e-12");
        assert_eq!(engineering(512.95e3), "512.95e3");
        assert_eq!(engineering(198.0), "198.0");
        assert_eq!(engineering(0.0), "0.0");
    }

    #[test]
    fn the_commented_table_parses_back_to_the_defaults() {
        let d = HemConfig::default();
        let text = d.to_commented_toml();
        #[derive(Deserialize)]
        struct Wrap {
            hem: HemConfig,
        }
        let w: Wrap = toml::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(w.hem, d);
        for p in HEM_PARAMETERS {
            assert!(text.contains(&format!("\n{} = ", p.name)), "{}", p.name);
            assert!(text.contains(p.unit), "{}", p.unit);
        }
    }

    #[test]
    fn docs_parameters_md_lists_the_mount_as_the_code_does() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/parameters.md");
        let (begin, end) = ("<!-- hem-table:begin -->\n", "<!-- hem-table:end -->");
        let doc = std::fs::read_to_string(path).unwrap_or_default();
        let (Some(b), Some(e)) = (doc.find(begin), doc.find(end)) else {
            panic!("{path} has no {begin:?} … {end:?} markers");
        };
        let table = markdown_table();
        let current = doc.get(b + begin.len()..e).unwrap_or("");
        if current != table {
            if std::env::var_os("HEMOPT_UPDATE_DOCS").is_some_and(|v| v == "1") {
                let new = format!(
                    "{}{table}{}",
                    doc.get(..b + begin.len()).unwrap_or(""),
                    doc.get(e..).unwrap_or("")
                );
                std::fs::write(path, new).unwrap_or_else(|err| panic!("{path}: {err}"));
            } else {
                panic!("the [hem] table in {path} is out of date: rerun with HEMOPT_UPDATE_DOCS=1");
            }
        }
    }
}
