//! The duties of a mount in model No. 1 and their measures (`docs/model.md` §19):
//!
//! - **run-up**: the engine's run-up, the paper's objective ([`super::evaluate`]);
//! - **idle**: the engine at `[idle] rpm`, eq. (11) at that constant speed;
//! - **road**: the engine off, the tyres on the `[road]` (ISO 8608 profile,
//!   obstacle);
//! - **idle+road**: both at once.
//!
//! Measures, averaged over the duty's window: the driver-seat vertical
//! acceleration weighted by ISO 2631-1's `W_k`, as an RMS (m/s²) — the duty's
//! objective, [`DutyMeasures::objective`] — and at each mount the relative motion
//! of engine and body along the mount's axis (the compression the fluid sees),
//! RMS and peak (mm), the shake measure.

use std::sync::Arc;

use hemopt_core::comfort::WeightedRms;
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::Design;
use hemopt_core::objective::{Window, WindowStats};
use hemopt_core::ode::Stats;
use serde::{Deserialize, Serialize};

use super::{run_samples, AnyIntegrator, X_REF};
use crate::config::Config;
use crate::engine::EngineCoefficients;
use crate::error::HemoptError;
use crate::road::{Road, WheelInput, WHEELS};
use crate::vehicle::full::{FullVehicleModel, FULL_STATES, FULL_STATE_NAMES};
use crate::vehicle::{VehicleSolve, MOUNTS};

/// A duty of the mount.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Duty {
    /// The configured run-up (the paper's objective).
    RunUp,
    /// The engine at idle speed on a still ground.
    Idle,
    /// The road, engine off.
    Road,
    /// The engine at idle speed on the road.
    #[serde(rename = "idle+road")]
    IdleRoad,
}

/// The names `--duty` takes, in order.
pub const DUTY_NAMES: [&str; 4] = ["runup", "idle", "road", "idle+road"];

impl Duty {
    /// From its name (`field`: the option that gave it).
    pub fn parse(field: &str, text: &str) -> Result<Self, HemoptError> {
        match text.trim() {
            "runup" => Ok(Duty::RunUp),
            "idle" => Ok(Duty::Idle),
            "road" => Ok(Duty::Road),
            "idle+road" => Ok(Duty::IdleRoad),
            other => Err(HemoptError::Input {
                field: field.into(),
                message: format!("`{other}` is not a duty: allowed {}", DUTY_NAMES.join(", ")),
            }),
        }
    }
    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Duty::RunUp => "runup",
            Duty::Idle => "idle",
            Duty::Road => "road",
            Duty::IdleRoad => "idle+road",
        }
    }
    /// Whether the engine runs at idle speed.
    pub fn idle(self) -> bool {
        matches!(self, Duty::Idle | Duty::IdleRoad)
    }
    /// Whether the tyres are on the road.
    pub fn road(self) -> bool {
        matches!(self, Duty::Road | Duty::IdleRoad)
    }
}

/// A duty made concrete under a configuration: the engine's speed and forcing,
/// the road, the window. Build it once and evaluate any number of designs.
#[derive(Debug, Clone)]
pub struct DutyPlan {
    /// The duty.
    pub duty: Duty,
    /// The engine's speed profile.
    pub profile: SpeedProfile<f64>,
    /// Whether eq. (11) drives the engine.
    pub engine_on: bool,
    /// The road (none: a still ground).
    pub road: Option<Arc<Road>>,
    /// Sampling and averaging: from the settle time to its end.
    pub window: Window<f64>,
}

/// The wheelbase of the configured vehicle (m).
pub fn wheelbase_m(cfg: &Config) -> f64 {
    let s = &cfg.vehicle.suspension;
    (s.rear.position_x_m - s.front.position_x_m).abs()
}

