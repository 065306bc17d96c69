//! The Model Exchange functions (FMI 2.0 §3.2): the importer integrates the
//! fluid states; the FMU gives their derivatives and nominal values, and has no
//! events.

use super::{slice, slice_mut, with_instance, Fmi2Boolean, Fmi2Component, Fmi2Status, FMI2_FALSE};
use crate::instance::Refusal;

/// `fmi2EventInfo`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Fmi2EventInfo {
    /// Another round of `fmi2NewDiscreteStates` is needed.
    pub new_discrete_states_needed: Fmi2Boolean,
    /// The model asks to stop.
    pub terminate_simulation: Fmi2Boolean,
    /// The states' nominal values changed.
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    /// The states' values changed.
    pub values_of_continuous_states_changed: Fmi2Boolean,
    /// `next_event_time` holds a time event.
    pub next_event_time_defined: Fmi2Boolean,
    /// The next time event (s).
    pub next_event_time: f64,
}

/// `fmi2EnterEventMode`.
///
/// # Safety
/// The FMI 2.0 contract; `c` is checked against the live instances.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2EnterEventMode", |h| h.inst.enter_event_mode())
}

/// `fmi2NewDiscreteStates`: nothing discrete, no time event.
///
/// # Safety
/// The FMI 2.0 contract: `info` points at a writable `fmi2EventInfo`.
#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: Fmi2Component,
    info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    with_instance(c, "fmi2NewDiscreteStates", |h| {
        h.inst.new_discrete_states()?;
        // SAFETY: the FMI contract, checked for null and alignment.
        let out = unsafe { slice_mut(info, 1, "fmi2eventInfo") }?;
        out.fill(Fmi2EventInfo {
            new_discrete_states_needed: FMI2_FALSE,
            terminate_simulation: FMI2_FALSE,
            nominals_of_continuous_states_changed: FMI2_FALSE,
            values_of_continuous_states_changed: FMI2_FALSE,
            next_event_time_defined: FMI2_FALSE,
            next_event_time: 0.0,
        });
        Ok(())
    })
}

/// `fmi2EnterContinuousTimeMode`.
///
/// # Safety
/// As [`fmi2EnterEventMode`].
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2EnterContinuousTimeMode", |h| {
        h.inst.enter_continuous_time_mode()
    })
}

/// `fmi2CompletedIntegratorStep`: never asks for event mode or to stop.
///
/// # Safety
/// The FMI 2.0 contract: both flags point at writable `fmi2Boolean`s.
#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: Fmi2Component,
    _no_set_fmu_state_prior: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2CompletedIntegratorStep", |h| {
        h.inst.completed_integrator_step()?;
        // SAFETY: the FMI contract, checked for null and alignment.
        let (a, b) = unsafe {
            (
                slice_mut(enter_event_mode, 1, "enterEventMode")?,
                slice_mut(terminate_simulation, 1, "terminateSimulation")?,
            )
        };
        a.fill(FMI2_FALSE);
        b.fill(FMI2_FALSE);
        Ok(())
    })
}

/// `fmi2SetTime`.
///
/// # Safety
/// As [`fmi2EnterEventMode`].
#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, time: f64) -> Fmi2Status {
    with_instance(c, "fmi2SetTime", |h| h.inst.set_time(time))
}

/// `fmi2SetContinuousStates`.
///
/// # Safety
/// The FMI 2.0 contract: `x` holds `nx` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: Fmi2Component,
    x: *const f64,
    nx: usize,
) -> Fmi2Status {
    with_instance(c, "fmi2SetContinuousStates", |h| {
        // SAFETY: the FMI contract, checked for null, alignment and length.
        let s = unsafe { slice(x, nx, "x") }?;
        h.inst.set_states(s)
    })
}

/// `fmi2GetDerivatives`: eqs. (1)–(6).
///
/// # Safety
/// The FMI 2.0 contract: `derivatives` holds `nx` writable elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: Fmi2Component,
    derivatives: *mut f64,
    nx: usize,
) -> Fmi2Status {
    with_instance(c, "fmi2GetDerivatives", |h| {
        let d = h.inst.derivatives(nx)?;
        // SAFETY: as in `fmi2SetContinuousStates`, for writing.
        let out = unsafe { slice_mut(derivatives, nx, "derivatives") }?;
        out.copy_from_slice(&d);
        Ok(())
    })
}

/// `fmi2GetEventIndicators`: there are none (`ni` must be 0).
///
/// # Safety
/// As [`fmi2EnterEventMode`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: Fmi2Component,
    _indicators: *mut f64,
    ni: usize,
) -> Fmi2Status {
    with_instance(c, "fmi2GetEventIndicators", |h| h.inst.event_indicators(ni))
}

/// `fmi2GetContinuousStates`.
///
/// # Safety
/// As [`fmi2GetDerivatives`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: Fmi2Component,
    x: *mut f64,
    nx: usize,
) -> Fmi2Status {
    with_instance(c, "fmi2GetContinuousStates", |h| {
        let s = h.inst.states(nx)?;
        // SAFETY: as in `fmi2GetDerivatives`.
        let out = unsafe { slice_mut(x, nx, "x") }?;
        out.copy_from_slice(&s);
        Ok(())
    })
}

/// `fmi2GetNominalsOfContinuousStates`: the pressure, flow and disc-travel
/// scales of a 1 mm stroke of the configured mount.
///
/// # Safety
/// As [`fmi2GetDerivatives`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: Fmi2Component,
    x_nominal: *mut f64,
    nx: usize,
) -> Fmi2Status {
    with_instance(c, "fmi2GetNominalsOfContinuousStates", |h| {
        let n = h.inst.nominals(nx)?;
        // SAFETY: as in `fmi2GetDerivatives`.
        let out = unsafe { slice_mut(x_nominal, nx, "x_nominal") }?;
        if out.len() != n.len() {
            return Err(Refusal("x_nominal".into()));
        }
        out.copy_from_slice(&n);
        Ok(())
    })
}
