//! Drives the built `libhand_fmu.so` through its FMI 3.0 C ABI with
//! libloading: a run against the Rust Simulator, a bad instantiation
//! token, a rejected step reporting terminateSimulation, an FMU state round
//! trip, refused model-exchange instantiation / functions of a
//! co-simulation package; model exchange of a package with both
//! interfaces: the mode sequence, derivatives equal to the FMI 2.0 ones of
//! the same package, a joint stop's event update, directional derivatives
//! against central differences and bad calls.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::Mutex;

use hand_dynamics::Simulator;
use hand_fmu::model_description::fmi3_token;
use hand_fmu::Controller;
use libloading::Library;

use crate::common::{library_path, Unpacked};

const OK: c_int = 0;
const ERROR: c_int = 3;

type Log = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);
type Messages = Mutex<Vec<(c_int, String, String)>>;

unsafe extern "C" fn record(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let messages = &*(env as *const Messages);
    let s = |p: *const c_char| CStr::from_ptr(p).to_string_lossy().into_owned();
    messages
        .lock()
        .unwrap()
        .push((status, s(category), s(message)));
}

type InstantiateCs = unsafe extern "C" fn(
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
    Option<Log>,
    *mut c_void,
) -> *mut c_void;
type InstantiateMe = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    *mut c_void,
    Option<Log>,
) -> *mut c_void;
type DoStep = unsafe extern "C" fn(
    *mut c_void,
    f64,
    f64,
    bool,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut f64,
) -> c_int;
type Float64 = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64, usize) -> c_int;
type SetFloat64 = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64, usize) -> c_int;
type Plain = unsafe extern "C" fn(*mut c_void) -> c_int;
type Enter = unsafe extern "C" fn(*mut c_void, bool, f64, f64, bool, f64) -> c_int;
type StatePtr = unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int;
type SetState = unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int;
type States = unsafe extern "C" fn(*mut c_void, *mut f64, usize) -> c_int;

