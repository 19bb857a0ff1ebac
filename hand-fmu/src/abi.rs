//! What the FMI 2.0 and 3.0 C ABI layers ([`crate::fmi2`], [`crate::fmi3`])
//! share: the component behind an instance pointer (engine behind a mutex,
//! logger, fatal flag), the `catch_unwind` + logging wrapper every exported
//! function runs in, instantiation and freeing, C array and string access,
//! and the FMU-state functions. The two versions differ only in their
//! logger callback (a [`Sink`] each layer implements) and their signatures;
//! the status codes are the
//! same numbers in both (OK 0, Warning 1, Discard 2, Error 3, Fatal 4).

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::Mutex;

use crate::engine::{FmuState, Instance};
use crate::error::{invalid, FmuError, Result};
use crate::log_categories::{self, Category};

/// `fmi2OK` / `fmi3OK`.
pub(crate) const OK: c_int = 0;
/// `fmi2Error` / `fmi3Error`.
pub(crate) const ERROR: c_int = 3;
/// `fmi2Fatal` / `fmi3Fatal`.
pub(crate) const FATAL: c_int = 4;

/// The importer's logging callback of one FMI version.
pub(crate) trait Sink {
    /// Passes `message` in `category` with `status` and the importer's
    /// `environment` pointer to the callback (nothing when it is NULL).
    fn log(&self, environment: *mut c_void, status: c_int, category: &CStr, message: &CStr);
}

/// The logger half of a component: where messages go, the importer's
/// environment pointer passed back with them, and the categories that are
/// on ([`crate::log_categories`]).
pub(crate) struct Log {
    /// The callback.
    pub sink: Box<dyn Sink>,
    /// `componentEnvironment` / `instanceEnvironment`.
    pub environment: *mut c_void,
    /// The [`Selection`] of categories sent to the logger.
    pub categories: AtomicU32,
}

impl Log {
    /// A logger sending the [`log_categories::DEFAULT`] categories.
    pub(crate) fn new(sink: impl Sink + 'static, environment: *mut c_void) -> Self {
        Self {
            sink: Box::new(sink),
            environment,
            categories: AtomicU32::new(log_categories::DEFAULT),
        }
    }

    /// Sends `message` (NUL bytes replaced) in `category` with `status`
    /// when that category is on.
    ///
    /// Never called while the instance's engine lock is held ([`call`]):
    /// the importer's logger may call back into the same instance.
    pub(crate) fn send(&self, status: c_int, category: Category, message: &str) {
        if self.categories.load(Ordering::Relaxed) & category.bit() == 0 {
            return;
        }
        let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let category = CString::new(category.name()).unwrap_or_default();
        self.sink.log(self.environment, status, &category, &text);
    }

    /// Sends `message` as an error in category `logStatusError`.
    pub(crate) fn error(&self, message: &str) {
        self.send(ERROR, Category::StatusError, message);
    }

    /// Sends `message` as fatal in category `logStatusFatal`.
    pub(crate) fn fatal(&self, message: &str) {
        self.send(FATAL, Category::StatusFatal, message);
    }
}

/// What an instance pointer (`fmi2Component`, `fmi3Instance`) points to.
struct Component {
    log: Log,
    engine: Mutex<Instance>,
    /// Set after a caught panic: every later call returns Fatal.
    fatal: AtomicBool,
}

#[cfg(test)]
thread_local! {
    /// Test hook: when set, the next [`call`] on this thread panics inside
    /// its engine lock, as an index out of bounds in the engine would
    /// (validated models leave no real way to panic; `crate::panic_tests`).
    pub(crate) static PANIC_IN_NEXT_CALL: std::cell::Cell<bool> =
        const { std::cell::Cell::new(false) };
}

/// Runs `body` on the component `c`, named `function` (e.g.
/// `fmi2SetDebugLogging`) in messages, without taking the engine lock:
/// NULL → Error; after an earlier panic → Fatal (logged); `Err` → Error
/// with `"function: reason"` logged; a panic is caught (nothing unwinds
/// across the ABI), logged with its text and → Fatal. The trace line
/// (category `logCalls`) is sent before `body` runs.
///
/// # Safety
/// `c` must be NULL or an instance of [`instantiate`] not yet freed.
unsafe fn with_component(
    c: *mut c_void,
    function: &str,
    body: impl FnOnce(&Component) -> Result<()>,
) -> c_int {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: non-NULL instance pointers are the Box<Component> of
    // `instantiate`, alive until `free_instance` (the caller's contract).
    let component = unsafe { &*(c as *const Component) };
    if component.fatal.load(Ordering::SeqCst) {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            component.log.fatal(&format!(
                "{function}: the instance is unusable after an earlier fatal error"
            ))
        }));
        return FATAL;
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        component.log.send(OK, Category::Calls, function);
        body(component)
    }));
    // Messages about the outcome: each inside its own catch_unwind.
    match outcome {
        Ok(Ok(())) => OK,
        Ok(Err(e)) => {
            let _ = catch_unwind(AssertUnwindSafe(|| {
                component.log.error(&format!("{function}: {e}"))
            }));
            ERROR
        }
        Err(panic) => {
            component.fatal.store(true, Ordering::SeqCst);
            let _ = catch_unwind(AssertUnwindSafe(|| {
                component.log.fatal(&format!(
                    "{function}: internal panic: {}",
                    panic_text(&panic)
                ))
            }));
            FATAL
        }
    }
}

