//! Designs in the user's terms: each design variable by its configuration key,
//! with its ratio, its physical value and unit in the model at hand, and the
//! bound it sits on ([`describe`], [`bound_notes`]); and the one place that
//! says which `[hem]` values a model does not use ([`check_applies`]).

use serde::Serialize;

use crate::config::{Config, DesignSpace, HemConfig};
use crate::error::{bound, HemoptError};
use crate::models::ModelKind;
use crate::vehicle::config::VEHICLE_RUBBER_KEYS;

/// A ratio within this relative distance of a bound counts as on it (DTS's
/// final steps are far below it).
const ON_BOUND: f64 = 1e-6;

/// Which bound a ratio sits on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Bound {
    /// At the smallest ratio allowed.
    Lower,
    /// At the largest ratio allowed.
    Upper,
}

/// One design variable of a design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignVariable {
    /// The configuration's key (`k_r`, `c_1`, …).
    pub name: &'static str,
    /// The paper's symbol (`K_r`, `C_1`, …).
    pub symbol: &'static str,
    /// Ratio to the baseline value.
    pub ratio: f64,
    /// The physical value in this model; `None` for K_r in models No. 1 and 2,
    /// where it scales each mount's rubber per direction (no single value).
    pub value: Option<f64>,
    /// SI unit of `value`.
    pub unit: &'static str,
    /// What the ratio scales where it has no single value (K_r and C_r in
    /// models No. 1 and 2: each mount's rubber stiffness or damping).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scales: Option<&'static str>,
    /// Smallest ratio allowed.
    pub lower: f64,
    /// Largest ratio allowed.
    pub upper: f64,
    /// The bound the ratio sits on, if any.
    pub at_bound: Option<Bound>,
}

/// The design `ratios` (in the order of `space`) in model `kind` under `cfg`.
pub fn describe(
    cfg: &Config,
    kind: ModelKind,
    space: &DesignSpace,
    ratios: &[f64],
) -> Vec<DesignVariable> {
    space
        .variables()
        .iter()
        .zip(ratios)
        .map(|(v, &ratio)| {
            let spec = v.spec;
            // In models No. 1 and 2 the K_r and C_r ratios scale each mount's
            // rubber per direction: no single value.
            let per_mount = VEHICLE_RUBBER_KEYS.contains(&spec.name) && kind.has_vehicle_mounts();
            // On a bound: within its tolerance of it, inside the box (a ratio
            // outside the box sits on no bound).
            let near = |b: f64| (ratio - b).abs() <= ON_BOUND * b.abs();
            let at_bound = if near(v.lower) {
                Some(Bound::Lower)
            } else if near(v.upper) {
                Some(Bound::Upper)
            } else {
                None
            };
            DesignVariable {
                name: spec.name,
                symbol: spec.symbol,
                ratio,
                value: (!per_mount)
                    .then(|| cfg.hem.get(spec.name).map(|x| x * ratio))
                    .flatten(),
                unit: spec.unit,
                scales: per_mount
                    .then(|| crate::vehicle::config::rubber_meaning(spec.name))
                    .flatten(),
                lower: v.lower,
                upper: v.upper,
                at_bound,
            }
        })
        .collect()
}

/// A sentence for each variable on a bound: `K_r at its lower bound 0.5: the
/// bound, not the physics, stops it`.
pub fn bound_notes(vars: &[DesignVariable]) -> Vec<String> {
    vars.iter()
        .filter_map(|v| {
            let (side, r) = match v.at_bound? {
                Bound::Lower => ("lower", v.lower),
                Bound::Upper => ("upper", v.upper),
            };
            Some(format!(
                "{} at its {side} bound {}: the bound, not the physics, stops it",
                v.symbol,
                bound(r)
            ))
        })
        .collect()
}

/// Refuse a configuration that changes a `[hem]` value model `kind` does not
/// use, saying where that model's value is set.
pub fn check_applies(cfg: &Config, kind: ModelKind) -> Result<(), HemoptError> {
    if !kind.has_vehicle_mounts() {
        return Ok(());
    }
    let default = HemConfig::default();
    for key in VEHICLE_RUBBER_KEYS {
        if cfg.hem.get(key) != default.get(key) {
            return Err(HemoptError::Input {
                field: format!("hem.{key}"),
                message: format!(
                    "has no effect on model No. {}: its mounts' rubber is set per mount and direction in [[vehicle.powertrain.mounts]] (stiffness_n_per_m, damping_n_s_per_m; the design ratio K_r scales the stiffness); remove hem.{key} or run model No. 3",
                    kind.number()
                ),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variables_on_a_bound_are_named_and_the_others_are_not() {
        let cfg = Config::default();
        let space = DesignSpace::paper();
        let d = [0.5, 1.3, 2.0, 1.0, 0.75];
        let vars = describe(&cfg, ModelKind::Single, &space, &d);
        let names: Vec<_> = vars.iter().map(|v| v.name).collect();
        assert_eq!(names, ["k_r", "c_1", "i_i", "r_i", "c_b"]);
        let bounds: Vec<_> = vars.iter().map(|v| v.at_bound).collect();
        assert_eq!(
            bounds,
            [Some(Bound::Lower), None, Some(Bound::Upper), None, None]
        );
        // The physical value is the configuration's value times the ratio.
        let c1 = vars.get(1).and_then(|v| v.value);
        assert_eq!(c1, cfg.hem.get("c_1").map(|v| v * 1.3));
        let notes = bound_notes(&vars);
        assert_eq!(notes.len(), 2);
        assert!(notes
            .first()
            .is_some_and(|n| n.starts_with("K_r at its lower bound 0.5")));
        assert!(notes
            .get(1)
            .is_some_and(|n| n.starts_with("I_i at its upper bound 2")));
        // In the vehicle models K_r scales each mount's rubber: no single value.
        let v2 = describe(&cfg, ModelKind::Powertrain, &space, &d);
        assert_eq!(v2.first().map(|v| v.value), Some(None));
    }

    #[test]
    fn rubber_changed_in_hem_is_refused_for_the_vehicle_models_only() {
        let cfg = Config::default();
        assert!(check_applies(&cfg, ModelKind::Full).is_ok());
        let c_r = cfg.hem.get("c_r").unwrap();
        let cfg = cfg.with_hem("c_r", 2.0 * c_r).unwrap();
        assert!(check_applies(&cfg, ModelKind::Single).is_ok());
        for kind in [ModelKind::Full, ModelKind::Powertrain] {
            match check_applies(&cfg, kind) {
                Err(HemoptError::Input { field, message }) => {
                    assert_eq!(field, "hem.c_r");
                    assert!(
                        message.contains("[[vehicle.powertrain.mounts]]"),
                        "{message}"
                    );
                }
                other => panic!("expected a refusal, got {other:?}"),
            }
        }
    }
}