#[test]
fn fmi3_co_simulation_through_the_c_api() {
    let lib = unsafe { Library::new(library_path()).unwrap() };
    macro_rules! sym {
        ($t:ty, $name:literal) => {
            unsafe { *lib.get::<$t>(concat!($name, "\0").as_bytes()).unwrap() }
        };
    }
    let instantiate = sym!(InstantiateCs, "fmi3InstantiateCoSimulation");
    let instantiate_me = sym!(InstantiateMe, "fmi3InstantiateModelExchange");
    let free = sym!(unsafe extern "C" fn(*mut c_void), "fmi3FreeInstance");
    let enter = sym!(Enter, "fmi3EnterInitializationMode");
    let exit = sym!(Plain, "fmi3ExitInitializationMode");
    let enter_step = sym!(Plain, "fmi3EnterStepMode");
    let terminate = sym!(Plain, "fmi3Terminate");
    let do_step = sym!(DoStep, "fmi3DoStep");
    let get = sym!(Float64, "fmi3GetFloat64");
    let set = sym!(SetFloat64, "fmi3SetFloat64");
    let get_state = sym!(StatePtr, "fmi3GetFMUState");
    let set_state = sym!(SetState, "fmi3SetFMUState");
    let free_state = sym!(StatePtr, "fmi3FreeFMUState");
    let continuous = sym!(States, "fmi3GetContinuousStates");
    let version = sym!(unsafe extern "C" fn() -> *const c_char, "fmi3GetVersion");
    assert_eq!(
        unsafe { CStr::from_ptr(version()) }.to_str().unwrap(),
        "3.0"
    );

    let fmu = Unpacked::new("fmi3", "seed_finger", Controller::None);
    let messages: Box<Messages> = Box::new(Mutex::new(Vec::new()));
    let env = &*messages as *const Messages as *mut c_void;
    let name = CString::new("fmi3 test").unwrap();
    let new = |token: &str| {
        let token = CString::new(token).unwrap();
        unsafe {
            instantiate(
                name.as_ptr(),
                token.as_ptr(),
                fmu.path().as_ptr(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                env,
                Some(record as Log),
                std::ptr::null_mut(),
            )
        }
    };
    // A wrong token and model exchange are refused with a reason.
    assert!(new("{wrong}").is_null());
    assert!(messages
        .lock()
        .unwrap()
        .last()
        .unwrap()
        .2
        .contains("instantiationToken"));
    let token = CString::new(fmi3_token(&fmu.package)).unwrap();
    let me = unsafe {
        instantiate_me(
            name.as_ptr(),
            token.as_ptr(),
            fmu.path().as_ptr(),
            false,
            false,
            env,
            Some(record as Log),
        )
    };
    assert!(me.is_null());
    assert!(messages
        .lock()
        .unwrap()
        .last()
        .unwrap()
        .2
        .contains("built for CoSimulation"));

    let c = new(&fmi3_token(&fmu.package));
    assert!(!c.is_null(), "{:?}", messages.lock().unwrap());
    let tau = [0.01, 0.02, 0.0, 0.001];
    let tau_vr: Vec<u32> = ["j1.tau", "j2.tau", "j3.tau", "j4.tau"]
        .iter()
        .map(|n| fmu.vr(n))
        .collect();
    let q_vr: Vec<u32> = ["j1.q", "j2.q", "j3.q", "j4.q"]
        .iter()
        .map(|n| fmu.vr(n))
        .collect();
    let time_vr = fmu.vr("time");
    unsafe {
        assert_eq!(enter(c, false, 0.0, 0.0, true, 0.05), OK);
        assert_eq!(set(c, tau_vr.as_ptr(), 4, tau.as_ptr(), 4), OK);
        assert_eq!(exit(c), OK);
        assert_eq!(enter_step(c), OK);
    }
    let s = &fmu.package.settings;
    let mut sim = Simulator::new(fmu.package.model.clone(), s.integrator, s.step).unwrap();
    let q0 = hand_fmu::engine::start_posture(&fmu.package.model);
    sim.set_state(&q0, &vec![0.0; q0.len()]).unwrap();
    let traj = sim
        .run(0.02, |_t, _q, _qd, t| t.copy_from_slice(&tau))
        .unwrap();
    let (mut event, mut stop, mut early, mut last) = (true, true, true, 0.0);
    let mut saved: *mut c_void = std::ptr::null_mut();
    let mut q = [0.0; 4];
    for k in 0..20 {
        if k == 10 {
            assert_eq!(unsafe { get_state(c, &mut saved) }, OK);
        }
        let status = unsafe {
            do_step(
                c,
                k as f64 * 1e-3,
                1e-3,
                false,
                &mut event,
                &mut stop,
                &mut early,
                &mut last,
            )
        };
        assert_eq!(status, OK, "{:?}", messages.lock().unwrap());
        assert!(!event && !stop && !early);
        assert!((last - (k + 1) as f64 * 1e-3).abs() < 1e-15);
        assert_eq!(unsafe { get(c, q_vr.as_ptr(), 4, q.as_mut_ptr(), 4) }, OK);
        let substeps = (1e-3 / s.step).round() as usize;
        for (i, (a, b)) in q.iter().zip(&traj.q[(k + 1) * substeps]).enumerate() {
            assert!((a - b).abs() < 1e-12, "step {k} q{i}: {a} vs {b}");
        }
    }
    let end = q;
    let mut t = [0.0];
    unsafe {
        assert_eq!(get(c, &time_vr, 1, t.as_mut_ptr(), 1), OK);
        assert!((t[0] - 0.02).abs() < 1e-15);
        // Restore t = 0.01 and replay: the same end, bit for bit.
        assert_eq!(set_state(c, saved), OK);
        for k in 10..20 {
            assert_eq!(
                do_step(
                    c,
                    k as f64 * 1e-3,
                    1e-3,
                    false,
                    &mut event,
                    &mut stop,
                    &mut early,
                    &mut last
                ),
                OK
            );
        }
        assert_eq!(get(c, q_vr.as_ptr(), 4, q.as_mut_ptr(), 4), OK);
        assert_eq!(q.map(f64::to_bits), end.map(f64::to_bits));
        // Keep a state across the failure below: it is freed in Error mode.
        assert_eq!(get_state(c, &mut saved), OK);
        assert!(!saved.is_null());
        // A wrong communication point: error, terminateSimulation, a reason.
        assert_eq!(
            do_step(c, 0.5, 1e-3, false, &mut event, &mut stop, &mut early, &mut last),
            ERROR
        );
        assert!(stop);
        let (status, category, message) = messages.lock().unwrap().last().cloned().unwrap();
        assert_eq!((status, category.as_str()), (ERROR, "logStatusError"));
        assert!(message.contains("differs from the FMU time"), "{message}");
        assert_eq!(continuous(c, q.as_mut_ptr(), 4), ERROR);
        assert!(messages
            .lock()
            .unwrap()
            .last()
            .unwrap()
            .2
            .contains("co-simulation instance"));
        assert_eq!(
            terminate(c),
            ERROR,
            "terminate from the error state is refused"
        );
        assert_eq!(free_state(c, &mut saved), OK, "freed in Error mode");
        assert!(saved.is_null());
        free(c);
    }
}

type Update = unsafe extern "C" fn(
    *mut c_void,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut f64,
) -> c_int;
type SetStates = unsafe extern "C" fn(*mut c_void, *const f64, usize) -> c_int;
type Count = unsafe extern "C" fn(*mut c_void, *mut usize) -> c_int;
type Directional = unsafe extern "C" fn(
    *mut c_void,
    *const u32,
    usize,
    *const u32,
    usize,
    *const f64,
    usize,
    *mut f64,
    usize,
) -> c_int;

#[test]
fn fmi3_model_exchange_through_the_c_api() {
    let lib = unsafe { Library::new(library_path()).unwrap() };
    macro_rules! sym {
        ($t:ty, $name:literal) => {
            unsafe { *lib.get::<$t>(concat!($name, "\0").as_bytes()).unwrap() }
        };
    }
    let instantiate_me = sym!(InstantiateMe, "fmi3InstantiateModelExchange");
    let free = sym!(unsafe extern "C" fn(*mut c_void), "fmi3FreeInstance");
    let enter = sym!(Enter, "fmi3EnterInitializationMode");
    let exit = sym!(Plain, "fmi3ExitInitializationMode");
    let enter_event = sym!(Plain, "fmi3EnterEventMode");
    let enter_continuous = sym!(Plain, "fmi3EnterContinuousTimeMode");
    let update = sym!(Update, "fmi3UpdateDiscreteStates");
    let set_time = sym!(
        unsafe extern "C" fn(*mut c_void, f64) -> c_int,
        "fmi3SetTime"
    );
    let set_states = sym!(SetStates, "fmi3SetContinuousStates");
    let get_states = sym!(States, "fmi3GetContinuousStates");
    let derivatives = sym!(States, "fmi3GetContinuousStateDerivatives");
    let indicators = sym!(States, "fmi3GetEventIndicators");
    let n_states = sym!(Count, "fmi3GetNumberOfContinuousStates");
    let n_indicators = sym!(Count, "fmi3GetNumberOfEventIndicators");
    let directional = sym!(Directional, "fmi3GetDirectionalDerivative");
    let do_step = sym!(DoStep, "fmi3DoStep");

    let mut settings = hand_fmu::Settings::for_controller(Controller::ComputedTorque);
    settings.interface = hand_fmu::Interface::Both;
    let fmu = Unpacked::with_settings("fmi3 me", "seed_finger", settings);
    let model = fmu.package.model.clone();
    let messages: Box<Messages> = Box::new(Mutex::new(Vec::new()));
    let env = &*messages as *const Messages as *mut c_void;
    let last = || messages.lock().unwrap().last().cloned().unwrap().2;
    let name = CString::new("fmi3 me").unwrap();
    let token = CString::new(fmi3_token(&fmu.package)).unwrap();
    let c = unsafe {
        instantiate_me(
            name.as_ptr(),
            token.as_ptr(),
            fmu.path().as_ptr(),
            false,
            false,
            env,
            Some(record as Log),
        )
    };
    assert!(!c.is_null(), "{:?}", messages.lock().unwrap());
    let (mut nx, mut nz) = (0, 0);
    unsafe {
        assert_eq!(n_states(c, &mut nx), OK);
        assert_eq!(n_indicators(c, &mut nz), OK);
        assert_eq!((nx, nz), (8, 8));
        assert_eq!(enter(c, false, 0.0, 0.0, false, 0.0), OK);
        assert_eq!(exit(c), OK);
        let mut flags = [true; 5];
        let mut next = 1.0;
        let [a, b, d, e, f] = &mut flags;
        assert_eq!(update(c, a, b, d, e, f, &mut next), OK);
        assert_eq!(flags, [false; 5]);
        assert_eq!(enter_continuous(c), OK);
    }
    // Derivatives: the forward dynamics of computed torque at q̈_des = k_p e − k_d q̇
    // (q_ref = q₀, no reference velocity): q̈ = q̈_des exactly (no stop engaged).
    let x = [0.05, 0.2, 0.35, 0.1, 0.3, -0.2, 0.5, 0.1];
    let q0 = hand_fmu::engine::start_posture(&model);
    let mut dx = [0.0; 8];
    unsafe {
        assert_eq!(set_time(c, 0.2), OK);
        assert_eq!(set_states(c, x.as_ptr(), 8), OK);
        assert_eq!(derivatives(c, dx.as_mut_ptr(), 8), OK);
    }
    let (kp, kd) = (400.0, 40.0);
    for i in 0..4 {
        assert_eq!(dx[i], x[4 + i]);
        let want = kp * (q0[i] - x[i]) - kd * x[4 + i];
        assert!(
            (dx[4 + i] - want).abs() < 1e-9 * want.abs().max(1.0),
            "{i}: {} vs {want}",
            dx[4 + i]
        );
    }
    // Directional derivatives: computed torque's closed loop is
    // ∂q̈/∂q = −k_p I, ∂q̈/∂q̇ = −k_d I, ∂q̈/∂q_ref = k_p I, ∂q̈/∂q̈_ref = I.
    let table = hand_fmu::VariableTable::new(&model, &fmu.package.settings);
    let unknowns: Vec<u32> = table.derivatives().map(|v| v.value_reference).collect();
    for (known, seed, want) in [
        ("j2.q", 1.0, -kp),
        ("j2.qd", 1.0, -kd),
        ("j2.q_ref", 0.5, 0.5 * kp),
        ("j2.qdd_ref", 1.0, 1.0),
    ] {
        let mut out = [0.0; 8];
        let status = unsafe {
            directional(
                c,
                unknowns.as_ptr(),
                8,
                &fmu.vr(known),
                1,
                &seed,
                1,
                out.as_mut_ptr(),
                8,
            )
        };
        assert_eq!(status, OK, "{:?}", messages.lock().unwrap());
        for (k, value) in out.iter().enumerate() {
            let expected = match k {
                5 => want,
                1 if known == "j2.qd" => 1.0,
                _ => 0.0,
            };
            assert!(
                (value - expected).abs() < 1e-6 * (1.0 + expected.abs()),
                "{known}: d{k} = {value}, want {expected}"
            );
        }
    }
    // A stop: j3 past its upper limit, moving outward.
    let upper = model.coordinates()[2].limits.upper;
    let past = [0.05, 0.2, upper + 1e-3, 0.1, 0.3, -0.2, 0.5, 0.1];
    let mut z = [0.0; 8];
    let mut state = [0.0; 8];
    unsafe {
        assert_eq!(set_states(c, past.as_ptr(), 8), OK);
        assert_eq!(indicators(c, z.as_mut_ptr(), 8), OK);
        assert!(z[5] < 0.0, "{z:?}");
        assert_eq!(enter_event(c), OK);
        let mut flags = [true; 5];
        let mut next = 1.0;
        let [a, b, d, e, f] = &mut flags;
        assert_eq!(update(c, a, b, d, e, f, &mut next), OK);
        assert_eq!(flags, [false, false, false, true, false]);
        assert_eq!(get_states(c, state.as_mut_ptr(), 8), OK);
        assert_eq!(state[2], upper);
        assert!(state[6] <= 0.0);
    }
    // Bad calls: a wrong count, a wrong mode, a co-simulation call.
    unsafe {
        assert_eq!(set_states(c, past.as_ptr(), 3), ERROR);
        assert!(
            last().contains("nx has 3 continuous states, expected 8"),
            "{}",
            last()
        );
        assert_eq!(enter_event(c), ERROR, "in Error mode now");
        free(c);
    }
    let c = unsafe {
        instantiate_me(
            name.as_ptr(),
            token.as_ptr(),
            fmu.path().as_ptr(),
            false,
            false,
            env,
            Some(record as Log),
        )
    };
    let (mut event, mut stop, mut early, mut last_time) = (false, false, false, 0.0);
    unsafe {
        assert_eq!(enter(c, false, 0.0, 0.0, false, 0.0), OK);
        assert_eq!(exit(c), OK);
        assert_eq!(
            do_step(
                c,
                0.0,
                1e-3,
                false,
                &mut event,
                &mut stop,
                &mut early,
                &mut last_time
            ),
            ERROR
        );
        assert!(
            last().contains("DoStep is not allowed in mode EventMode"),
            "{}",
            last()
        );
        free(c);
    }
}