/// Runs `body` on the engine of component `c` under its lock, named
/// `function` (e.g. `fmi2DoStep`) in messages; statuses and messages as
/// [`with_component`]. The importer's logger is never called while the
/// lock is held: the trace goes out before the lock is taken and the
/// outcome after it is released, so a logger that calls back into the
/// instance (fmi2GetReal from inside the callback, say) cannot deadlock.
///
/// # Safety
/// `c` must be NULL or an instance of [`instantiate`] not yet freed.
pub(crate) unsafe fn call(
    c: *mut c_void,
    function: &str,
    body: impl FnOnce(&mut Instance) -> Result<()>,
) -> c_int {
    with_component(c, function, |component| {
        let mut engine = component
            .engine
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        #[cfg(test)]
        if PANIC_IN_NEXT_CALL.with(|p| p.replace(false)) {
            let empty: &[f64] = &[];
            let k = engine.model().nq() + 10_000;
            let _ = empty[k];
        }
        body(&mut engine)
        // The guard drops here, before `with_component` logs.
    })
}

/// SetDebugLogging: the categories of `names` ([`log_categories::select`])
/// become the instance's selection; an unknown name is an error and leaves
/// the selection unchanged. Does not take the engine lock.
///
/// # Safety
/// `c` must be NULL or an instance of [`instantiate`] not yet freed;
/// `categories` NULL or `n` valid NUL-terminated strings.
pub(crate) unsafe fn set_debug_logging(
    c: *mut c_void,
    function: &str,
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    with_component(c, function, |component| {
        let names = if logging_on {
            slice(categories, n, "categories")?
                .iter()
                .map(|&p| {
                    if p.is_null() {
                        Err(invalid("categories", "a NULL category name"))
                    } else {
                        Ok(text(p))
                    }
                })
                .collect::<std::result::Result<Vec<String>, _>>()?
        } else {
            Vec::new()
        };
        let selection = log_categories::select(logging_on, names.iter().map(String::as_str))
            .map_err(|reason| invalid("categories", reason))?;
        component.log.categories.store(selection, Ordering::Relaxed);
        Ok(())
    })
}

/// FreeFMUstate: frees `*state` and sets it to NULL, in every mode and
/// after a fatal error too (the state is the importer's memory to give
/// back; it needs no instance). OK unless `c` is NULL; a panic is caught.
///
/// # Safety
/// `state` NULL or valid; `*state` NULL or a state of this library not
/// yet freed.
pub(crate) unsafe fn free_state_of(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    if c.is_null() {
        return ERROR;
    }
    match catch_unwind(AssertUnwindSafe(|| free_state(state))) {
        Ok(Ok(())) => OK,
        Ok(Err(_)) => ERROR,
        Err(_) => FATAL,
    }
}

fn panic_text(panic: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = panic.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = panic.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".into()
    }
}

/// An instance pointer for the engine `build` makes, or NULL with the
/// reason logged as `"function: reason"` through `log`; a panic is caught
/// (nothing unwinds across the ABI), logged with its text as Fatal, and
/// gives NULL.
pub(crate) fn instantiate(
    log: Log,
    function: &str,
    build: impl FnOnce() -> Result<Instance>,
) -> *mut c_void {
    match catch_unwind(AssertUnwindSafe(build)) {
        Ok(Ok(instance)) => Box::into_raw(Box::new(Component {
            log,
            engine: Mutex::new(instance),
            fatal: AtomicBool::new(false),
        })) as *mut c_void,
        Ok(Err(e)) => {
            log.error(&format!("{function}: {e}"));
            std::ptr::null_mut()
        }
        Err(panic) => {
            log.fatal(&format!(
                "{function}: internal panic: {}",
                panic_text(&panic)
            ));
            std::ptr::null_mut()
        }
    }
}

/// Frees an instance of [`instantiate`] (NULL is ignored).
///
/// # Safety
/// `c` must be NULL or an instance of [`instantiate`] not yet freed.
pub(crate) unsafe fn free_instance(c: *mut c_void) {
    if !c.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            drop(Box::from_raw(c as *mut Component));
        }));
    }
}

/// A C array as a slice; NULL is accepted only for n = 0.
///
/// # Safety
/// `ptr` must point to `n` valid elements when non-NULL.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(invalid(what, format!("NULL array of {n} elements")).into())
    } else {
        Ok(std::slice::from_raw_parts(ptr, n))
    }
}

/// A mutable C array as a slice; NULL is accepted only for n = 0.
///
/// # Safety
/// `ptr` must point to `n` valid, writable elements when non-NULL.
pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(invalid(what, format!("NULL array of {n} elements")).into())
    } else {
        Ok(std::slice::from_raw_parts_mut(ptr, n))
    }
}

