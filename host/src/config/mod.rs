//! Configuration: TOML over built-in defaults. Every physical constant of hemopt
//! lives here, with its unit and provenance in `docs/parameters.md`.
//!
//! A configuration file overrides any subset of the defaults; unknown keys are
//! refused. [`RawConfig`] is the configuration as written, tables with public
//! fields; [`RawConfig::validate`] checks every field and names the first bad
//! one. [`Config`] is a configuration that passed that check: its one field is
//! private, it is read through `Deref` and changed only by
//! [`Config::edited`], which checks again, so every function that takes a
//! `&Config` holds a valid one without checking it.
//!
//! - `commented`: the configuration as TOML with a comment on every key;
//! - [`design`]: the `[design]` table, the design variables and their bounds;
//! - [`hem`]: the `[hem]` table, read, written, commented and documented through
//!   the core's one list of the mount's parameters;
//! - `idle`: the `[idle]` table, the engine's constant speed of the idle duty;
//! - `validate`: [`RawConfig::validate`], every field checked;
//! - [`switch`]: the optional `[switch]` table, the switchable mount of model
//!   No. 1, its valve's controller and the drive-away;
//! - this file: the other tables and the whole configuration.

use hemopt_core::excitation::SpeedProfile;
use hemopt_core::objective::Window;
use hemopt_core::ParamError;
use serde::{Deserialize, Serialize};

use crate::error::HemoptError;

mod commented;
pub mod design;
pub mod hem;
mod idle;
pub mod switch;
mod validate;

pub use design::{DesignConfig, DesignPoint, DesignSpace};
pub use hem::{DecouplerKind, HemConfig};
pub use idle::IdleConfig;
pub use switch::SwitchConfig;

/// Model No. 3 (seed Section IV.B).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SingleConfig {
    /// The supported mass (kg): one third of the engine mass, 139.5/3.
    pub mass_kg: f64,
    /// Fraction of the vertical engine force that drives the mass (1/3).
    pub force_fraction: f64,
}

impl Default for SingleConfig {
    fn default() -> Self {
        SingleConfig {
            mass_kg: hemopt_core::single::BASELINE_MASS_KG,
            force_fraction: hemopt_core::single::BASELINE_FORCE_FRACTION,
        }
    }
}

/// The engine run-up of the objective (seed Section IV.B: 1000 → 5000 rpm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RunUpConfig {
    /// Start speed (rpm).
    pub rpm_start: f64,
    /// End speed (rpm).
    pub rpm_end: f64,
    /// Time at the start speed before the ramp, excluded from the average (s). The
    /// default, 0.5 s plus 16 revolutions at 1000 rpm, starts the ramp at the crank
    /// angle of 0.5 s; what is left of the start transient there biases the
    /// objective by 1e-5 to 1e-4 near the baseline and by up to ~2 % on part of the
    /// design box (measured per model in docs/model.md §2).
    pub t_settle_s: f64,
    /// Ramp duration (s).
    pub t_ramp_s: f64,
    /// The engine forcing rises from zero over this time (s), a `sin²` ramp, so
    /// that switching it on does not leave a transient in the averaging window.
    pub fade_in_s: f64,
}

impl Default for RunUpConfig {
    fn default() -> Self {
        RunUpConfig {
            rpm_start: 1000.0,
            rpm_end: 5000.0,
            t_settle_s: 1.46,
            t_ramp_s: 4.0,
            fade_in_s: 0.0,
        }
    }
}

impl RunUpConfig {
    /// The speed profile.
    pub fn profile(&self) -> Result<SpeedProfile<f64>, ParamError> {
        SpeedProfile::run_up(self.rpm_start, self.rpm_end, self.t_settle_s, self.t_ramp_s)
            .and_then(|p| p.with_fade_in(self.fade_in_s))
            .map_err(|e| ParamError {
                // Name the fields as the configuration spells them.
                field: match e.field {
                    "run_up.t_settle" => "run_up.t_settle_s",
                    "run_up.t_ramp" => "run_up.t_ramp_s",
                    "excitation.fade_in_s" => "run_up.fade_in_s",
                    f => f,
                },
                ..e
            })
    }

