//! The base of models No. 2 and No. 3 on a road (`docs/model.md` §21): model
//! No. 1's body motion on that road with the baseline mounts, engine as the
//! scenario has it, recorded at every output sample from `t = 0` to the end of
//! the window ([`record`]), with the maps that carry it to their mounts
//! (`vehicle::base`).

use std::sync::Arc;

use hemopt_core::hem::DesignRatios;

use super::build::full_model;
use super::integrator::AnyIntegrator;
use super::{run_samples, X_REF};
use crate::config::Config;
use crate::error::HemoptError;
use crate::road::body::BodyMotion;
use crate::scenario::Scenario;
use crate::vehicle::base::BaseMaps;
use crate::vehicle::full::{FULL_STATES, FULL_STATE_NAMES};
use crate::vehicle::VehicleSolve;

pub use crate::vehicle::base::BodyBase;

/// Record model No. 1's body under `scenario` with the baseline design.
pub fn record(cfg: &Config, scenario: &Scenario) -> Result<BodyBase, HemoptError> {
    let m = full_model(cfg, &DesignRatios::baseline(), scenario)?;
    let integ = AnyIntegrator::<FULL_STATES, VehicleSolve>::from_config(
        cfg,
        m.atol(X_REF, cfg.integrator.atol_frac),
    )?;
    let mut samples = Vec::new();
    run_samples(&m, integ, scenario.window(), &FULL_STATE_NAMES, |t, y| {
        samples.push(m.body_sample(t, y))
    })?;
    let motion = BodyMotion::new(1.0 / scenario.window().sample_rate_hz(), samples)?;
    Ok(BodyBase {
        motion: Arc::new(motion),
        maps: BaseMaps::of(&cfg.vehicle).map_err(HemoptError::Vehicle)?,
    })
}

/// `scenario` with model No. 1's body on its road recorded (as it is when it
/// has no road, or carries the record already).
pub fn with_body(cfg: &Config, scenario: Scenario) -> Result<Scenario, HemoptError> {
    if scenario.road().is_none() || scenario.base().is_some() {
        return Ok(scenario);
    }
    let base = record(cfg, &scenario)?;
    Ok(scenario.with_base(Arc::new(base)))
}
