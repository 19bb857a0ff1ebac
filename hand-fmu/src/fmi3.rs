//! The FMI 3.0 co-simulation C ABI over the [`crate::engine`]: every
//! function of `fmi3Functions.h` is exported (fmpy and FMI 3.0.1 require
//! them all) as `#[no_mangle] unsafe extern "C"` (each with a `# Safety`
//! section) with the exact signature of the official header (fmpy's
//! `c-code/fmi3FunctionTypes.h`). Co-simulation and model exchange run
//! (model exchange: continuous states x = (q, q̇), joint stops as state
//! events, directional derivatives of ẋ, [`crate::engine::continuous`]);
//! scheduled execution, clocks, configuration mode, adjoint and output
//! derivatives return `fmi3Error` (or NULL for the scheduled-execution
//! instantiation) with a logged reason, as does a function of the other
//! interface than the instance's. As in [`crate::fmi2`], every body runs inside
//! [`std::panic::catch_unwind`] and an instance is guarded by a mutex (the
//! shared half is `crate::abi`).

use std::ffi::{c_char, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::abi::{self, call, text, Log, Sink};
use crate::engine::{Instance, Mode};
use crate::error::{invalid, FmuError, Result};
use crate::model_description::fmi3_token;
use crate::resources::load_package;

/// `fmi3Status` (`fmi3OK` = 0 … `fmi3Fatal` = 4).
pub type Fmi3Status = c_int;

/// `fmi3LogMessageCallback`.
pub type Fmi3LogMessage = unsafe extern "C" fn(
    instance_environment: *mut c_void,
    status: Fmi3Status,
    category: *const c_char,
    message: *const c_char,
);

/// `fmi3LogMessageCallback`.
pub(crate) struct Fmi3Sink {
    /// The callback (NULL: nothing is logged).
    pub(crate) logger: Option<Fmi3LogMessage>,
}

impl Sink for Fmi3Sink {
    fn log(&self, environment: *mut c_void, status: c_int, category: &CStr, message: &CStr) {
        if let Some(logger) = self.logger {
            // SAFETY: the importer's fmi3LogMessageCallback with valid
            // NUL-terminated strings.
            unsafe { logger(environment, status, category.as_ptr(), message.as_ptr()) }
        }
    }
}

/// `fmi3DependencyKind` (a C enum, passed as an int).
pub type Fmi3DependencyKind = c_int;

/// `fmi3IntervalQualifier` (a C enum, passed as an int).
pub type Fmi3IntervalQualifier = c_int;

/// `fmi3IntermediateUpdateCallback` (not called: intermediate updates are
/// not used).
pub type Fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        instance_environment: *mut c_void,
        intermediate_update_time: f64,
        intermediate_variable_set_requested: bool,
        intermediate_variable_get_allowed: bool,
        intermediate_step_finished: bool,
        can_return_early: bool,
        early_return_requested: *mut bool,
        early_return_time: *mut f64,
    ),
>;

/// `fmi3ClockUpdateCallback` (scheduled execution only: not provided).
pub type Fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(instance_environment: *mut c_void)>;

/// `fmi3LockPreemptionCallback` (scheduled execution only: not provided).
pub type Fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;

/// `fmi3UnlockPreemptionCallback` (scheduled execution only: not provided).
pub type Fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

fn check_counts(n_refs: usize, n_values: usize) -> Result<()> {
    if n_refs == n_values {
        Ok(())
    } else {
        Err(invalid(
            "nValues",
            format!("{n_values} values for {n_refs} scalar value references"),
        )
        .into())
    }
}

/// `fmi3GetVersion`: `"3.0"`.
///
/// # Safety
/// None: it reads no argument and returns a static string; `unsafe`
/// only so that every FMI entry point has the same contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3SetDebugLogging`: selects the log categories sent to the logger
/// (the rule of `crate::log_categories`: with logging on, exactly the
/// named ones, or all but the `logCalls` trace when none is named).
///
/// # Safety
/// `instance` must be NULL or a live instance of
/// [`fmi3InstantiateCoSimulation`] (not yet freed, and not freed while this
/// call runs);
/// `categories` NULL or `nCategories` valid NUL-terminated strings when
/// logging is turned on.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: *mut c_void,
    logging_on: bool,
    n_categories: usize,
    categories: *const *const c_char,
) -> Fmi3Status {
    abi::set_debug_logging(
        instance,
        "fmi3SetDebugLogging",
        logging_on,
        n_categories,
        categories,
    )
}