    /// The objective's sampling window over the run-up under the sampling of
    /// `objective`: from the settle time to the run-up's end (the one place it
    /// is built; `Scenario::run_up` holds it).
    pub fn window(&self, objective: &ObjectiveConfig) -> Result<Window<f64>, ParamError> {
        let p = self.profile()?;
        Window::new(
            objective.sample_rate_hz,
            objective.cutoff_hz,
            self.t_settle_s,
            p.duration(),
        )
        .map_err(|e| ParamError {
            // The window's ends come from the run-up: name its fields.
            field: match e.field {
                "objective.t_end" => "run_up.t_settle_s + run_up.t_ramp_s",
                "objective.t_start" => "run_up.t_settle_s",
                f => f,
            },
            ..e
        })
    }
}

/// Sampling and band limit of the objective.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ObjectiveConfig {
    /// Output sample rate (Hz).
    pub sample_rate_hz: f64,
    /// Band limit of the mean square (Hz).
    pub cutoff_hz: f64,
}

impl Default for ObjectiveConfig {
    fn default() -> Self {
        ObjectiveConfig {
            sample_rate_hz: 2000.0,
            cutoff_hz: 200.0,
        }
    }
}

/// Integrator choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// L-stable Rosenbrock 2(3) (`ode23s`) with dense output.
    Rosenbrock23,
    /// L-stable Rodas4 with dense output.
    Rodas4,
    /// Dormand–Prince 5(4).
    Dopri5,
    /// Fixed-step RK4.
    Rk4,
}

/// Integrator settings. The defaults hold the run-up objective's error within
/// 1e-3 of a tight reference over the whole design box at the least cost
/// (`cargo run --release -p hemopt --example error_scan`, `docs/performance.md`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorConfig {
    /// Method. Default Rosenbrock 2(3): over the design box it is cheaper than
    /// Rodas4 at the same worst objective error (the decoupler's end stop keeps
    /// both near order one).
    pub method: Method,
    /// Relative tolerance (adaptive methods). Default 1e-4: the objective's
    /// error is set mostly by the absolute tolerance; 3e-4 (at atol_frac 3e-5)
    /// raises the worst error over the box above 1e-3.
    pub rtol: f64,
    /// Absolute tolerances as a fraction of each state's scale for a 1 mm stroke.
    /// Default 2e-5: 1e-4, 5e-5 and 3e-5 leave objective errors above 1e-3 on
    /// part of the design box (up to 2.4e-3, 1.7e-3 and 1.3e-3 in model No. 2).
    pub atol_frac: f64,
    /// Largest step (s). Default 10 ms: the step is set by the error control
    /// (dense output gives the samples), not by a cap.
    pub h_max_s: f64,
    /// RK4 step (s).
    pub rk4_step_s: f64,
}

impl Default for IntegratorConfig {
    fn default() -> Self {
        IntegratorConfig {
            method: Method::Rosenbrock23,
            rtol: 1e-4,
            atol_frac: 2e-5,
            h_max_s: 1e-2,
            rk4_step_s: 2e-7,
        }
    }
}

/// Settings of `hemopt reproduce` and `hemopt study params`; `quick_*` values
/// replace their full counterparts under `--quick`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ReproduceConfig {
    /// DTS evaluation budget per model.
    pub budget: u64,
    /// DTS budget under `--quick`.
    pub quick_budget: u64,
    /// Seed of the optimizations.
    pub seed: u64,
    /// Parameter study: lowest engine speed (rpm).
    pub study_rpm_min: f64,
    /// Parameter study: highest engine speed (rpm).
    pub study_rpm_max: f64,
    /// Parameter study: number of speeds.
    pub study_points: usize,
    /// Parameter study under `--quick`: number of speeds.
    pub quick_study_points: usize,
    /// Steady state: relative change of the per-revolution peak.
    pub steady_tol: f64,
    /// Steady state: consecutive revolutions within the tolerance.
    pub steady_revolutions: usize,
    /// Steady state: longest simulated time (s).
    pub steady_t_max_s: f64,
    /// Steady state under `--quick`: longest simulated time (s).
    pub quick_steady_t_max_s: f64,
    /// Run-up ramp under `--quick` (s).
    pub quick_t_ramp_s: f64,
    /// Settle time under `--quick` (s).
    pub quick_t_settle_s: f64,
    /// Fig. 4: width of the speed bins (rpm).
    pub fig4_bin_rpm: f64,
    /// Table I: number of local optima of models No. 2 and 3 besides G.
    pub local_points: usize,
}

