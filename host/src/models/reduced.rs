//! The low-speed duties of models No. 2 and No. 3 (`docs/model.md` §21): the
//! engine at idle on the still ground, and the road, which these models feel only
//! through their base.
//!
//! - **road**: the base moves as model No. 1's body did on the same road with the
//!   baseline mounts, recorded once per configuration ([`record_body_motion`]) and
//!   carried to model No. 2's mounts as the body's rigid motion and to model
//!   No. 3's mount as the mean vertical motion of the three base points
//!   (`vehicle::base`); the engine is off;
//! - **idle**: eq. (11) at `[idle] rpm`, the base still.
//!
//! Measures ([`ReducedMeasures`]), over the duty's window: the `W_k`-weighted RMS
//! of the vertical force transmitted to the base (the model's own objective
//! signal, weighted as model No. 1 weights the seat), and each mount's relative
//! motion along its axis, RMS and peak (mm).

use std::sync::Arc;

use hemopt_core::comfort::WeightedRms;
use hemopt_core::excitation::OrderCoeffs;
use hemopt_core::hem::Design;
use hemopt_core::objective::{Model, WindowStats};
use hemopt_core::ode::{Integrator, Stats};
use hemopt_core::single::{SingleSolve, SINGLE_STATES, SINGLE_STATE_NAMES};
use serde::Serialize;

use super::duty::{run_duty, DutyPlan, MountMotion};
use super::{run_samples, vertical_engine_force, AnyIntegrator, ModelKind, X_REF};
use crate::config::Config;
use crate::engine::EngineCoefficients;
use crate::error::HemoptError;
use crate::road::body::BodyMotion;
use crate::vehicle::base::{BaseMaps, VerticalBase};
use crate::vehicle::powertrain::{PowertrainModel, POWERTRAIN_STATES, POWERTRAIN_STATE_NAMES};
use crate::vehicle::VehicleSolve;

/// The base of models No. 2 and No. 3 on the road: model No. 1's body motion and
/// the maps that carry it to them.
#[derive(Debug, Clone)]
pub struct ReducedBase {
    /// The body's motion.
    pub motion: Arc<BodyMotion>,
    /// The maps to model No. 2's mounts and model No. 3's mount.
    pub maps: BaseMaps,
}

/// Record model No. 1's body under `plan` (a road duty) with the baseline design:
/// every sample from `t = 0` to the window's end.
pub fn record_body_motion(cfg: &Config, plan: &DutyPlan) -> Result<ReducedBase, HemoptError> {
    let baseline = cfg.design_space()?.baseline();
    let mut samples = Vec::new();
    run_duty(cfg, plan, &baseline, |m, t, y, _| {
        samples.push(m.body_sample(t, y))
    })?;
    let motion = BodyMotion::new(1.0 / plan.window.sample_rate_hz(), samples)?;
    Ok(ReducedBase {
        motion: Arc::new(motion),
        maps: BaseMaps::of(&cfg.vehicle).map_err(HemoptError::Vehicle)?,
    })
}

/// What a low-speed duty measures of a design in model No. 2 or No. 3.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReducedMeasures {
    /// The vertical force transmitted to the base, ISO 2631-1 `W_k`-weighted, RMS
    /// over the window (N).
    pub force_wk_rms_n: f64,
    /// Each mount's relative motion along its axis (one for model No. 3).
    pub mounts: Vec<MountMotion>,
    /// Integrator statistics.
    #[serde(skip)]
    pub stats: Stats,
}

