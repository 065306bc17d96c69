//! The FMI 2.0 C interface: every function of Model Exchange and Co-Simulation,
//! exported unmangled, each a thin shell over [`Instance`]. This folder holds the
//! crate's only `unsafe` code: reading what the importer's pointers point at.
//!
//! What keeps the importer safe:
//! - every exported function runs inside [`std::panic::catch_unwind`], so no
//!   panic crosses the C boundary (a caught one is `fmi2Error` and a message);
//! - a component pointer is used only if this library handed it out and has not
//!   freed it (a registry of live instances), and an FMU state only if it
//!   belongs to that instance; anything else is `fmi2Error`;
//! - a null array with a non-zero length, a length past the address space, or a
//!   misaligned array is `fmi2Error` (what FMI lets a library check); a pointer
//!   to memory that is not the importer's cannot be told apart from a good one
//!   and is the importer's fault;
//! - every refusal goes to the logger with the function's name; errors and
//!   warnings are always given to the logger, whatever `loggingOn` says.
//!
//! Files: this one (types, registry, logger, the guards, pointer checks,
//! `fmi2Instantiate`, `fmi2FreeInstance`), `common.rs` (the other functions of
//! both interfaces), `me.rs` (Model Exchange), `cs.rs` (Co-Simulation),
//! `tests.rs` (the error paths through the C functions).

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::Mutex;

use crate::instance::{Instance, Kind, Outcome, Refusal};
use crate::values::{parse_resource, RESOURCE_FILE};
use crate::vars::{layout_hex, LAYOUT_MARKER, LAYOUT_MARKER_PREFIX};

mod common;
mod cs;
mod me;
#[cfg(test)]
mod tests;

pub use common::*;
pub use cs::*;
pub use me::*;

/// `fmi2Status`.
pub type Fmi2Status = c_int;
/// `fmi2OK`.
pub const FMI2_OK: Fmi2Status = 0;
/// `fmi2Warning`.
pub const FMI2_WARNING: Fmi2Status = 1;
/// `fmi2Discard`.
pub const FMI2_DISCARD: Fmi2Status = 2;
/// `fmi2Error`.
pub const FMI2_ERROR: Fmi2Status = 3;
/// `fmi2Component`.
pub type Fmi2Component = *mut c_void;
/// `fmi2FMUstate`.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Boolean`.
pub type Fmi2Boolean = c_int;
/// `fmi2True`.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2CallbackLogger`: `printf`-style, so the message is passed as the
/// argument of a `"%s"` format and never read as a format itself.
pub type Fmi2CallbackLogger = unsafe extern "C" fn(
    env: *mut c_void,
    instance_name: *const c_char,
    status: Fmi2Status,
    category: *const c_char,
    message: *const c_char,
    ...
);

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// The logger.
    pub logger: Option<Fmi2CallbackLogger>,
    /// Unused: the library allocates with Rust's allocator
    /// (`canNotUseMemoryManagementFunctions`).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// Unused, as `allocate_memory`.
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// Unused: steps are never asynchronous.
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    /// Handed back to the logger.
    pub component_environment: *mut c_void,
}

/// The bytes `hemopt fmu` looks for in the library; read at every
/// `fmi2Instantiate`, so the linker keeps them.
#[used]
static MARKER: [u8; 34] = LAYOUT_MARKER;

/// What a component pointer points at.
pub struct Handle {
    inst: Instance,
    name: CString,
    logger: Option<Fmi2CallbackLogger>,
    env: *mut c_void,
    /// FMU states handed out and not freed (addresses of `Box<Snapshot>`).
    states: Vec<usize>,
}

/// The addresses of live instances.
static LIVE: Mutex<Vec<usize>> = Mutex::new(Vec::new());

fn live() -> std::sync::MutexGuard<'static, Vec<usize>> {
    LIVE.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// A C string for the logger, any NUL replaced.