impl Default for ReproduceConfig {
    fn default() -> Self {
        ReproduceConfig {
            budget: 300,
            quick_budget: 100,
            seed: 1,
            study_rpm_min: 500.0,
            study_rpm_max: 5000.0,
            study_points: 19,
            quick_study_points: 4,
            steady_tol: 5e-3,
            steady_revolutions: 3,
            steady_t_max_s: 8.0,
            quick_steady_t_max_s: 3.0,
            quick_t_ramp_s: 1.0,
            quick_t_settle_s: 0.2,
            fig4_bin_rpm: 50.0,
            local_points: 4,
        }
    }
}

/// The whole configuration as written: every table, not yet checked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema, Default)]
#[serde(deny_unknown_fields, default)]
pub struct RawConfig {
    /// The mount (all three mounts of models No. 1 and 2 share it); its keys are
    /// commented from the core's parameter list, not from this schema.
    #[schemars(skip)]
    pub hem: HemConfig,
    /// The design variables and their bounds.
    pub design: DesignConfig,
    /// Model No. 3.
    pub single: SingleConfig,
    /// The run-up.
    pub run_up: RunUpConfig,
    /// The objective.
    pub objective: ObjectiveConfig,
    /// The integrator.
    pub integrator: IntegratorConfig,
    /// The studies.
    pub reproduce: ReproduceConfig,
    /// The V-4 engine's moving parts (eq. (11) coefficients; `model.md` (vehicle part)).
    pub engine: crate::engine::EngineConfig,
    /// Engine, mounts, body, suspension of models No. 1 and 2 (`model.md` (vehicle part)).
    pub vehicle: crate::vehicle::config::VehicleConfig,
    /// The road of the road duties (model No. 1; `model.md` §19).
    pub road: crate::road::RoadConfig,
    /// The idle duty (model No. 1).
    pub idle: IdleConfig,
    /// The switchable mount, its controller and the drive-away (optional: the
    /// built-in values without it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub switch: Option<SwitchConfig>,
}

/// A configuration that passed [`RawConfig::validate`]; read it through
/// `Deref` (`cfg.hem.k_r`), change it through [`Config::edited`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawConfig", into = "RawConfig")]
pub struct Config(RawConfig);

impl From<Config> for RawConfig {
    fn from(cfg: Config) -> RawConfig {
        cfg.0
    }
}

impl std::ops::Deref for Config {
    type Target = RawConfig;
    fn deref(&self) -> &RawConfig {
        &self.0
    }
}

impl Default for Config {
    /// The built-in defaults, which are valid (`tests::defaults_are_valid`).
    fn default() -> Self {
        Config(RawConfig::default())
    }
}

impl TryFrom<RawConfig> for Config {
    type Error = HemoptError;
    fn try_from(raw: RawConfig) -> Result<Self, HemoptError> {
        Config::new(raw)
    }
}

impl Config {
    /// Check `raw`; the error names its first bad field.
    pub fn new(raw: RawConfig) -> Result<Self, HemoptError> {
        raw.validate()?;
        Ok(Config(raw))
    }

    /// This configuration changed by `edit`, checked again.
    pub fn edited(&self, edit: impl FnOnce(&mut RawConfig)) -> Result<Self, HemoptError> {
        let mut raw = self.0.clone();
        edit(&mut raw);
        Config::new(raw)
    }

    /// The tables, to change and check again through [`Config::new`].
    pub fn into_raw(self) -> RawConfig {
        self.0
    }

    /// Parse TOML over the defaults and validate.
    pub fn from_toml(text: &str) -> Result<Self, HemoptError> {
        let raw: RawConfig = toml::from_str(text).map_err(|e| HemoptError::Config {
            message: e.message().to_string(),
            span: e.span().map(|s| (s.start, s.end)),
            source_text: text.to_string(),
        })?;
        Config::new(raw)
    }