/// A C string (NULL → empty).
///
/// # Safety
/// `ptr` must be NULL or a NUL-terminated string.
pub(crate) unsafe fn text(ptr: *const c_char) -> String {
    if ptr.is_null() {
        String::new()
    } else {
        CStr::from_ptr(ptr).to_string_lossy().into_owned()
    }
}

/// GetReal / GetFloat64 of `n` scalars.
///
/// # Safety
/// `vr` and `values` must hold `n` elements when non-NULL.
pub(crate) unsafe fn get_reals(
    fmu: &mut Instance,
    vr: *const u32,
    n: usize,
    values: *mut f64,
) -> Result<()> {
    fmu.get_real(slice(vr, n, "vr")?, slice_mut(values, n, "value")?)
}

/// SetReal / SetFloat64 of `n` scalars.
///
/// # Safety
/// `vr` and `values` must hold `n` elements when non-NULL.
pub(crate) unsafe fn set_reals(
    fmu: &mut Instance,
    vr: *const u32,
    n: usize,
    values: *const f64,
) -> Result<()> {
    fmu.set_real(slice(vr, n, "vr")?, slice(values, n, "value")?)
}

/// Getters and setters of a type this FMU has no variables of: OK for no
/// value references, otherwise the first is unknown.
///
/// # Safety
/// `vr` must hold `n` elements when non-NULL.
pub(crate) unsafe fn no_variables_of_type(vr: *const u32, n: usize) -> Result<()> {
    match slice(vr, n, "vr")?.first() {
        Some(&first) => Err(FmuError::UnknownValueReference(first)),
        None => Ok(()),
    }
}

/// GetFMUstate: saves into `*state`, reusing a state this library
/// allocated or allocating one when `*state` is NULL.
///
/// # Safety
/// `state` NULL or valid; `*state` NULL or a state of this library.
pub(crate) unsafe fn get_state(fmu: &mut Instance, state: *mut *mut c_void) -> Result<()> {
    if state.is_null() {
        return Err(invalid("FMUstate", "NULL pointer").into());
    }
    if (*state).is_null() {
        *state = Box::into_raw(Box::new(fmu.save_state())) as *mut c_void;
    } else {
        fmu.save_state_into(&mut *(*state as *mut FmuState));
    }
    Ok(())
}

/// SetFMUstate: restores a saved state, mode and time included.
///
/// # Safety
/// `state` NULL or a state of this library.
pub(crate) unsafe fn set_state(fmu: &mut Instance, state: *mut c_void) -> Result<()> {
    if state.is_null() {
        return Err(invalid("FMUstate", "NULL state").into());
    }
    fmu.restore_state(&*(state as *const FmuState))
}

/// FreeFMUstate: frees `*state` and sets it to NULL.
///
/// # Safety
/// `state` NULL or valid; `*state` NULL or a state of this library.
pub(crate) unsafe fn free_state(state: *mut *mut c_void) -> Result<()> {
    if !state.is_null() && !(*state).is_null() {
        drop(Box::from_raw(*state as *mut FmuState));
        *state = std::ptr::null_mut();
    }
    Ok(())
}

/// SerializedFMUstateSize.
///
/// # Safety
/// `state` NULL or a state of this library, `size` NULL or valid.
pub(crate) unsafe fn serialized_size(state: *mut c_void, size: *mut usize) -> Result<()> {
    if state.is_null() || size.is_null() {
        return Err(invalid("FMUstate / size", "NULL pointer").into());
    }
    *size = (*(state as *const FmuState)).byte_len();
    Ok(())
}

/// SerializeFMUstate: the bytes of [`FmuState::serialize`] into `size`
/// bytes at `bytes`.
///
/// # Safety
/// `state` NULL or a state of this library, `bytes` `size` writable bytes.
pub(crate) unsafe fn serialize(state: *mut c_void, bytes: *mut u8, size: usize) -> Result<()> {
    if state.is_null() {
        return Err(invalid("FMUstate", "NULL state").into());
    }
    let data = (*(state as *const FmuState)).serialize();
    if size < data.len() {
        return Err(invalid(
            "size",
            format!("{size} bytes, the state needs {}", data.len()),
        )
        .into());
    }
    slice_mut(bytes, data.len(), "serializedState")?.copy_from_slice(&data);
    Ok(())
}

/// DeSerializeFMUstate: a new state from `size` bytes into `*state` (a
/// state already there is freed).
///
/// # Safety
/// `bytes` must hold `size` bytes, `state` NULL or valid, `*state` NULL or
/// a state of this library.
pub(crate) unsafe fn deserialize(
    fmu: &Instance,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Result<()> {
    if state.is_null() {
        return Err(invalid("FMUstate", "NULL pointer").into());
    }
    let model = fmu.model();
    let restored = FmuState::deserialize(
        slice(bytes, size, "serializedState")?,
        fmu.identity(),
        model.nq(),
        model.fingers().len(),
    )?;
    if !(*state).is_null() {
        drop(Box::from_raw(*state as *mut FmuState));
    }
    *state = Box::into_raw(Box::new(restored)) as *mut c_void;
    Ok(())
}
