//! The `[design]` table: which of the mount's parameters are design variables,
//! each with its bounds as ratios to the configured value, validated into a
//! [`DesignSpace`]; a design of that space is a [`DesignPoint`].
//!
//! The default is the paper's: K_r, C_1, I_i, R_i, C_b, each in `[0.5, 2]`. The
//! order of `variables` is the order of `--ratios` and of every ratio array.

use std::collections::BTreeMap;

use hemopt_core::hem::{
    hem_parameter, Design, HemParamSpec, DESIGN_INDICES, HEM_PARAMETERS, RATIO_MAX, RATIO_MIN,
};
use serde::{Deserialize, Serialize};

use super::HemConfig;
use crate::error::{bound, HemoptError};

/// The most design variables a search takes (`crate::search`).
pub const MAX_VARIABLES: usize = crate::search::MAX_VARIABLES;

/// The widest ratio bounds allowed: `(0, MAX_RATIO]`.
pub const MAX_RATIO: f64 = 100.0;

/// The `[design]` table as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct DesignConfig {
    /// `[hem]` keys of the design variables, in the order of every ratio array.
    pub variables: Vec<String>,
    /// Bounds `[lower, upper]` on the ratio of a variable (default `[0.5, 2]`).
    #[serde(deserialize_with = "crate::exact::map_of_arrays")]
    pub bounds: BTreeMap<String, [f64; 2]>,
}

impl Default for DesignConfig {
    fn default() -> Self {
        DesignConfig {
            variables: DESIGN_INDICES
                .iter()
                .filter_map(|&i| HEM_PARAMETERS.get(i))
                .map(|p| p.name.to_string())
                .collect(),
            bounds: BTreeMap::new(),
        }
    }
}

/// One design variable: a mount parameter and the bounds of its ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// Index in [`HEM_PARAMETERS`].
    pub index: usize,
    /// The parameter.
    pub spec: &'static HemParamSpec,
    /// Smallest ratio.
    pub lower: f64,
    /// Largest ratio.
    pub upper: f64,
}

/// The validated design variables.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSpace {
    vars: Vec<Variable>,
}

/// A design: a ratio on each variable of its space, in the space's order.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignPoint {
    pairs: Vec<(usize, f64)>,
}

fn input(field: impl Into<String>, message: impl Into<String>) -> HemoptError {
    HemoptError::Input {
        field: field.into(),
        message: message.into(),
    }
}

impl DesignConfig {
    /// Validate: 1 to [`MAX_VARIABLES`] known, distinct keys; bounds
    /// `0 < lower < upper ≤ 100`, only for variables. Whether the mount can be
    /// searched over the whole box is [`DesignSpace::check_box`].
    pub fn space(&self) -> Result<DesignSpace, HemoptError> {
        let n = self.variables.len();
        if n == 0 || n > MAX_VARIABLES {
            return Err(input(
                "design.variables",
                format!("{n} variables: allowed 1 to {MAX_VARIABLES} keys of [hem]"),
            ));
        }
        let mut vars: Vec<Variable> = Vec::with_capacity(n);
        for name in &self.variables {
            let Some((index, spec)) = hem_parameter(name) else {
                let keys: Vec<&str> = HEM_PARAMETERS.iter().map(|p| p.name).collect();
                return Err(input(
                    "design.variables",
                    format!(
                        "`{name}` is not a key of [hem]; allowed: {}",
                        keys.join(", ")
                    ),
                ));
            };
            if vars.iter().any(|v| v.index == index) {
                return Err(input(
                    "design.variables",
                    format!("`{name}` is given twice: name each variable once"),
                ));
            }
            let [lower, upper] = self
                .bounds
                .get(name)
                .copied()
                .unwrap_or([RATIO_MIN, RATIO_MAX]);
            let field = format!("design.bounds.{name}");
            if !(lower.is_finite()
                && upper.is_finite()
                && lower > 0.0
                && lower < upper
                && upper <= MAX_RATIO)
            {
                return Err(input(
                    field,
                    format!(
                        "[{}, {}] is not a bound: allowed 0 < lower < upper ≤ {}",
                        bound(lower),
                        bound(upper),
                        bound(MAX_RATIO)
                    ),
                ));
            }
            vars.push(Variable {
                index,
                spec,
                lower,
                upper,
            });
        }
        if let Some(k) = self.bounds.keys().find(|k| !self.variables.contains(k)) {
            return Err(input(
                format!("design.bounds.{k}"),
                format!(
                    "`{k}` is not a design variable; the variables are {}",
                    self.variables.join(", ")
                ),
            ));
        }
        Ok(DesignSpace { vars })
    }
}

