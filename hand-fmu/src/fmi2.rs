//! The FMI 2.0 co-simulation and model-exchange C ABI over the
//! [`crate::engine`].
//!
//! Every function of `fmi2Functions.h` that co-simulation or model
//! exchange needs is exported `#[no_mangle] unsafe extern "C"` (each with a `# Safety`
//! section: the pointers are the importer's, nothing Rust can check) with
//! the exact signature of the official header (fmpy's `c-code/fmi2FunctionTypes.h`). Each body runs
//! inside [`std::panic::catch_unwind`]: nothing unwinds across the ABI, a
//! caught panic is logged and returns `fmi2Fatal`. Errors are logged
//! through the importer's logger with the format `"%s"` and the
//! pre-formatted message, a non-NULL category and the importer's
//! `componentEnvironment`. A function of the other interface than the
//! instance's (fmi2DoStep on a model-exchange instance, fmi2GetDerivatives
//! on a co-simulation one) and unsupported functions return `fmi2Error`
//! with a logged reason. Model exchange: continuous states x = (q, q̇),
//! joint stops as state events, directional derivatives of ẋ
//! ([`crate::engine::continuous`]). An instance is guarded by a
//! mutex (thread-safe per instance), the importer's logger is never called
//! while that lock is held (it may call back into the instance), and
//! instances are independent (canBeInstantiatedOnlyOncePerProcess is
//! false). The
//! version-neutral half (component, wrapper, arrays, FMU states) is in
//! `crate::abi`.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};

use crate::abi::{self, call, text, Log, Sink};
use crate::engine::Instance;
use crate::error::FmuError;
use crate::model_description::fmi2_guid;
use crate::resources::load_package;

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
/// `fmi2Fatal`.
pub const FMI2_FATAL: Fmi2Status = 4;
/// `fmi2Type` (a C enum, passed as an int).
pub type Fmi2Type = c_int;
/// `fmi2ModelExchange` of `fmi2Type`.
pub const FMI2_MODEL_EXCHANGE: Fmi2Type = 0;
/// `fmi2CoSimulation` of `fmi2Type`.
pub const FMI2_COSIMULATION: Fmi2Type = 1;
/// `fmi2StatusKind` (a C enum, passed as an int).
pub type Fmi2StatusKind = c_int;
/// `fmi2StatusKind` values.
pub const FMI2_DO_STEP_STATUS: Fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const FMI2_PENDING_STATUS: Fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const FMI2_TERMINATED: Fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: variadic, called here with `"%s"` and one string.
pub type Fmi2Logger = unsafe extern "C" fn(
    component_environment: *mut c_void,
    instance_name: *const c_char,
    status: Fmi2Status,
    category: *const c_char,
    message: *const c_char,
    ...
);

/// `fmi2CallbackLogger` (variadic; called with `"%s"` and the message as
/// its argument, never the message as a format string) and the instance
/// name it is given.
pub(crate) struct Fmi2Sink {
    /// The callback (NULL: nothing is logged).
    pub(crate) logger: Option<Fmi2Logger>,
    /// `instanceName` of fmi2Instantiate.
    pub(crate) name: CString,
}

impl Sink for Fmi2Sink {
    fn log(&self, environment: *mut c_void, status: c_int, category: &CStr, message: &CStr) {
        if let Some(logger) = self.logger {
            // SAFETY: the importer's fmi2CallbackLogger, called with valid
            // NUL-terminated strings that outlive the call.
            unsafe {
                logger(
                    environment,
                    self.name.as_ptr(),
                    status,
                    category.as_ptr(),
                    c"%s".as_ptr(),
                    message.as_ptr(),
                )
            }
        }
    }
}

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// Logger (may be NULL: nothing is logged).
    pub logger: Option<Fmi2Logger>,
    /// Unused (canNotUseMemoryManagementFunctions="true").
    pub allocate_memory: Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>,
    /// Unused.
    pub free_memory: Option<unsafe extern "C" fn(obj: *mut c_void)>,
    /// Unused (no asynchronous steps).
    pub step_finished: Option<unsafe extern "C" fn(env: *mut c_void, status: Fmi2Status)>,
    /// Passed back to the logger.
    pub component_environment: *mut c_void,
}

