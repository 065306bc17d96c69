//! The model registry: the one place that turns a configuration, a model number
//! and a design into a runnable model with its integrator — what `objective`,
//! `simulate`, `optimize`, the studies and `reproduce` all call.
//!
//! - [`ModelKind`]: the paper's three models; every dispatch over them is an
//!   exhaustive `match` in this module;
//! - [`visit_model`]: build a model and hand it, with the configured integrator
//!   ([`integrator`]), to a [`ModelVisitor`] (the models' state sizes differ, so
//!   work on them is written once, generic over the size);
//! - [`evaluate`]: the objective of a design; [`baseline`]: the baseline's, computed
//!   once per configuration;
//! - [`series`]: time series of any model, streamed row by row;
//! - [`duty`]: model No. 1 under each duty of the mount (run-up, idle, road,
//!   idle on the road) and its ride-comfort and shake measures;
//! - [`reduced`]: models No. 2 and No. 3 under the low-speed duties, the road
//!   reaching them through their base as model No. 1's body moved on it.

pub mod baseline;
pub mod duty;
pub mod integrator;
pub mod reduced;
pub mod series;

use hemopt_core::excitation::{OrderCoeffs, SpeedProfile};
use hemopt_core::hem::{Design, HemParams};
use hemopt_core::objective::{band_limited_mean_square, simulate_sampled, Model, Window};
use hemopt_core::ode::{Integrator, Stats};
use hemopt_core::single::{SingleMount, SingleSolve, SINGLE_STATES, SINGLE_STATE_NAMES};
use serde::Serialize;

pub use integrator::AnyIntegrator;

use crate::config::Config;
use crate::error::HemoptError;
use crate::vehicle::full::{FullVehicleModel, FULL_STATES, FULL_STATE_NAMES};
use crate::vehicle::powertrain::{PowertrainModel, POWERTRAIN_STATES, POWERTRAIN_STATE_NAMES};
use crate::vehicle::VehicleSolve;

/// The three models of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ModelKind {
    /// Model No. 1: the 13-DOF full vehicle (objective: driver-seat acceleration).
    Full,
    /// Model No. 2: the 6-DOF engine on three HEMs to ground (transmitted force).
    Powertrain,
    /// Model No. 3: a mass on one HEM (transmitted force).
    Single,
}

impl ModelKind {
    /// From the paper's number 1, 2 or 3.
    pub fn from_number(n: u8) -> Result<Self, HemoptError> {
        match n {
            1 => Ok(ModelKind::Full),
            2 => Ok(ModelKind::Powertrain),
            3 => Ok(ModelKind::Single),
            _ => Err(HemoptError::Input {
                field: "--model".into(),
                message: format!("{n} is not a model: allowed 1, 2 or 3"),
            }),
        }
    }
    /// The paper's number.
    pub fn number(self) -> u8 {
        match self {
            ModelKind::Full => 1,
            ModelKind::Powertrain => 2,
            ModelKind::Single => 3,
        }
    }
    /// What the objective measures, with its unit.
    pub fn objective_signal(self) -> &'static str {
        match self {
            ModelKind::Full => "driver-seat vertical acceleration (m/s^2)",
            ModelKind::Powertrain | ModelKind::Single => {
                "vertical force transmitted to the ground (N)"
            }
        }
    }
    /// The unit of the objective (a mean square of the signal).
    pub fn objective_unit(self) -> &'static str {
        match self {
            ModelKind::Full => "(m/s^2)^2",
            ModelKind::Powertrain | ModelKind::Single => "N^2",
        }
    }
}

/// Design ratios as `--ratios` takes them: `0.5000,1.9708,0.5000,1.4177,0.7770`
/// (four decimals; `--json` gives every digit).
pub fn format_ratios(ratios: &[f64]) -> String {
    let v: Vec<String> = ratios.iter().map(|r| format!("{r:.4}")).collect();
    v.join(",")
}

/// An objective value with the work it took.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Evaluation {
    /// Band-limited mean square of the model's signal.
    pub objective: f64,
    /// Largest filtered magnitude of the signal in the window.
    pub peak: f64,
    /// Integrator statistics.
    #[serde(skip)]
    pub stats: Stats,
}

