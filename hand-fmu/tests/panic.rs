//! A panic inside an FMI entry point stays inside the FMU: the built
//! `libhand_fmu.so` is driven through its C ABI (libloading) into a real
//! panic, and each entry point must catch it, log it through the importer's
//! logger and return fmi2Fatal / fmi3Fatal, leave the instance unusable
//! (fatal) but freeable, and leave other instances working.
//!
//! The panics come from a corrupted `resources/model.json`, an input the
//! importer controls: `Model` deserializes without checking its indices.
//! A fingertip frame whose parent body index is out of range loads,
//! instantiates (the GUID is the hash of the corrupted package, as a tool
//! repackaging the FMU would compute it) and panics with an index out of
//! bounds the first time the fingertip outputs are computed (the first
//! GetReal); a coordinate naming a missing joint panics while the
//! instantiation computes the GUID. No test-only hook in the library is
//! needed (if `Model` ever validates its indices on load, `corrupted` says
//! so and the test needs another way into a panic).

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::sync::Mutex;

use hand_fmu::fmi2::Fmi2CallbackFunctions;
use hand_fmu::model_description::{fmi2_guid, fmi3_token};
use hand_fmu::{Controller, Package};
use libloading::Library;

mod common;
use common::{library_path, Unpacked};

const OK: c_int = 0;
const FATAL: c_int = 4;

/// An FMU directory of the PD finger whose model.json hangs the fingertip
/// frame from body 10 000 (the finger has 4 bodies), and the package read
/// back from that file.
fn corrupted(tag: &str) -> (Unpacked, Package) {
    let unpacked = Unpacked::new(tag, "seed_finger", Controller::Pd);
    let file = unpacked.dir.join("resources/model.json");
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let frames = json["model"]["frames"].as_array_mut().unwrap();
    let tip = frames
        .iter_mut()
        .find(|f| f["kind"] == "Fingertip")
        .unwrap();
    tip["parent"] = 10_000.into();
    let text = serde_json::to_string(&json).unwrap();
    std::fs::write(&file, &text).unwrap();
    let package = Package::from_json(&text, "corrupted model.json")
        .expect("the corrupted model.json no longer loads: if Model now validates its indices, this test needs another way into a panic");
    (unpacked, package)
}

/// Messages the logger received: (status, category, message).
type Messages = Mutex<Vec<(c_int, String, String)>>;

fn text(p: *const c_char) -> String {
    // SAFETY: the FMU passes NUL-terminated strings.
    unsafe { CStr::from_ptr(p).to_string_lossy().into_owned() }
}

/// A non-variadic stand-in for the variadic fmi2CallbackLogger (as in
/// fmi2_abi.rs): on x86-64 System V the FMU's `"%s", message` call lands in
/// these six arguments.
unsafe extern "C" fn record2(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    assert_eq!(text(format), "%s");
    let messages = &*(env as *const Messages);
    messages
        .lock()
        .unwrap()
        .push((status, text(category), text(message)));
}

unsafe extern "C" fn record3(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let messages = &*(env as *const Messages);
    messages
        .lock()
        .unwrap()
        .push((status, text(category), text(message)));
}

/// Looks up `name` in `lib` as a value of type `T` (a function pointer).
///
/// # Safety
/// `T` must be the symbol's type.
unsafe fn sym<T: Copy>(lib: &Library, name: &str) -> T {
    *lib.get::<T>(format!("{name}\0").as_bytes()).unwrap()
}

type Instantiate2 = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const Fmi2CallbackFunctions,
    c_int,
    c_int,
) -> *mut c_void;
type Setup2 = unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int;
type Call = unsafe extern "C" fn(*mut c_void) -> c_int;
type GetReal2 = unsafe extern "C" fn(*mut c_void, *const c_uint, usize, *mut f64) -> c_int;
type DoStep2 = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;
type Free = unsafe extern "C" fn(*mut c_void);