/// `fmi2EventInfo`, the result of fmi2NewDiscreteStates (`fmi2Boolean`
/// fields are C ints).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Fmi2EventInfo {
    /// Another event iteration is needed (never: no discrete states).
    pub new_discrete_states_needed: c_int,
    /// The simulation must stop (never).
    pub terminate_simulation: c_int,
    /// The nominals changed (never: they are all 1).
    pub nominals_of_continuous_states_changed: c_int,
    /// The event changed x (a joint stop's impact).
    pub values_of_continuous_states_changed: c_int,
    /// A time event is scheduled (never).
    pub next_event_time_defined: c_int,
    /// The time event's time (unused).
    pub next_event_time: f64,
}

/// `fmi2GetTypesPlatform`: `"default"`.
///
/// # Safety
/// None: it reads no argument and returns a static string; `unsafe`
/// only so that every FMI entry point has the same contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
///
/// # Safety
/// None: it reads no argument and returns a static string; `unsafe`
/// only so that every FMI entry point has the same contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging`: selects the log categories sent to the logger
/// (the rule of `crate::log_categories`: with logging on, exactly the
/// named ones, or all but the `logCalls` trace when none is named).
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs); `categories` NULL or
/// `nCategories` valid NUL-terminated strings when logging is turned on.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    logging_on: c_int,
    n_categories: usize,
    categories: *const *const c_char,
) -> Fmi2Status {
    abi::set_debug_logging(
        c,
        "fmi2SetDebugLogging",
        logging_on != 0,
        n_categories,
        categories,
    )
}

/// `fmi2Instantiate`: `fmi2CoSimulation` or `fmi2ModelExchange` (the
/// interfaces the package offers); reads `resources/model.json` under
/// `fmuResourceLocation`, checks `fmuGUID` against the hash of the model
/// description of that package, and returns the instance (NULL, with the
/// reason logged, on failure).
///
/// # Safety
/// Pointers as the FMI 2.0 standard requires (strings NUL-terminated,
/// `functions` NULL or valid).
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: Fmi2Type,
    fmu_guid: *const c_char,
    fmu_resource_location: *const c_char,
    functions: *const Fmi2CallbackFunctions,
    _visible: c_int,
    // Debug categories are off at instantiation either way (the `logCalls`
    // trace must be named in fmi2SetDebugLogging): nothing to switch.
    _logging_on: c_int,
) -> *mut c_void {
    let callbacks = if functions.is_null() {
        None
    } else {
        Some(*functions)
    };
    let log = Log::new(
        Fmi2Sink {
            logger: callbacks.and_then(|f| f.logger),
            name: CString::new(text(instance_name)).unwrap_or_default(),
        },
        callbacks.map_or(std::ptr::null_mut(), |f| f.component_environment),
    );
    abi::instantiate(log, "fmi2Instantiate", || {
        if fmu_type != FMI2_COSIMULATION && fmu_type != FMI2_MODEL_EXCHANGE {
            return Err(crate::error::invalid(
                "fmuType",
                format!("{fmu_type} is neither model exchange (0) nor co-simulation (1)"),
            )
            .into());
        }
        let package = load_package(&text(fmu_resource_location))?;
        let expected = fmi2_guid(&package);
        let given = text(fmu_guid);
        if given != expected {
            return Err(crate::error::invalid(
                "fmuGUID",
                format!("{given} does not match the packaged model ({expected})"),
            )
            .into());
        }
        if fmu_type == FMI2_MODEL_EXCHANGE {
            Instance::new_model_exchange(package)
        } else {
            Instance::new(package)
        }
    })
}