impl DutyPlan {
    /// The plan of `duty` under `cfg`. The run-up duty's measures here are the
    /// seat's `W_k` RMS and the mounts' motion over the run-up's window; its
    /// objective stays [`super::evaluate`]'s.
    pub fn new(cfg: &Config, duty: Duty) -> Result<Self, HemoptError> {
        let fs = cfg.objective.sample_rate_hz;
        let (profile, settle, duration) = match duty {
            Duty::RunUp => {
                let p = cfg.run_up.profile()?;
                (p, cfg.run_up.t_settle_s, cfg.run_up.t_ramp_s)
            }
            Duty::Idle => (idle_profile(cfg)?, cfg.idle.settle_s, cfg.idle.duration_s),
            // The engine's speed is only a label without its forcing.
            Duty::Road => (idle_profile(cfg)?, cfg.road.settle_s, cfg.road.duration_s),
            Duty::IdleRoad => (
                idle_profile(cfg)?,
                cfg.road.settle_s.max(cfg.idle.settle_s),
                cfg.road.duration_s,
            ),
        };
        let window = Window::new(fs, cfg.objective.cutoff_hz, settle, settle + duration)?;
        // The W_k filter needs its sample rate; refuse it here, named.
        WeightedRms::new(fs, settle).map_err(|e| hemopt_core::ParamError {
            field: "objective.sample_rate_hz",
            ..e
        })?;
        let road = if duty.road() {
            Some(Arc::new(Road::new(&cfg.road, wheelbase_m(cfg))?))
        } else {
            None
        };
        Ok(DutyPlan {
            duty,
            profile,
            engine_on: duty == Duty::RunUp || duty.idle(),
            road,
            window,
        })
    }

    /// Simulated time of one evaluation (s).
    pub fn seconds(&self) -> f64 {
        self.window.t_end()
    }
}

fn idle_profile(cfg: &Config) -> Result<SpeedProfile<f64>, HemoptError> {
    SpeedProfile::constant(cfg.idle.rpm).map_err(|e| {
        hemopt_core::ParamError {
            field: "idle.rpm",
            ..e
        }
        .into()
    })
}

/// The relative motion of one mount, engine against body along its axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MountMotion {
    /// RMS over the window (mm).
    pub rms_mm: f64,
    /// Largest magnitude in the window (mm).
    pub peak_mm: f64,
}

/// What a duty measures of a design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DutyMeasures {
    /// Driver-seat vertical acceleration, ISO 2631-1 `W_k`-weighted, RMS over
    /// the window (m/s²).
    pub seat_wk_rms_m_s2: f64,
    /// Its largest weighted magnitude in the window (m/s²).
    pub seat_wk_peak_m_s2: f64,
    /// Each mount's relative motion along its axis.
    pub mounts: [MountMotion; MOUNTS],
}

impl DutyMeasures {
    /// The duty's scalar objective: the seat's `W_k` RMS (m/s²).
    pub fn objective(&self) -> f64 {
        self.seat_wk_rms_m_s2
    }
}

/// The measures of a design with the work they took.
#[derive(Debug, Clone, Copy)]
pub struct DutyEvaluation {
    /// The measures.
    pub measures: DutyMeasures,
    /// Integrator statistics.
    pub stats: Stats,
}

/// Model No. 1 for `design` under `plan` (the engine's forcing on or off, the
/// tyres on its road).
pub fn duty_model(
    cfg: &Config,
    plan: &DutyPlan,
    design: &dyn Design<f64>,
) -> Result<FullVehicleModel, HemoptError> {
    let forcing = if plan.engine_on {
        cfg.engine.coefficients()
    } else {
        EngineCoefficients::zero()
    };
    let m = FullVehicleModel::new(
        &cfg.vehicle,
        &cfg.hem.params()?,
        design,
        forcing,
        plan.profile,
    )
    .map_err(HemoptError::Vehicle)?;
    match &plan.road {
        Some(r) => {
            let input: Arc<dyn WheelInput> = r.clone();
            m.with_road(input).map_err(HemoptError::Vehicle)
        }
        None => Ok(m),
    }
}

