//! What a model runs under: a [`Scenario`], built once from the configuration and
//! handed to every evaluation that shares it.
//!
//! A scenario is one of the mount's duties ([`Duty`], `docs/model.md` §19) or a
//! run at a constant engine speed:
//!
//! - **run-up**: the engine's run-up, the paper's objective (`[run_up]`);
//! - **idle**: the engine at `[idle] rpm` on a still ground;
//! - **road**: the engine off, the tyres on the `[road]`;
//! - **idle+road**: both at once;
//! - **driven**: the engine at a given speed profile for a given time
//!   (`simulate --rpm`, the steady states of Fig. 3);
//! - **drive-away**: from idle through the switching speed of the switchable
//!   mount (`[switch]`, `docs/model.md` §24).
//!
//! Each fixes the engine's speed profile, whether eq. (11) drives the engine,
//! the road (if any) and the sampling window: from the settle time to the end
//! of the run. The window of every scenario is built here and nowhere else; the
//! settle time of a run is its window's start.
//!
//! On a road, models No. 2 and No. 3 feel it through their base, which moves as
//! model No. 1's body did on the same road with the baseline mounts
//! (recorded by `models::base`); a scenario carries that record once it is made
//! ([`Scenario::with_base`]).

use std::sync::Arc;

use hemopt_core::comfort::WeightedRms;
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::objective::Window;
use hemopt_core::ParamError;
use serde::Serialize;

use crate::config::Config;
use crate::error::HemoptError;
use crate::road::Road;
use crate::vehicle::base::BodyBase;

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

/// The conditions of a run, validated.
#[derive(Debug, Clone)]
pub struct Scenario {
    duty: Option<Duty>,
    profile: SpeedProfile<f64>,
    engine_on: bool,
    road: Option<Arc<Road>>,
    base: Option<Arc<BodyBase>>,
    window: Window<f64>,
}

/// The wheelbase of the configured vehicle (m).
pub fn wheelbase_m(cfg: &Config) -> f64 {
    let s = &cfg.vehicle.suspension;
    (s.rear.position_x_m - s.front.position_x_m).abs()
}

/// The longest run at constant speed (s), `hemopt simulate --duration` and the
/// Python package's `duration_s`.
pub const MAX_DURATION_S: f64 = 600.0;

impl Scenario {
    /// A run at the constant speed `rpm` for `duration_s`, the forcing on, the
    /// window the whole run; the errors name `fields` (the speed's and the
    /// duration's option, as the caller calls them).
    pub fn at_speed(
        cfg: &Config,
        rpm: f64,
        duration_s: f64,
        fields: (&str, &str),
    ) -> Result<Scenario, HemoptError> {
        use crate::error::{bound, num};
        let input = |field: &str, message: String| HemoptError::Input {
            field: field.into(),
            message,
        };
        let p = SpeedProfile::constant(rpm).map_err(|_| {
            input(
                fields.0,
                format!("{} is out of range: allowed (0, 20000]", num(rpm)),
            )
        })?;
        if !(duration_s.is_finite() && duration_s > 0.0 && duration_s <= MAX_DURATION_S) {
            return Err(input(
                fields.1,
                format!(
                    "{} is out of range: allowed (0, {}]",
                    num(duration_s),
                    bound(MAX_DURATION_S)
                ),
            ));
        }
        Scenario::driven(cfg, p, duration_s).map_err(|e| match e.field {
            "objective.t_start" => input(
                fields.1,
                format!(
                    "{} is shorter than one sample: allowed [{}, {}]",
                    num(duration_s),
                    bound(1.0 / cfg.objective.sample_rate_hz),
                    num(MAX_DURATION_S)
                ),
            ),
            _ => e.into(),
        })
    }

    /// The scenario of `duty` under `cfg`.
    pub fn new(cfg: &Config, duty: Duty) -> Result<Self, HemoptError> {
        let fs = cfg.objective.sample_rate_hz;
        let low = |settle: f64, duration: f64| {
            Window::new(fs, cfg.objective.cutoff_hz, settle, settle + duration)
        };
        let window = match duty {
            Duty::RunUp => cfg.run_up.window(&cfg.objective)?,
            Duty::Idle => low(cfg.idle.settle_s, cfg.idle.duration_s)?,
            Duty::Road => low(cfg.road.settle_s, cfg.road.duration_s)?,
            // The longer settle of the two, the road's duration.
            Duty::IdleRoad => low(
                cfg.road.settle_s.max(cfg.idle.settle_s),
                cfg.road.duration_s,
            )?,
        };
        // Without its forcing, the engine's speed is only a label.
        let profile = match duty {
            Duty::RunUp => cfg.run_up.profile()?,
            Duty::Idle | Duty::Road | Duty::IdleRoad => idle_profile(cfg)?,
        };
        // The W_k filter of the duties' measures needs its sample rate; refuse
        // it here, named.
        WeightedRms::new(fs, window.t_start()).map_err(|e| ParamError {
            field: "objective.sample_rate_hz",
            ..e
        })?;
        let road = if duty.road() {
            Some(Arc::new(Road::new(&cfg.road, wheelbase_m(cfg))?))
        } else {
            None
        };
        Ok(Scenario {
            duty: Some(duty),
            profile,
            engine_on: duty == Duty::RunUp || duty.idle(),
            road,
            base: None,
            window,
        })
    }