/// `fmi2FreeInstance`: frees the instance (NULL is ignored).
///
/// # Safety
/// `c` must be NULL or an instance of [`fmi2Instantiate`] not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    abi::free_instance(c)
}

/// `fmi2SetupExperiment`: start time and optional stop time (the tolerance
/// is ignored: fixed-step integration).
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: c_int,
    stop_time: f64,
) -> Fmi2Status {
    call(c, "fmi2SetupExperiment", |fmu| {
        fmu.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))
    })
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Fmi2Status {
    call(c, "fmi2EnterInitializationMode", |fmu| {
        fmu.enter_initialization_mode()
    })
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Fmi2Status {
    call(c, "fmi2ExitInitializationMode", |fmu| {
        fmu.exit_initialization_mode()
    })
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> Fmi2Status {
    call(c, "fmi2Terminate", |fmu| fmu.terminate())
}

/// `fmi2Reset`: back to the instantiated state with start values.
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> Fmi2Status {
    call(c, "fmi2Reset", |fmu| {
        fmu.reset();
        Ok(())
    })
}

/// `fmi2GetReal`.
///
/// # Safety
/// `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const c_uint,
    nvr: usize,
    value: *mut f64,
) -> Fmi2Status {
    call(c, "fmi2GetReal", |fmu| abi::get_reals(fmu, vr, nvr, value))
}

/// `fmi2SetReal`: NaN/∞ and out-of-range values are rejected.
///
/// # Safety
/// `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const c_uint,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    call(c, "fmi2SetReal", |fmu| abi::set_reals(fmu, vr, nvr, value))
}

macro_rules! no_variables {
    ($get:ident, $set:ident, $ty:ty, $label_get:literal, $label_set:literal) => {
        /// This FMU has no variables of this type: OK for nvr = 0, otherwise
        /// an unknown value reference.
        ///
        /// # Safety
        /// `vr` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            c: *mut c_void,
            vr: *const c_uint,
            nvr: usize,
            _value: *mut $ty,
        ) -> Fmi2Status {
            call(c, $label_get, |_| abi::no_variables_of_type(vr, nvr))
        }

        /// This FMU has no variables of this type: OK for nvr = 0, otherwise
        /// an unknown value reference.
        ///
        /// # Safety
        /// `vr` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            c: *mut c_void,
            vr: *const c_uint,
            nvr: usize,
            _value: *const $ty,
        ) -> Fmi2Status {
            call(c, $label_set, |_| abi::no_variables_of_type(vr, nvr))
        }
    };
}

no_variables!(
    fmi2GetInteger,
    fmi2SetInteger,
    c_int,
    "fmi2GetInteger",
    "fmi2SetInteger"
);
no_variables!(
    fmi2GetBoolean,
    fmi2SetBoolean,
    c_int,
    "fmi2GetBoolean",
    "fmi2SetBoolean"
);
no_variables!(
    fmi2GetString,
    fmi2SetString,
    *const c_char,
    "fmi2GetString",
    "fmi2SetString"
);

/// `fmi2GetFMUstate`: saves the state into `*state` (reusing a state this
/// FMU allocated, or allocating one when `*state` is NULL).
///
/// # Safety
/// `state` must be valid; `*state` NULL or a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, state: *mut *mut c_void) -> Fmi2Status {
    call(c, "fmi2GetFMUstate", |fmu| abi::get_state(fmu, state))
}

