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
use crate::vehicle::VehicleRosenbrock;
use hemopt_core::objective::Model;
use hemopt_core::ode::Integrator;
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

/// A vehicle model whose Rosenbrock linear solves can go through its block
/// structure.
trait StructuredSolve<const N: usize>: Model<f64, N> + Sync {
    fn structured(&self, tol: Tolerances<f64, N>) -> VehicleRosenbrock<'_, N>;
}

impl StructuredSolve<POWERTRAIN_STATES> for PowertrainModel {
    fn structured(
        &self,
        tol: Tolerances<f64, POWERTRAIN_STATES>,
    ) -> VehicleRosenbrock<'_, POWERTRAIN_STATES> {
        self.rosenbrock(tol)
    }
}

impl StructuredSolve<FULL_STATES> for FullVehicleModel {
    fn structured(&self, tol: Tolerances<f64, FULL_STATES>) -> VehicleRosenbrock<'_, FULL_STATES> {
        self.rosenbrock(tol)
    }
}

/// Hand `m` to `v` with the configured integrator: for Rosenbrock 2(3), the core's
/// method with the linear solves done through the model's block structure (the
/// same steps, a fraction of the work).
fn visit_with<M: StructuredSolve<N>, V: ModelVisitor, const N: usize>(
    cfg: &Config,
    m: &M,
    atol: [f64; N],
    names: &'static [&'static str],
    v: V,
) -> Result<V::Out, HemoptError> {
    let ic = &cfg.integrator;
    if ic.method == Method::Rosenbrock23 {
        let tol = Tolerances::new(ic.rtol, atol, 1e-14, ic.h_max_s);
        v.visit(m, m.structured(tol), names)
    } else {
        v.visit(m, AnyIntegrator::<N>::from_config(cfg, atol), names)
    }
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
    match kind {
        ModelKind::Powertrain => {
            let m = powertrain_model(cfg, design, profile)?;
            let atol = m.atol(models::X_REF, frac);
            visit_with(cfg, &m, atol, &POWERTRAIN_STATE_NAMES, v)
        }
        _ => {
            let m = full_model(cfg, design, profile)?;
            let atol = m.atol(models::X_REF, frac);
            visit_with(cfg, &m, atol, &FULL_STATE_NAMES, v)
        }
    }
}

/// Hands every sample of a run to a row builder.
struct SamplesVisitor<'a, F> {
    window: &'a Window<f64>,
    row: F,
}

impl<F: FnMut(f64, &[f64]) -> Vec<f64>> ModelVisitor for SamplesVisitor<'_, F> {
    type Out = Vec<Vec<f64>>;
    fn visit<M: Model<f64, N> + Sync, I: Integrator<f64, N>, const N: usize>(
        mut self,
        model: &M,
        integ: I,
        names: &'static [&'static str],
    ) -> Result<Vec<Vec<f64>>, HemoptError> {
        let mut rows = Vec::new();
        models::run_samples(model, integ, self.window, names, |t, y| {
            rows.push((self.row)(t, y));
        })?;
        Ok(rows)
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
    match kind {
        ModelKind::Powertrain => {
            let m = powertrain_model(cfg, design, profile)?;
            let atol = m.atol(models::X_REF, frac);
            let row = |t: f64, y: &[f64]| {
                let mut state = [0.0; POWERTRAIN_STATES];
                state.copy_from_slice(y);
                let s = m.sample(t, &state);
                vec![
                    s.t_s,
                    s.rpm,
                    s.ground_vertical_force_n,
                    s.mount1_vertical_force_n,
                    s.mount2_vertical_force_n,
                    s.mount3_vertical_force_n,
                    s.engine_vertical_m,
                ]
            };
            let v = SamplesVisitor { window, row };
            let rows = visit_with(cfg, &m, atol, &POWERTRAIN_STATE_NAMES, v)?;
            Ok((POWERTRAIN_COLUMNS.to_vec(), rows))
        }
        _ => {
            let m = full_model(cfg, design, profile)?;
            let atol = m.atol(models::X_REF, frac);
            let row = |t: f64, y: &[f64]| {
                let mut state = [0.0; FULL_STATES];
                state.copy_from_slice(y);
                let s = m.sample(t, &state);
                vec![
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
                ]
            };
            let v = SamplesVisitor { window, row };
            let rows = visit_with(cfg, &m, atol, &FULL_STATE_NAMES, v)?;
            Ok((FULL_COLUMNS.to_vec(), rows))
        }
    }
}
