//! Bridges between the configuration and the engine and vehicle models.

use hemopt_core::excitation::{OrderCoeffs, SpeedProfile};
use hemopt_core::hem::DesignRatios;
use hemopt_core::objective::Window;

use crate::config::{Config, Method};
use crate::error::HemoptError;
use crate::models::AnyIntegrator;
use crate::models::{self, ModelKind, ModelVisitor};
use crate::vehicle::full::{FullVehicleModel, FULL_STATES, FULL_STATE_NAMES};
use crate::vehicle::powertrain::{PowertrainModel, POWERTRAIN_STATES, POWERTRAIN_STATE_NAMES};
use hemopt_core::ode::Tolerances;

/// The vertical engine force of eq. (11) (paper x axis, upward).
pub fn vertical_engine_force(cfg: &Config) -> OrderCoeffs<f64> {
    cfg.engine.coefficients().vertical_force()
}

/// Model No. 2 for `design` over `profile`.
pub fn powertrain_model(
    cfg: &Config,
    design: &DesignRatios<f64>,
    profile: SpeedProfile<f64>,
) -> Result<PowertrainModel, HemoptError> {
    PowertrainModel::new(
        &cfg.vehicle.powertrain,
        &cfg.hem.params()?,
        design,
        cfg.engine.coefficients(),
        profile,
    )
    .map_err(HemoptError::Vehicle)
}

/// Model No. 1 for `design` over `profile`.
pub fn full_model(
    cfg: &Config,
    design: &DesignRatios<f64>,
    profile: SpeedProfile<f64>,
) -> Result<FullVehicleModel, HemoptError> {
    FullVehicleModel::new(
        &cfg.vehicle,
        &cfg.hem.params()?,
        design,
        cfg.engine.coefficients(),
        profile,
    )
    .map_err(HemoptError::Vehicle)
}

/// Build vehicle model `kind` (No. 1 or No. 2) and hand it to `v`.
pub fn visit_vehicle<V: ModelVisitor>(
    cfg: &Config,
    kind: ModelKind,
    design: &DesignRatios<f64>,
    profile: SpeedProfile<f64>,
    v: V,
) -> Result<V::Out, HemoptError> {
    let frac = cfg.integrator.atol_frac;
    let ic = &cfg.integrator;
    let structured = ic.method == Method::Rosenbrock23;
    match kind {
        ModelKind::Powertrain => {
            let m = powertrain_model(cfg, design, profile)?;
            let atol = m.atol(models::X_REF, frac);
            if structured {
                // The core's Rosenbrock 2(3) with the linear solves done through the
                // model's block structure: the same steps, a fraction of the work.
                let tol = Tolerances::new(ic.rtol, atol, 1e-14, ic.h_max_s);
                v.visit(&m, m.rosenbrock(tol), &POWERTRAIN_STATE_NAMES)
            } else {
                let integ = AnyIntegrator::<POWERTRAIN_STATES>::from_config(cfg, atol);
                v.visit(&m, integ, &POWERTRAIN_STATE_NAMES)
            }
        }
        _ => {
            let m = full_model(cfg, design, profile)?;
            let atol = m.atol(models::X_REF, frac);
            if structured {
                let tol = Tolerances::new(ic.rtol, atol, 1e-14, ic.h_max_s);
                v.visit(&m, m.rosenbrock(tol), &FULL_STATE_NAMES)
            } else {
                let integ = AnyIntegrator::<FULL_STATES>::from_config(cfg, atol);
                v.visit(&m, integ, &FULL_STATE_NAMES)
            }
        }
    }
}

/// Columns of a model No. 2 time series.
pub const POWERTRAIN_COLUMNS: [&str; 7] = [
    "t_s",
    "rpm",
    "ground_vertical_force_n",
    "mount1_vertical_force_n",
    "mount2_vertical_force_n",
    "mount3_vertical_force_n",
    "engine_vertical_m",
];

/// Columns of a model No. 1 time series.
pub const FULL_COLUMNS: [&str; 10] = [
    "t_s",
    "rpm",
    "seat_acceleration_m_s2",
    "mount1_vertical_force_n",
    "mount2_vertical_force_n",
    "mount3_vertical_force_n",
    "engine_vertical_m",
    "body_heave_m",
    "body_roll_rad",
    "body_pitch_rad",
];

/// Time series of models No. 1 and No. 2: header and rows.
pub fn simulate_vehicle(
    cfg: &Config,
    kind: ModelKind,
    design: &DesignRatios<f64>,
    profile: SpeedProfile<f64>,
    window: &Window<f64>,
) -> Result<(Vec<&'static str>, Vec<Vec<f64>>), HemoptError> {
    let frac = cfg.integrator.atol_frac;
    let mut rows = Vec::new();
    let header = match kind {
        ModelKind::Powertrain => {
            let m = powertrain_model(cfg, design, profile)?;
            let atol = m.atol(models::X_REF, frac);
            let integ = AnyIntegrator::<POWERTRAIN_STATES>::from_config(cfg, atol);
            models::run_samples(&m, integ, window, &POWERTRAIN_STATE_NAMES, |t, y| {
                let s = m.sample(t, y);
                rows.push(vec![
                    s.t_s,
                    s.rpm,
                    s.ground_vertical_force_n,
                    s.mount1_vertical_force_n,
                    s.mount2_vertical_force_n,
                    s.mount3_vertical_force_n,
                    s.engine_vertical_m,
                ]);
            })?;
            POWERTRAIN_COLUMNS.to_vec()
        }
        _ => {
            let m = full_model(cfg, design, profile)?;
            let atol = m.atol(models::X_REF, frac);
            let integ = AnyIntegrator::<FULL_STATES>::from_config(cfg, atol);
            models::run_samples(&m, integ, window, &FULL_STATE_NAMES, |t, y| {
                let s = m.sample(t, y);
                rows.push(vec![
                    s.t_s,
                    s.rpm,
                    s.seat_acceleration_m_s2,
                    s.mount1_vertical_force_n,
                    s.mount2_vertical_force_n,
                    s.mount3_vertical_force_n,
                    s.engine_vertical_m,
                    s.body_heave_m,
                    s.body_roll_rad,
                    s.body_pitch_rad,
                ]);
            })?;
            FULL_COLUMNS.to_vec()
        }
    };
    Ok((header, rows))
}
