//! Bridges between the configuration and the engine and vehicle models.

use hemopt_core::excitation::{OrderCoeffs, SpeedProfile};
use hemopt_core::hem::DesignRatios;
use hemopt_core::objective::Window;

use crate::config::Config;
use crate::error::HemoptError;
use crate::models::ModelKind;

/// The vertical engine force of eq. (11) (paper x axis, upward).
pub fn vertical_engine_force(_cfg: &Config) -> OrderCoeffs<f64> {
    // Interim: inline-4 secondary force 4·m·r·λ·ω²·cos 2θ (baseline §4).
    let (m, r, l) = (0.55, 0.043, 0.139);
    OrderCoeffs {
        a1: 0.0,
        a2: 0.0,
        a3: 4.0 * m * r * (r / l),
        a4: 0.0,
    }
}

/// Build vehicle model `kind` (No. 1 or No. 2) and hand it to `v`.
pub fn visit_vehicle<V: crate::models::ModelVisitor>(
    _cfg: &Config,
    kind: ModelKind,
    _design: &DesignRatios<f64>,
    _profile: SpeedProfile<f64>,
    _v: V,
) -> Result<V::Out, HemoptError> {
    Err(HemoptError::Input {
        field: "--model".into(),
        message: format!("model {} is not available in this build", kind.number()),
    })
}

/// Time series of models No. 1 and No. 2: header and rows.
pub fn simulate_vehicle(
    _cfg: &Config,
    kind: ModelKind,
    _design: &DesignRatios<f64>,
    _profile: SpeedProfile<f64>,
    _window: &Window<f64>,
) -> Result<(Vec<&'static str>, Vec<Vec<f64>>), HemoptError> {
    Err(HemoptError::Input {
        field: "--model".into(),
        message: format!("model {} is not available in this build", kind.number()),
    })
}
