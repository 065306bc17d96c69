//! The model description, `modelDescription.xml` (FMI 2.0), written from the
//! variable table ([`crate::vars`]), the core's parameter list and the values
//! the FMU is made with: every variable with its unit, range and start value;
//! the units with their SI base units; `ModelStructure` from the partials of
//! [`crate::model::dependencies`].

use hemopt_core::hem::{HEM_PARAMETERS, HEM_STATES};
use hemopt_core::ParamError;

use crate::model::{dependencies, N_KNOWN};
use crate::values::{decoupler_item, Values};
use crate::vars::{
    Var, DECOUPLER_DESCRIPTIONS, DECOUPLER_NAMES, DERIVATIVE_UNITS, FORCE_DESCRIPTIONS,
    SOLVER_PARAMETERS, STATE_DESCRIPTIONS, STATE_UNITS, VARIABLES,
};

/// The `modelIdentifier`: the shared library is `binaries/<platform>/hemopt_mount.so`.
pub const MODEL_IDENTIFIER: &str = "hemopt_mount";

/// `s` with the five XML special characters escaped.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A unit of the core's list in FMI's (Modelica's) spelling: `N·s/m⁵` →
/// `N.s/m5`, `m²` → `m2`.
pub fn fmi_unit(unit: &str) -> String {
    unit.chars()
        .map(|c| match c {
            '·' => '.',
            '²' => '2',
            '³' => '3',
            '⁴' => '4',
            '⁵' => '5',
            '⁶' => '6',
            '⁷' => '7',
            '⁸' => '8',
            '⁹' => '9',
            c => c,
        })
        .collect()
}

/// Exponents of kg, m, s.
type Base = [i32; 3];

fn symbol_base(sym: &str) -> Option<Base> {
    Some(match sym {
        "kg" => [1, 0, 0],
        "m" => [0, 1, 0],
        "s" => [0, 0, 1],
        "N" => [1, 1, -2],
        "Pa" => [1, -1, -2],
        _ => return None,
    })
}

/// The SI base units of an FMI unit name made of `kg`, `m`, `s`, `N`, `Pa`
/// with digit exponents, `.` and one `/` (`None` for anything else).
pub fn base_unit(unit: &str) -> Option<Base> {
    let (num, den) = match unit.split_once('/') {
        Some((n, d)) => (n, Some(d)),
        None => (unit, None),
    };
    let mut total = [0; 3];
    for (part, sign) in [(Some(num), 1), (den, -1)] {
        let Some(part) = part else { continue };
        for factor in part.split('.') {
            let digits = factor.trim_start_matches(|c: char| c.is_ascii_alphabetic());
            let sym = factor.get(..factor.len() - digits.len())?;
            let exp: i32 = if digits.is_empty() {
                1
            } else {
                digits.parse().ok()?
            };
            let b = symbol_base(sym)?;
            for (t, e) in total.iter_mut().zip(b) {
                *t += sign * exp * e;
            }
        }
    }
    Some(total)
}

/// Every unit the variables use, each once, in order of appearance.
fn units() -> Vec<String> {
    let mut all: Vec<String> = vec!["m".into(), "m/s".into(), "N".into()];
    all.extend(STATE_UNITS.iter().map(|u| u.to_string()));
    all.extend(DERIVATIVE_UNITS.iter().map(|u| u.to_string()));
    all.extend(HEM_PARAMETERS.iter().map(|p| fmi_unit(p.unit)));
    let mut seen = Vec::new();
    for u in all {
        if !seen.contains(&u) {
            seen.push(u);
        }
    }
    seen
}

fn unit_of(var: Var) -> Option<String> {
    match var {
        Var::Input(0) => Some("m".into()),
        Var::Input(_) => Some("m/s".into()),
        Var::Force(_) => Some("N".into()),
        Var::State(i) => STATE_UNITS.get(i).map(|u| u.to_string()),
        Var::Derivative(i) => DERIVATIVE_UNITS.get(i).map(|u| u.to_string()),
        Var::Hem(i) => HEM_PARAMETERS.get(i).map(|p| fmi_unit(p.unit)),
        Var::Solver(_) | Var::Bell | Var::Decoupler => None,
    }
}

/// The allowed range as the core's messages write it: `(0, 1e9]`.
fn range_text(min: f64, max: f64, min_exclusive: bool) -> String {
    ParamError {
        field: "",
        value: 0.0,
        min,
        max,
        min_exclusive,
    }
    .allowed()
    .to_string()
}

