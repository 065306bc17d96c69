//! The Model Exchange interface of an [`Instance`]: events, time, the
//! continuous states and their derivatives, as FMI 2.0 defines them.

// The rest of `Instance`, split by interface: everything of its module.
use super::*;

impl Instance {
    /// `fmi2EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> Outcome<()> {
        self.require_kind("fmi2EnterEventMode", Kind::ModelExchange)?;
        self.require("fmi2EnterEventMode", &[Mode::Event, Mode::Continuous])?;
        self.now.mode = Mode::Event;
        Ok(())
    }

    /// `fmi2NewDiscreteStates`: the mount has no discrete states and no events.
    pub fn new_discrete_states(&mut self) -> Outcome<()> {
        self.require_kind("fmi2NewDiscreteStates", Kind::ModelExchange)?;
        self.require("fmi2NewDiscreteStates", &[Mode::Event])
    }

    /// `fmi2EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Outcome<()> {
        self.require_kind("fmi2EnterContinuousTimeMode", Kind::ModelExchange)?;
        self.require("fmi2EnterContinuousTimeMode", &[Mode::Event])?;
        self.now.mode = Mode::Continuous;
        Ok(())
    }

    /// `fmi2CompletedIntegratorStep`: never an event.
    pub fn completed_integrator_step(&mut self) -> Outcome<()> {
        self.require_kind("fmi2CompletedIntegratorStep", Kind::ModelExchange)?;
        self.require("fmi2CompletedIntegratorStep", &[Mode::Continuous])
    }

    /// `fmi2SetTime`.
    pub fn set_time(&mut self, t: f64) -> Outcome<()> {
        self.require_kind("fmi2SetTime", Kind::ModelExchange)?;
        self.require("fmi2SetTime", &[Mode::Event, Mode::Continuous])?;
        if !t.is_finite() {
            return refuse(format!("time = {t} is not a finite number"));
        }
        self.now.time = t;
        Ok(())
    }

    fn check_states(call: &str, n: usize) -> Outcome<()> {
        if n == HEM_STATES {
            Ok(())
        } else {
            refuse(format!(
                "{call}: nx = {n}, the FMU has {HEM_STATES} continuous states"
            ))
        }
    }

    /// `fmi2SetContinuousStates`.
    pub fn set_states(&mut self, s: &[f64]) -> Outcome<()> {
        self.require_kind("fmi2SetContinuousStates", Kind::ModelExchange)?;
        self.require("fmi2SetContinuousStates", &[Mode::Event, Mode::Continuous])?;
        Self::check_states("fmi2SetContinuousStates", s.len())?;
        if let Some(i) = s.iter().position(|v| !v.is_finite()) {
            return refuse(format!(
                "fmi2SetContinuousStates: {} = {} is not a finite number",
                Var::State(i).name(),
                s.get(i).copied().unwrap_or(f64::NAN)
            ));
        }
        self.now.s.copy_from_slice(s);
        Ok(())
    }

    /// `fmi2GetContinuousStates`.
    pub fn states(&self, n: usize) -> Outcome<[f64; HEM_STATES]> {
        self.require_kind("fmi2GetContinuousStates", Kind::ModelExchange)?;
        Self::check_states("fmi2GetContinuousStates", n)?;
        Ok(self.now.s)
    }

    /// `fmi2GetDerivatives`.
    pub fn derivatives(&self, n: usize) -> Outcome<[f64; HEM_STATES]> {
        self.require_kind("fmi2GetDerivatives", Kind::ModelExchange)?;
        Self::check_states("fmi2GetDerivatives", n)?;
        Ok(crate::model::derivatives(
            self.now.values.hem(),
            &self.point(),
        ))
    }

    /// `fmi2GetNominalsOfContinuousStates`: the scales of a 1 mm stroke of the
    /// configured mount ([`Values::nominals`]).
    pub fn nominals(&self, n: usize) -> Outcome<[f64; HEM_STATES]> {
        self.require_kind("fmi2GetNominalsOfContinuousStates", Kind::ModelExchange)?;
        Self::check_states("fmi2GetNominalsOfContinuousStates", n)?;
        Ok(self.nominals)
    }

    /// `fmi2GetEventIndicators`: there are none.
    pub fn event_indicators(&self, n: usize) -> Outcome<()> {
        self.require_kind("fmi2GetEventIndicators", Kind::ModelExchange)?;
        if n == 0 {
            Ok(())
        } else {
            refuse(format!(
                "fmi2GetEventIndicators: ni = {n}, the FMU has no event indicators"
            ))
        }
    }
}