/// Run `model` with `integ`, sampling `window`.
pub fn run_objective<M: Model<f64, N>, I: Integrator<f64, N, M>, const N: usize>(
    model: &M,
    mut integ: I,
    window: &Window<f64>,
    names: &'static [&'static str],
) -> Result<Evaluation, HemoptError> {
    let acc = band_limited_mean_square(model, &mut integ, window)
        .map_err(|e| HemoptError::sim(e, names))?;
    let objective = acc.mean_square();
    if !objective.is_finite() {
        return Err(HemoptError::sim(
            hemopt_core::OdeError::NonFinite {
                t: window.t_end(),
                index: 0,
            },
            names,
        ));
    }
    Ok(Evaluation {
        objective,
        peak: acc.peak(),
        stats: integ.stats(),
    })
}

/// Integrate `model` with `integ` and hand every sample to `f`.
pub fn run_samples<
    M: Model<f64, N>,
    I: Integrator<f64, N, M>,
    F: FnMut(f64, &[f64; N]),
    const N: usize,
>(
    model: &M,
    mut integ: I,
    window: &Window<f64>,
    names: &'static [&'static str],
    f: F,
) -> Result<Stats, HemoptError> {
    simulate_sampled(model, &mut integ, window, f).map_err(|e| HemoptError::sim(e, names))?;
    Ok(integ.stats())
}

/// The vertical engine force of eq. (11) (paper x axis, upward).
pub fn vertical_engine_force(cfg: &Config) -> OrderCoeffs<f64> {
    cfg.engine.coefficients().vertical_force()
}

/// The reference stroke for absolute tolerances (m).
pub const X_REF: f64 = 1e-3;

/// Model No. 3 for `design` over `profile`.
pub fn single_model(
    cfg: &Config,
    design: &dyn Design<f64>,
    profile: SpeedProfile<f64>,
) -> Result<SingleMount<f64>, HemoptError> {
    let hem: HemParams<f64> = cfg.hem.params()?.with_design(design)?;
    Ok(cfg.single_model(hem, profile, &vertical_engine_force(cfg))?)
}

/// Model No. 2 for `design` over `profile`.
pub fn powertrain_model(
    cfg: &Config,
    design: &dyn Design<f64>,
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
    design: &dyn Design<f64>,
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

/// Something to do with a model whatever its state size: the way to be generic
/// over the three models, whose state arrays have different lengths.
pub trait ModelVisitor {
    /// The result.
    type Out;
    /// Work on `model` with the integrator the configuration asks for, fresh.
    fn visit<M: Model<f64, N> + Sync, I: Integrator<f64, N, M>, const N: usize>(
        self,
        model: &M,
        integ: I,
        names: &'static [&'static str],
    ) -> Result<Self::Out, HemoptError>;
}

/// Build model `kind` for `design` over `profile` and hand it, with the configured
/// integrator, to `v`.
pub fn visit_model<V: ModelVisitor>(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
    profile: SpeedProfile<f64>,
    v: V,
) -> Result<V::Out, HemoptError> {
    let frac = cfg.integrator.atol_frac;
    match kind {
        ModelKind::Single => {
            let m = single_model(cfg, design, profile)?;
            let integ = AnyIntegrator::<SINGLE_STATES, SingleSolve<f64>>::from_config(
                cfg,
                m.atol(X_REF, frac),
            )?;
            v.visit(&m, integ, &SINGLE_STATE_NAMES)
        }
        ModelKind::Powertrain => {
            let m = powertrain_model(cfg, design, profile)?;
            let integ = AnyIntegrator::<POWERTRAIN_STATES, VehicleSolve>::from_config(
                cfg,
                m.atol(X_REF, frac),
            )?;
            v.visit(&m, integ, &POWERTRAIN_STATE_NAMES)
        }
        ModelKind::Full => {
            let m = full_model(cfg, design, profile)?;
            let integ =
                AnyIntegrator::<FULL_STATES, VehicleSolve>::from_config(cfg, m.atol(X_REF, frac))?;
            v.visit(&m, integ, &FULL_STATE_NAMES)
        }
    }
}

struct ObjectiveVisitor {
    window: Window<f64>,
}

impl ModelVisitor for ObjectiveVisitor {
    type Out = Evaluation;
    fn visit<M: Model<f64, N> + Sync, I: Integrator<f64, N, M>, const N: usize>(
        self,
        model: &M,
        integ: I,
        names: &'static [&'static str],
    ) -> Result<Evaluation, HemoptError> {
        run_objective(model, integ, &self.window, names)
    }
}

/// The objective of `kind` for `design` on the configured run-up.
pub fn evaluate(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
) -> Result<Evaluation, HemoptError> {
    let window = cfg.window()?;
    let profile = cfg.run_up.profile()?;
    visit_model(cfg, kind, design, profile, ObjectiveVisitor { window })
}
