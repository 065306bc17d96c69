//! One FMU instance in safe Rust: its mode (FMI 2.0's state machine), its
//! values, inputs and fluid state, and every operation the C functions of
//! `ffi/` forward to it. A refused operation changes nothing and returns the
//! message the logger is given; `ffi/` then puts the instance in [`Mode::Error`],
//! from which only reading, [`Instance::reset`] and restoring a saved state lead
//! on (FMI 2.0: after `fmi2Error` the simulation cannot go on as it was).

use hemopt_core::hem::{HemRaw, HEM_STATES};
use hemopt_core::ode::{Integrator, Rosenbrock, RosenbrockMethod, Tolerances};

use crate::model::{computed, known_index, Driven, Gradients, InputPath, Point, N_KNOWN};
use crate::values::{decoupler_item, decoupler_of_item, Values};
use crate::vars::{Var, N_SOLVER, SOLVER_PARAMETERS, VR_BELL, VR_DECOUPLER};

/// Which interface an instance serves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Model Exchange: the importer integrates the fluid states.
    ModelExchange,
    /// Co-Simulation: the FMU integrates them in `fmi2DoStep`.
    CoSimulation,
}

/// The modes of FMI 2.0's state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Model Exchange: event mode.
    Event,
    /// Model Exchange: continuous-time mode.
    Continuous,
    /// Co-Simulation: between steps.
    StepComplete,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a call that returned `fmi2Error`.
    Error,
}

impl Mode {
    fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "the instantiated mode",
            Mode::Initialization => "initialization mode",
            Mode::Event => "event mode",
            Mode::Continuous => "continuous-time mode",
            Mode::StepComplete => "step mode",
            Mode::Terminated => "the terminated mode",
            Mode::Error => "the error mode (after fmi2Error: call fmi2Reset)",
        }
    }
    /// The code a serialized state stores.
    pub(crate) fn code(self) -> u8 {
        self as u8
    }
    /// The mode of a stored code.
    pub(crate) fn of_code(c: u8) -> Option<Mode> {
        [
            Mode::Instantiated,
            Mode::Initialization,
            Mode::Event,
            Mode::Continuous,
            Mode::StepComplete,
            Mode::Terminated,
            Mode::Error,
        ]
        .into_iter()
        .find(|m| m.code() == c)
    }
}

/// A refused call: the message for the logger (the status is `fmi2Error`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refusal(pub String);

impl std::fmt::Display for Refusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// What an operation returns.
pub type Outcome<T> = Result<T, Refusal>;

fn refuse<T>(message: impl Into<String>) -> Outcome<T> {
    Err(Refusal(message.into()))
}

/// The Co-Simulation integrator.
pub type Rodas4 = Rosenbrock<f64, HEM_STATES>;

/// Everything of an instance that changes: what `fmi2GetFMUstate` saves.
#[derive(Debug, Clone, Copy)]
pub struct Snapshot {
    pub(crate) mode: Mode,
    pub(crate) time: f64,
    /// `fmi2SetupExperiment`'s tolerance, when it gave one.
    pub(crate) tolerance: Option<f64>,
    pub(crate) values: Values,
    pub(crate) x: InputPath,
    pub(crate) v: InputPath,
    pub(crate) s: [f64; HEM_STATES],
    /// Built at the first step; kept for its step size.
    pub(crate) integrator: Option<Rodas4>,
}

impl Snapshot {
    fn fresh(values: Values) -> Self {
        Snapshot {
            mode: Mode::Instantiated,
            time: 0.0,
            tolerance: None,
            values,
            x: InputPath::default(),
            v: InputPath::default(),
            s: [0.0; HEM_STATES],
            integrator: None,
        }
    }
}

/// The most trial steps of one `fmi2DoStep` before it gives up.
pub const MAX_STEPS_PER_DO_STEP: u64 = 200_000;
/// The smallest step of Co-Simulation's Rodas4 (s).
pub const H_MIN_S: f64 = 1e-14;

/// One FMU instance.
#[derive(Debug, Clone)]
pub struct Instance {
    kind: Kind,
    configured: Values,
    nominals: [f64; HEM_STATES],
    now: Snapshot,
}

const SETTABLE_INPUT: [Mode; 5] = [
    Mode::Instantiated,
    Mode::Initialization,
    Mode::Event,
    Mode::Continuous,
    Mode::StepComplete,
];
const BEFORE_INIT_END: [Mode; 2] = [Mode::Instantiated, Mode::Initialization];
const RUNNING: [Mode; 5] = [
    Mode::Initialization,
    Mode::Event,
    Mode::Continuous,
    Mode::StepComplete,
    Mode::Terminated,
];

impl Instance {
    /// A new instance of `kind` with the FMU's configured values.
    pub fn new(kind: Kind, configured: Values) -> Self {
        Instance {
            kind,
            configured,
            nominals: configured.nominals(),
            now: Snapshot::fresh(configured),
        }
    }

