//! The functions both interfaces share (FMI 2.0 §2.1), each a guard over
//! [`Instance`](crate::instance::Instance).

use std::ffi::{c_char, CStr};

use super::{
    slice, slice_mut, with_instance, Fmi2Boolean, Fmi2Component, Fmi2FmuState, Fmi2Status,
    Fmi2ValueReference, FMI2_FALSE, FMI2_TRUE,
};
use crate::instance::{Refusal, Snapshot};
use crate::state::{deserialize, serialize, SERIALIZED_SIZE};

/// `fmi2GetTypesPlatform`: `"default"`.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging`: the FMU has one category, `logStatusError`, always
/// on; a category it does not have is refused.
///
/// # Safety
/// The FMI 2.0 contract: `categories` holds `n` NUL-terminated strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    _logging_on: Fmi2Boolean,
    n: usize,
    categories: *const *const c_char,
) -> Fmi2Status {
    with_instance(c, "fmi2SetDebugLogging", |_| {
        // SAFETY: the FMI contract, checked for null and length.
        let cats = unsafe { slice(categories, n, "categories") }?;
        for &p in cats {
            if p.is_null() {
                return Err(Refusal("a category is a null pointer".into()));
            }
            // SAFETY: non-null, NUL-terminated by the FMI contract.
            let name = unsafe { CStr::from_ptr(p) }.to_string_lossy();
            if name != "logStatusError" {
                return Err(Refusal(format!(
                    "no log category {name:?}: the FMU has logStatusError"
                )));
            }
        }
        Ok(())
    })
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// The FMI 2.0 contract; `c` is checked against the live instances.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: f64,
    start_time: f64,
    _stop_time_defined: Fmi2Boolean,
    _stop_time: f64,
) -> Fmi2Status {
    with_instance(c, "fmi2SetupExperiment", |h| {
        let tol = (tolerance_defined != FMI2_FALSE).then_some(tolerance);
        h.inst.setup_experiment(tol, start_time)
    })
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// As [`fmi2SetupExperiment`].
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2EnterInitializationMode", |h| {
        h.inst.enter_initialization()
    })
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// As [`fmi2SetupExperiment`].
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2ExitInitializationMode", |h| {
        h.inst.exit_initialization()
    })
}

/// `fmi2Terminate`.
///
/// # Safety
/// As [`fmi2SetupExperiment`].
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2Terminate", |h| h.inst.terminate())
}

/// `fmi2Reset`: back to the configured mount, the fluid at rest.
///
/// # Safety
/// As [`fmi2SetupExperiment`].
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2Reset", |h| {
        h.inst.reset();
        Ok(())
    })
}

/// `fmi2GetReal`.
///
/// # Safety
/// The FMI 2.0 contract: `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut f64,
) -> Fmi2Status {
    with_instance(c, "fmi2GetReal", |h| {
        // SAFETY: the FMI contract, checked for null, alignment and length.
        let (vr, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        for (o, &r) in out.iter_mut().zip(vr) {
            *o = h.inst.get_real(r)?;
        }
        Ok(())
    })
}

/// `fmi2GetInteger`: the decoupler model.
///
/// # Safety
/// As [`fmi2GetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut i32,
) -> Fmi2Status {
    with_instance(c, "fmi2GetInteger", |h| {
        // SAFETY: as in `fmi2GetReal`.
        let (vr, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        for (o, &r) in out.iter_mut().zip(vr) {
            *o = h.inst.get_integer(r)?;
        }
        Ok(())
    })
}

/// `fmi2GetBoolean`: the bell plate.
///
/// # Safety
/// As [`fmi2GetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2GetBoolean", |h| {
        // SAFETY: as in `fmi2GetReal`.
        let (vr, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        for (o, &r) in out.iter_mut().zip(vr) {
            *o = if h.inst.get_boolean(r)? {
                FMI2_TRUE
            } else {
                FMI2_FALSE
            };
        }
        Ok(())
    })
}