/// One `ScalarVariable` element.
fn scalar(var: Var, values: &Values, nominals: &[f64; HEM_STATES]) -> String {
    let raw = values.raw();
    let name = esc(var.name());
    let vr = var.vr();
    let unit = unit_of(var)
        .map(|u| format!(" unit=\"{}\"", esc(&u)))
        .unwrap_or_default();
    let (attrs, description, element) = match var {
        Var::Input(i) => (
            "causality=\"input\" variability=\"continuous\"",
            if i == 0 {
                "Compression of the mount: displacement of its upper end into the mount (base fixed)".to_string()
            } else {
                "Rate of compression, the time derivative of x".to_string()
            },
            format!("<Real start=\"0\"{unit}/>"),
        ),
        Var::Force(i) => (
            "causality=\"output\" variability=\"continuous\" initial=\"calculated\"",
            FORCE_DESCRIPTIONS.get(i).copied().unwrap_or("").to_string(),
            format!("<Real{unit}/>"),
        ),
        Var::State(i) => (
            "causality=\"output\" variability=\"continuous\" initial=\"exact\"",
            format!(
                "{} (a continuous state)",
                STATE_DESCRIPTIONS.get(i).copied().unwrap_or("")
            ),
            format!(
                "<Real start=\"0\"{unit} nominal=\"{:e}\"/>",
                nominals.get(i).copied().unwrap_or(1.0)
            ),
        ),
        Var::Derivative(i) => (
            "causality=\"local\" variability=\"continuous\" initial=\"calculated\"",
            format!(
                "Time derivative of {}",
                STATE_DESCRIPTIONS.get(i).copied().unwrap_or("")
            ),
            format!(
                "<Real{unit} derivative=\"{}\"/>",
                Var::State(i).position() + 1
            ),
        ),
        Var::Hem(i) => {
            let p = HEM_PARAMETERS.get(i).copied().unwrap_or(HEM_PARAMETERS[0]);
            let start = raw.values().get(i).copied().unwrap_or(p.default);
            (
                "causality=\"parameter\" variability=\"fixed\" initial=\"exact\"",
                format!(
                    "{} {}, allowed {} (the [hem] key {})",
                    p.meaning,
                    p.symbol,
                    range_text(p.min, p.max, p.min_exclusive),
                    p.name
                ),
                format!(
                    "<Real start=\"{start:e}\"{unit} min=\"{:e}\" max=\"{:e}\"/>",
                    p.min, p.max
                ),
            )
        }
        Var::Solver(i) => {
            let p = SOLVER_PARAMETERS
                .get(i)
                .copied()
                .unwrap_or(SOLVER_PARAMETERS[0]);
            let start = values.solver().get(i).copied().unwrap_or(p.default);
            (
                "causality=\"parameter\" variability=\"fixed\" initial=\"exact\"",
                format!(
                    "{}, allowed {}",
                    p.description,
                    range_text(p.min, p.max, true)
                ),
                format!(
                    "<Real start=\"{start:e}\" min=\"{:e}\" max=\"{:e}\"/>",
                    p.min, p.max
                ),
            )
        }
        Var::Bell => (
            "causality=\"parameter\" variability=\"fixed\" initial=\"exact\"",
            "Whether the bell plate is fitted (the [hem] key bell)".to_string(),
            format!("<Boolean start=\"{}\"/>", raw.bell),
        ),
        Var::Decoupler => (
            "causality=\"parameter\" variability=\"fixed\" initial=\"exact\"",
            "Decoupler model (the [hem] key decoupler)".to_string(),
            format!(
                "<Enumeration declaredType=\"Decoupler\" start=\"{}\"/>",
                decoupler_item(raw.decoupler)
            ),
        ),
    };
    format!(
        "    <ScalarVariable name=\"{name}\" valueReference=\"{vr}\" {attrs} description=\"{}\">\n      {element}\n    </ScalarVariable>\n",
        esc(&description)
    )
}

/// The index (1-based, in `ModelVariables`) of each known `(x, v, s)`.
fn known_indices() -> [usize; N_KNOWN] {
    let mut out = [0; N_KNOWN];
    for (k, o) in out.iter_mut().enumerate() {
        let var = if k < 2 {
            Var::Input(k)
        } else {
            Var::State(k - 2)
        };
        *o = var.position() + 1;
    }
    out
}

fn unknown(var: Var) -> String {
    let known = known_indices();
    let deps: Vec<String> = dependencies(var)
        .into_iter()
        .filter_map(|k| known.get(k).map(|i| i.to_string()))
        .collect();
    format!(
        "      <Unknown index=\"{}\" dependencies=\"{}\"/>\n",
        var.position() + 1,
        deps.join(" ")
    )
}