    /// Read a TOML file over the defaults and validate; only a regular file of
    /// at most [`CONFIG_MAX_BYTES`](crate::output::input::CONFIG_MAX_BYTES).
    pub fn from_file(path: &std::path::Path) -> Result<Self, HemoptError> {
        use crate::output::input::{read_bounded, CONFIG_MAX_BYTES};
        let bytes = read_bounded("--config", path, CONFIG_MAX_BYTES)?;
        let text = String::from_utf8(bytes).map_err(|_| HemoptError::Input {
            field: "--config".into(),
            message: format!("cannot read {}: it is not text (UTF-8)", path.display()),
        })?;
        if text.trim().is_empty() {
            return Err(HemoptError::Input {
                field: "--config".into(),
                message: format!(
                    "{} is empty: give at least one table, or omit --config for the defaults",
                    path.display()
                ),
            });
        }
        Self::from_toml(&text)
    }

    /// This configuration with the `[hem]` value `key` set to `value`,
    /// validated as the `[hem]` table is (the error names `hem.<key>` and its
    /// range).
    pub fn with_hem(&self, key: &str, value: f64) -> Result<Config, HemoptError> {
        self.with_hem_values(&[(key, value)])
    }

    /// This configuration with the `[hem]` values `pairs` set, validated once
    /// with all of them in (as a `[hem]` table that gives them is), so a set
    /// of values valid together is taken in any order. The error names the
    /// first unknown key or bad field.
    pub fn with_hem_values(&self, pairs: &[(&str, f64)]) -> Result<Config, HemoptError> {
        let mut c = self.0.clone();
        for &(key, value) in pairs {
            let Some(slot) = c.hem.get_mut(key) else {
                let keys: Vec<&str> = hemopt_core::hem::HEM_PARAMETERS
                    .iter()
                    .map(|p| p.name)
                    .collect();
                return Err(HemoptError::Input {
                    field: format!("hem.{key}"),
                    message: format!(
                        "`{key}` is not a value of [hem]; allowed: {}",
                        keys.join(", ")
                    ),
                });
            };
            *slot = value;
        }
        Config::new(c)
    }

    /// The configuration as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// The configuration as TOML for a person to edit, a comment above every
    /// key (`commented`): `[hem]` and `[design]` first, the other tables after.
    pub fn to_commented_toml(&self) -> String {
        commented::commented_toml(self)
    }

    /// The configuration `--quick` runs with: shorter run-up, smaller budgets;
    /// validated.
    pub fn quick(&self) -> Result<Config, HemoptError> {
        let r = self.reproduce;
        self.edited(|c| {
            c.run_up.t_ramp_s = r.quick_t_ramp_s;
            c.run_up.t_settle_s = r.quick_t_settle_s;
            c.reproduce.budget = r.quick_budget;
            c.reproduce.study_points = r.quick_study_points;
            c.reproduce.steady_t_max_s = r.quick_steady_t_max_s;
        })
    }

    /// The configuration a run with `--quick` (`quick`) or without it takes.
    pub fn quick_if(&self, quick: bool) -> Result<Config, HemoptError> {
        if quick {
            self.quick()
        } else {
            Ok(self.clone())
        }
    }
}

impl RawConfig {
    /// The `[switch]` table, or the built-in values without one.
    pub fn switch(&self) -> SwitchConfig {
        self.switch.unwrap_or_default()
    }

    /// The design variables, validated.
    pub fn design_space(&self) -> Result<DesignSpace, HemoptError> {
        self.design.space()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        // `Config::default` hands out the built-in tables unchecked: they must pass.
        assert!(RawConfig::default().validate().is_ok());
    }

    #[test]
    fn an_edit_is_checked_again() {
        let cfg = Config::default();
        let bad = cfg.edited(|c| c.single.mass_kg = -1.0);
        assert!(matches!(bad, Err(e) if e.to_string().contains("single.mass_kg")));
        let good = cfg.edited(|c| c.single.mass_kg = 100.0);
        assert!(matches!(good, Ok(c) if c.single.mass_kg == 100.0));
    }

    #[test]
    fn deserialized_configurations_are_checked() {
        let bad: Result<Config, _> = toml::from_str("[single]\nmass_kg = -1.0\n");
        assert!(bad.is_err());
    }
}