/// The measures of `design` in model `kind` (No. 2 or No. 3) under `plan`, on
/// `base` when the plan has a road, which it then needs (model No. 1 is
/// `duty::evaluate_duty`'s).
pub fn evaluate_reduced_duty(
    cfg: &Config,
    kind: ModelKind,
    plan: &DutyPlan,
    base: Option<&ReducedBase>,
    design: &dyn Design<f64>,
) -> Result<ReducedMeasures, HemoptError> {
    let frac = cfg.integrator.atol_frac;
    let base = match (plan.road.is_some(), base) {
        (true, Some(b)) => Some(b),
        (true, None) => {
            return Err(HemoptError::Input {
                field: "--duty".into(),
                message: format!(
                    "{} on model No. {} needs model No. 1's body motion on the road",
                    plan.duty.name(),
                    kind.number()
                ),
            })
        }
        (false, _) => None,
    };
    match kind {
        ModelKind::Single => {
            let hem = cfg.hem.params()?.with_design(design)?;
            let forcing = if plan.engine_on {
                vertical_engine_force(cfg)
            } else {
                OrderCoeffs::default()
            };
            let m = cfg.single_model(hem, plan.profile, &forcing)?;
            let atol = m.atol(X_REF, frac);
            let integ = AnyIntegrator::<SINGLE_STATES, SingleSolve<f64>>::from_config(cfg, atol)?;
            let compression = |y: &[f64; SINGLE_STATES]| vec![y[0]];
            match base {
                Some(b) => {
                    let vertical = VerticalBase::new(b.motion.clone(), &b.maps);
                    let m = m.on_base(&vertical);
                    measure(&m, integ, plan, &SINGLE_STATE_NAMES, compression)
                }
                None => measure(&m, integ, plan, &SINGLE_STATE_NAMES, compression),
            }
        }
        ModelKind::Powertrain => {
            let forcing = if plan.engine_on {
                cfg.engine.coefficients()
            } else {
                EngineCoefficients::zero()
            };
            let mut m = PowertrainModel::new(
                &cfg.vehicle.powertrain,
                &cfg.hem.params()?,
                design,
                forcing,
                plan.profile,
            )
            .map_err(HemoptError::Vehicle)?;
            if let Some(b) = base {
                m = m.on_base(b.motion.clone(), &b.maps);
            }
            let atol = m.atol(X_REF, frac);
            let integ = AnyIntegrator::<POWERTRAIN_STATES, VehicleSolve>::from_config(cfg, atol)?;
            measure(&m, integ, plan, &POWERTRAIN_STATE_NAMES, |y| {
                m.mount_compressions(y).to_vec()
            })
        }
        ModelKind::Full => Err(HemoptError::Input {
            field: "--model".into(),
            message: "model No. 1's duties are measured by `duty::evaluate_duty`".into(),
        }),
    }
}

/// Run `m` over `plan`'s window: the `W_k` RMS of its output (the transmitted
/// vertical force) and the motion of each mount, `compressions(y)` in m.
fn measure<M: Model<f64, N>, I: Integrator<f64, N, M>, const N: usize>(
    m: &M,
    integ: I,
    plan: &DutyPlan,
    names: &'static [&'static str],
    compressions: impl Fn(&[f64; N]) -> Vec<f64>,
) -> Result<ReducedMeasures, HemoptError> {
    let t0 = plan.window.t_start();
    let mut force = WeightedRms::new(plan.window.sample_rate_hz(), t0)?;
    let mut mounts: Vec<WindowStats<f64>> = Vec::new();
    let stats = run_samples(m, integ, &plan.window, names, |t, y| {
        force.push(t, m.output(t, y));
        let x = compressions(y);
        mounts.resize(x.len(), WindowStats::new(t0));
        for (s, x) in mounts.iter_mut().zip(x) {
            s.push(t, 1e3 * x);
        }
    })?;
    let out = ReducedMeasures {
        force_wk_rms_n: force.rms(),
        mounts: mounts
            .iter()
            .map(|s| MountMotion {
                rms_mm: s.rms(),
                peak_mm: s.peak(),
            })
            .collect(),
        stats,
    };
    if !out.force_wk_rms_n.is_finite() || out.mounts.iter().any(|m| !m.rms_mm.is_finite()) {
        return Err(HemoptError::sim(
            hemopt_core::OdeError::NonFinite {
                t: plan.window.t_end(),
                index: 0,
            },
            names,
        ));
    }
    Ok(out)
}
