//! A panic inside an FMI entry point stays inside the FMU: each exported
//! function, driven into a real panic, must catch it, log it through the
//! importer's logger as Fatal in `logStatusFatal`, return fmi2Fatal /
//! fmi3Fatal (NULL from an instantiation), leave the instance unusable but
//! freeable, and leave other instances working.
//!
//! A packaged FMU cannot be driven into a panic any more: a `Model` read
//! by serde is validated (`Model::validate`), so a corrupted `model.json`
//! is refused with a named reason (tests/fmi2_abi.rs). These tests
//! therefore arm the test hook `abi::PANIC_IN_NEXT_CALL`, which makes the
//! next exported call on this thread index out of bounds inside its engine
//! lock, exactly where an engine bug would, and then call the real
//! exported functions.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::sync::Mutex;

use hand_kinematics::builtin;

use crate::abi::{self, Log};
use crate::engine::{Instance, VariableTable};
use crate::fmi2::{
    fmi2DoStep, fmi2FreeFMUstate, fmi2FreeInstance, fmi2GetFMUstate, fmi2GetReal, Fmi2Logger,
    Fmi2Sink,
};
use crate::fmi3::{
    fmi3EnterInitializationMode, fmi3ExitInitializationMode, fmi3FreeFMUState, fmi3FreeInstance,
    fmi3GetFMUState, fmi3GetFloat64, Fmi3Sink,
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
    Log::new(
        Fmi2Sink {
            logger: Some(logger),
            name: CString::new("finger").unwrap(),
        },
        messages as *const Messages as *mut c_void,
    )
}

fn fmi3_log(messages: &Messages) -> Log {
    Log::new(
        Fmi3Sink {
            logger: Some(record3),
        },
        messages as *const Messages as *mut c_void,
    )
}

/// The PD seed finger's package.
fn package() -> Package {
    Package {
        model: builtin::seed_finger().unwrap(),
        settings: Settings::for_controller(Controller::Pd),
    }
}

/// Makes the next exported call on this thread panic inside its lock.
fn arm_panic() {
    abi::PANIC_IN_NEXT_CALL.with(|p| p.set(true));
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
    let bad = package();
    let vr = [vr(&bad, "j1.q")];
    let c = instance(fmi2_log(&bad_log), "fmi2Instantiate", bad);
    let other = instance(fmi2_log(&good_log), "fmi2Instantiate", package());
    let mut value = [f64::NAN];
    // SAFETY: instance pointers of abi::instantiate, valid arrays.
    unsafe {
        // The panic (an index out of bounds in the engine): caught,
        // logged with its message, fmi2Fatal.
        assert_eq!(fmi2GetReal(c, vr.as_ptr(), 1, value.as_mut_ptr()), OK);
        arm_panic();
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
    let bad = package();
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
        arm_panic();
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
    let logs: [(&str, MakeLog); 2] = [
        ("fmi2Instantiate", fmi2_log),
        ("fmi3InstantiateCoSimulation", fmi3_log),
    ];
    for (name, log) in logs {
        let messages = Messages::default();
        let sink = log(&messages);
        let package = package();
        let c = abi::instantiate(sink, name, || {
            let _guid = fmi2_guid(&package);
            // An index out of bounds while building, as a bug would.
            let coordinates = package.model.coordinates();
            let _ = &coordinates[coordinates.len() + 10_000];
            Instance::new(package.clone())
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

/// FMU states taken before a fatal error are still freed afterwards (the
/// instance refuses everything else), in both versions.
#[test]
fn fmu_states_are_freed_after_a_fatal_error() {
    let messages = Messages::default();
    let p = package();
    let vr = [vr(&p, "j1.q")];
    let mut value = [f64::NAN];
    // SAFETY: instance pointers of abi::instantiate, states of this library.
    unsafe {
        let c = instance(fmi2_log(&messages), "fmi2Instantiate", p.clone());
        let mut state: *mut c_void = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), OK);
        assert!(!state.is_null());
        arm_panic();
        assert_eq!(fmi2GetReal(c, vr.as_ptr(), 1, value.as_mut_ptr()), FATAL);
        assert_eq!(fmi2GetFMUstate(c, &mut state), FATAL, "fatal: refused");
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        assert!(state.is_null(), "freed and cleared");
        fmi2FreeInstance(c);

        let c = abi::instantiate(fmi3_log(&messages), "fmi3InstantiateCoSimulation", || {
            Instance::new(p)
        });
        let mut state: *mut c_void = std::ptr::null_mut();
        assert_eq!(fmi3GetFMUState(c, &mut state), OK);
        arm_panic();
        assert_eq!(
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            FATAL
        );
        assert_eq!(fmi3FreeFMUState(c, &mut state), OK);
        assert!(state.is_null());
        fmi3FreeInstance(c);
    }
}

/// The model-exchange entry points run in the same guard: a panic in
/// fmi2GetDerivatives / fmi3GetContinuousStateDerivatives is caught,
/// logged and Fatal.
#[test]
fn a_panic_in_a_model_exchange_entry_point_is_caught_logged_and_fatal() {
    use crate::fmi2::{
        fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2GetDerivatives,
    };
    use crate::fmi3::fmi3GetContinuousStateDerivatives;
    let mut me = package();
    me.settings.interface = crate::Interface::ModelExchange;
    for version in [2, 3] {
        let log = Messages::default();
        let sink = if version == 2 {
            fmi2_log(&log)
        } else {
            fmi3_log(&log)
        };
        let package = me.clone();
        let c = abi::instantiate(sink, "instantiate", || {
            Instance::new_model_exchange(package)
        });
        assert!(!c.is_null());
        let mut dx = [0.0; 8];
        // SAFETY: an instance pointer of abi::instantiate, a valid array.
        unsafe {
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            assert_eq!(fmi2ExitInitializationMode(c), OK);
            arm_panic();
            let (status, name) = if version == 2 {
                (
                    fmi2GetDerivatives(c, dx.as_mut_ptr(), 8),
                    "fmi2GetDerivatives",
                )
            } else {
                (
                    fmi3GetContinuousStateDerivatives(c, dx.as_mut_ptr(), 8),
                    "fmi3GetContinuousStateDerivatives",
                )
            };
            assert_eq!(status, FATAL);
            let (status, category, message) = last(&log);
            assert_eq!((status, category.as_str()), (FATAL, "logStatusFatal"));
            assert!(
                message.starts_with(&format!("{name}: internal panic")),
                "{message}"
            );
            assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 8), FATAL);
            fmi2FreeInstance(c);
        }
    }
}