    /// Its interface.
    pub fn kind(&self) -> Kind {
        self.kind
    }
    /// Its mode.
    pub fn mode(&self) -> Mode {
        self.now.mode
    }
    /// Its time (s).
    pub fn time(&self) -> f64 {
        self.now.time
    }
    /// Its current values.
    pub fn values(&self) -> &Values {
        &self.now.values
    }
    /// After a refused call: the error mode.
    pub fn fail(&mut self) {
        self.now.mode = Mode::Error;
    }

    fn require(&self, call: &str, allowed: &[Mode]) -> Outcome<()> {
        if allowed.contains(&self.now.mode) {
            Ok(())
        } else {
            refuse(format!("{call} is not allowed in {}", self.now.mode.name()))
        }
    }

    fn require_kind(&self, call: &str, kind: Kind) -> Outcome<()> {
        match (kind, self.kind) {
            (a, b) if a == b => Ok(()),
            (Kind::CoSimulation, _) => refuse(format!(
                "{call} belongs to Co-Simulation: this instance is Model Exchange"
            )),
            (Kind::ModelExchange, _) => refuse(format!(
                "{call} belongs to Model Exchange: this instance is Co-Simulation"
            )),
        }
    }

    fn point(&self) -> Point {
        Point {
            x: self.now.x.value,
            v: self.now.v.value,
            s: self.now.s,
        }
    }