/// `fmi2SetFMUstate`: restores a saved state, mode and time included.
///
/// # Safety
/// `state` must be a state of [`fmi2GetFMUstate`] or
/// [`fmi2DeSerializeFMUstate`].
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, state: *mut c_void) -> Fmi2Status {
    call(c, "fmi2SetFMUstate", |fmu| abi::set_state(fmu, state))
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL; in every mode,
/// after an error or a fatal error too (`crate::abi::free_state_of`).
///
/// # Safety
/// `state` must be valid; `*state` NULL or a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, state: *mut *mut c_void) -> Fmi2Status {
    abi::free_state_of(c, state)
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `state` a state of this library, `size` valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> Fmi2Status {
    call(c, "fmi2SerializedFMUstateSize", |_| {
        abi::serialized_size(state, size)
    })
}

/// `fmi2SerializeFMUstate`: writes the bytes of
/// [`crate::engine::FmuState::serialize`].
///
/// # Safety
/// `state` a state of this library, `bytes` `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: *mut c_void,
    state: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    call(c, "fmi2SerializeFMUstate", |_| {
        abi::serialize(state, bytes as *mut u8, size)
    })
}

/// `fmi2DeSerializeFMUstate`: a new state from serialized bytes.
///
/// # Safety
/// `bytes` must hold `size` bytes, `state` valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void,
    bytes: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> Fmi2Status {
    call(c, "fmi2DeSerializeFMUstate", |fmu| {
        abi::deserialize(fmu, bytes as *const u8, size, state)
    })
}

/// `fmi2GetDirectionalDerivative` (model exchange, event and
/// continuous-time mode): `dvUnknown` = ∂ unknowns / ∂ knowns · `dvKnown`
/// for state derivatives `der(c.q)`, `der(c.qd)` with respect to states
/// and inputs ([`Instance::directional_derivative`]); another value
/// reference is an error naming it.
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs); `unknown` and `dv_unknown`
/// hold `n_unknown` elements, `known` and `dv_known` `n_known`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: *mut c_void,
    unknown: *const c_uint,
    n_unknown: usize,
    known: *const c_uint,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Fmi2Status {
    call(c, "fmi2GetDirectionalDerivative", |fmu| {
        fmu.directional_derivative(
            abi::slice(unknown, n_unknown, "vUnknown_ref")?,
            abi::slice(known, n_known, "vKnown_ref")?,
            abi::slice(dv_known, n_known, "dvKnown")?,
            abi::slice_mut(dv_unknown, n_unknown, "dvUnknown")?,
        )
    })
}

/// `fmi2EnterEventMode` (model exchange, continuous-time mode).
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: *mut c_void) -> Fmi2Status {
    call(c, "fmi2EnterEventMode", |fmu| fmu.enter_event_mode())
}

/// `fmi2NewDiscreteStates` (event mode): the joint stops' impact
/// ([`Instance::update_discrete_states`]); `valuesOfContinuousStatesChanged`
/// says whether x changed, every other flag is false.
///
/// # Safety
/// `c` as for [`fmi2EnterEventMode`]; `event_info` NULL (an error) or valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: *mut c_void,
    event_info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    call(c, "fmi2NewDiscreteStates", |fmu| {
        if event_info.is_null() {
            return Err(crate::error::invalid("fmi2EventInfo", "NULL pointer").into());
        }
        let update = fmu.update_discrete_states()?;
        *event_info = Fmi2EventInfo {
            new_discrete_states_needed: 0,
            terminate_simulation: 0,
            nominals_of_continuous_states_changed: 0,
            values_of_continuous_states_changed: c_int::from(
                update.values_of_continuous_states_changed,
            ),
            next_event_time_defined: 0,
            next_event_time: 0.0,
        };
        Ok(())
    })
}

/// `fmi2EnterContinuousTimeMode` (event mode).
///
/// # Safety
/// `c` as for [`fmi2EnterEventMode`].
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: *mut c_void) -> Fmi2Status {
    call(c, "fmi2EnterContinuousTimeMode", |fmu| {
        fmu.enter_continuous_time_mode()
    })
}

/// `fmi2CompletedIntegratorStep` (continuous-time mode): never asks for an
/// event or for termination.
///
/// # Safety
/// `c` as for [`fmi2EnterEventMode`]; the flag pointers NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: *mut c_void,
    _no_set_fmu_state_prior_to_current_point: c_int,
    enter_event_mode: *mut c_int,
    terminate_simulation: *mut c_int,
) -> Fmi2Status {
    call(c, "fmi2CompletedIntegratorStep", |fmu| {
        fmu.completed_integrator_step()?;
        for flag in [enter_event_mode, terminate_simulation] {
            if !flag.is_null() {
                *flag = 0;
            }
        }
        Ok(())
    })
}

