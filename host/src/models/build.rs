//! Each model built for a design under a scenario: the one place that turns
//! (configuration, model, design, scenario) into a model — its mounts after the
//! design, the engine's forcing on or off, what it stands on (the still ground,
//! model No. 1's road, models No. 2 and No. 3's moving base); model No. 1 on
//! switchable mounts is model No. 1 with each hydraulic mount's second track.

use std::sync::Arc;

use hemopt_core::excitation::OrderCoeffs;
use hemopt_core::hem::{Design, HemParams};
use hemopt_core::single::SingleMount;

use crate::config::{Config, SwitchConfig};
use crate::engine::EngineCoefficients;
use crate::error::HemoptError;
use crate::road::WheelInput;
use crate::scenario::Scenario;
use crate::vehicle::base::BodyBase;
use crate::vehicle::base::VerticalBase;
use crate::vehicle::full::FullVehicleModel;
use crate::vehicle::powertrain::PowertrainModel;
use crate::vehicle::switchable::SwitchableFull;

/// The vertical engine force of eq. (11) (paper x axis, upward).
pub fn vertical_engine_force(cfg: &Config) -> OrderCoeffs<f64> {
    cfg.engine.coefficients().vertical_force()
}

/// The engine's forcing under `scenario`: eq. (11)'s, or none with the engine off.
fn forcing(cfg: &Config, scenario: &Scenario) -> EngineCoefficients {
    if scenario.engine_on() {
        cfg.engine.coefficients()
    } else {
        EngineCoefficients::zero()
    }
}

/// The force driving model No. 3 along the compression direction: the
/// configured fraction of the vertical engine force, with the sign flipped (an
/// upward engine force unloads the mount); none with the engine off.
pub fn single_forcing(cfg: &Config, scenario: &Scenario) -> OrderCoeffs<f64> {
    if scenario.engine_on() {
        vertical_engine_force(cfg).scaled(-cfg.single.force_fraction)
    } else {
        OrderCoeffs::default()
    }
}

/// Model No. 3 for `design` under `scenario`, on the still ground (on a road
/// its base moves: [`single_base`]).
pub fn single_model(
    cfg: &Config,
    design: &dyn Design<f64>,
    scenario: &Scenario,
) -> Result<SingleMount<f64>, HemoptError> {
    let hem: HemParams<f64> = cfg.hem.params()?.with_design(design)?;
    Ok(SingleMount::new(
        hem,
        cfg.single.mass_kg,
        single_forcing(cfg, scenario),
        *scenario.profile(),
    )?)
}

/// Model No. 3's base on `scenario`'s road: the mean vertical motion of the
/// three mounts' base points as model No. 1's body moves there.
pub fn single_base(base: &BodyBase) -> VerticalBase {
    VerticalBase::new(base.motion.clone(), &base.maps)
}

/// Model No. 2 for `design` under `scenario`; on a road, on model No. 1's body
/// (`base`).
pub fn powertrain_model(
    cfg: &Config,
    design: &dyn Design<f64>,
    scenario: &Scenario,
    base: Option<&BodyBase>,
) -> Result<PowertrainModel, HemoptError> {
    let m = PowertrainModel::new(
        &cfg.vehicle.powertrain,
        &cfg.hem.params()?,
        design,
        forcing(cfg, scenario),
        *scenario.profile(),
    )
    .map_err(HemoptError::Vehicle)?;
    Ok(match base {
        Some(b) => m.on_base(b.motion.clone(), &b.maps),
        None => m,
    })
}

/// Model No. 1 for `design` under `scenario`, its tyres on the scenario's road.
pub fn full_model(
    cfg: &Config,
    design: &dyn Design<f64>,
    scenario: &Scenario,
) -> Result<FullVehicleModel, HemoptError> {
    let m = FullVehicleModel::new(
        &cfg.vehicle,
        &cfg.hem.params()?,
        design,
        forcing(cfg, scenario),
        *scenario.profile(),
    )
    .map_err(HemoptError::Vehicle)?;
    match scenario.road() {
        Some(r) => {
            let input: Arc<dyn WheelInput> = r.clone();
            m.with_road(input).map_err(HemoptError::Vehicle)
        }
        None => Ok(m),
    }
}

/// Model No. 1 on switchable mounts: [`full_model`] with every hydraulic
/// mount's second track after `switch` (its ratios on the mount's own `I_i`,
/// `R_i` before the design), the valves commanded closed.
pub fn switchable_full_model(
    cfg: &Config,
    design: &dyn Design<f64>,
    switch: &SwitchConfig,
    scenario: &Scenario,
) -> Result<SwitchableFull, HemoptError> {
    let m = full_model(cfg, design, scenario)?;
    let shared = cfg.hem.params()?;
    let mounts = &cfg.vehicle.powertrain.mounts;
    let mut tracks = [None; crate::vehicle::MOUNTS];
    for (i, (slot, mc)) in tracks.iter_mut().zip(mounts).enumerate() {
        if mc.hydraulic {
            let own = mc.fluid(i, &shared).map_err(HemoptError::Vehicle)?;
            *slot = Some(switch.track(&own)?);
        }
    }
    Ok(SwitchableFull::new(m, tracks))
}