/// An FMI 2 instance of the FMU in `unpacked` with GUID `guid`, logging
/// into `messages`, after SetupExperiment and EnterInitializationMode.
///
/// # Safety
/// `lib` is the hand-fmu cdylib; `messages` outlives the instance.
unsafe fn fmi2_instance(
    lib: &Library,
    unpacked: &Unpacked,
    guid: &str,
    messages: &Messages,
) -> *mut c_void {
    let callbacks = Fmi2CallbackFunctions {
        logger: Some(
            std::mem::transmute::<*const (), hand_fmu::fmi2::Fmi2Logger>(record2 as *const ()),
        ),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: messages as *const Messages as *mut c_void,
    };
    let guid = CString::new(guid).unwrap();
    let c = sym::<Instantiate2>(lib, "fmi2Instantiate")(
        c"finger".as_ptr(),
        1,
        guid.as_ptr(),
        unpacked.uri().as_ptr(),
        &callbacks,
        0,
        0,
    );
    assert!(
        !c.is_null(),
        "fmi2Instantiate failed: {:?}",
        messages.lock()
    );
    assert_eq!(
        sym::<Setup2>(lib, "fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0),
        OK
    );
    assert_eq!(sym::<Call>(lib, "fmi2EnterInitializationMode")(c), OK);
    c
}

#[test]
fn a_panic_in_an_fmi2_entry_point_is_caught_logged_and_fatal() {
    let (bad, package) = corrupted("panic2");
    let good = Unpacked::new("panic2 good", "seed_finger", Controller::Pd);
    // SAFETY: the cdylib under test, called with the FMI 2.0 signatures.
    unsafe {
        let lib = Library::new(library_path()).unwrap();
        let get_real = sym::<GetReal2>(&lib, "fmi2GetReal");
        let do_step = sym::<DoStep2>(&lib, "fmi2DoStep");
        let free = sym::<Free>(&lib, "fmi2FreeInstance");
        let bad_log = Messages::default();
        let good_log = Messages::default();
        let c = fmi2_instance(&lib, &bad, &fmi2_guid(&package), &bad_log);
        let other = fmi2_instance(&lib, &good, &fmi2_guid(&good.package), &good_log);
        let vr = [bad.vr("j1.q")];
        let mut value = [f64::NAN];

        // The panic: caught, logged with its message, fmi2Fatal.
        assert_eq!(get_real(c, vr.as_ptr(), 1, value.as_mut_ptr()), FATAL);
        {
            let log = bad_log.lock().unwrap();
            let (status, category, message) = log.last().unwrap();
            assert_eq!((*status, category.as_str()), (FATAL, "logStatusFatal"));
            assert!(
                message.starts_with("fmi2GetReal: internal panic")
                    && message.contains("index out of bounds"),
                "{message}"
            );
        }
        // The instance is unusable afterwards, each call says so.
        let logged = bad_log.lock().unwrap().len();
        assert_eq!(do_step(c, 0.0, 0.001, 1), FATAL);
        assert_eq!(get_real(c, vr.as_ptr(), 1, value.as_mut_ptr()), FATAL);
        {
            let log = bad_log.lock().unwrap();
            assert_eq!(log.len(), logged + 2);
            for (status, _, message) in &log[logged..] {
                assert_eq!(*status, FATAL);
                assert!(message.contains("unusable"), "{message}");
            }
        }
        // Another instance of the same library is unaffected.
        assert_eq!(sym::<Call>(&lib, "fmi2ExitInitializationMode")(other), OK);
        assert_eq!(do_step(other, 0.0, 0.001, 1), OK);
        assert_eq!(get_real(other, vr.as_ptr(), 1, value.as_mut_ptr()), OK);
        assert!(value[0].is_finite());
        assert!(good_log.lock().unwrap().is_empty());
        free(c);
        free(other);
    }
}

type Instantiate3 = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    bool,
    bool,
    *const u32,
    usize,
    *mut c_void,
    Option<hand_fmu::fmi3::Fmi3LogMessage>,
    *mut c_void,
) -> *mut c_void;
type Enter3 = unsafe extern "C" fn(*mut c_void, bool, f64, f64, bool, f64) -> c_int;
type GetFloat64 = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64, usize) -> c_int;