/// `fmi3InstantiateCoSimulation`: reads `model.json` under `resourcePath`
/// (a directory path or `file:` URI), checks `instantiationToken`; NULL
/// with a logged reason on failure. Event mode, early return and
/// intermediate updates are not used.
///
/// # Safety
/// Pointers as the FMI 3.0 standard requires.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    _instance_name: *const c_char,
    instantiation_token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    // Debug categories are off at instantiation either way (the `logCalls`
    // trace must be named in fmi3SetDebugLogging): nothing to switch.
    _logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate_variables: *const u32,
    _n_required_intermediate_variables: usize,
    instance_environment: *mut c_void,
    log_message: Option<Fmi3LogMessage>,
    _intermediate_update: Fmi3IntermediateUpdateCallback,
) -> *mut c_void {
    let log = Log::new(
        Fmi3Sink {
            logger: log_message,
        },
        instance_environment,
    );
    abi::instantiate(log, "fmi3InstantiateCoSimulation", || {
        if event_mode_used {
            return Err(invalid("eventModeUsed", "this FMU has no event mode").into());
        }
        let package = load_package(&text(resource_path))?;
        let expected = fmi3_token(&package);
        let given = text(instantiation_token);
        if given != expected {
            return Err(invalid(
                "instantiationToken",
                format!("{given} does not match the packaged model ({expected})"),
            )
            .into());
        }
        Instance::new(package)
    })
}

/// Logs that an interface is not provided and returns NULL.
fn refuse_instantiation(
    env: *mut c_void,
    log_message: Option<Fmi3LogMessage>,
    what: &str,
) -> *mut c_void {
    let log = Log::new(
        Fmi3Sink {
            logger: log_message,
        },
        env,
    );
    let _ = catch_unwind(AssertUnwindSafe(|| {
        log.error(&format!(
            "{what}: this FMU provides co-simulation and model exchange only"
        ))
    }));
    std::ptr::null_mut()
}

/// `fmi3InstantiateModelExchange`: reads `model.json` under
/// `resourcePath`, checks `instantiationToken` and that the package offers
/// model exchange; NULL with a logged reason on failure.
///
/// # Safety
/// Pointers as the FMI 3.0 standard requires.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instance_name: *const c_char,
    instantiation_token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    // As for co-simulation: debug categories start off.
    _logging_on: bool,
    instance_environment: *mut c_void,
    log_message: Option<Fmi3LogMessage>,
) -> *mut c_void {
    let log = Log::new(
        Fmi3Sink {
            logger: log_message,
        },
        instance_environment,
    );
    abi::instantiate(log, "fmi3InstantiateModelExchange", || {
        let package = load_package(&text(resource_path))?;
        let expected = fmi3_token(&package);
        let given = text(instantiation_token);
        if given != expected {
            return Err(invalid(
                "instantiationToken",
                format!("{given} does not match the packaged model ({expected})"),
            )
            .into());
        }
        Instance::new_model_exchange(package)
    })
}

/// `fmi3InstantiateScheduledExecution`: not provided, NULL.
///
/// # Safety
/// `log_message` NULL or a valid `fmi3LogMessageCallback`, called with
/// `instance_environment`; the other pointers are not read.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instance_name: *const c_char,
    _instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    instance_environment: *mut c_void,
    log_message: Option<Fmi3LogMessage>,
    _clock_update: Fmi3ClockUpdateCallback,
    _lock_preemption: Fmi3LockPreemptionCallback,
    _unlock_preemption: Fmi3UnlockPreemptionCallback,
) -> *mut c_void {
    refuse_instantiation(
        instance_environment,
        log_message,
        "fmi3InstantiateScheduledExecution",
    )
}

/// `fmi3FreeInstance` (NULL ignored).
///
/// # Safety
/// `instance` NULL or a live instance of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: *mut c_void) {
    abi::free_instance(instance)
}

/// `fmi3EnterInitializationMode`: start/stop time, then initialization mode.
///
/// # Safety
/// `instance` must be NULL or a live instance of
/// [`fmi3InstantiateCoSimulation`] (not yet freed, and not freed while this
/// call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: *mut c_void,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> Fmi3Status {
    call(instance, "fmi3EnterInitializationMode", |fmu| {
        fmu.setup_experiment(start_time, stop_time_defined.then_some(stop_time))?;
        fmu.enter_initialization_mode()
    })
}

