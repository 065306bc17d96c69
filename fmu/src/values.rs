//! The values an FMU carries: the mount's parameters (validated as the `[hem]`
//! table is, by [`HemParams::new`]) and the solver's tolerances; the resource
//! file they travel in from `hemopt fmu` to the shared library; and the fluid
//! states' nominal values.
//!
//! The resource file, `resources/hemopt-mount.txt`, is one `key = value` a
//! line (`#` starts a comment): `format`, `layout` ([`crate::vars::LAYOUT`]),
//! `guid`, then every key of the `[hem]` table and of [`SOLVER_PARAMETERS`],
//! each exactly once. Numbers are written as Rust's shortest round-trip
//! decimal, so the library reads back the very values the model description
//! gives as `start`.

use hemopt_core::hem::{
    Decoupler, HemParams, HemRaw, HEM_PARAMETERS, HEM_STATES, HEM_VALUES, HEM_VALUE_NAMES,
};
use hemopt_core::ParamError;

use crate::vars::{layout_hex, DECOUPLER_NAMES, N_SOLVER, SOLVER_PARAMETERS};

/// The name of the resource file in the FMU's `resources/` folder.
pub const RESOURCE_FILE: &str = "hemopt-mount.txt";
/// The value of the resource file's `format` key.
pub const RESOURCE_FORMAT: &str = "hemopt-fmu-resources 1";
/// The stroke (m) whose pressure, flow and disc-travel scales are the fluid
/// states' nominal values ([`HemParams::fluid_atol`]: 1 mm at 50 Hz).
pub const NOMINAL_STROKE_M: f64 = 1e-3;

/// Validated values of one FMU instance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Values {
    hem: HemParams<f64>,
    solver: [f64; N_SOLVER],
}

impl Values {
    /// Validate `raw` exactly as the `[hem]` table is ([`HemParams::new`]) and the
    /// solver's values against [`SOLVER_PARAMETERS`].
    pub fn new(raw: HemRaw<f64>, solver: [f64; N_SOLVER]) -> Result<Self, ParamError> {
        let hem = HemParams::new(raw)?;
        for (p, &v) in SOLVER_PARAMETERS.iter().zip(solver.iter()) {
            ParamError::check(p.name, v, p.min, p.max, true)?;
        }
        Ok(Values { hem, solver })
    }

    /// A validated mount with the solver's default tolerances.
    pub fn with_default_solver(hem: HemParams<f64>) -> Self {
        Values {
            hem,
            solver: SOLVER_PARAMETERS.map(|p| p.default),
        }
    }

    /// The mount.
    pub fn hem(&self) -> &HemParams<f64> {
        &self.hem
    }

    /// The mount's raw values.
    pub fn raw(&self) -> HemRaw<f64> {
        *self.hem.raw()
    }

    /// The solver's values, in the order of [`SOLVER_PARAMETERS`].
    pub fn solver(&self) -> [f64; N_SOLVER] {
        self.solver
    }

    /// The fluid states' nominal values: the scales of [`NOMINAL_STROKE_M`].
    pub fn nominals(&self) -> [f64; HEM_STATES] {
        self.hem.fluid_atol(NOMINAL_STROKE_M, 1.0)
    }
}

/// The enumeration value (1, 2, 3) of a decoupler model.
pub fn decoupler_item(d: Decoupler) -> i32 {
    match d {
        Decoupler::Nonlinear => 1,
        Decoupler::Locked => 2,
        Decoupler::Free => 3,
    }
}

/// The decoupler model of an enumeration value.
pub fn decoupler_of_item(item: i32) -> Option<Decoupler> {
    match item {
        1 => Some(Decoupler::Nonlinear),
        2 => Some(Decoupler::Locked),
        3 => Some(Decoupler::Free),
        _ => None,
    }
}

fn decoupler_name(d: Decoupler) -> &'static str {
    let i = decoupler_item(d) as usize - 1;
    DECOUPLER_NAMES.get(i).copied().unwrap_or("nonlinear")
}

