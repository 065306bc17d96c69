//! The model registry: the one place that turns a configuration, a model, a
//! design and a scenario into a running model with its integrator and its
//! outputs — what every command, search and study calls.
//!
//! - [`ModelKind`]: the paper's three models and their labels; every dispatch
//!   over them is in this module;
//! - [`run`]: build the model ([`build`]) and hand it, with the configured
//!   integrator ([`integrator`]), to a [`Visitor`] (the models' state sizes
//!   differ, so work on them is written once, generic over the size, against the
//!   [`Plant`] every model is);
//! - [`measure`]: one run's measures ([`measures`]: the run-up's objective, the
//!   duties' `W_k` RMS, the mounts' motion) in one pass; [`stream`]: its time
//!   series, one [`Sample`] per output sample ([`sample`]);
//! - [`base`]: model No. 1's body on a road, recorded, the base of models No. 2
//!   and No. 3 there;
//! - [`switched`]: model No. 1 on switchable mounts with the valve's controller
//!   (or any decision, the firmware's among them) in the loop, its measures and
//!   the switch's transient.

pub mod base;
pub mod build;
pub mod integrator;
pub mod measures;
pub mod sample;
pub mod switched;

use hemopt_core::hem::Design;
use hemopt_core::objective::{simulate_sampled, Model, Window};
use hemopt_core::ode::{Integrator, Stats};
use hemopt_core::single::{
    BaseMotion, SingleMount, SingleSolve, SINGLE_STATES, SINGLE_STATE_NAMES,
};
use serde::Serialize;

pub use build::{single_model, vertical_engine_force};
pub use integrator::AnyIntegrator;
pub use measures::{shake_mm, Measures, MountMotion};
pub use sample::Sample;

use crate::config::Config;
use crate::error::HemoptError;
use crate::scenario::Scenario;
use crate::vehicle::full::{FullVehicleModel, FULL_STATES, FULL_STATE_NAMES};
use crate::vehicle::powertrain::{PowertrainModel, POWERTRAIN_STATES, POWERTRAIN_STATE_NAMES};
use crate::vehicle::{VehicleSolve, MOUNTS};

/// The three models of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum ModelKind {
    /// Model No. 1: the 13-DOF full vehicle (objective: driver-seat acceleration).
    Full,
    /// Model No. 2: the 6-DOF engine on three HEMs to ground (transmitted force).
    Powertrain,
    /// Model No. 3: a mass on one HEM (transmitted force).
    Single,
}

/// The three models, model No. 1 first.
pub const MODELS: [ModelKind; 3] = [ModelKind::Full, ModelKind::Powertrain, ModelKind::Single];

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
    /// Its place in [`MODELS`] (0, 1, 2): an index into per-model tables.
    pub fn index(self) -> usize {
        usize::from(self.number() - 1)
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
    /// What a low-speed duty measures, with its unit: the signal's `W_k`
    /// RMS.
    pub fn duty_signal(self) -> &'static str {
        match self {
            ModelKind::Full => {
                "driver-seat vertical acceleration, ISO 2631-1 W_k-weighted RMS (m/s^2)"
            }
            ModelKind::Powertrain | ModelKind::Single => {
                "vertical force transmitted to the base, ISO 2631-1 W_k-weighted RMS (N)"
            }
        }
    }
    /// The unit of the signal (and of its `W_k` RMS).
    pub fn signal_unit(self) -> &'static str {
        match self {
            ModelKind::Full => "m/s^2",
            ModelKind::Powertrain | ModelKind::Single => "N",
        }
    }
    /// Its mounts' names in the configuration (model No. 3's one stands for
    /// the vehicle's three).
    pub fn mount_names(self, cfg: &Config) -> Vec<String> {
        match self {
            ModelKind::Single => vec!["model No. 3's mount".to_string()],
            ModelKind::Powertrain | ModelKind::Full => cfg
                .vehicle
                .powertrain
                .mounts
                .iter()
                .map(|m| m.name.clone())
                .collect(),
        }
    }
    /// Whether it feels a road through its base (model No. 1's body on that
    /// road) rather than under its own wheels.
    pub fn feels_road_through_base(self) -> bool {
        match self {
            ModelKind::Full => false,
            ModelKind::Powertrain | ModelKind::Single => true,
        }
    }
    /// Whether its mounts' rubber is each vehicle mount's own (per direction,
    /// `[[vehicle.powertrain.mounts]]`) rather than `[hem] k_r`, `c_r`.
    pub fn has_vehicle_mounts(self) -> bool {
        match self {
            ModelKind::Single => false,
            ModelKind::Powertrain | ModelKind::Full => true,
        }
    }
}