    // --- common -------------------------------------------------------------

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64) -> Outcome<()> {
        self.require("fmi2SetupExperiment", &[Mode::Instantiated])?;
        if !start.is_finite() {
            return refuse(format!("startTime = {start} is not a finite number"));
        }
        // Model Exchange leaves the integration, and its tolerance, to the
        // importer; Co-Simulation's Rodas4 takes it in place of `cs_rtol`.
        if let (Some(tol), Kind::CoSimulation) = (tolerance, self.kind) {
            let p = SOLVER_PARAMETERS[0];
            if !(tol > p.min && tol <= p.max) {
                return refuse(format!(
                    "tolerance = {tol:e} is out of range: allowed ({}, {}]",
                    p.min, p.max
                ));
            }
        }
        self.now.tolerance = tolerance;
        self.now.time = start;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> Outcome<()> {
        self.require("fmi2EnterInitializationMode", &[Mode::Instantiated])?;
        self.now.mode = Mode::Initialization;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: event mode (Model Exchange) or step mode
    /// (Co-Simulation).
    pub fn exit_initialization(&mut self) -> Outcome<()> {
        self.require("fmi2ExitInitializationMode", &[Mode::Initialization])?;
        self.now.mode = match self.kind {
            Kind::ModelExchange => Mode::Event,
            Kind::CoSimulation => Mode::StepComplete,
        };
        self.now.integrator = None;
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Outcome<()> {
        self.require(
            "fmi2Terminate",
            &[Mode::Event, Mode::Continuous, Mode::StepComplete],
        )?;
        self.now.mode = Mode::Terminated;
        Ok(())
    }

    /// `fmi2Reset`: the configured values, the fluid at rest, time zero.
    pub fn reset(&mut self) {
        self.now = Snapshot::fresh(self.configured);
    }

    /// `fmi2GetReal` of one variable.
    pub fn get_real(&self, vr: u32) -> Outcome<f64> {
        let Some(var) = Var::real(vr) else {
            return refuse(format!("no Real variable has the value reference {vr}"));
        };
        let raw = self.now.values.raw();
        match var {
            Var::Input(0) => Ok(self.now.x.value),
            Var::Input(_) => Ok(self.now.v.value),
            Var::Hem(i) => raw
                .values()
                .get(i)
                .copied()
                .ok_or(Refusal(format!("vr {vr}"))),
            Var::Solver(i) => self
                .now
                .values
                .solver()
                .get(i)
                .copied()
                .ok_or(Refusal(format!("vr {vr}"))),
            v => {
                computed(self.now.values.hem(), &self.point(), v).ok_or(Refusal(format!("vr {vr}")))
            }
        }
    }

    /// `fmi2SetReal`: all of `vr` at once (a set of parameters is validated as a
    /// whole, exactly as the `[hem]` table is), or none of them.
    pub fn set_reals(&mut self, vr: &[u32], value: &[f64]) -> Outcome<()> {
        let mut next = self.now;
        let mut raw: HemRaw<f64> = next.values.raw();
        let mut solver: [f64; N_SOLVER] = next.values.solver();
        let mut parameters = false;
        for (&r, &x) in vr.iter().zip(value) {
            let Some(var) = Var::real(r) else {
                return refuse(format!("no Real variable has the value reference {r}"));
            };
            let name = var.name();
            let settable = match var {
                Var::Input(_) => SETTABLE_INPUT.as_slice(),
                Var::State(_) | Var::Hem(_) | Var::Solver(_) => BEFORE_INIT_END.as_slice(),
                Var::Force(_) | Var::Derivative(_) | Var::Bell | Var::Decoupler => {
                    return refuse(format!("{name} is computed by the FMU: it cannot be set"))
                }
            };
            if !settable.contains(&self.now.mode) {
                return refuse(format!("{name} cannot be set in {}", self.now.mode.name()));
            }
            if !x.is_finite() {
                return refuse(format!("{name} = {x}: the value must be a finite number"));
            }
            match var {
                Var::Input(0) => next.x.value = x,
                Var::Input(_) => next.v.value = x,
                Var::State(i) => {
                    if let Some(slot) = next.s.get_mut(i) {
                        *slot = x;
                    }
                }
                Var::Hem(i) => {
                    if let Some(slot) = raw.values_mut().into_iter().nth(i) {
                        *slot = x;
                    }
                    parameters = true;
                }
                Var::Solver(i) => {
                    if let Some(slot) = solver.get_mut(i) {
                        *slot = x;
                    }
                    parameters = true;
                }
                _ => {}
            }
        }
        if parameters {
            next.values = Values::new(raw, solver).map_err(|e| Refusal(e.to_string()))?;
        }
        self.now = next;
        Ok(())
    }

    fn set_switch(
        &mut self,
        call: &str,
        name: &str,
        apply: impl FnOnce(&mut HemRaw<f64>),
    ) -> Outcome<()> {
        if !BEFORE_INIT_END.contains(&self.now.mode) {
            return refuse(format!(
                "{call}: {name} cannot be set in {}",
                self.now.mode.name()
            ));
        }
        let mut raw = self.now.values.raw();
        apply(&mut raw);
        self.now.values =
            Values::new(raw, self.now.values.solver()).map_err(|e| Refusal(e.to_string()))?;
        Ok(())
    }

    /// `fmi2GetInteger`: the decoupler model's enumeration value.
    pub fn get_integer(&self, vr: u32) -> Outcome<i32> {
        if vr == VR_DECOUPLER {
            Ok(decoupler_item(self.now.values.raw().decoupler))
        } else {
            refuse(format!(
                "no Integer or enumeration variable has the value reference {vr}"
            ))
        }
    }

    /// `fmi2SetInteger`: the decoupler model (1 nonlinear, 2 locked, 3 free).
    pub fn set_integer(&mut self, vr: u32, value: i32) -> Outcome<()> {
        if vr != VR_DECOUPLER {
            return refuse(format!(
                "no Integer or enumeration variable has the value reference {vr}"
            ));
        }
        let Some(d) = decoupler_of_item(value) else {
            return refuse(format!(
                "decoupler = {value}: allowed 1 (nonlinear), 2 (locked) or 3 (free)"
            ));
        };
        self.set_switch("fmi2SetInteger", "decoupler", |raw| raw.decoupler = d)
    }

    /// `fmi2GetBoolean`: whether the bell plate is fitted.
    pub fn get_boolean(&self, vr: u32) -> Outcome<bool> {
        if vr == VR_BELL {
            Ok(self.now.values.raw().bell)
        } else {
            refuse(format!("no Boolean variable has the value reference {vr}"))
        }
    }

    /// `fmi2SetBoolean`: the bell plate.
    pub fn set_boolean(&mut self, vr: u32, value: bool) -> Outcome<()> {
        if vr != VR_BELL {
            return refuse(format!("no Boolean variable has the value reference {vr}"));
        }
        self.set_switch("fmi2SetBoolean", "bell", |raw| raw.bell = value)
    }

    /// `fmi2GetDirectionalDerivative`: `Σ_k ∂unknown/∂known_k · dv_k` for each
    /// unknown (a force, state or derivative), the knowns being the inputs and
    /// the states.
    pub fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
    ) -> Outcome<Vec<f64>> {
        self.require("fmi2GetDirectionalDerivative", &RUNNING)?;
        let mut seed = [0.0; N_KNOWN];
        for (&r, &d) in knowns.iter().zip(dv_known) {
            let Some(k) = Var::real(r).and_then(known_index) else {
                return refuse(format!(
                    "value reference {r} is not a known: give the inputs x, v or the fluid states"
                ));
            };
            if !d.is_finite() {
                return refuse(format!("dvKnown = {d} is not a finite number"));
            }
            if let Some(s) = seed.get_mut(k) {
                *s += d;
            }
        }
        let g = Gradients::at(self.now.values.hem(), &self.point());
        unknowns
            .iter()
            .map(|&r| {
                let row = Var::real(r).and_then(|v| g.of(v)).ok_or_else(|| {
                    Refusal(format!(
                        "value reference {r} is not an unknown: give a force, a fluid state or its derivative"
                    ))
                })?;
                Ok(row.iter().zip(seed).map(|(a, b)| a * b).sum())
            })
            .collect()
    }

    /// The values `fmi2GetFMUstate` saves.
    pub fn snapshot(&self) -> Snapshot {
        self.now
    }

    /// `fmi2SetFMUstate`.
    pub fn restore(&mut self, s: &Snapshot) {
        self.now = *s;
    }
}

/// The fluid states in the integrator's order, for its messages.
fn state_names() -> String {
    let names: Vec<&str> = (0..HEM_STATES).map(|i| Var::State(i).name()).collect();
    format!("state indices 0–6: {}", names.join(", "))
}

mod cosim;
mod exchange;
#[cfg(test)]
mod tests;
