//! One place that turns a configuration, a model number and a design into an
//! objective value: what `objective`, `optimize` and `reproduce` all call.

use hemopt_core::excitation::{OrderCoeffs, SpeedProfile};
use hemopt_core::hem::{DesignRatios, HemParams, N_DESIGN};
use hemopt_core::objective::{band_limited_mean_square, simulate_sampled, Model, Window};
use hemopt_core::ode::{Dopri5, Integrator, Rk4, Rosenbrock23, Stats, Tolerances};
use hemopt_core::single::{SingleMount, SINGLE_STATES, SINGLE_STATE_NAMES};
use serde::Serialize;

use crate::config::{Config, Method};
use crate::error::HemoptError;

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
            _ => "vertical force transmitted to the ground (N)",
        }
    }
}

/// Parse `"KR,C1,II,RI,CB"` into validated design ratios.
pub fn parse_ratios(text: &str) -> Result<DesignRatios<f64>, HemoptError> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != N_DESIGN {
        return Err(HemoptError::Input {
            field: "--ratios".into(),
            message: format!(
                "expected {N_DESIGN} comma-separated ratios K_r,C_1,I_i,R_i,C_b, got {}",
                parts.len()
            ),
        });
    }
    let mut v = [0.0; N_DESIGN];
    for ((slot, part), name) in v.iter_mut().zip(&parts).zip(hemopt_core::hem::DESIGN_NAMES) {
        *slot = part.parse::<f64>().map_err(|_| HemoptError::Input {
            field: "--ratios".into(),
            message: format!("{name} = `{part}` is not a number; allowed [0.5, 2]"),
        })?;
    }
    Ok(DesignRatios::new(v)?)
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

/// Run `model` with the configured integrator, sampling `window`.
pub fn run_objective<M: Model<f64, N>, const N: usize>(
    cfg: &Config,
    model: &M,
    atol: [f64; N],
    window: &Window<f64>,
    names: &'static [&'static str],
) -> Result<Evaluation, HemoptError> {
    let ic = &cfg.integrator;
    let (acc, stats) = match ic.method {
        Method::Rosenbrock23 => {
            let mut integ =
                Rosenbrock23::adaptive(Tolerances::new(ic.rtol, atol, 1e-14, ic.h_max_s));
            let acc = band_limited_mean_square(model, &mut integ, window);
            (acc, integ.stats())
        }
        Method::Dopri5 => {
            let mut integ = Dopri5::new(Tolerances::new(ic.rtol, atol, 1e-14, ic.h_max_s));
            let acc = band_limited_mean_square(model, &mut integ, window);
            (acc, Integrator::<f64, N>::stats(&integ))
        }
        Method::Rk4 => {
            let mut integ = Rk4::new(ic.rk4_step_s);
            let acc = band_limited_mean_square(model, &mut integ, window);
            (acc, Integrator::<f64, N>::stats(&integ))
        }
    };
    let acc = acc.map_err(|e| HemoptError::sim(e, names))?;
    let objective = acc.mean_square();
    if !objective.is_finite() {
        return Err(HemoptError::sim(
            hemopt_core::OdeError::NonFinite {
                t: window.t_end,
                index: 0,
            },
            names,
        ));
    }
    Ok(Evaluation {
        objective,
        peak: acc.peak(),
        stats,
    })
}

/// Integrate `model` with the configured integrator and hand every sample to `f`.
pub fn run_samples<M: Model<f64, N>, F: FnMut(f64, &[f64; N]), const N: usize>(
    cfg: &Config,
    model: &M,
    atol: [f64; N],
    window: &Window<f64>,
    names: &'static [&'static str],
    f: F,
) -> Result<Stats, HemoptError> {
    let ic = &cfg.integrator;
    let r = match ic.method {
        Method::Rosenbrock23 => {
            let mut integ =
                Rosenbrock23::adaptive(Tolerances::new(ic.rtol, atol, 1e-14, ic.h_max_s));
            simulate_sampled(model, &mut integ, window, f).map(|_| integ.stats())
        }
        Method::Dopri5 => {
            let mut integ = Dopri5::new(Tolerances::new(ic.rtol, atol, 1e-14, ic.h_max_s));
            simulate_sampled(model, &mut integ, window, f)
                .map(|_| Integrator::<f64, N>::stats(&integ))
        }
        Method::Rk4 => {
            let mut integ = Rk4::new(ic.rk4_step_s);
            simulate_sampled(model, &mut integ, window, f)
                .map(|_| Integrator::<f64, N>::stats(&integ))
        }
    };
    r.map_err(|e| HemoptError::sim(e, names))
}

/// The vertical engine force of eq. (11) (paper x axis, upward).
pub fn vertical_engine_force(cfg: &Config) -> OrderCoeffs<f64> {
    crate::wiring::vertical_engine_force(cfg)
}

/// The reference stroke for absolute tolerances (m).
pub const X_REF: f64 = 1e-3;

/// Model No. 3 for `design` over `profile`.
pub fn single_model(
    cfg: &Config,
    design: &DesignRatios<f64>,
    profile: SpeedProfile<f64>,
) -> Result<SingleMount<f64>, HemoptError> {
    let hem: HemParams<f64> = cfg.hem.params()?.with_design(design)?;
    Ok(cfg.single_model(hem, profile, &vertical_engine_force(cfg))?)
}

/// The objective of `kind` for `design` on the configured run-up.
pub fn evaluate(
    cfg: &Config,
    kind: ModelKind,
    design: &DesignRatios<f64>,
) -> Result<Evaluation, HemoptError> {
    let window = cfg.window()?;
    let profile = cfg.run_up.profile()?;
    match kind {
        ModelKind::Single => {
            let m = single_model(cfg, design, profile)?;
            let atol = m.atol(X_REF, cfg.integrator.atol_frac);
            run_objective::<_, SINGLE_STATES>(cfg, &m, atol, &window, &SINGLE_STATE_NAMES)
        }
        ModelKind::Powertrain | ModelKind::Full => crate::wiring::evaluate_vehicle(cfg, kind, design, profile, &window),
    }
}