/// Design ratios as `--ratios` takes them: `0.5000,1.9708,0.5000,1.4177,0.7770`
/// (four decimals; `--json` gives every digit).
pub fn format_ratios(ratios: &[f64]) -> String {
    let v: Vec<String> = ratios.iter().map(|r| format!("{r:.4}")).collect();
    v.join(",")
}

/// The reference stroke for absolute tolerances (m).
pub const X_REF: f64 = 1e-3;

/// What every model offers the outputs: its signal ([`Model::output`]), its
/// mounts' motion and one sample of its time series.
pub trait Plant<const N: usize>: Model<f64, N> + Sync {
    /// How many mounts it has.
    fn mounts(&self) -> usize;
    /// Each mount's axial compression, engine against base (m; the first
    /// [`mounts`](Plant::mounts) entries).
    fn compressions(&self, y: &[f64; N]) -> [f64; MOUNTS];
    /// The sample at `(t, y)` (its `signal_wk` left for the caller's meter).
    fn sample(&self, t: f64, y: &[f64; N]) -> Sample;
}

impl<B: BaseMotion<f64> + Sync> Plant<SINGLE_STATES> for SingleMount<f64, B> {
    fn mounts(&self) -> usize {
        1
    }
    fn compressions(&self, y: &[f64; SINGLE_STATES]) -> [f64; MOUNTS] {
        [y[0], 0.0, 0.0]
    }
    fn sample(&self, t: f64, y: &[f64; SINGLE_STATES]) -> Sample {
        let f = self.transmitted_force(y);
        Sample {
            t_s: t,
            rpm: self.profile().rpm(t),
            signal: f,
            mount_forces_n: [f, 0.0, 0.0],
            compressions_m: self.compressions(y),
            // x_e is the compression: the mass moves down as it grows.
            engine_vertical_m: -y[0],
            excitation_n: self.force(t),
            states: *y,
            ..Sample::default()
        }
    }
}

/// The sample fields every vehicle model has.
fn vehicle_sample<const N: usize>(
    m: &crate::vehicle::VehicleModel<N>,
    t: f64,
    y: &[f64; N],
    signal: f64,
) -> Sample {
    let f = m.mount_forces(y);
    Sample {
        t_s: t,
        rpm: m.profile().rpm(t),
        signal,
        mount_forces_n: f.map(|x| x.vertical_down_n()),
        compressions_m: m.mount_compressions(y),
        engine_vertical_m: y[0],
        ..Sample::default()
    }
}

impl Plant<POWERTRAIN_STATES> for PowertrainModel {
    fn mounts(&self) -> usize {
        MOUNTS
    }
    fn compressions(&self, y: &[f64; POWERTRAIN_STATES]) -> [f64; MOUNTS] {
        self.mount_compressions(y)
    }
    fn sample(&self, t: f64, y: &[f64; POWERTRAIN_STATES]) -> Sample {
        vehicle_sample(self, t, y, self.ground_vertical_force(y))
    }
}

impl Plant<FULL_STATES> for FullVehicleModel {
    fn mounts(&self) -> usize {
        MOUNTS
    }
    fn compressions(&self, y: &[f64; FULL_STATES]) -> [f64; MOUNTS] {
        self.mount_compressions(y)
    }
    fn sample(&self, t: f64, y: &[f64; FULL_STATES]) -> Sample {
        let road = self.road_inputs(t).map_or([0.0; 4], |r| r.map(|w| w.0));
        // Roll and pitch in ISO 8855 (the model's θ_sy, θ_sz are the paper's).
        let [heave, theta_y, theta_z] = self.body_position(y);
        let [roll, pitch, _] = crate::vehicle::frame::paper_to_iso([0.0, theta_y, theta_z]);
        Sample {
            body: [heave, roll, pitch],
            road_m: road,
            ..vehicle_sample(self, t, y, self.seat_acceleration(y))
        }
    }
}