/// The resource file without its `guid` line: what the GUID is made from.
pub fn resource_body(v: &Values) -> String {
    let raw = v.raw();
    let mut s = format!(
        "# The mount of a hemopt FMU, read by its shared library at fmi2Instantiate.\n\
         # Written by `hemopt fmu` with the model description's start values.\n\
         format = {RESOURCE_FORMAT}\nlayout = {}\n",
        layout_hex()
    );
    for (name, value) in HEM_VALUE_NAMES.iter().zip(raw.values()) {
        s.push_str(&format!("{name} = {value:e}\n"));
    }
    s.push_str(&format!("bell = {}\n", raw.bell));
    s.push_str(&format!("decoupler = {}\n", decoupler_name(raw.decoupler)));
    for (p, value) in SOLVER_PARAMETERS.iter().zip(v.solver) {
        s.push_str(&format!("{} = {value:e}\n", p.name));
    }
    s
}

/// The whole resource file.
pub fn resource_text(v: &Values, guid: &str) -> String {
    format!("{}guid = {guid}\n", resource_body(v))
}

/// What a resource file holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Resource {
    /// The values.
    pub values: Values,
    /// The GUID of the model description written with it.
    pub guid: String,
    /// The layout fingerprint it was written for (16 hexadecimal digits).
    pub layout: String,
}