/// `fmi3ExitInitializationMode`: enters step mode (co-simulation, no event
/// mode) or event mode (model exchange).
///
/// # Safety
/// `instance` must be NULL or a live instance of
/// [`fmi3InstantiateCoSimulation`] (not yet freed, and not freed while this
/// call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: *mut c_void) -> Fmi3Status {
    call(instance, "fmi3ExitInitializationMode", |fmu| {
        fmu.exit_initialization_mode()
    })
}

/// `fmi3EnterStepMode`: OK in step mode (the FMU never leaves it for
/// event mode), an error elsewhere.
///
/// # Safety
/// `instance` must be NULL or a live instance of
/// [`fmi3InstantiateCoSimulation`] (not yet freed, and not freed while this
/// call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: *mut c_void) -> Fmi3Status {
    call(instance, "fmi3EnterStepMode", |fmu| {
        if fmu.mode() == Mode::StepMode {
            Ok(())
        } else {
            Err(FmuError::CallOrder {
                function: "EnterStepMode",
                mode: fmu.mode(),
            })
        }
    })
}

/// `fmi3Terminate`.
///
/// # Safety
/// `instance` must be NULL or a live instance of
/// [`fmi3InstantiateCoSimulation`] (not yet freed, and not freed while this
/// call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: *mut c_void) -> Fmi3Status {
    call(instance, "fmi3Terminate", |fmu| fmu.terminate())
}

/// `fmi3Reset`.
///
/// # Safety
/// `instance` must be NULL or a live instance of
/// [`fmi3InstantiateCoSimulation`] (not yet freed, and not freed while this
/// call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: *mut c_void) -> Fmi3Status {
    call(instance, "fmi3Reset", |fmu| {
        fmu.reset();
        Ok(())
    })
}

/// `fmi3GetFloat64` (scalars only: nValues = nValueReferences).
///
/// # Safety
/// Arrays of the given lengths.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: *mut c_void,
    value_references: *const u32,
    n_value_references: usize,
    values: *mut f64,
    n_values: usize,
) -> Fmi3Status {
    call(instance, "fmi3GetFloat64", |fmu| {
        check_counts(n_value_references, n_values)?;
        abi::get_reals(fmu, value_references, n_value_references, values)
    })
}

/// `fmi3SetFloat64` (NaN/∞ and out-of-range values rejected).
///
/// # Safety
/// Arrays of the given lengths.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: *mut c_void,
    value_references: *const u32,
    n_value_references: usize,
    values: *const f64,
    n_values: usize,
) -> Fmi3Status {
    call(instance, "fmi3SetFloat64", |fmu| {
        check_counts(n_value_references, n_values)?;
        abi::set_reals(fmu, value_references, n_value_references, values)
    })
}

macro_rules! no_variables_of_type {
    ($($name:ident($value:ty);)*) => {$(
        /// This FMU has no variables of this type: OK for no value
        /// references, otherwise an unknown value reference.
        ///
        /// # Safety
        /// `value_references` holds `n_value_references` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: *mut c_void,
            value_references: *const u32,
            n_value_references: usize,
            _values: $value,
            _n_values: usize,
        ) -> Fmi3Status {
            call(instance, stringify!($name), |_| {
                abi::no_variables_of_type(value_references, n_value_references)
            })
        }
    )*};
}

no_variables_of_type! {
    fmi3GetFloat32(*mut f32);
    fmi3GetInt8(*mut i8);
    fmi3GetUInt8(*mut u8);
    fmi3GetInt16(*mut i16);
    fmi3GetUInt16(*mut u16);
    fmi3GetInt32(*mut i32);
    fmi3GetUInt32(*mut u32);
    fmi3GetInt64(*mut i64);
    fmi3GetUInt64(*mut u64);
    fmi3GetBoolean(*mut bool);
    fmi3GetString(*mut *const c_char);
    fmi3SetFloat32(*const f32);
    fmi3SetInt8(*const i8);
    fmi3SetUInt8(*const u8);
    fmi3SetInt16(*const i16);
    fmi3SetUInt16(*const u16);
    fmi3SetInt32(*const i32);
    fmi3SetUInt32(*const u32);
    fmi3SetInt64(*const i64);
    fmi3SetUInt64(*const u64);
    fmi3SetBoolean(*const bool);
    fmi3SetString(*const *const c_char);
}