impl DesignConfig {
    /// The `[design]` table as TOML with a comment on every key.
    pub fn to_commented_toml(&self) -> String {
        let quoted: Vec<String> = self.variables.iter().map(|v| format!("{v:?}")).collect();
        let mut out = format!(
            "[design]\n# The design variables: 1 to {MAX_VARIABLES} keys of [hem], in the order of --ratios and of every ratio array\nvariables = [{}]\n\n# Bounds [lower, upper] on a variable's ratio to its [hem] value, 0 < lower < upper <= {} (default [{}, {}])\n[design.bounds]\n",
            quoted.join(", "),
            bound(MAX_RATIO),
            bound(RATIO_MIN),
            bound(RATIO_MAX)
        );
        for (k, [lo, hi]) in &self.bounds {
            out.push_str(&format!("{k} = [{lo:?}, {hi:?}]\n"));
        }
        out
    }
}

impl DesignSpace {
    /// Refuse a box the mount `hem` cannot be searched over: a variable whose
    /// value is 0 (no ratio changes it), or a bound that takes a parameter out
    /// of its allowed range. A search (`optimize`, `reproduce`) asks this; one
    /// design is checked by itself when it is applied.
    pub fn check_box(&self, hem: &HemConfig) -> Result<(), HemoptError> {
        for v in &self.vars {
            let spec = v.spec;
            let value = hem.get(spec.name).unwrap_or(0.0);
            if value == 0.0 {
                return Err(input(
                    "design.variables",
                    format!(
                        "{} = 0: a ratio cannot change it; give it a value first or choose another variable",
                        spec.path
                    ),
                ));
            }
            for (end, r) in [("lower", v.lower), ("upper", v.upper)] {
                if spec.check(value * r).is_err() {
                    return Err(input(
                        format!("design.bounds.{}", spec.name),
                        format!(
                            "the {end} ratio {} puts {} at {} {}, outside its allowed range {}; narrow the bound or change {}",
                            bound(r),
                            spec.path,
                            bound(value * r),
                            spec.unit,
                            super::hem::range_text(spec),
                            spec.path
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The paper's space: K_r, C_1, I_i, R_i, C_b, each in `[0.5, 2]`.
    pub fn paper() -> Self {
        DesignSpace {
            vars: DESIGN_INDICES
                .iter()
                .filter_map(|&index| {
                    Some(Variable {
                        index,
                        spec: HEM_PARAMETERS.get(index)?,
                        lower: RATIO_MIN,
                        upper: RATIO_MAX,
                    })
                })
                .collect(),
        }
    }
    /// Whether this is the paper's space (the comparisons with its figures
    /// apply).
    pub fn is_paper(&self) -> bool {
        *self == DesignSpace::paper()
    }
    /// The variables, in order.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }
    /// Number of variables.
    pub fn len(&self) -> usize {
        self.vars.len()
    }
    /// Whether there are none (never, once validated).
    pub fn is_empty(&self) -> bool {
        self.vars.is_empty()
    }
    /// Lower bounds, in order.
    pub fn lower(&self) -> Vec<f64> {
        self.vars.iter().map(|v| v.lower).collect()
    }
    /// Upper bounds, in order.
    pub fn upper(&self) -> Vec<f64> {
        self.vars.iter().map(|v| v.upper).collect()
    }
    /// The box as the arrays a search of `N` variables takes, lower and upper (NaN
    /// past the last variable: a caller dispatches on [`len`](Self::len) first).
    pub fn box_arrays<const N: usize>(&self) -> ([f64; N], [f64; N]) {
        let at = |i: usize, upper: bool| {
            self.vars
                .get(i)
                .map_or(f64::NAN, |v| if upper { v.upper } else { v.lower })
        };
        (
            std::array::from_fn(|i| at(i, false)),
            std::array::from_fn(|i| at(i, true)),
        )
    }
    /// Whether `ratios` (in order) lie in the box.
    pub fn contains(&self, ratios: &[f64]) -> bool {
        ratios.len() == self.vars.len()
            && self
                .vars
                .iter()
                .zip(ratios)
                .all(|(v, &r)| r >= v.lower && r <= v.upper)
    }
    /// `design K_r,C_1,I_i,R_i,C_b = 0.6, 1.4, 0.7, 1.6, 0.8`: the design of
    /// `ratios` in the user's terms, for a message.
    pub fn context(&self, ratios: &[f64]) -> String {
        let values: Vec<String> = ratios.iter().map(|&r| bound(r)).collect();
        format!("design {} = {}", self.symbols(), values.join(", "))
    }
    /// `K_r,C_1,I_i,R_i,C_b`: the symbols, in order.
    pub fn symbols(&self) -> String {
        let s: Vec<&str> = self.vars.iter().map(|v| v.spec.symbol).collect();
        s.join(",")
    }
    /// The baseline design: every ratio 1.
    pub fn baseline(&self) -> DesignPoint {
        DesignPoint {
            pairs: self.vars.iter().map(|v| (v.index, 1.0)).collect(),
        }
    }
    /// The design with `ratios` (in order), each within its bounds; the error
    /// names `field` and the variable.
    pub fn point(&self, field: &str, ratios: &[f64]) -> Result<DesignPoint, HemoptError> {
        if ratios.len() != self.vars.len() {
            return Err(input(
                field,
                format!(
                    "expected {} ratios {}, got {}",
                    self.vars.len(),
                    self.symbols(),
                    ratios.len()
                ),
            ));
        }
        for (v, &r) in self.vars.iter().zip(ratios) {
            if !(r >= v.lower && r <= v.upper) {
                return Err(input(
                    field,
                    format!(
                        "{} = {} is out of range: allowed [{}, {}]",
                        v.spec.symbol,
                        bound(r),
                        bound(v.lower),
                        bound(v.upper)
                    ),
                ));
            }
        }
        Ok(DesignPoint {
            pairs: self
                .vars
                .iter()
                .map(|v| v.index)
                .zip(ratios.iter().copied())
                .collect(),
        })
    }
    /// `--ratios`: comma-separated ratios in the order of the variables.
    pub fn parse(&self, field: &str, text: &str) -> Result<DesignPoint, HemoptError> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if parts.len() != self.vars.len() {
            return Err(input(
                field,
                format!(
                    "expected {} comma-separated ratios {}, got {}",
                    self.vars.len(),
                    self.symbols(),
                    parts.len()
                ),
            ));
        }
        let mut ratios = Vec::with_capacity(parts.len());
        for (v, part) in self.vars.iter().zip(&parts) {
            let r = part.parse::<f64>().map_err(|_| {
                input(
                    field,
                    format!(
                        "{} = `{part}` is not a number; allowed [{}, {}]",
                        v.spec.symbol,
                        bound(v.lower),
                        bound(v.upper)
                    ),
                )
            })?;
            ratios.push(r);
        }
        self.point(field, &ratios)
    }
}

impl DesignPoint {
    /// The ratios, in the order of the space's variables.
    pub fn ratios(&self) -> Vec<f64> {
        self.pairs.iter().map(|&(_, r)| r).collect()
    }
}

impl Design<f64> for DesignPoint {
    fn ratio(&self, index: usize) -> f64 {
        self.pairs
            .iter()
            .find(|(i, _)| *i == index)
            .map_or(1.0, |&(_, r)| r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hemopt_core::hem::DesignRatios;

    fn refused(d: &DesignConfig) -> String {
        match d
            .space()
            .and_then(|s| s.check_box(&HemConfig::default()).map(|()| s))
        {
            Err(HemoptError::Input { field, message }) => format!("{field}: {message}"),
            other => format!("accepted: {other:?}"),
        }
    }

    #[test]
    fn the_default_is_the_paper_s_space_and_applies_as_the_paper_s_ratios() {
        let space = DesignConfig::default().space();
        assert_eq!(space.as_ref().ok(), Some(&DesignSpace::paper()));
        let space = DesignSpace::paper();
        let r = [0.5, 1.3, 2.0, 0.9, 0.7];
        let p = space.point("--ratios", &r).ok();
        let d = DesignRatios::new(r).ok();
        let hem = HemConfig::default().params().ok();
        let (Some(p), Some(d), Some(hem)) = (p, d, hem) else {
            panic!("the paper's design must be valid");
        };
        assert_eq!(hem.with_design(&p).ok(), hem.with_design(&d).ok());
        assert_eq!(space.symbols(), "K_r,C_1,I_i,R_i,C_b");
    }

    #[test]
    fn other_variables_with_their_own_bounds_are_taken_in_their_order() {
        let d = DesignConfig {
            variables: vec!["i_d".into(), "k_r".into(), "c_2".into()],
            bounds: BTreeMap::from([("i_d".into(), [0.25, 4.0])]),
        };
        let Ok(space) = d.space() else {
            panic!("{}", refused(&d));
        };
        assert_eq!(space.symbols(), "I_d,K_r,C_2");
        assert_eq!(space.lower(), [0.25, 0.5, 0.5]);
        assert_eq!(space.upper(), [4.0, 2.0, 2.0]);
        let p = space.parse("--ratios", "3, 0.6, 1").ok();
        let p = p.unwrap_or_else(|| space.baseline());
        assert_eq!(p.ratios(), [3.0, 0.6, 1.0]);
        assert_eq!(p.ratio(hem_parameter("i_d").map_or(0, |(i, _)| i)), 3.0);
        assert_eq!(p.ratio(hem_parameter("c_1").map_or(0, |(i, _)| i)), 1.0);
        // Out of its own bounds, named.
        let e = space
            .parse("--ratios", "5,1,1")
            .err()
            .map(|e| e.to_string());
        assert!(e.is_some_and(|e| e.contains("I_d = 5") && e.contains("[0.25, 4]")));
    }

    #[test]
    fn bad_variables_and_bounds_are_refused_naming_the_field() {
        let mut d = DesignConfig::default();
        d.variables.push("k_rr".into());
        assert!(refused(&d).starts_with("design.variables: `k_rr` is not a key of [hem]"));
        let mut d = DesignConfig::default();
        d.variables.push("k_r".into());
        assert!(refused(&d).contains("given twice"), "{}", refused(&d));
        let d = DesignConfig {
            variables: vec!["r_i_turb".into()],
            ..DesignConfig::default()
        };
        assert!(refused(&d).contains("hem.r_i_turb = 0"), "{}", refused(&d));
        let d = DesignConfig {
            variables: vec![],
            ..DesignConfig::default()
        };
        assert!(refused(&d).starts_with("design.variables: 0 variables"));
        for b in [[2.0, 0.5], [0.0, 1.0], [0.5, f64::NAN], [0.5, 200.0]] {
            let mut d = DesignConfig::default();
            d.bounds.insert("c_1".into(), b);
            assert!(
                refused(&d).starts_with("design.bounds.c_1: "),
                "{}",
                refused(&d)
            );
        }
        // A bound that takes the parameter out of its range (X_0 ≤ 0.1 m).
        let d = DesignConfig {
            variables: vec!["x_0".into()],
            bounds: BTreeMap::from([("x_0".into(), [0.5, 20.0])]),
        };
        let mut hem = HemConfig::default();
        if let Some(x) = hem.get_mut("x_0") {
            *x = 0.01;
        }
        let e = d.space().err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.is_empty(), "{e}");
        let space = d.space().unwrap_or_else(|_| DesignSpace::paper());
        let e = space
            .check_box(&hem)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(
            e.contains("design.bounds.x_0") && e.contains("upper ratio 20"),
            "{e}"
        );
        assert!(space.check_box(&HemConfig::default()).is_ok());
        let mut d = DesignConfig::default();
        d.bounds.insert("i_d".into(), [0.5, 2.0]);
        assert!(refused(&d).starts_with("design.bounds.i_d: `i_d` is not a design variable"));
    }
}