/// `fmi2GetString`: the FMU has no String variable.
///
/// # Safety
/// As [`fmi2GetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *mut *const c_char,
) -> Fmi2Status {
    with_instance(c, "fmi2GetString", |_| {
        // SAFETY: as in `fmi2GetReal`.
        let vr = unsafe { slice(vr, nvr, "vr") }?;
        match vr.first() {
            None => Ok(()),
            Some(r) => Err(Refusal(format!(
                "no String variable has the value reference {r}"
            ))),
        }
    })
}

/// `fmi2SetReal`: inputs, the states' start values and the parameters (these
/// validated together as the `[hem]` table is; a refused call changes
/// nothing).
///
/// # Safety
/// As [`fmi2GetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    with_instance(c, "fmi2SetReal", |h| {
        // SAFETY: as in `fmi2GetReal`.
        let (vr, v) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        h.inst.set_reals(vr, v)
    })
}

/// `fmi2SetInteger`: the decoupler model.
///
/// # Safety
/// As [`fmi2GetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const i32,
) -> Fmi2Status {
    with_instance(c, "fmi2SetInteger", |h| {
        // SAFETY: as in `fmi2GetReal`.
        let (vr, v) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let before = h.inst.snapshot();
        for (&r, &x) in vr.iter().zip(v) {
            if let Err(e) = h.inst.set_integer(r, x) {
                h.inst.restore(&before);
                return Err(e);
            }
        }
        Ok(())
    })
}

/// `fmi2SetBoolean`: the bell plate.
///
/// # Safety
/// As [`fmi2GetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2SetBoolean", |h| {
        // SAFETY: as in `fmi2GetReal`.
        let (vr, v) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let before = h.inst.snapshot();
        for (&r, &x) in vr.iter().zip(v) {
            if let Err(e) = h.inst.set_boolean(r, x != FMI2_FALSE) {
                h.inst.restore(&before);
                return Err(e);
            }
        }
        Ok(())
    })
}

/// `fmi2SetString`: the FMU has no String variable.
///
/// # Safety
/// As [`fmi2GetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *const *const c_char,
) -> Fmi2Status {
    with_instance(c, "fmi2SetString", |_| {
        // SAFETY: as in `fmi2GetReal`.
        let vr = unsafe { slice(vr, nvr, "vr") }?;
        match vr.first() {
            None => Ok(()),
            Some(r) => Err(Refusal(format!(
                "no String variable has the value reference {r}"
            ))),
        }
    })
}

/// `fmi2GetFMUstate`: a new saved state, or the one `*state` names
/// overwritten.
///
/// # Safety
/// The FMI 2.0 contract: `state` points at a writable `fmi2FMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance(c, "fmi2GetFMUstate", |h| {
        // SAFETY: the FMI contract, checked for null and alignment.
        let slot = unsafe { slice_mut(state, 1, "FMUstate") }?;
        let Some(slot) = slot.first_mut() else {
            return Err(Refusal("FMUstate".into()));
        };
        let snap = h.inst.snapshot();
        if slot.is_null() {
            let p = Box::into_raw(Box::new(snap));
            h.states.push(p as usize);
            *slot = p as Fmi2FmuState;
        } else {
            let addr = *slot as usize;
            if !h.states.contains(&addr) {
                return Err(Refusal(
                    "*FMUstate is not a state of this instance (give null for a new one)".into(),
                ));
            }
            // SAFETY: registered, so a live `Box<Snapshot>` of this instance.
            unsafe { *(*slot as *mut Snapshot) = snap };
        }
        Ok(())
    })
}

/// The saved state `p` of `h`, checked against its registry.
fn registered(states: &[usize], p: Fmi2FmuState) -> Result<Snapshot, Refusal> {
    if p.is_null() || !states.contains(&(p as usize)) {
        return Err(Refusal("FMUstate is not a state of this instance".into()));
    }
    // SAFETY: registered, so a live `Box<Snapshot>` this instance handed out; it
    // is freed only through `fmi2FreeFMUstate` or `fmi2FreeInstance` of the same
    // instance, which the importer does not call during this call.
    Ok(unsafe { *(p as *const Snapshot) })
}

