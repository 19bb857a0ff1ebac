//! A panic inside an FMI entry point stays inside the FMU: each exported
//! function, driven into a real panic, must catch it, log it through the
//! importer's logger as Fatal in `logStatusFatal`, return fmi2Fatal /
//! fmi3Fatal (NULL from an instantiation), leave the instance unusable but
//! freeable, and leave other instances working.
//!
//! A packaged FMU cannot be driven into a panic any more: `Package::from_json`
//! validates the model (`Model::validate`), so a corrupted `model.json` is
//! refused with a named reason (tests/fmi2_abi.rs). These tests therefore
//! build the instance in-crate from a package deserialized *without* that
//! validation (a fingertip frame hung from body 10 000; a coordinate naming
//! joint 10 000), through the same `abi::instantiate` the exported
//! instantiation functions use, and then call the real exported functions,
//! which index out of bounds inside.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::sync::atomic::AtomicBool;
use std::sync::Mutex;

use hand_kinematics::builtin;

use crate::abi::{self, Log, Sink};
use crate::engine::{Instance, VariableTable};
use crate::fmi2::{fmi2DoStep, fmi2FreeInstance, fmi2GetReal, Fmi2Logger};
use crate::fmi3::{
    fmi3EnterInitializationMode, fmi3ExitInitializationMode, fmi3FreeInstance, fmi3GetFloat64,
};
use crate::model_description::fmi2_guid;
use crate::settings::{Controller, Package, Settings};

const OK: c_int = 0;
const FATAL: c_int = 4;

/// Messages a logger received: (status, category, message).
type Messages = Mutex<Vec<(c_int, String, String)>>;

fn text(p: *const c_char) -> String {
    // SAFETY: the FMU passes NUL-terminated strings.
    unsafe { CStr::from_ptr(p).to_string_lossy().into_owned() }
}

/// A non-variadic stand-in for the variadic fmi2CallbackLogger: on x86-64
/// System V the FMU's `"%s", message` call lands in these six arguments.
unsafe extern "C" fn record2(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    assert_eq!(text(format), "%s");
    let messages = unsafe { &*(env as *const Messages) };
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
    let messages = unsafe { &*(env as *const Messages) };
    messages
        .lock()
        .unwrap()
        .push((status, text(category), text(message)));
}

/// A logger of either version writing into `messages`.
type MakeLog = fn(&Messages) -> Log;

fn fmi2_log(messages: &Messages) -> Log {
    // SAFETY: record2 has the register-level signature of the variadic
    // logger for the calls the FMU makes (format "%s" + one string).
    let logger = unsafe { std::mem::transmute::<*const (), Fmi2Logger>(record2 as *const ()) };
    Log {
        sink: Sink::Fmi2 {
            logger: Some(logger),
            name: CString::new("finger").unwrap(),
        },
        environment: messages as *const Messages as *mut c_void,
        debug: AtomicBool::new(false),
    }
}

fn fmi3_log(messages: &Messages) -> Log {
    Log {
        sink: Sink::Fmi3 {
            logger: Some(record3),
        },
        environment: messages as *const Messages as *mut c_void,
        debug: AtomicBool::new(false),
    }
}

/// The PD seed finger's package, edited as JSON by `corrupt` and read back
/// without validation.
fn package(corrupt: impl FnOnce(&mut serde_json::Value)) -> Package {
    let package = Package {
        model: builtin::seed_finger().unwrap(),
        settings: Settings::for_controller(Controller::Pd),
    };
    let mut json = serde_json::to_value(&package).unwrap();
    corrupt(&mut json);
    serde_json::from_value(json).unwrap()
}

/// A package whose fingertip frame hangs from body 10 000 (the finger has 4).
fn bad_fingertip() -> Package {
    package(|json| {
        let frames = json["model"]["frames"].as_array_mut().unwrap();
        let tip = frames
            .iter_mut()
            .find(|f| f["kind"] == "Fingertip")
            .unwrap();
        tip["parent"] = 10_000.into();
    })
}

fn vr(package: &Package, name: &str) -> c_uint {
    VariableTable::new(&package.model, &package.settings)
        .by_name(name)
        .unwrap()
        .value_reference
}

/// An initialised instance of `package` through `abi::instantiate`, as
/// fmi2Instantiate / fmi3InstantiateCoSimulation make it.
fn instance(log: Log, function: &str, package: Package) -> *mut c_void {
    let c = abi::instantiate(log, function, || {
        let mut instance = Instance::new(package)?;
        instance.setup_experiment(0.0, None)?;
        instance.enter_initialization_mode()?;
        Ok(instance)
    });
    assert!(!c.is_null());
    c
}