/// Run model No. 1 for `design` under `plan` and hand every sample, with its
/// `W_k`-weighted seat acceleration, to `f` (after the measures have taken it).
pub fn run_duty<F: FnMut(&FullVehicleModel, f64, &[f64; FULL_STATES], f64)>(
    cfg: &Config,
    plan: &DutyPlan,
    design: &dyn Design<f64>,
    mut f: F,
) -> Result<DutyEvaluation, HemoptError> {
    let m = duty_model(cfg, plan, design)?;
    let integ = AnyIntegrator::<FULL_STATES, VehicleSolve>::from_config(
        cfg,
        m.atol(X_REF, cfg.integrator.atol_frac),
    )?;
    let t0 = plan.window.t_start();
    let mut seat = WeightedRms::new(plan.window.sample_rate_hz(), t0)?;
    let mut mounts = [WindowStats::new(t0); MOUNTS];
    let stats = run_samples(&m, integ, &plan.window, &FULL_STATE_NAMES, |t, y| {
        let wk = seat.push(t, m.seat_acceleration(y));
        for (s, x) in mounts.iter_mut().zip(m.mount_compressions(y)) {
            s.push(t, 1e3 * x);
        }
        f(&m, t, y, wk);
    })?;
    let measures = DutyMeasures {
        seat_wk_rms_m_s2: seat.rms(),
        seat_wk_peak_m_s2: seat.peak(),
        mounts: mounts.map(|s| MountMotion {
            rms_mm: s.rms(),
            peak_mm: s.peak(),
        }),
    };
    if !measures.seat_wk_rms_m_s2.is_finite()
        || measures.mounts.iter().any(|m| !m.rms_mm.is_finite())
    {
        return Err(HemoptError::sim(
            hemopt_core::OdeError::NonFinite {
                t: plan.window.t_end(),
                index: 0,
            },
            &FULL_STATE_NAMES,
        ));
    }
    Ok(DutyEvaluation { measures, stats })
}

/// The measures of `design` under `plan`.
pub fn evaluate_duty(
    cfg: &Config,
    plan: &DutyPlan,
    design: &dyn Design<f64>,
) -> Result<DutyEvaluation, HemoptError> {
    run_duty(cfg, plan, design, |_, _, _, _| {})
}

/// Columns of a duty's time series.
pub const DUTY_COLUMNS: [&str; 14] = [
    "t_s",
    "engine_speed_rpm",
    "seat_acceleration_m_s2",
    "seat_acceleration_wk_m_s2",
    "mount1_relative_motion_mm",
    "mount2_relative_motion_mm",
    "mount3_relative_motion_mm",
    "road_front_left_m",
    "road_rear_left_m",
    "road_rear_right_m",
    "road_front_right_m",
    "body_heave_m",
    "body_roll_rad",
    "body_pitch_rad",
];

/// Simulate `design` under `plan` and hand each row (in the order of
/// [`DUTY_COLUMNS`]) to `sink`; the first sink error stops the rows. Returns
/// the rows written and the measures.
pub fn simulate_duty<S: FnMut(&[f64]) -> Result<(), HemoptError>>(
    cfg: &Config,
    plan: &DutyPlan,
    design: &dyn Design<f64>,
    mut sink: S,
) -> Result<(u64, DutyEvaluation), HemoptError> {
    let mut failed: Option<HemoptError> = None;
    let mut rows = 0u64;
    let e = run_duty(cfg, plan, design, |m, t, y, wk| {
        if failed.is_some() {
            return;
        }
        let x = m.mount_compressions(y);
        let road = m.road_inputs(t).unwrap_or([(0.0, 0.0); WHEELS]);
        let row = [
            t,
            if plan.engine_on {
                plan.profile.rpm(t)
            } else {
                0.0
            },
            m.seat_acceleration(y),
            wk,
            1e3 * x[0],
            1e3 * x[1],
            1e3 * x[2],
            road[0].0,
            road[1].0,
            road[2].0,
            road[3].0,
            y[6],
            y[7],
            y[8],
        ];
        match sink(&row) {
            Ok(()) => rows += 1,
            Err(err) => failed = Some(err),
        }
    })?;
    match failed {
        Some(err) => Err(err),
        None => Ok((rows, e)),
    }
}