/// `fmi2SetFMUstate`: also the way out of the error mode.
///
/// # Safety
/// The FMI 2.0 contract; `state` is checked against the instance's states.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    with_instance(c, "fmi2SetFMUstate", |h| {
        let snap = registered(&h.states, state)?;
        h.inst.restore(&snap);
        Ok(())
    })
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to null.
///
/// # Safety
/// As [`fmi2GetFMUstate`].
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance(c, "fmi2FreeFMUstate", |h| {
        // SAFETY: the FMI contract, checked for null and alignment.
        let slot = unsafe { slice_mut(state, 1, "FMUstate") }?;
        let Some(slot) = slot.first_mut() else {
            return Err(Refusal("FMUstate".into()));
        };
        if slot.is_null() {
            return Ok(());
        }
        let addr = *slot as usize;
        let Some(i) = h.states.iter().position(|&a| a == addr) else {
            return Err(Refusal("*FMUstate is not a state of this instance".into()));
        };
        h.states.swap_remove(i);
        // SAFETY: it was registered, so a live `Box<Snapshot>`; it has just left
        // the registry.
        drop(unsafe { Box::from_raw(addr as *mut Snapshot) });
        *slot = std::ptr::null_mut();
        Ok(())
    })
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// The FMI 2.0 contract: `size` points at a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance(c, "fmi2SerializedFMUstateSize", |h| {
        registered(&h.states, state)?;
        // SAFETY: the FMI contract, checked for null and alignment.
        let out = unsafe { slice_mut(size, 1, "size") }?;
        out.fill(SERIALIZED_SIZE);
        Ok(())
    })
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// The FMI 2.0 contract: `bytes` holds `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    with_instance(c, "fmi2SerializeFMUstate", |h| {
        let snap = registered(&h.states, state)?;
        if size < SERIALIZED_SIZE {
            return Err(Refusal(format!(
                "size = {size}: a serialized state needs {SERIALIZED_SIZE} bytes"
            )));
        }
        // SAFETY: the FMI contract, checked for null and length.
        let out = unsafe { slice_mut(bytes.cast::<u8>(), SERIALIZED_SIZE, "serializedState") }?;
        out.copy_from_slice(&serialize(h.inst.kind(), &snap));
        Ok(())
    })
}

/// `fmi2DeSerializeFMUstate`: a new saved state from bytes, checked whole.
///
/// # Safety
/// The FMI 2.0 contract: `bytes` holds `size` bytes, `state` points at a
/// writable `fmi2FMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    bytes: *const c_char,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance(c, "fmi2DeSerializeFMUstate", |h| {
        // SAFETY: the FMI contract, checked for null, alignment and length.
        let (input, slot) = unsafe {
            (
                slice(bytes.cast::<u8>(), size, "serializedState")?,
                slice_mut(state, 1, "FMUstate")?,
            )
        };
        let snap = deserialize(h.inst.kind(), input).map_err(Refusal)?;
        let Some(slot) = slot.first_mut() else {
            return Err(Refusal("FMUstate".into()));
        };
        let addr = *slot as usize;
        if !slot.is_null() && h.states.contains(&addr) {
            // SAFETY: registered, so a live `Box<Snapshot>` of this instance.
            unsafe { *(addr as *mut Snapshot) = snap };
        } else {
            let p = Box::into_raw(Box::new(snap));
            h.states.push(p as usize);
            *slot = p as Fmi2FmuState;
        }
        Ok(())
    })
}

/// `fmi2GetDirectionalDerivative`: from the analytic partials.
///
/// # Safety
/// The FMI 2.0 contract: the arrays hold the lengths given.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    unknowns: *const Fmi2ValueReference,
    n_unknown: usize,
    knowns: *const Fmi2ValueReference,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Fmi2Status {
    with_instance(c, "fmi2GetDirectionalDerivative", |h| {
        // SAFETY: the FMI contract, checked for null, alignment and length.
        let (u, k, dk, du) = unsafe {
            (
                slice(unknowns, n_unknown, "vUnknown_ref")?,
                slice(knowns, n_known, "vKnown_ref")?,
                slice(dv_known, n_known, "dvKnown")?,
                slice_mut(dv_unknown, n_unknown, "dvUnknown")?,
            )
        };
        let d = h.inst.directional_derivative(u, k, dk)?;
        du.copy_from_slice(&d);
        Ok(())
    })
}
