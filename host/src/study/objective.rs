//! What a search minimizes in a model. Today one kind: the paper's objective
//! (the band-limited mean square of each model's signal over the run-up,
//! `models::evaluate`). A second kind (for instance a two-duty objective) is
//! a new variant here with its name, unit and evaluation; the searches of
//! [`super::optimize_with`] and the multi-fidelity strategy
//! ([`super::fidelity`]) take the kind and need nothing else.

use serde::Serialize;

use crate::config::Config;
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
}

impl ObjectiveKind {
    /// Its name in the outputs (`"paper"`).
    pub fn name(self) -> &'static str {
        match self {
            ObjectiveKind::Paper => "paper",
        }
    }

    /// Its unit in model `kind`.
    pub fn unit(self, kind: ModelKind) -> &'static str {
        match self {
            ObjectiveKind::Paper => kind.objective_unit(),
        }
    }

    /// Its value for `design` in model `kind`.
    pub fn evaluate(
        self,
        cfg: &Config,
        kind: ModelKind,
        design: &dyn hemopt_core::hem::Design<f64>,
    ) -> Result<f64, HemoptError> {
        match self {
            ObjectiveKind::Paper => Ok(models::evaluate(cfg, kind, design)?.objective),
        }
    }
}