/// `fmi3GetBinary`: no binary variables.
///
/// # Safety
/// `value_references` holds `n_value_references` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: *mut c_void,
    value_references: *const u32,
    n_value_references: usize,
    _value_sizes: *mut usize,
    _values: *mut *const u8,
    _n_values: usize,
) -> Fmi3Status {
    call(instance, "fmi3GetBinary", |_| {
        abi::no_variables_of_type(value_references, n_value_references)
    })
}

/// `fmi3SetBinary`: no binary variables.
///
/// # Safety
/// `value_references` holds `n_value_references` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: *mut c_void,
    value_references: *const u32,
    n_value_references: usize,
    _value_sizes: *const usize,
    _values: *const *const u8,
    _n_values: usize,
) -> Fmi3Status {
    call(instance, "fmi3SetBinary", |_| {
        abi::no_variables_of_type(value_references, n_value_references)
    })
}

/// `fmi3GetFMUState`: saves into `*state` (reused when non-NULL).
///
/// # Safety
/// `state` valid; `*state` NULL or a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: *mut c_void,
    state: *mut *mut c_void,
) -> Fmi3Status {
    call(instance, "fmi3GetFMUState", |fmu| {
        abi::get_state(fmu, state)
    })
}

/// `fmi3SetFMUState`: restores mode, time, state, inputs and parameters.
///
/// # Safety
/// `state` a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(instance: *mut c_void, state: *mut c_void) -> Fmi3Status {
    call(instance, "fmi3SetFMUState", |fmu| {
        abi::set_state(fmu, state)
    })
}

/// `fmi3FreeFMUState`: frees `*state`, sets it NULL; in every mode, after
/// an error or a fatal error too (`crate::abi::free_state_of`).
///
/// # Safety
/// `state` valid; `*state` NULL or a state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: *mut c_void,
    state: *mut *mut c_void,
) -> Fmi3Status {
    abi::free_state_of(instance, state)
}

/// `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// `state` a state of this library, `size` valid.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> Fmi3Status {
    call(instance, "fmi3SerializedFMUStateSize", |_| {
        abi::serialized_size(state, size)
    })
}

/// `fmi3SerializeFMUState`.
///
/// # Safety
/// `state` a state of this library, `bytes` `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: *mut c_void,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Fmi3Status {
    call(instance, "fmi3SerializeFMUState", |_| {
        abi::serialize(state, bytes, size)
    })
}

/// `fmi3DeserializeFMUState`.
///
/// # Safety
/// `bytes` holds `size` bytes, `state` valid.
#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: *mut c_void,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Fmi3Status {
    call(instance, "fmi3DeserializeFMUState", |fmu| {
        abi::deserialize(fmu, bytes, size, state)
    })
}

/// `fmi3DoStep`: one communication step ([`Instance::do_step`]); never
/// needs event handling or returns early; `terminateSimulation` is true
/// after a failed step, `lastSuccessfulTime` the FMU time.
///
/// # Safety
/// Output pointers NULL or valid.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    call(instance, "fmi3DoStep", |fmu| {
        let result = fmu.do_step(current_communication_point, communication_step_size);
        let flags = [
            (event_handling_needed, false),
            (terminate_simulation, result.is_err()),
            (early_return, false),
        ];
        for (ptr, value) in flags {
            if !ptr.is_null() {
                *ptr = value;
            }
        }
        if !last_successful_time.is_null() {
            *last_successful_time = fmu.time();
        }
        result
    })
}

/// Errors unless `fmu` is a model-exchange instance.
fn model_exchange(fmu: &Instance, function: &str) -> Result<()> {
    if fmu.interface() == crate::Interface::ModelExchange {
        Ok(())
    } else {
        Err(invalid(
            function,
            "a model-exchange function called on a co-simulation instance",
        )
        .into())
    }
}

/// `fmi3EnterEventMode` (model exchange, continuous-time mode; a
/// co-simulation instance has no event mode).
///
/// # Safety
/// `instance` must be NULL or a live instance of this library (not yet
/// freed, and not freed while this call runs).
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: *mut c_void) -> Fmi3Status {
    call(instance, "fmi3EnterEventMode", |fmu| fmu.enter_event_mode())
}