/// Something to do with a running model whatever its state size.
pub trait Visitor {
    /// The result.
    type Out;
    /// Work on `model` with its integrator, fresh.
    fn visit<M: Plant<N>, I: Integrator<f64, N, M>, const N: usize>(
        self,
        model: &M,
        integ: I,
        names: &'static [&'static str],
    ) -> Result<Self::Out, HemoptError>;
}

/// What works on a vehicle model (No. 1 or 2) as built, without an integrator:
/// its linearization, say.
pub trait VehicleVisitor {
    /// The result.
    type Out;
    /// Work on `model`; `scales` are its states' scales for a 1 mm stroke.
    fn visit<M, const N: usize>(
        self,
        model: &M,
        scales: &[f64; N],
    ) -> Result<Self::Out, HemoptError>
    where
        M: crate::vehicle::VehicleSystem + hemopt_core::ode::System<f64, N>;
}

/// Build vehicle model `kind` (No. 1 or 2; `field` names the option that chose
/// it) for `design` under `scenario`, fixed base, and hand it to `v`.
pub fn vehicle<V: VehicleVisitor>(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
    scenario: &Scenario,
    field: &str,
    v: V,
) -> Result<V::Out, HemoptError> {
    match kind {
        ModelKind::Powertrain => {
            let m = build::powertrain_model(cfg, design, scenario, None)?;
            v.visit(&m, &m.atol(1e-3, 1.0))
        }
        ModelKind::Full => {
            let m = build::full_model(cfg, design, scenario)?;
            v.visit(&m, &m.atol(1e-3, 1.0))
        }
        ModelKind::Single => Err(HemoptError::Input {
            field: field.into(),
            message: "3 has no vehicle: allowed 1 or 2".into(),
        }),
    }
}

/// The linear structure (mass, stiffness, damping, mount geometry) of vehicle
/// model `kind` (No. 1 or 2) with the rubber scaled by `rubber`.
pub fn structure(
    kind: ModelKind,
    cfg: &crate::vehicle::config::VehicleConfig,
    rubber: crate::vehicle::structure::RubberScale,
) -> Result<crate::vehicle::structure::Structure, crate::vehicle::VehicleError> {
    use crate::vehicle::structure::Structure;
    match kind {
        ModelKind::Powertrain => Structure::powertrain(&cfg.powertrain, rubber),
        ModelKind::Full => Structure::full(cfg, rubber),
        ModelKind::Single => Err(crate::vehicle::VehicleError::Config {
            field: "--model".into(),
            value: 3.0,
            allowed: "1 or 2 (model No. 3 has one degree of freedom)".into(),
        }),
    }
}

/// Build model `kind` for `design` under `scenario` and hand it, with the
/// configured integrator, to `v`. On a road, models No. 2 and No. 3 stand on
/// model No. 1's body: the scenario's record, or one made here when it has none
/// (a search records it once, in its plan).
pub fn run<V: Visitor>(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
    scenario: &Scenario,
    v: V,
) -> Result<V::Out, HemoptError> {
    let frac = cfg.integrator.atol_frac;
    // Models No. 2 and No. 3 feel the road through their base.
    let body = match (kind, scenario.road(), scenario.base()) {
        (ModelKind::Full, _, _) | (_, None, _) => None,
        (ModelKind::Powertrain | ModelKind::Single, Some(_), Some(b)) => Some(b.clone()),
        (ModelKind::Powertrain | ModelKind::Single, Some(_), None) => {
            Some(std::sync::Arc::new(base::record(cfg, scenario)?))
        }
    };
    match kind {
        ModelKind::Single => {
            let m = build::single_model(cfg, design, scenario)?;
            let integ = AnyIntegrator::<SINGLE_STATES, SingleSolve<f64>>::from_config(
                cfg,
                m.atol(X_REF, frac),
            )?;
            match &body {
                Some(b) => v.visit(
                    &m.on_base(build::single_base(b)),
                    integ,
                    &SINGLE_STATE_NAMES,
                ),
                None => v.visit(&m, integ, &SINGLE_STATE_NAMES),
            }
        }
        ModelKind::Powertrain => {
            let m = build::powertrain_model(cfg, design, scenario, body.as_deref())?;
            let integ = AnyIntegrator::<POWERTRAIN_STATES, VehicleSolve>::from_config(
                cfg,
                m.atol(X_REF, frac),
            )?;
            v.visit(&m, integ, &POWERTRAIN_STATE_NAMES)
        }
        ModelKind::Full => {
            let m = build::full_model(cfg, design, scenario)?;
            let integ =
                AnyIntegrator::<FULL_STATES, VehicleSolve>::from_config(cfg, m.atol(X_REF, frac))?;
            v.visit(&m, integ, &FULL_STATE_NAMES)
        }
    }
}

