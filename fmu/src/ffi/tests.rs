//! The C functions as an importer calls them, and as a careless one does:
//! wrong call order, NaN, null and foreign pointers, damaged states. Each bad
//! call returns `fmi2Error` (or null from `fmi2Instantiate`) and nothing
//! crashes.

use std::ffi::CString;
use std::ptr::{null, null_mut};

use super::*;
use crate::values::{resource_text, Values};
use crate::vars::{VR_FORCES, VR_HEM, VR_STATES, VR_V, VR_X};
use hemopt_core::hem::{HemRaw, HEM_STATES};

const GUID: &str = "{00000000-0000-0000-0000-000000000001}";

/// A resource folder for the built-in mount, and its `file:` URI.
fn resources(tag: &str) -> (std::path::PathBuf, CString) {
    let dir = std::env::temp_dir().join(format!("hemopt-fmu-test-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let v = Values::new(HemRaw::baseline(), [1e-6, 1e-7]).unwrap();
    std::fs::write(dir.join(RESOURCE_FILE), resource_text(&v, GUID)).unwrap();
    let uri = format!("file://{}", dir.display()).replace(' ', "%20");
    (dir, CString::new(uri).unwrap())
}

fn instantiate(kind: i32, guid: &str, uri: &CString) -> Fmi2Component {
    let guid = CString::new(guid).unwrap();
    // SAFETY: valid NUL-terminated strings, no callbacks.
    unsafe {
        fmi2Instantiate(
            c"test".as_ptr(),
            kind,
            guid.as_ptr(),
            uri.as_ptr(),
            null(),
            0,
            0,
        )
    }
}

fn started(kind: i32, uri: &CString) -> Fmi2Component {
    let c = instantiate(kind, GUID, uri);
    assert!(!c.is_null());
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_OK);
    }
    c
}