/// `fmi2SetTime` (event and continuous-time mode).
///
/// # Safety
/// `c` as for [`fmi2EnterEventMode`].
#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: *mut c_void, time: f64) -> Fmi2Status {
    call(c, "fmi2SetTime", |fmu| fmu.set_time(time))
}

/// `fmi2SetContinuousStates`: x = (q, q̇), `nx` = 2 nq.
///
/// # Safety
/// `c` as for [`fmi2EnterEventMode`]; `x` holds `nx` values.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: *mut c_void,
    x: *const f64,
    nx: usize,
) -> Fmi2Status {
    call(c, "fmi2SetContinuousStates", |fmu| {
        fmu.set_continuous_states(abi::slice(x, nx, "x")?)
    })
}

/// `fmi2GetDerivatives`: ẋ = (q̇, q̈), `nx` = 2 nq.
///
/// # Safety
/// `c` as for [`fmi2EnterEventMode`]; `derivatives` holds `nx` values.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: *mut c_void,
    derivatives: *mut f64,
    nx: usize,
) -> Fmi2Status {
    call(c, "fmi2GetDerivatives", |fmu| {
        fmu.derivatives(abi::slice_mut(derivatives, nx, "derivatives")?)
    })
}

/// `fmi2GetEventIndicators`: the joint stops' q − lower and upper − q.
///
/// # Safety
/// `c` as for [`fmi2EnterEventMode`]; `event_indicators` holds `ni` values.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: *mut c_void,
    event_indicators: *mut f64,
    ni: usize,
) -> Fmi2Status {
    call(c, "fmi2GetEventIndicators", |fmu| {
        fmu.event_indicators(abi::slice_mut(event_indicators, ni, "eventIndicators")?)
    })
}

/// `fmi2GetContinuousStates`: x = (q, q̇).
///
/// # Safety
/// `c` as for [`fmi2EnterEventMode`]; `x` holds `nx` values.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: *mut c_void,
    x: *mut f64,
    nx: usize,
) -> Fmi2Status {
    call(c, "fmi2GetContinuousStates", |fmu| {
        fmu.continuous_states(abi::slice_mut(x, nx, "x")?)
    })
}

/// `fmi2GetNominalsOfContinuousStates`: 1 for every state.
///
/// # Safety
/// `c` as for [`fmi2EnterEventMode`]; `x_nominal` holds `nx` values.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: *mut c_void,
    x_nominal: *mut f64,
    nx: usize,
) -> Fmi2Status {
    call(c, "fmi2GetNominalsOfContinuousStates", |fmu| {
        fmu.nominals_of_continuous_states(abi::slice_mut(x_nominal, nx, "x_nominal")?)
    })
}

/// `fmi2SetRealInputDerivatives`: not provided (canInterpolateInputs is false).
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs); the other pointers are not read.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: *mut c_void,
    _vr: *const c_uint,
    _nvr: usize,
    _order: *const c_int,
    _value: *const f64,
) -> Fmi2Status {
    call(c, "fmi2SetRealInputDerivatives", |_| {
        Err(FmuError::Unsupported("fmi2SetRealInputDerivatives"))
    })
}

/// `fmi2GetRealOutputDerivatives`: not provided (maxOutputDerivativeOrder = 0).
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs); the other pointers are not read.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: *mut c_void,
    _vr: *const c_uint,
    _nvr: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Fmi2Status {
    call(c, "fmi2GetRealOutputDerivatives", |_| {
        Err(FmuError::Unsupported("fmi2GetRealOutputDerivatives"))
    })
}

