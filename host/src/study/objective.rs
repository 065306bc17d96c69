//! What a search minimizes in a model:
//!
//! - **paper**: the band-limited mean square of each model's signal over the
//!   run-up (`models::evaluate`);
//! - **two-duty**: the run-up with the low-speed duties as a constraint — the
//!   run-up ratio `J/J₀` in the model, feasibility first, subject to the static
//!   travel and to neither low-speed ratio (idle, road) above 1 in that model
//!   (`docs/model.md` §20, (D2) at ε = 1, and §21 for models No. 2 and No. 3).
//!   Its baseline value is 1; an infeasible design's value is above every
//!   feasible one's (`crate::constrained`).
//!
//! The searches of [`super::optimize_with`] and the multi-fidelity strategy
//! ([`super::fidelity`]) take the kind and need nothing else.

use std::sync::{Arc, Mutex, OnceLock};

use serde::Serialize;

use hemopt_core::objective::improvement_percent;

use super::duty_measure::{measure_design, plans, value, Plans};
use super::duty_models::TWO_DUTY_LEVEL;
use crate::config::Config;
use crate::constrained::{decode, Decoded};
use crate::error::HemoptError;
use crate::models::{self, ModelKind};

/// The objective a search minimizes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObjectiveKind {
    /// The paper's: the band-limited mean square of the model's signal during
    /// the run-up (model No. 1: driver-seat acceleration; No. 2 and 3: force to
    /// the ground).
    Paper,
    /// The run-up ratio with neither low-speed duty worse than the baseline's
    /// and the static travel, feasibility first.
    TwoDuty,
}

/// The names `--objective` takes.
pub const OBJECTIVE_NAMES: [&str; 2] = ["paper", "two-duty"];

impl ObjectiveKind {
    /// From its name (`field`: the option that gave it).
    pub fn parse(field: &str, text: &str) -> Result<Self, HemoptError> {
        match text.trim() {
            "paper" => Ok(ObjectiveKind::Paper),
            "two-duty" => Ok(ObjectiveKind::TwoDuty),
            other => Err(HemoptError::Input {
                field: field.into(),
                message: format!(
                    "`{other}` is not an objective: allowed {}",
                    OBJECTIVE_NAMES.join(", ")
                ),
            }),
        }
    }

    /// Its name in the outputs (`"paper"`, `"two-duty"`).
    pub fn name(self) -> &'static str {
        match self {
            ObjectiveKind::Paper => "paper",
            ObjectiveKind::TwoDuty => "two-duty",
        }
    }

    /// What it measures in model `kind`, in words with the unit.
    pub fn signal(self, kind: ModelKind) -> &'static str {
        match self {
            ObjectiveKind::Paper => kind.objective_signal(),
            ObjectiveKind::TwoDuty => {
                "run-up objective over the baseline's (J/J0, 1), with neither the idle nor the road duty worse than the baseline's and the static travel kept"
            }
        }
    }

    /// Its unit in model `kind`.
    pub fn unit(self, kind: ModelKind) -> &'static str {
        match self {
            ObjectiveKind::Paper => kind.objective_unit(),
            ObjectiveKind::TwoDuty => "1 (run-up J/J0, feasibility first)",
        }
    }

    /// Whether the value `j` is that of a design that meets the objective's
    /// constraints (always, for the paper's).
    pub fn meets(self, j: f64) -> bool {
        match self {
            ObjectiveKind::Paper => j.is_finite(),
            ObjectiveKind::TwoDuty => matches!(decode(j), Decoded::Feasible(_)),
        }
    }

    /// The improvement (%) of the value `j` over the baseline's `base`; a design
    /// that does not meet the two-duty constraints improves nothing (0 %: the
    /// baseline, which meets them, is kept).
    pub fn improvement_percent(self, base: f64, j: f64) -> f64 {
        if self == ObjectiveKind::Paper || self.meets(j) {
            improvement_percent(base, j)
        } else {
            0.0
        }
    }

    /// Its value for `design` in model `kind`.
    pub fn evaluate(
        self,
        cfg: &Config,
        kind: ModelKind,
        design: &(dyn hemopt_core::hem::Design<f64> + Sync),
    ) -> Result<f64, HemoptError> {
        match self {
            ObjectiveKind::Paper => Ok(models::evaluate(cfg, kind, design)?.objective),
            ObjectiveKind::TwoDuty => {
                let p = two_duty_plans(cfg, kind)?;
                let d = measure_design(cfg, &p, design, &[])?;
                Ok(value(&d, TWO_DUTY_LEVEL, p.travel_limit_mm))
            }
        }
    }
}

/// The duties' plans and references of `kind` under `cfg`, built once per
/// configuration and model in a run: models No. 2 and No. 3 need model No. 1's
/// body on the road and their own baselines, which a search must not redo at
/// every evaluation. Keyed by the configuration's whole TOML text.
fn two_duty_plans(cfg: &Config, kind: ModelKind) -> Result<Arc<Plans>, HemoptError> {
    type Cache = Mutex<Vec<(String, ModelKind, Arc<Plans>)>>;
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let text = toml::to_string(cfg).map_err(|e| HemoptError::Input {
        field: "configuration".into(),
        message: e.to_string(),
    })?;
    let cache = CACHE.get_or_init(|| Mutex::new(Vec::new()));
    let found = cache.lock().ok().and_then(|c| {
        c.iter()
            .find(|(t, k, _)| *k == kind && *t == text)
            .map(|(_, _, p)| p.clone())
    });
    if let Some(p) = found {
        return Ok(p);
    }
    let body = match kind {
        ModelKind::Full => None,
        ModelKind::Powertrain | ModelKind::Single => {
            let full = two_duty_plans(cfg, ModelKind::Full)?;
            Some(crate::models::reduced::record_body_motion(cfg, &full.road)?)
        }
    };
    let p = Arc::new(plans(cfg, kind, body)?);
    if let Ok(mut c) = cache.lock() {
        c.push((text, kind, p.clone()));
    }
    Ok(p)
}