/// Read a resource file; the error says which line or key is wrong.
pub fn parse_resource(text: &str) -> Result<Resource, String> {
    let mut raw = HemRaw::<f64>::baseline();
    let mut solver = [0.0; N_SOLVER];
    let mut seen_hem = [false; HEM_VALUES];
    let mut seen_solver = [false; N_SOLVER];
    let (mut bell, mut decoupler) = (None, None);
    let (mut format, mut layout, mut guid) = (None, None, None);
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let Some((key, value)) = line.split_once('=') else {
            return Err(format!("line {}: not `key = value`", n + 1));
        };
        let (key, value) = (key.trim(), value.trim());
        let number = || {
            value
                .parse::<f64>()
                .map_err(|_| format!("line {}: {key} = {value:?} is not a number", n + 1))
        };
        let twice = || format!("line {}: {key} given twice", n + 1);
        match key {
            "format" => format = Some(value.to_string()),
            "layout" => layout = Some(value.to_string()),
            "guid" => guid = Some(value.to_string()),
            "bell" => {
                if bell.is_some() {
                    return Err(twice());
                }
                bell = Some(match value {
                    "true" => true,
                    "false" => false,
                    _ => return Err(format!("line {}: bell = {value:?}: true or false", n + 1)),
                });
            }
            "decoupler" => {
                if decoupler.is_some() {
                    return Err(twice());
                }
                let i = DECOUPLER_NAMES.iter().position(|&d| d == value);
                decoupler = Some(i.and_then(|i| decoupler_of_item(i as i32 + 1)).ok_or_else(
                    || {
                        format!(
                            "line {}: decoupler = {value:?}: one of {}",
                            n + 1,
                            DECOUPLER_NAMES.join(", ")
                        )
                    },
                )?);
            }
            _ => {
                if let Some(i) = HEM_VALUE_NAMES.iter().position(|&k| k == key) {
                    let (Some(seen), Some(slot)) =
                        (seen_hem.get_mut(i), raw.values_mut().into_iter().nth(i))
                    else {
                        return Err(format!("line {}: {key}", n + 1));
                    };
                    if *seen {
                        return Err(twice());
                    }
                    *seen = true;
                    *slot = number()?;
                } else if let Some(i) = SOLVER_PARAMETERS.iter().position(|p| p.name == key) {
                    let (Some(seen), Some(slot)) = (seen_solver.get_mut(i), solver.get_mut(i))
                    else {
                        return Err(format!("line {}: {key}", n + 1));
                    };
                    if *seen {
                        return Err(twice());
                    }
                    *seen = true;
                    *slot = number()?;
                } else {
                    return Err(format!("line {}: unknown key {key}", n + 1));
                }
            }
        }
    }
    if format.as_deref() != Some(RESOURCE_FORMAT) {
        return Err(format!(
            "format is {:?}, not {RESOURCE_FORMAT:?}",
            format.unwrap_or_default()
        ));
    }
    let missing = HEM_PARAMETERS
        .iter()
        .zip(seen_hem)
        .filter(|(_, s)| !s)
        .map(|(p, _)| p.name)
        .chain(
            SOLVER_PARAMETERS
                .iter()
                .zip(seen_solver)
                .filter(|(_, s)| !s)
                .map(|(p, _)| p.name),
        )
        .chain(bell.is_none().then_some("bell"))
        .chain(decoupler.is_none().then_some("decoupler"))
        .chain(layout.is_none().then_some("layout"))
        .chain(guid.is_none().then_some("guid"))
        .collect::<Vec<_>>();
    if !missing.is_empty() {
        return Err(format!("missing {}", missing.join(", ")));
    }
    raw.bell = bell.unwrap_or(true);
    raw.decoupler = decoupler.unwrap_or(Decoupler::Nonlinear);
    let values = Values::new(raw, solver).map_err(|e| e.to_string())?;
    Ok(Resource {
        values,
        guid: guid.unwrap_or_default(),
        layout: layout.unwrap_or_default(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Values {
        let mut raw = HemRaw::<f64>::baseline();
        raw.k_r = 620.0e3;
        raw.c_1 = 2.06e-11 * 1.1;
        raw.decoupler = Decoupler::Free;
        Values::new(raw, [3e-7, 2e-8]).unwrap()
    }

    #[test]
    fn the_resource_file_reads_back_to_the_same_values() {
        let v = sample();
        let text = resource_text(&v, "{abc}");
        let r = parse_resource(&text).unwrap();
        assert_eq!(r.values, v);
        assert_eq!(r.guid, "{abc}");
        assert_eq!(r.layout, layout_hex());
        for (a, b) in r.values.raw().values().iter().zip(v.raw().values()) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
    }

    #[test]
    fn a_bad_resource_file_is_refused_with_the_reason() {
        let text = resource_text(&sample(), "{abc}");
        let no_k_r: String = text
            .lines()
            .filter(|l| !l.starts_with("k_r"))
            .map(|l| format!("{l}\n"))
            .collect();
        assert!(parse_resource(&no_k_r).unwrap_err().contains("missing k_r"));
        let twice = format!("{text}k_r = 1e5\n");
        assert!(parse_resource(&twice)
            .unwrap_err()
            .contains("k_r given twice"));
        let negative = text.replace("c_1 = ", "c_1 = -");
        assert!(parse_resource(&negative).unwrap_err().contains("hem.c_1"));
        let unknown = format!("{text}k_x = 1\n");
        assert!(parse_resource(&unknown)
            .unwrap_err()
            .contains("unknown key k_x"));
        let other = text.replace(RESOURCE_FORMAT, "hemopt-fmu-resources 0");
        assert!(parse_resource(&other).unwrap_err().contains("format"));
        assert!(parse_resource("").is_err());
    }

    #[test]
    fn nominal_values_are_the_scales_of_a_millimetre_stroke() {
        let v = sample();
        let n = v.nominals();
        let raw = v.raw();
        // pressure A_p·x/C_1, flow A_p·x·2π·50 Hz, disc travel X_d-max
        assert!((n[1] - raw.a_p * 1e-3 / raw.c_1).abs() <= 1e-12 * n[1]);
        assert!((n[4] - raw.a_p * 1e-3 * 2.0 * std::f64::consts::PI * 50.0).abs() <= 1e-12 * n[4]);
        assert_eq!(n[6], raw.x_dmax);
    }
}