/// `fmi3UpdateDiscreteStates` (event mode): the joint stops' impact
/// ([`Instance::update_discrete_states`]); `valuesOfContinuousStatesChanged`
/// says whether x changed, every other flag is false.
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`]; the output pointers NULL or
/// valid.
#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: *mut c_void,
    discrete_states_need_update: *mut bool,
    terminate_simulation: *mut bool,
    nominals_of_continuous_states_changed: *mut bool,
    values_of_continuous_states_changed: *mut bool,
    next_event_time_defined: *mut bool,
    next_event_time: *mut f64,
) -> Fmi3Status {
    call(instance, "fmi3UpdateDiscreteStates", |fmu| {
        let update = fmu.update_discrete_states()?;
        let flags = [
            (discrete_states_need_update, false),
            (terminate_simulation, false),
            (nominals_of_continuous_states_changed, false),
            (
                values_of_continuous_states_changed,
                update.values_of_continuous_states_changed,
            ),
            (next_event_time_defined, false),
        ];
        for (ptr, value) in flags {
            if !ptr.is_null() {
                *ptr = value;
            }
        }
        if !next_event_time.is_null() {
            *next_event_time = 0.0;
        }
        Ok(())
    })
}

/// `fmi3EnterContinuousTimeMode` (event mode).
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`].
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: *mut c_void) -> Fmi3Status {
    call(instance, "fmi3EnterContinuousTimeMode", |fmu| {
        fmu.enter_continuous_time_mode()
    })
}

/// `fmi3CompletedIntegratorStep` (continuous-time mode): never asks for an
/// event or for termination.
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`]; the flag pointers NULL or
/// valid.
#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: *mut c_void,
    _no_set_fmu_state_prior_to_current_point: bool,
    enter_event_mode: *mut bool,
    terminate_simulation: *mut bool,
) -> Fmi3Status {
    call(instance, "fmi3CompletedIntegratorStep", |fmu| {
        fmu.completed_integrator_step()?;
        for flag in [enter_event_mode, terminate_simulation] {
            if !flag.is_null() {
                *flag = false;
            }
        }
        Ok(())
    })
}

/// `fmi3SetTime` (event and continuous-time mode).
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`].
#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(instance: *mut c_void, time: f64) -> Fmi3Status {
    call(instance, "fmi3SetTime", |fmu| fmu.set_time(time))
}

/// `fmi3SetContinuousStates`: x = (q, q̇), `nContinuousStates` = 2 nq.
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`]; `states` holds `n` values.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: *mut c_void,
    states: *const f64,
    n: usize,
) -> Fmi3Status {
    call(instance, "fmi3SetContinuousStates", |fmu| {
        fmu.set_continuous_states(abi::slice(states, n, "continuousStates")?)
    })
}

/// `fmi3GetContinuousStateDerivatives`: ẋ = (q̇, q̈).
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`]; `derivatives` holds `n` values.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: *mut c_void,
    derivatives: *mut f64,
    n: usize,
) -> Fmi3Status {
    call(instance, "fmi3GetContinuousStateDerivatives", |fmu| {
        fmu.derivatives(abi::slice_mut(derivatives, n, "derivatives")?)
    })
}

/// `fmi3GetEventIndicators`: the joint stops' q − lower and upper − q.
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`]; `indicators` holds `n` values.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: *mut c_void,
    indicators: *mut f64,
    n: usize,
) -> Fmi3Status {
    call(instance, "fmi3GetEventIndicators", |fmu| {
        fmu.event_indicators(abi::slice_mut(indicators, n, "eventIndicators")?)
    })
}

/// `fmi3GetContinuousStates`: x = (q, q̇).
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`]; `states` holds `n` values.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: *mut c_void,
    states: *mut f64,
    n: usize,
) -> Fmi3Status {
    call(instance, "fmi3GetContinuousStates", |fmu| {
        fmu.continuous_states(abi::slice_mut(states, n, "continuousStates")?)
    })
}

/// `fmi3GetNominalsOfContinuousStates`: 1 for every state.
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`]; `nominals` holds `n` values.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: *mut c_void,
    nominals: *mut f64,
    n: usize,
) -> Fmi3Status {
    call(instance, "fmi3GetNominalsOfContinuousStates", |fmu| {
        fmu.nominals_of_continuous_states(abi::slice_mut(nominals, n, "nominals")?)
    })
}

/// `fmi3GetNumberOfEventIndicators` (model exchange): the finite joint
/// stop sides.
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`]; `n` NULL (an error) or valid.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: *mut c_void,
    n: *mut usize,
) -> Fmi3Status {
    call(instance, "fmi3GetNumberOfEventIndicators", |fmu| {
        model_exchange(fmu, "fmi3GetNumberOfEventIndicators")?;
        if n.is_null() {
            return Err(invalid("nEventIndicators", "NULL pointer").into());
        }
        *n = fmu.number_of_event_indicators();
        Ok(())
    })
}