/// `fmi2DoStep`: one communication step (synchronous; see
/// [`Instance::do_step`]). A rejected step returns fmi2Error, logs why and
/// leaves the instance in error (fmi2GetBooleanStatus(fmi2Terminated) is
/// then true).
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: c_int,
) -> Fmi2Status {
    call(c, "fmi2DoStep", |fmu| {
        fmu.do_step(current_communication_point, communication_step_size)
    })
}

/// `fmi2CancelStep`: steps are synchronous, nothing to cancel: fmi2Error.
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: *mut c_void) -> Fmi2Status {
    call(c, "fmi2CancelStep", |_| {
        Err(FmuError::Unsupported(
            "fmi2CancelStep (steps are synchronous)",
        ))
    })
}

/// `fmi2GetStatus`: fmi2DoStepStatus → fmi2OK, or fmi2Error after a failed
/// call; other kinds are errors (no asynchronous steps).
///
/// # Safety
/// `value` must be valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: *mut c_void,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    call(c, "fmi2GetStatus", |fmu| match kind {
        FMI2_DO_STEP_STATUS if !value.is_null() => {
            *value = if fmu.mode() == crate::engine::Mode::Error {
                FMI2_ERROR
            } else {
                FMI2_OK
            };
            Ok(())
        }
        _ => Err(crate::error::invalid(
            "fmi2GetStatus",
            format!("status kind {kind} not provided"),
        )
        .into()),
    })
}

/// `fmi2GetRealStatus`: fmi2LastSuccessfulTime → the FMU time.
///
/// # Safety
/// `value` must be valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: *mut c_void,
    kind: Fmi2StatusKind,
    value: *mut f64,
) -> Fmi2Status {
    call(c, "fmi2GetRealStatus", |fmu| match kind {
        FMI2_LAST_SUCCESSFUL_TIME if !value.is_null() => {
            *value = fmu.time();
            Ok(())
        }
        _ => Err(crate::error::invalid(
            "fmi2GetRealStatus",
            format!("status kind {kind} not provided"),
        )
        .into()),
    })
}

/// `fmi2GetIntegerStatus`: no integer status exists: fmi2Error.
///
/// # Safety
/// `c` must be NULL or a live instance of [`fmi2Instantiate`] (not yet
/// freed, and not freed while this call runs); the other pointers are not read.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: *mut c_void,
    kind: Fmi2StatusKind,
    _value: *mut c_int,
) -> Fmi2Status {
    call(c, "fmi2GetIntegerStatus", |_| {
        Err(crate::error::invalid(
            "fmi2GetIntegerStatus",
            format!("status kind {kind} not provided"),
        )
        .into())
    })
}

/// `fmi2GetBooleanStatus`: fmi2Terminated → true after Terminate or a
/// failed call (so importers stop instead of retrying).
///
/// # Safety
/// `value` must be valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: *mut c_void,
    kind: Fmi2StatusKind,
    value: *mut c_int,
) -> Fmi2Status {
    call(c, "fmi2GetBooleanStatus", |fmu| match kind {
        FMI2_TERMINATED if !value.is_null() => {
            use crate::engine::Mode;
            *value = c_int::from(matches!(fmu.mode(), Mode::Error | Mode::Terminated));
            Ok(())
        }
        _ => Err(crate::error::invalid(
            "fmi2GetBooleanStatus",
            format!("status kind {kind} not provided"),
        )
        .into()),
    })
}

/// `fmi2GetStringStatus`: fmi2PendingStatus → `""` (never pending).
///
/// # Safety
/// `value` must be valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: *mut c_void,
    kind: Fmi2StatusKind,
    value: *mut *const c_char,
) -> Fmi2Status {
    call(c, "fmi2GetStringStatus", |_| match kind {
        FMI2_PENDING_STATUS if !value.is_null() => {
            *value = c"".as_ptr();
            Ok(())
        }
        _ => Err(crate::error::invalid(
            "fmi2GetStringStatus",
            format!("status kind {kind} not provided"),
        )
        .into()),
    })
}