fn last(messages: &Messages) -> (c_int, String, String) {
    messages.lock().unwrap().last().cloned().unwrap()
}

#[test]
fn a_panic_in_an_fmi2_entry_point_is_caught_logged_and_fatal() {
    let bad_log = Messages::default();
    let good_log = Messages::default();
    let bad = bad_fingertip();
    let vr = [vr(&bad, "j1.q")];
    let c = instance(fmi2_log(&bad_log), "fmi2Instantiate", bad);
    let good = package(|_| {});
    let other = instance(fmi2_log(&good_log), "fmi2Instantiate", good);
    let mut value = [f64::NAN];
    // SAFETY: instance pointers of abi::instantiate, valid arrays.
    unsafe {
        // The panic (the fingertip outputs index body 10 000): caught,
        // logged with its message, fmi2Fatal.
        assert_eq!(fmi2GetReal(c, vr.as_ptr(), 1, value.as_mut_ptr()), FATAL);
        let (status, category, message) = last(&bad_log);
        assert_eq!((status, category.as_str()), (FATAL, "logStatusFatal"));
        assert!(
            message.starts_with("fmi2GetReal: internal panic")
                && message.contains("index out of bounds"),
            "{message}"
        );
        // Unusable afterwards: every call says so.
        let logged = bad_log.lock().unwrap().len();
        assert_eq!(fmi2DoStep(c, 0.0, 0.001, 1), FATAL);
        assert_eq!(fmi2GetReal(c, vr.as_ptr(), 1, value.as_mut_ptr()), FATAL);
        {
            let log = bad_log.lock().unwrap();
            assert_eq!(log.len(), logged + 2);
            for (status, _, message) in &log[logged..] {
                assert_eq!(*status, FATAL);
                assert!(message.contains("unusable"), "{message}");
            }
        }
        // Another instance is unaffected.
        assert_eq!(fmi2GetReal(other, vr.as_ptr(), 1, value.as_mut_ptr()), OK);
        assert!(value[0].is_finite());
        assert!(good_log.lock().unwrap().is_empty());
        fmi2FreeInstance(c);
        fmi2FreeInstance(other);
    }
}

#[test]
fn a_panic_in_an_fmi3_entry_point_is_caught_logged_and_fatal() {
    let log = Messages::default();
    let bad = bad_fingertip();
    let vr = [vr(&bad, "j1.q")];
    let instance = abi::instantiate(fmi3_log(&log), "fmi3InstantiateCoSimulation", || {
        Instance::new(bad)
    });
    assert!(!instance.is_null());
    let mut value = [f64::NAN];
    // SAFETY: an instance pointer of abi::instantiate, valid arrays.
    unsafe {
        assert_eq!(
            fmi3EnterInitializationMode(instance, false, 0.0, 0.0, false, 0.0),
            OK
        );
        assert_eq!(
            fmi3GetFloat64(instance, vr.as_ptr(), 1, value.as_mut_ptr(), 1),
            FATAL
        );
        let (status, category, message) = last(&log);
        assert_eq!((status, category.as_str()), (FATAL, "logStatusFatal"));
        assert!(
            message.starts_with("fmi3GetFloat64: internal panic"),
            "{message}"
        );
        assert_eq!(fmi3ExitInitializationMode(instance), FATAL);
        fmi3FreeInstance(instance);
    }
}

#[test]
fn a_panic_during_instantiation_returns_null_and_is_logged() {
    // A coordinate naming joint 10 000: the variable table, hence the GUID
    // fmi2Instantiate computes, indexes out of bounds.
    let corrupt = || package(|json| json["model"]["coordinates"][0]["joint"] = 10_000.into());
    let logs: [(&str, MakeLog); 2] = [
        ("fmi2Instantiate", fmi2_log),
        ("fmi3InstantiateCoSimulation", fmi3_log),
    ];
    for (name, log) in logs {
        let messages = Messages::default();
        let sink = log(&messages);
        let package = corrupt();
        let c = abi::instantiate(sink, name, || {
            let _guid = fmi2_guid(&package);
            Instance::new(package)
        });
        assert!(c.is_null());
        let (status, category, message) = last(&messages);
        assert_eq!((status, category.as_str()), (FATAL, "logStatusFatal"));
        assert!(
            message.starts_with(&format!("{name}: internal panic")),
            "{name}: {message}"
        );
    }
}