/// The whole `modelDescription.xml` for `values`, with `guid` and the name of
/// the tool that wrote it.
pub fn model_description(values: &Values, guid: &str, generation_tool: &str) -> String {
    let nominals = values.nominals();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&format!(
        "<fmiModelDescription\n  fmiVersion=\"2.0\"\n  modelName=\"hemopt mount\"\n  guid=\"{}\"\n  description=\"{}\"\n  generationTool=\"{}\"\n  variableNamingConvention=\"structured\"\n  numberOfEventIndicators=\"0\">\n\n",
        esc(guid),
        esc("A hydraulic engine mount with inertia track, decoupler and bell plate (hemopt): inputs the compression x and its rate v, outputs the forces on both ends"),
        esc(generation_tool)
    ));
    let caps = "canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"true\" canNotUseMemoryManagementFunctions=\"true\"";
    x.push_str(&format!(
        "  <ModelExchange modelIdentifier=\"{MODEL_IDENTIFIER}\" completedIntegratorStepNotNeeded=\"true\" {caps}/>\n\n"
    ));
    x.push_str(&format!(
        "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"true\" maxOutputDerivativeOrder=\"1\" {caps}/>\n\n"
    ));
    x.push_str("  <UnitDefinitions>\n");
    for u in units() {
        match base_unit(&u) {
            Some([kg, m, s]) => {
                let mut attrs = String::new();
                for (name, e) in [("kg", kg), ("m", m), ("s", s)] {
                    if e != 0 {
                        attrs.push_str(&format!(" {name}=\"{e}\""));
                    }
                }
                x.push_str(&format!(
                    "    <Unit name=\"{}\">\n      <BaseUnit{attrs}/>\n    </Unit>\n",
                    esc(&u)
                ));
            }
            None => x.push_str(&format!("    <Unit name=\"{}\"/>\n", esc(&u))),
        }
    }
    x.push_str("  </UnitDefinitions>\n\n  <TypeDefinitions>\n    <SimpleType name=\"Decoupler\">\n      <Enumeration>\n");
    for (i, (name, what)) in DECOUPLER_NAMES
        .iter()
        .zip(DECOUPLER_DESCRIPTIONS)
        .enumerate()
    {
        x.push_str(&format!(
            "        <Item name=\"{name}\" value=\"{}\" description=\"{}\"/>\n",
            i + 1,
            esc(what)
        ));
    }
    x.push_str("      </Enumeration>\n    </SimpleType>\n  </TypeDefinitions>\n\n");
    x.push_str("  <LogCategories>\n    <Category name=\"logStatusError\" description=\"Errors: always given to the logger\"/>\n  </LogCategories>\n\n");
    x.push_str("  <DefaultExperiment startTime=\"0\" stopTime=\"1\" tolerance=\"1e-6\" stepSize=\"1e-4\"/>\n\n");
    x.push_str("  <ModelVariables>\n");
    for var in VARIABLES {
        x.push_str(&scalar(var, values, &nominals));
    }
    x.push_str("  </ModelVariables>\n\n  <ModelStructure>\n    <Outputs>\n");
    for var in VARIABLES {
        if matches!(var, Var::Force(_) | Var::State(_)) {
            x.push_str(&unknown(var));
        }
    }
    x.push_str("    </Outputs>\n    <Derivatives>\n");
    for var in VARIABLES {
        if matches!(var, Var::Derivative(_)) {
            x.push_str(&unknown(var));
        }
    }
    x.push_str("    </Derivatives>\n    <InitialUnknowns>\n");
    // The outputs and derivatives computed at initialization (the states are
    // exact: known then); without `dependencies`, each may depend on every known.
    for var in VARIABLES {
        if matches!(var, Var::Force(_) | Var::Derivative(_)) {
            x.push_str(&format!(
                "      <Unknown index=\"{}\"/>\n",
                var.position() + 1
            ));
        }
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n\n</fmiModelDescription>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use hemopt_core::hem::HemRaw;

    #[test]
    fn every_unit_has_its_si_base() {
        for u in units() {
            assert!(base_unit(&u).is_some(), "{u}");
        }
        assert_eq!(base_unit("N.s/m5"), Some([1, -4, -1]));
        assert_eq!(base_unit("m5/N"), Some([-1, 4, 2]));
        assert_eq!(base_unit("Pa/s"), Some([1, -1, -3]));
        assert_eq!(base_unit("N.s2/m8"), Some([1, -7, 0]));
        assert_eq!(base_unit("furlong"), None);
        assert_eq!(fmi_unit("N·s²/m⁸"), "N.s2/m8");
    }

    #[test]
    fn the_description_carries_the_configured_values_as_start() {
        let mut raw = HemRaw::<f64>::baseline();
        raw.k_r = 6.2e5;
        raw.bell = false;
        let v = Values::new(raw, [2e-6, 1e-7]).unwrap();
        let xml = model_description(&v, "{g}", "hemopt test");
        assert!(xml.contains("name=\"k_r\" valueReference=\"100\""));
        assert!(xml.contains("<Real start=\"6.2e5\" unit=\"N/m\" min=\"0e0\" max=\"1e9\"/>"));
        assert!(xml.contains("<Boolean start=\"false\"/>"));
        assert!(xml.contains("<Real start=\"2e-6\" min=\"0e0\" max=\"1e-1\"/>"));
        assert!(xml.contains("allowed (0, 0.001]"), "c_1's range in words");
        // every variable once
        for var in VARIABLES {
            let tag = format!("name=\"{}\"", esc(var.name()));
            assert_eq!(xml.matches(&tag).count(), 1, "{tag}");
        }
    }
}