/// The band-limited mean square of `model`'s signal over `window`, integrated
/// with `integ` (the paper's objective of a model built by hand).
pub fn band_limited_objective<M: Model<f64, N>, I: Integrator<f64, N, M>, const N: usize>(
    model: &M,
    mut integ: I,
    window: &Window<f64>,
    names: &'static [&'static str],
) -> Result<f64, HemoptError> {
    hemopt_core::objective::band_limited_mean_square(model, &mut integ, window)
        .map(|a| a.mean_square())
        .map_err(|e| HemoptError::sim(e, names))
}

/// Integrate `model` with `integ` over `window` and hand every sample to `f`.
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

/// The run-up's measures of `design` in model `kind` under `cfg`: the paper's
/// objective is their `objective` (one evaluation; a search keeps the
/// scenario in its plan).
pub fn evaluate(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
) -> Result<Measures, HemoptError> {
    measure(cfg, kind, design, &Scenario::run_up(cfg)?)
}

/// The measures of `design` in model `kind` under `scenario`.
pub fn measure(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
    scenario: &Scenario,
) -> Result<Measures, HemoptError> {
    run(
        cfg,
        kind,
        design,
        scenario,
        Stream {
            scenario,
            sink: None::<fn(&Sample) -> Result<(), HemoptError>>,
        },
    )
}

/// Run `design` in model `kind` under `scenario`, handing every sample (its
/// `W_k`-weighted signal in) to `sink`; the first sink error stops the run and
/// is returned. The measures of the run come back.
pub fn stream<S: FnMut(&Sample) -> Result<(), HemoptError>>(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
    scenario: &Scenario,
    sink: S,
) -> Result<Measures, HemoptError> {
    run(
        cfg,
        kind,
        design,
        scenario,
        Stream {
            scenario,
            sink: Some(sink),
        },
    )
}

/// A run's measures, its samples handed to `sink` when there is one.
struct Stream<'a, S> {
    scenario: &'a Scenario,
    sink: Option<S>,
}

impl<S: FnMut(&Sample) -> Result<(), HemoptError>> Visitor for Stream<'_, S> {
    type Out = Measures;
    fn visit<M: Plant<N>, I: Integrator<f64, N, M>, const N: usize>(
        mut self,
        model: &M,
        integ: I,
        names: &'static [&'static str],
    ) -> Result<Measures, HemoptError> {
        let window = self.scenario.window();
        let engine_on = self.scenario.engine_on();
        let mut meter = measures::Meter::new(window, model.mounts())?;
        let mut failed: Option<HemoptError> = None;
        let stats = run_samples(model, integ, window, names, |t, y| {
            let signal = model.output(t, y);
            let wk = meter.push(t, signal, &model.compressions(y));
            if let (Some(sink), None) = (self.sink.as_mut(), &failed) {
                let mut s = model.sample(t, y);
                s.signal_wk = wk;
                if !engine_on {
                    s.rpm = 0.0;
                }
                if let Err(e) = sink(&s) {
                    failed = Some(e);
                }
            }
        })?;
        match failed {
            Some(e) => Err(e),
            None => meter.finish(stats, window.t_end(), names),
        }
    }
}