#[test]
fn a_panic_in_an_fmi3_entry_point_is_caught_logged_and_fatal() {
    let (bad, package) = corrupted("panic3");
    // SAFETY: the cdylib under test, called with the FMI 3.0 signatures.
    unsafe {
        let lib = Library::new(library_path()).unwrap();
        let log = Messages::default();
        let token = CString::new(fmi3_token(&package)).unwrap();
        let instance = sym::<Instantiate3>(&lib, "fmi3InstantiateCoSimulation")(
            c"finger".as_ptr(),
            token.as_ptr(),
            bad.path().as_ptr(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            &log as *const Messages as *mut c_void,
            Some(record3),
            std::ptr::null_mut(),
        );
        assert!(!instance.is_null(), "{:?}", log.lock());
        let enter = sym::<Enter3>(&lib, "fmi3EnterInitializationMode");
        assert_eq!(enter(instance, false, 0.0, 0.0, false, 0.0), OK);
        let get = sym::<GetFloat64>(&lib, "fmi3GetFloat64");
        let vr = [bad.vr("j1.q")];
        let mut value = [f64::NAN];
        assert_eq!(get(instance, vr.as_ptr(), 1, value.as_mut_ptr(), 1), FATAL);
        {
            let log = log.lock().unwrap();
            let (status, category, message) = log.last().unwrap();
            assert_eq!((*status, category.as_str()), (FATAL, "logStatusFatal"));
            assert!(
                message.starts_with("fmi3GetFloat64: internal panic"),
                "{message}"
            );
        }
        assert_eq!(
            sym::<Call>(&lib, "fmi3ExitInitializationMode")(instance),
            FATAL
        );
        sym::<Free>(&lib, "fmi3FreeInstance")(instance);
    }
}

/// A model.json whose first coordinate names joint 10 000 (the finger has
/// 4): computing the variable table, hence the GUID, panics.
fn corrupted_coordinate(tag: &str) -> Unpacked {
    let unpacked = Unpacked::new(tag, "seed_finger", Controller::Pd);
    let file = unpacked.dir.join("resources/model.json");
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    json["model"]["coordinates"][0]["joint"] = 10_000.into();
    std::fs::write(&file, serde_json::to_string(&json).unwrap()).unwrap();
    unpacked
}

#[test]
fn a_panic_during_instantiation_returns_null_and_is_logged() {
    let unpacked = corrupted_coordinate("panic instantiate");
    // SAFETY: the cdylib under test, called with the FMI 2.0 / 3.0 signatures.
    unsafe {
        let lib = Library::new(library_path()).unwrap();
        let log2 = Messages::default();
        let callbacks = Fmi2CallbackFunctions {
            logger: Some(
                std::mem::transmute::<*const (), hand_fmu::fmi2::Fmi2Logger>(record2 as *const ()),
            ),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &log2 as *const Messages as *mut c_void,
        };
        let c = sym::<Instantiate2>(&lib, "fmi2Instantiate")(
            c"finger".as_ptr(),
            1,
            c"{any}".as_ptr(),
            unpacked.uri().as_ptr(),
            &callbacks,
            0,
            0,
        );
        assert!(c.is_null());
        let log3 = Messages::default();
        let instance = sym::<Instantiate3>(&lib, "fmi3InstantiateCoSimulation")(
            c"finger".as_ptr(),
            c"{any}".as_ptr(),
            unpacked.path().as_ptr(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            &log3 as *const Messages as *mut c_void,
            Some(record3),
            std::ptr::null_mut(),
        );
        assert!(instance.is_null());
        for (log, function) in [
            (&log2, "fmi2Instantiate"),
            (&log3, "fmi3InstantiateCoSimulation"),
        ] {
            let log = log.lock().unwrap();
            assert!(
                log.iter()
                    .any(|(status, category, message)| *status == FATAL
                        && category == "logStatusFatal"
                        && message.starts_with(&format!("{function}: internal panic"))),
                "{function} returned NULL without logging the panic: {log:?}"
            );
        }
    }
}