fn c_text(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

/// Give `message` to `logger`.
fn log_with(
    logger: Option<Fmi2CallbackLogger>,
    env: *mut c_void,
    name: &CStr,
    status: Fmi2Status,
    message: &str,
) {
    let Some(logger) = logger else { return };
    let category = if status == FMI2_WARNING {
        c"logStatusWarning"
    } else {
        c"logStatusError"
    };
    let message = c_text(message);
    // SAFETY: `logger` is the importer's callback of the FMI 2.0 type; every
    // string passed is NUL-terminated and outlives the call; the message goes
    // through "%s" so the logger's formatting reads exactly one string argument.
    unsafe {
        logger(
            env,
            name.as_ptr(),
            status,
            category.as_ptr(),
            c"%s".as_ptr(),
            message.as_ptr(),
        )
    };
}

impl Handle {
    fn log(&self, status: Fmi2Status, message: &str) {
        log_with(self.logger, self.env, &self.name, status, message);
    }
}

/// Run `f` with the instance behind `c`: `fmi2Error` for a pointer this library
/// did not hand out; a refusal or a panic puts the instance in the error mode
/// and is logged as `<call>: <message>`.
pub(crate) fn with_instance(
    c: Fmi2Component,
    call: &str,
    f: impl FnOnce(&mut Handle) -> Outcome<()>,
) -> Fmi2Status {
    let run = || {
        let addr = c as usize;
        if c.is_null() || !live().contains(&addr) {
            return FMI2_ERROR;
        }
        // SAFETY: `c` is in the registry, so it came from `Box::into_raw` in
        // `fmi2Instantiate` and has not been freed (it leaves the registry before
        // it is freed); FMI 2.0 has one thread call an instance at a time, so no
        // other reference to it exists during this call.
        let h = unsafe { &mut *(c as *mut Handle) };
        match catch_unwind(AssertUnwindSafe(|| f(h))) {
            Ok(Ok(())) => FMI2_OK,
            Ok(Err(Refusal(message))) => {
                h.inst.fail();
                h.log(FMI2_ERROR, &format!("{call}: {message}"));
                FMI2_ERROR
            }
            Err(_) => {
                h.inst.fail();
                h.log(
                    FMI2_ERROR,
                    &format!("{call}: internal error (a bug of hemopt-fmu): the instance is in the error mode"),
                );
                FMI2_ERROR
            }
        }
    };
    catch_unwind(AssertUnwindSafe(run)).unwrap_or(FMI2_ERROR)
}

/// `n` elements at `p` as a slice (`n == 0`: empty, whatever `p`).
///
/// # Safety
/// When `n > 0` and `p` is not null, `p` must point at `n` initialized
/// elements that stay unchanged during the call (the FMI 2.0 contract).
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Outcome<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(p, n, what)?;
    // SAFETY: checked non-null, aligned, within the address space; the caller
    // guarantees `n` readable elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// `n` elements at `p` as a mutable slice.
///
/// # Safety
/// As [`slice`], for writable elements no one else reads during the call.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Outcome<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(p, n, what)?;
    // SAFETY: as in `slice`, and the caller guarantees the elements writable
    // and not aliased.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

fn check_array<T>(p: *const T, n: usize, what: &str) -> Outcome<()> {
    if p.is_null() {
        return Err(Refusal(format!(
            "{what} is a null pointer with {n} elements"
        )));
    }
    if (p as usize) % std::mem::align_of::<T>() != 0 {
        return Err(Refusal(format!("{what} is not aligned")));
    }
    if n.checked_mul(std::mem::size_of::<T>())
        .is_none_or(|b| b > isize::MAX as usize)
    {
        return Err(Refusal(format!(
            "{what} has {n} elements: past the address space"
        )));
    }
    Ok(())
}

/// A string argument, or `None` for a null pointer or text that is not UTF-8.
///
/// # Safety
/// A non-null `p` must point at a NUL-terminated string.
unsafe fn text(p: *const c_char) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-null, and the caller guarantees NUL termination.
    let s = unsafe { CStr::from_ptr(p) };
    s.to_str().ok().map(str::to_string)
}

/// The folder of a `file:` URI (`file:///a/b`, `file:/a/b`,
/// `file://localhost/a/b`), percent-decoded.
pub fn resource_folder(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(r) = rest.strip_prefix("//") {
        let slash = r.find('/')?;
        let (host, path) = r.split_at(slash);
        if !(host.is_empty() || host == "localhost") {
            return None;
        }
        path
    } else {
        rest
    };
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while let Some(&b) = bytes.get(i) {
        if b == b'%' {
            let hex = path.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b);
            i += 1;
        }
    }
    let path = String::from_utf8(out).ok()?;
    path.starts_with('/').then(|| PathBuf::from(path))
}