    /// The configured run-up.
    pub fn run_up(cfg: &Config) -> Result<Self, HemoptError> {
        Scenario::new(cfg, Duty::RunUp)
    }

    /// The engine driven by eq. (11) at `profile`'s speed for `seconds` (s) on
    /// a still ground, sampled from the start: `simulate --rpm`, the steady
    /// states of Fig. 3 (a constant speed), a run-up of the caller's own.
    pub fn driven(
        cfg: &Config,
        profile: SpeedProfile<f64>,
        seconds: f64,
    ) -> Result<Self, ParamError> {
        let window = Window::new(
            cfg.objective.sample_rate_hz,
            cfg.objective.cutoff_hz,
            0.0,
            seconds,
        )?;
        Ok(Scenario {
            duty: None,
            profile,
            engine_on: true,
            road: None,
            base: None,
            window,
        })
    }

    /// The drive-away of `[switch]`: `[idle] rpm` for `drive_idle_s`, then
    /// linearly to `drive_rpm` in `drive_ramp_s`, held for `drive_hold_s`, the
    /// forcing on from the start, a still ground; sampled from `drive_settle_s`.
    pub fn drive_away(cfg: &Config) -> Result<Self, HemoptError> {
        let s = cfg.switch();
        s.validate(cfg.idle.rpm)?;
        let profile =
            SpeedProfile::run_up(cfg.idle.rpm, s.drive_rpm, s.drive_idle_s, s.drive_ramp_s)
                .map_err(|e| ParamError {
                    field: match e.field {
                        "run_up.rpm_start" => "idle.rpm",
                        "run_up.rpm_end" => "switch.drive_rpm",
                        "run_up.t_settle" => "switch.drive_idle_s",
                        _ => "switch.drive_ramp_s",
                    },
                    ..e
                })?;
        let t_end = s.drive_idle_s + s.drive_ramp_s + s.drive_hold_s;
        let window = Window::new(
            cfg.objective.sample_rate_hz,
            cfg.objective.cutoff_hz,
            s.drive_settle_s,
            t_end,
        )?;
        Ok(Scenario {
            duty: None,
            profile,
            engine_on: true,
            road: None,
            base: None,
            window,
        })
    }

    /// The same scenario with model No. 1's body motion on its road, the base of
    /// models No. 2 and No. 3 there.
    pub fn with_base(mut self, base: Arc<BodyBase>) -> Self {
        self.base = Some(base);
        self
    }

    /// The duty, if the scenario is one.
    pub fn duty(&self) -> Option<Duty> {
        self.duty
    }
    /// Its name: the duty's, `constant speed` or `engine speed profile`.
    pub fn name(&self) -> &'static str {
        match self.duty {
            Some(d) => d.name(),
            None if self.profile.rpm(0.0) == self.profile.rpm(self.window.t_end()) => {
                "constant speed"
            }
            None => "engine speed profile",
        }
    }
    /// The engine's speed profile.
    pub fn profile(&self) -> &SpeedProfile<f64> {
        &self.profile
    }
    /// Whether eq. (11) drives the engine.
    pub fn engine_on(&self) -> bool {
        self.engine_on
    }
    /// The road under model No. 1's tyres (none: a still ground).
    pub fn road(&self) -> Option<&Arc<Road>> {
        self.road.as_ref()
    }
    /// Model No. 1's body on this road, once recorded.
    pub fn base(&self) -> Option<&Arc<BodyBase>> {
        self.base.as_ref()
    }
    /// Sampling and averaging: from the settle time to the end of the run.
    pub fn window(&self) -> &Window<f64> {
        &self.window
    }
    /// Simulated time of one run (s).
    pub fn seconds(&self) -> f64 {
        self.window.t_end()
    }
}

fn idle_profile(cfg: &Config) -> Result<SpeedProfile<f64>, HemoptError> {
    SpeedProfile::constant(cfg.idle.rpm).map_err(|e| {
        ParamError {
            field: "idle.rpm",
            ..e
        }
        .into()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_duty_has_its_window_and_forcing() {
        let cfg = Config::default();
        for (duty, engine, road, t0, t1) in [
            (Duty::RunUp, true, false, 1.46, 5.46),
            (Duty::Idle, true, false, 1.5, 3.5),
            (
                Duty::Road,
                false,
                true,
                cfg.road.settle_s,
                cfg.road.settle_s + cfg.road.duration_s,
            ),
        ] {
            let s = Scenario::new(&cfg, duty).ok();
            let s = s.as_ref();
            assert_eq!(s.map(Scenario::engine_on), Some(engine), "{duty:?}");
            assert_eq!(s.map(|s| s.road().is_some()), Some(road), "{duty:?}");
            let w = s.map(|s| (s.window().t_start(), s.window().t_end()));
            let (a, b) = w.unwrap_or((f64::NAN, f64::NAN));
            assert!(
                (a - t0).abs() < 1e-12 && (b - t1).abs() < 1e-9,
                "{duty:?}: {a} {b}"
            );
        }
        for name in DUTY_NAMES {
            assert_eq!(Duty::parse("--duty", name).ok().map(Duty::name), Some(name));
        }
    }
}