#[test]
fn a_run_through_both_interfaces() {
    let (dir, uri) = resources("run");
    let me = started(0, &uri);
    let mut info = Fmi2EventInfo {
        new_discrete_states_needed: 1,
        terminate_simulation: 1,
        nominals_of_continuous_states_changed: 1,
        values_of_continuous_states_changed: 1,
        next_event_time_defined: 1,
        next_event_time: 1.0,
    };
    let s = [1.0, 2e4, 1e3, 1e-5, 2e-5, 3e-6, 1e-5];
    let mut d = [0.0; HEM_STATES];
    let mut n = [0.0; HEM_STATES];
    // SAFETY: a live instance and arrays of the lengths given.
    unsafe {
        assert_eq!(fmi2NewDiscreteStates(me, &mut info), FMI2_OK);
        assert_eq!(info.new_discrete_states_needed, FMI2_FALSE);
        assert_eq!(fmi2EnterContinuousTimeMode(me), FMI2_OK);
        assert_eq!(fmi2SetTime(me, 0.1), FMI2_OK);
        assert_eq!(fmi2SetContinuousStates(me, s.as_ptr(), HEM_STATES), FMI2_OK);
        assert_eq!(fmi2GetDerivatives(me, d.as_mut_ptr(), HEM_STATES), FMI2_OK);
        assert_eq!(
            fmi2GetNominalsOfContinuousStates(me, n.as_mut_ptr(), HEM_STATES),
            FMI2_OK
        );
        let (mut a, mut b) = (1, 1);
        assert_eq!(fmi2CompletedIntegratorStep(me, 1, &mut a, &mut b), FMI2_OK);
        assert_eq!((a, b), (FMI2_FALSE, FMI2_FALSE));
        assert_eq!(fmi2Terminate(me), FMI2_OK);
        fmi2FreeInstance(me);
    }
    assert!(d.iter().any(|&x| x != 0.0));
    assert!(n.iter().all(|&x| x > 0.0));
    let cs = started(1, &uri);
    let vr = [VR_X, VR_V];
    let (order, rate) = ([1, 1], [0.01, 0.0]);
    let mut f = [0.0];
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            fmi2SetReal(cs, vr.as_ptr(), 2, [0.0, 0.01].as_ptr()),
            FMI2_OK
        );
        assert_eq!(
            fmi2SetRealInputDerivatives(cs, vr.as_ptr(), 2, order.as_ptr(), rate.as_ptr()),
            FMI2_OK
        );
        assert_eq!(fmi2DoStep(cs, 0.0, 1e-3, 1), FMI2_OK);
        assert_eq!(
            fmi2GetReal(cs, [VR_FORCES].as_ptr(), 1, f.as_mut_ptr()),
            FMI2_OK
        );
        let mut t = 0.0;
        assert_eq!(fmi2GetRealStatus(cs, 2, &mut t), FMI2_OK);
        assert_eq!(t, 1e-3);
        let mut st = 0;
        assert_eq!(fmi2GetStatus(cs, 0, &mut st), FMI2_DISCARD);
        assert_eq!(
            fmi2DoStep(cs, 1e-3, 1e-3, 1),
            FMI2_OK,
            "a status not defined is no error"
        );
        fmi2FreeInstance(cs);
    }
    // the force of a 10 µm compression: mostly K_r x
    assert!(f[0] > 0.0);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_instantiations_give_null() {
    let (dir, uri) = resources("inst");
    assert!(
        instantiate(0, "{other}", &uri).is_null(),
        "a GUID of another FMU"
    );
    assert!(instantiate(7, GUID, &uri).is_null(), "no such interface");
    let nowhere = CString::new("file:///nonexistent/hemopt").unwrap();
    assert!(instantiate(0, GUID, &nowhere).is_null(), "no resources");
    let http = CString::new("http://example.invalid/r").unwrap();
    assert!(instantiate(0, GUID, &http).is_null(), "not a file: URI");
    // SAFETY: null strings, which the function checks.
    let c = unsafe { fmi2Instantiate(null(), 0, null(), uri.as_ptr(), null(), 0, 0) };
    assert!(c.is_null(), "no GUID");
    // damaged resources: a negative compliance
    let text = std::fs::read_to_string(dir.join(RESOURCE_FILE)).unwrap();
    std::fs::write(dir.join(RESOURCE_FILE), text.replace("c_1 = ", "c_1 = -")).unwrap();
    assert!(instantiate(0, GUID, &uri).is_null());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn foreign_and_stale_pointers_are_refused() {
    let (dir, uri) = resources("ptr");
    let mut fake = [0u64; 16];
    let foreign = fake.as_mut_ptr().cast::<c_void>();
    let c = started(1, &uri);
    // SAFETY: every pointer below is either live or checked by the function.
    unsafe {
        for bad in [null_mut(), foreign, 0x10 as Fmi2Component] {
            assert_eq!(fmi2EnterInitializationMode(bad), FMI2_ERROR);
            assert_eq!(fmi2DoStep(bad, 0.0, 1e-3, 1), FMI2_ERROR);
            assert_eq!(
                fmi2GetReal(bad, [0].as_ptr(), 1, [0.0].as_mut_ptr()),
                FMI2_ERROR
            );
            fmi2FreeInstance(bad);
        }
        fmi2FreeInstance(c);
        // used after it was freed
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), FMI2_ERROR);
        assert_eq!(fmi2Reset(c), FMI2_ERROR);
        fmi2FreeInstance(c);
    }
    assert_eq!(
        fake, [0; 16],
        "nothing was written through a foreign pointer"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_arguments_and_wrong_order_give_errors() {
    let (dir, uri) = resources("args");
    let cs = instantiate(1, GUID, &uri);
    assert!(!cs.is_null());
    let mut out = [0.0; 4];
    // SAFETY: a live instance; null or short arrays are checked by the functions.
    unsafe {
        assert_eq!(
            fmi2DoStep(cs, 0.0, 1e-3, 1),
            FMI2_ERROR,
            "before initialization"
        );
        assert_eq!(fmi2Reset(cs), FMI2_OK, "the way out of the error mode");
        assert_eq!(fmi2GetReal(cs, null(), 2, out.as_mut_ptr()), FMI2_ERROR);
        assert_eq!(fmi2Reset(cs), FMI2_OK);
        assert_eq!(fmi2GetReal(cs, [VR_X].as_ptr(), 1, null_mut()), FMI2_ERROR);
        assert_eq!(fmi2Reset(cs), FMI2_OK);
        assert_eq!(
            fmi2GetReal(cs, null(), 0, null_mut()),
            FMI2_OK,
            "nothing asked"
        );
        let bytes = [0u8; 16];
        let misaligned = bytes.as_ptr().wrapping_add(1).cast::<Fmi2ValueReference>();
        assert_eq!(fmi2GetReal(cs, misaligned, 1, out.as_mut_ptr()), FMI2_ERROR);
        assert_eq!(fmi2Reset(cs), FMI2_OK);
        assert_eq!(
            fmi2SetReal(cs, [VR_V].as_ptr(), 1, [f64::NAN].as_ptr()),
            FMI2_ERROR
        );
        assert_eq!(fmi2Reset(cs), FMI2_OK);
        assert_eq!(
            fmi2SetReal(cs, [VR_HEM + 6].as_ptr(), 1, [-2e-11].as_ptr()),
            FMI2_ERROR
        );
        assert_eq!(
            fmi2EnterInitializationMode(cs),
            FMI2_ERROR,
            "in the error mode"
        );
        assert_eq!(fmi2Reset(cs), FMI2_OK);
        assert_eq!(
            fmi2SetTime(cs, 0.0),
            FMI2_ERROR,
            "a Model Exchange function"
        );
        assert_eq!(fmi2Reset(cs), FMI2_OK);
        assert_eq!(fmi2SetString(cs, [0].as_ptr(), 1, null()), FMI2_ERROR);
        assert_eq!(fmi2Reset(cs), FMI2_OK);
        let cat = [c"logAll".as_ptr()];
        assert_eq!(fmi2SetDebugLogging(cs, 1, 1, cat.as_ptr()), FMI2_ERROR);
        assert_eq!(fmi2Reset(cs), FMI2_OK);
        assert_eq!(
            fmi2SetDebugLogging(cs, 1, 1, [c"logStatusError".as_ptr()].as_ptr()),
            FMI2_OK
        );
        assert_eq!(fmi2EnterInitializationMode(cs), FMI2_OK);
        assert_eq!(fmi2ExitInitializationMode(cs), FMI2_OK);
        assert_eq!(fmi2DoStep(cs, 0.0, 1e-3, 1), FMI2_OK);
        let order = [2];
        assert_eq!(
            fmi2GetRealOutputDerivatives(
                cs,
                [VR_FORCES].as_ptr(),
                1,
                order.as_ptr(),
                out.as_mut_ptr()
            ),
            FMI2_ERROR
        );
        fmi2FreeInstance(cs);
    }
    let me = started(0, &uri);
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            fmi2DoStep(me, 0.0, 1e-3, 1),
            FMI2_ERROR,
            "a Co-Simulation function"
        );
        assert_eq!(fmi2Reset(me), FMI2_OK);
        assert_eq!(
            fmi2SetContinuousStates(me, out.as_ptr(), 4),
            FMI2_ERROR,
            "before continuous time"
        );
        assert_eq!(fmi2NewDiscreteStates(me, null_mut()), FMI2_ERROR);
        assert_eq!(fmi2GetEventIndicators(me, null_mut(), 0), FMI2_OK);
        fmi2FreeInstance(me);
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn fmu_states_are_kept_checked_and_serialized() {
    let (dir, uri) = resources("state");
    let a = started(1, &uri);
    let b = started(1, &uri);
    let mut saved: Fmi2FmuState = null_mut();
    let mut f = [0.0; 2];
    // SAFETY: live instances; the states are the ones they handed out, or
    // checked.
    unsafe {
        assert_eq!(fmi2SetReal(a, [VR_V].as_ptr(), 1, [0.02].as_ptr()), FMI2_OK);
        assert_eq!(fmi2DoStep(a, 0.0, 1e-3, 1), FMI2_OK);
        assert_eq!(fmi2GetFMUstate(a, &mut saved), FMI2_OK);
        assert!(!saved.is_null());
        assert_eq!(fmi2DoStep(a, 1e-3, 1e-3, 1), FMI2_OK);
        assert_eq!(
            fmi2GetReal(a, [VR_STATES + 1].as_ptr(), 1, f.as_mut_ptr()),
            FMI2_OK
        );
        // back one step and again: the same state
        assert_eq!(fmi2SetFMUstate(a, saved), FMI2_OK);
        assert_eq!(fmi2DoStep(a, 1e-3, 1e-3, 1), FMI2_OK);
        assert_eq!(
            fmi2GetReal(a, [VR_STATES + 1].as_ptr(), 1, f[1..].as_mut_ptr()),
            FMI2_OK
        );
        assert_eq!(f[0], f[1]);
        // serialized and read back
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(a, saved, &mut size), FMI2_OK);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(
            fmi2SerializeFMUstate(a, saved, bytes.as_mut_ptr(), size),
            FMI2_OK
        );
        assert_eq!(
            fmi2SerializeFMUstate(a, saved, bytes.as_mut_ptr(), size - 1),
            FMI2_ERROR
        );
        assert_eq!(fmi2Reset(a), FMI2_OK);
        let mut back: Fmi2FmuState = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(a, bytes.as_ptr(), size, &mut back),
            FMI2_OK
        );
        assert_eq!(fmi2SetFMUstate(a, back), FMI2_OK);
        assert_eq!(
            fmi2GetReal(a, [VR_STATES + 1].as_ptr(), 1, f.as_mut_ptr()),
            FMI2_OK
        );
        // damaged bytes, a state of another instance, a made-up state
        bytes[3] = 0;
        let mut bad: Fmi2FmuState = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(a, bytes.as_ptr(), size, &mut bad),
            FMI2_ERROR
        );
        assert!(bad.is_null());
        assert_eq!(fmi2Reset(a), FMI2_OK);
        assert_eq!(fmi2SetFMUstate(b, saved), FMI2_ERROR);
        let mut fake = [0u64; 8];
        assert_eq!(fmi2SetFMUstate(a, fake.as_mut_ptr().cast()), FMI2_ERROR);
        assert_eq!(fake, [0; 8]);
        assert_eq!(fmi2Reset(a), FMI2_OK);
        assert_eq!(fmi2FreeFMUstate(a, &mut saved), FMI2_OK);
        assert!(saved.is_null());
        assert_eq!(
            fmi2FreeFMUstate(a, &mut saved),
            FMI2_OK,
            "null: nothing to free"
        );
        fmi2FreeInstance(a);
        fmi2FreeInstance(b);
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_panic_stays_inside_and_is_an_error() {
    let (dir, uri) = resources("panic");
    let c = started(1, &uri);
    let status = with_instance(c, "test", |_| panic!("on purpose"));
    assert_eq!(status, FMI2_ERROR);
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(
            fmi2DoStep(c, 0.0, 1e-3, 1),
            FMI2_ERROR,
            "left in the error mode"
        );
        assert_eq!(fmi2Reset(c), FMI2_OK);
        fmi2FreeInstance(c);
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn resource_uris_are_decoded() {
    assert_eq!(resource_folder("file:///a/b%20c"), Some("/a/b c".into()));
    assert_eq!(resource_folder("file:/a/b"), Some("/a/b".into()));
    assert_eq!(resource_folder("file://localhost/a"), Some("/a".into()));
    assert_eq!(resource_folder("file://host/a"), None);
    assert_eq!(resource_folder("file:///a%2"), None);
    assert_eq!(resource_folder("/a/b"), None);
}