/// The instance `fmi2Instantiate` makes, or the reason it makes none.
fn instantiate(
    kind: c_int,
    guid: Option<String>,
    resources: Option<String>,
) -> Result<Instance, String> {
    let kind = match kind {
        0 => Kind::ModelExchange,
        1 => Kind::CoSimulation,
        k => {
            return Err(format!(
                "fmuType = {k}: 0 (Model Exchange) or 1 (Co-Simulation)"
            ))
        }
    };
    let guid = guid.ok_or("fmuGUID is null or not UTF-8")?;
    let uri = resources.ok_or("fmuResourceLocation is null or not UTF-8")?;
    let folder = resource_folder(&uri).ok_or_else(|| {
        format!("fmuResourceLocation {uri:?} is not a file: URI of a local folder")
    })?;
    let file = folder.join(RESOURCE_FILE);
    let text = std::fs::read_to_string(&file)
        .map_err(|e| format!("cannot read {}: {e}", file.display()))?;
    let r = parse_resource(&text).map_err(|e| format!("{}: {e}", file.display()))?;
    let ours = std::hint::black_box(&MARKER);
    let ours = ours.get(LAYOUT_MARKER_PREFIX.len()..).unwrap_or(&[]);
    if r.layout.as_bytes() != ours {
        return Err(format!(
            "{} was written for another build of the FMU's library (layout {}, this library {}): write the FMU again with `hemopt fmu`",
            file.display(),
            r.layout,
            layout_hex()
        ));
    }
    if r.guid != guid {
        return Err(format!(
            "fmuGUID {guid} is not the GUID of this FMU's resources ({})",
            r.guid
        ));
    }
    Ok(Instance::new(kind, r.values))
}

/// `fmi2Instantiate`: a new instance with the FMU's configured mount (read
/// from its resources), or null with the reason given to the logger.
///
/// # Safety
/// The FMI 2.0 contract: the strings NUL-terminated, `functions` null or a
/// valid `fmi2CallbackFunctions`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    fmu_resource_location: *const c_char,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    _logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let run = || {
        // SAFETY: the importer passes null or a valid callback structure.
        let callbacks = unsafe { functions.as_ref() }.copied();
        let (logger, env) = callbacks.map_or((None, std::ptr::null_mut()), |f| {
            (f.logger, f.component_environment)
        });
        // SAFETY: the FMI contract: null or NUL-terminated strings.
        let name = unsafe { text(instance_name) }.unwrap_or_default();
        let name_c = c_text(&name);
        // SAFETY: as above.
        let (guid, resources) = unsafe { (text(fmu_guid), text(fmu_resource_location)) };
        let made = catch_unwind(AssertUnwindSafe(|| instantiate(fmu_type, guid, resources)))
            .unwrap_or_else(|_| Err("internal error (a bug of hemopt-fmu)".into()));
        match made {
            Ok(inst) => {
                let h = Box::new(Handle {
                    inst,
                    name: name_c,
                    logger,
                    env,
                    states: Vec::new(),
                });
                let p = Box::into_raw(h);
                live().push(p as usize);
                p as Fmi2Component
            }
            Err(message) => {
                log_with(
                    logger,
                    env,
                    &name_c,
                    FMI2_ERROR,
                    &format!("fmi2Instantiate: {message}"),
                );
                std::ptr::null_mut()
            }
        }
    };
    catch_unwind(AssertUnwindSafe(run)).unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: the instance and the FMU states it handed out; a pointer
/// this library did not hand out is left alone.
///
/// # Safety
/// The FMI 2.0 contract; any pointer value is checked against the registry.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    let run = || {
        let addr = c as usize;
        {
            let mut l = live();
            let Some(i) = l.iter().position(|&a| a == addr) else {
                return;
            };
            l.swap_remove(i);
        }
        // SAFETY: the address was in the registry, so it is a `Box<Handle>` from
        // `fmi2Instantiate` not yet freed; it has just left the registry, so no
        // later call can reach it.
        let h = unsafe { Box::from_raw(c as *mut Handle) };
        for s in &h.states {
            // SAFETY: each registered state is a `Box<Snapshot>` this instance
            // handed out and has not freed.
            drop(unsafe { Box::from_raw(*s as *mut crate::instance::Snapshot) });
        }
    };
    let _ = catch_unwind(AssertUnwindSafe(run));
}
