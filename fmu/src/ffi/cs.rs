//! The Co-Simulation functions (FMI 2.0 §4.2): `fmi2DoStep` integrates the
//! fluid with Rodas4; the inputs move along the derivatives the importer gives.

use super::{
    slice, slice_mut, with_instance, Fmi2Boolean, Fmi2Component, Fmi2Status, Fmi2ValueReference,
    FMI2_DISCARD, FMI2_FALSE, FMI2_OK,
};
use crate::instance::Refusal;

/// `fmi2StatusKind` `fmi2LastSuccessfulTime`.
const LAST_SUCCESSFUL_TIME: i32 = 2;
/// `fmi2StatusKind` `fmi2Terminated`.
const TERMINATED: i32 = 3;

/// `fmi2SetRealInputDerivatives`: derivatives of order 1 to 3 of `x` and `v`
/// at the current communication point, for the next step.
///
/// # Safety
/// The FMI 2.0 contract: `vr`, `order` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const i32,
    value: *const f64,
) -> Fmi2Status {
    with_instance(c, "fmi2SetRealInputDerivatives", |h| {
        // SAFETY: the FMI contract, checked for null, alignment and length.
        let (vr, order, value) = unsafe {
            (
                slice(vr, nvr, "vr")?,
                slice(order, nvr, "order")?,
                slice(value, nvr, "value")?,
            )
        };
        let before = h.inst.snapshot();
        for ((&r, &o), &v) in vr.iter().zip(order).zip(value) {
            if let Err(e) = h.inst.set_input_derivative(r, o, v) {
                h.inst.restore(&before);
                return Err(e);
            }
        }
        Ok(())
    })
}

/// `fmi2GetRealOutputDerivatives`: first derivatives of the forces, states and
/// derivatives.
///
/// # Safety
/// The FMI 2.0 contract: `vr`, `order` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const i32,
    value: *mut f64,
) -> Fmi2Status {
    with_instance(c, "fmi2GetRealOutputDerivatives", |h| {
        // SAFETY: as in `fmi2SetRealInputDerivatives`, `value` for writing.
        let (vr, order, out) = unsafe {
            (
                slice(vr, nvr, "vr")?,
                slice(order, nvr, "order")?,
                slice_mut(value, nvr, "value")?,
            )
        };
        for ((o, &r), &k) in out.iter_mut().zip(vr).zip(order) {
            *o = h.inst.output_derivative(r, k)?;
        }
        Ok(())
    })
}

/// `fmi2DoStep`: synchronous; a failed integration is `fmi2Error` with the
/// state left at the step's start.
///
/// # Safety
/// The FMI 2.0 contract; `c` is checked against the live instances.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2DoStep", |h| {
        h.inst
            .do_step(current_communication_point, communication_step_size)
    })
}

/// `fmi2CancelStep`: steps are synchronous, there is nothing to cancel.
///
/// # Safety
/// As [`fmi2DoStep`].
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2CancelStep", |_| {
        Err(Refusal(
            "no step is pending: fmi2DoStep never returns fmi2Pending".into(),
        ))
    })
}

/// `fmi2Discard` (FMI 2.0 §4.2.3: the status asked for is not defined) for a
/// live instance, which stays in its mode.
fn not_defined(c: Fmi2Component, call: &str) -> Fmi2Status {
    match with_instance(c, call, |_| Ok(())) {
        FMI2_OK => FMI2_DISCARD,
        s => s,
    }
}

/// `fmi2GetStatus`: `fmi2Discard`, not defined (no step is ever pending).
///
/// # Safety
/// As [`fmi2DoStep`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    kind: i32,
    _value: *mut Fmi2Status,
) -> Fmi2Status {
    let _ = kind;
    not_defined(c, "fmi2GetStatus")
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`, the instance's time.
///
/// # Safety
/// The FMI 2.0 contract: `value` points at a writable `fmi2Real`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: i32,
    value: *mut f64,
) -> Fmi2Status {
    if kind != LAST_SUCCESSFUL_TIME {
        return not_defined(c, "fmi2GetRealStatus");
    }
    with_instance(c, "fmi2GetRealStatus", |h| {
        // SAFETY: the FMI contract, checked for null and alignment.
        let out = unsafe { slice_mut(value, 1, "value") }?;
        out.fill(h.inst.time());
        Ok(())
    })
}

/// `fmi2GetIntegerStatus`: `fmi2Discard`, not defined.
///
/// # Safety
/// As [`fmi2DoStep`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: i32,
    _value: *mut i32,
) -> Fmi2Status {
    let _ = kind;
    not_defined(c, "fmi2GetIntegerStatus")
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated`, false (the FMU never asks to
/// stop).
///
/// # Safety
/// The FMI 2.0 contract: `value` points at a writable `fmi2Boolean`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: i32,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    if kind != TERMINATED {
        return not_defined(c, "fmi2GetBooleanStatus");
    }
    with_instance(c, "fmi2GetBooleanStatus", |_| {
        // SAFETY: the FMI contract, checked for null and alignment.
        let out = unsafe { slice_mut(value, 1, "value") }?;
        out.fill(FMI2_FALSE);
        Ok(())
    })
}

/// `fmi2GetStringStatus`: `fmi2Discard`, not defined.
///
/// # Safety
/// As [`fmi2DoStep`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: i32,
    _value: *mut *const std::ffi::c_char,
) -> Fmi2Status {
    let _ = kind;
    not_defined(c, "fmi2GetStringStatus")
}