/// `fmi3GetNumberOfContinuousStates` (model exchange): 2 nq.
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`]; `n` NULL (an error) or valid.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: *mut c_void,
    n: *mut usize,
) -> Fmi3Status {
    call(instance, "fmi3GetNumberOfContinuousStates", |fmu| {
        model_exchange(fmu, "fmi3GetNumberOfContinuousStates")?;
        if n.is_null() {
            return Err(invalid("nContinuousStates", "NULL pointer").into());
        }
        *n = fmu.number_of_continuous_states();
        Ok(())
    })
}

/// `fmi3GetDirectionalDerivative` (model exchange, event and
/// continuous-time mode): `sensitivity` = ∂ unknowns / ∂ knowns · `seed`
/// for state derivatives with respect to states and inputs
/// ([`Instance::directional_derivative`]); scalars only (`nSeed` =
/// `nKnowns`, `nSensitivity` = `nUnknowns`).
///
/// # Safety
/// `instance` as for [`fmi3EnterEventMode`]; the arrays of the given
/// lengths.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: *mut c_void,
    unknowns: *const u32,
    n_unknowns: usize,
    knowns: *const u32,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Fmi3Status {
    call(instance, "fmi3GetDirectionalDerivative", |fmu| {
        fmu.directional_derivative(
            abi::slice(unknowns, n_unknowns, "unknowns")?,
            abi::slice(knowns, n_knowns, "knowns")?,
            abi::slice(seed, n_seed, "seed")?,
            abi::slice_mut(sensitivity, n_sensitivity, "sensitivity")?,
        )
    })
}

macro_rules! unsupported {
    ($($name:ident($($arg:ident: $ty:ty),*);)*) => {$(
        /// Not provided by this FMU: fmi3Error with a logged reason.
        ///
        /// # Safety
        /// `instance` must be NULL or a live instance of
        /// [`fmi3InstantiateCoSimulation`] (not yet freed, and not freed
        /// while this call runs); the other pointers are not read.
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: *mut c_void, $($arg: $ty),*) -> Fmi3Status {
            call(instance, stringify!($name), |_| {
                Err(FmuError::Unsupported(stringify!($name)))
            })
        }
    )*};
}

unsupported! {
    fmi3GetClock(_vr: *const u32, _n: usize, _values: *mut bool);
    fmi3SetClock(_vr: *const u32, _n: usize, _values: *const bool);
    fmi3GetNumberOfVariableDependencies(_vr: u32, _n: *mut usize);
    fmi3GetVariableDependencies(_dependent: u32, _element_indices_of_dependent: *mut usize, _independents: *mut u32, _element_indices_of_independents: *mut usize, _kinds: *mut Fmi3DependencyKind, _n: usize);
    fmi3GetAdjointDerivative(_unknowns: *const u32, _n_unknowns: usize, _knowns: *const u32, _n_knowns: usize, _seed: *const f64, _n_seed: usize, _sensitivity: *mut f64, _n_sensitivity: usize);
    fmi3EnterConfigurationMode();
    fmi3ExitConfigurationMode();
    fmi3GetIntervalDecimal(_vr: *const u32, _n: usize, _intervals: *mut f64, _qualifiers: *mut Fmi3IntervalQualifier);
    fmi3GetIntervalFraction(_vr: *const u32, _n: usize, _counters: *mut u64, _resolutions: *mut u64, _qualifiers: *mut Fmi3IntervalQualifier);
    fmi3GetShiftDecimal(_vr: *const u32, _n: usize, _shifts: *mut f64);
    fmi3GetShiftFraction(_vr: *const u32, _n: usize, _counters: *mut u64, _resolutions: *mut u64);
    fmi3SetIntervalDecimal(_vr: *const u32, _n: usize, _intervals: *const f64);
    fmi3SetIntervalFraction(_vr: *const u32, _n: usize, _counters: *const u64, _resolutions: *const u64);
    fmi3SetShiftDecimal(_vr: *const u32, _n: usize, _shifts: *const f64);
    fmi3SetShiftFraction(_vr: *const u32, _n: usize, _counters: *const u64, _resolutions: *const u64);
    fmi3EvaluateDiscreteStates();
    fmi3GetOutputDerivatives(_vr: *const u32, _n: usize, _orders: *const i32, _values: *mut f64, _n_values: usize);
    fmi3ActivateModelPartition(_clock_reference: u32, _activation_time: f64);
}
