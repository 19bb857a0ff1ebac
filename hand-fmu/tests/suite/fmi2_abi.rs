//! Drives the built `libhand_fmu.so` through its FMI 2.0 C ABI with
//! libloading, as an importer would: normal runs against the Rust
//! Simulator, wrong call order, NaN input, bad GUID, a wrong communication
//! point, FMU state round trips and two interleaved instances; model
//! exchange's derivatives against the forward dynamics, the joint stops as
//! state events, directional derivatives against central differences and
//! its bad calls.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::Path;
use std::sync::Mutex;

use hand_dynamics::{
    crba, gravity, rnea, rnea_with_wrenches, DynamicsData, ExternalWrench, IntegratorKind,
    Simulator,
};
use hand_fmu::fmi2::{Fmi2CallbackFunctions, Fmi2EventInfo};
use hand_fmu::model_description::fmi2_guid;
use hand_fmu::{Controller, Interface, Settings};
use libloading::Library;
use nalgebra::{DVector, Vector3};

use crate::common::{library_path, Unpacked};

const OK: c_int = 0;
const ERROR: c_int = 3;

type Component = *mut c_void;

struct Api {
    _lib: Library,
    instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const Fmi2CallbackFunctions,
        c_int,
        c_int,
    ) -> Component,
    free: unsafe extern "C" fn(Component),
    setup: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_int,
    enter: unsafe extern "C" fn(Component) -> c_int,
    exit: unsafe extern "C" fn(Component) -> c_int,
    terminate: unsafe extern "C" fn(Component) -> c_int,
    reset: unsafe extern "C" fn(Component) -> c_int,
    get_real: unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> c_int,
    set_real: unsafe extern "C" fn(Component, *const c_uint, usize, *const f64) -> c_int,
    get_integer: unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> c_int,
    do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> c_int,
    get_state: unsafe extern "C" fn(Component, *mut *mut c_void) -> c_int,
    set_state: unsafe extern "C" fn(Component, *mut c_void) -> c_int,
    free_state: unsafe extern "C" fn(Component, *mut *mut c_void) -> c_int,
    state_size: unsafe extern "C" fn(Component, *mut c_void, *mut usize) -> c_int,
    serialize: unsafe extern "C" fn(Component, *mut c_void, *mut c_char, usize) -> c_int,
    deserialize: unsafe extern "C" fn(Component, *const c_char, usize, *mut *mut c_void) -> c_int,
    boolean_status: unsafe extern "C" fn(Component, c_int, *mut c_int) -> c_int,
    real_status: unsafe extern "C" fn(Component, c_int, *mut f64) -> c_int,
    directional: unsafe extern "C" fn(
        Component,
        *const c_uint,
        usize,
        *const c_uint,
        usize,
        *const f64,
        *mut f64,
    ) -> c_int,
    version: unsafe extern "C" fn() -> *const c_char,
    debug_logging: unsafe extern "C" fn(Component, c_int, usize, *const *const c_char) -> c_int,
    enter_event_mode: unsafe extern "C" fn(Component) -> c_int,
    new_discrete_states: unsafe extern "C" fn(Component, *mut Fmi2EventInfo) -> c_int,
    enter_continuous: unsafe extern "C" fn(Component) -> c_int,
    completed_step: unsafe extern "C" fn(Component, c_int, *mut c_int, *mut c_int) -> c_int,
    set_time: unsafe extern "C" fn(Component, f64) -> c_int,
    set_states: unsafe extern "C" fn(Component, *const f64, usize) -> c_int,
    get_derivatives: unsafe extern "C" fn(Component, *mut f64, usize) -> c_int,
    get_indicators: unsafe extern "C" fn(Component, *mut f64, usize) -> c_int,
    get_states: unsafe extern "C" fn(Component, *mut f64, usize) -> c_int,
    get_nominals: unsafe extern "C" fn(Component, *mut f64, usize) -> c_int,
}

impl Api {
    fn load() -> Self {
        unsafe {
            let lib = Library::new(library_path()).unwrap();
            macro_rules! sym {
                ($name:literal) => {
                    *lib.get(concat!($name, "\0").as_bytes()).unwrap()
                };
            }
            Self {
                instantiate: sym!("fmi2Instantiate"),
                free: sym!("fmi2FreeInstance"),
                setup: sym!("fmi2SetupExperiment"),
                enter: sym!("fmi2EnterInitializationMode"),
                exit: sym!("fmi2ExitInitializationMode"),
                terminate: sym!("fmi2Terminate"),
                reset: sym!("fmi2Reset"),
                get_real: sym!("fmi2GetReal"),
                set_real: sym!("fmi2SetReal"),
                get_integer: sym!("fmi2GetInteger"),
                do_step: sym!("fmi2DoStep"),
                get_state: sym!("fmi2GetFMUstate"),
                set_state: sym!("fmi2SetFMUstate"),
                free_state: sym!("fmi2FreeFMUstate"),
                state_size: sym!("fmi2SerializedFMUstateSize"),
                serialize: sym!("fmi2SerializeFMUstate"),
                deserialize: sym!("fmi2DeSerializeFMUstate"),
                boolean_status: sym!("fmi2GetBooleanStatus"),
                real_status: sym!("fmi2GetRealStatus"),
                directional: sym!("fmi2GetDirectionalDerivative"),
                version: sym!("fmi2GetVersion"),
                debug_logging: sym!("fmi2SetDebugLogging"),
                enter_event_mode: sym!("fmi2EnterEventMode"),
                new_discrete_states: sym!("fmi2NewDiscreteStates"),
                enter_continuous: sym!("fmi2EnterContinuousTimeMode"),
                completed_step: sym!("fmi2CompletedIntegratorStep"),
                set_time: sym!("fmi2SetTime"),
                set_states: sym!("fmi2SetContinuousStates"),
                get_derivatives: sym!("fmi2GetDerivatives"),
                get_indicators: sym!("fmi2GetEventIndicators"),
                get_states: sym!("fmi2GetContinuousStates"),
                get_nominals: sym!("fmi2GetNominalsOfContinuousStates"),
                _lib: lib,
            }
        }
    }
}

/// Messages the logger received: (status, category, format, message).
type Messages = Mutex<Vec<(c_int, String, String, String)>>;

/// A non-variadic stand-in for the variadic fmi2CallbackLogger: on x86-64
/// System V the FMU's `"%s", message` call lands in these six arguments.
unsafe extern "C" fn record(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    let messages = &*(env as *const Messages);
    let s = |p: *const c_char| CStr::from_ptr(p).to_string_lossy().into_owned();
    messages
        .lock()
        .unwrap()
        .push((status, s(category), s(format), s(message)));
}

struct Session<'a> {
    api: &'a Api,
    c: Component,
    messages: Box<Messages>,
    _callbacks: Box<Fmi2CallbackFunctions>,
}

impl<'a> Session<'a> {
    fn try_new(api: &'a Api, fmu: &Unpacked, guid: &str, fmu_type: c_int) -> Self {
        let messages: Box<Messages> = Box::new(Mutex::new(Vec::new()));
        let callbacks = Box::new(Fmi2CallbackFunctions {
            logger: Some(unsafe {
                std::mem::transmute::<*const (), hand_fmu::fmi2::Fmi2Logger>(record as *const ())
            }),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*messages as *const Messages as *mut c_void,
        });
        let name = CString::new("test").unwrap();
        let guid = CString::new(guid).unwrap();
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                fmu.uri().as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        Self {
            api,
            c,
            messages,
            _callbacks: callbacks,
        }
    }

    fn new(api: &'a Api, fmu: &Unpacked) -> Self {
        let s = Self::try_new(api, fmu, &fmi2_guid(&fmu.package), 1);
        assert!(!s.c.is_null(), "{:?}", s.log());
        s
    }

    fn start(&self, stop: Option<f64>) {
        unsafe {
            assert_eq!(
                (self.api.setup)(
                    self.c,
                    0,
                    0.0,
                    0.0,
                    c_int::from(stop.is_some()),
                    stop.unwrap_or(0.0)
                ),
                OK
            );
            assert_eq!((self.api.enter)(self.c), OK);
            assert_eq!((self.api.exit)(self.c), OK);
        }
    }

    fn set(&self, vr: &[c_uint], v: &[f64]) -> c_int {
        unsafe { (self.api.set_real)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    fn get(&self, vr: &[c_uint]) -> Vec<f64> {
        let mut out = vec![0.0; vr.len()];
        let status =
            unsafe { (self.api.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        assert_eq!(status, OK, "{:?}", self.log());
        out
    }

    fn step(&self, t: f64, h: f64) -> c_int {
        unsafe { (self.api.do_step)(self.c, t, h, 1) }
    }

    fn log(&self) -> Vec<(c_int, String, String, String)> {
        self.messages.lock().unwrap().clone()
    }

    fn last_error(&self) -> String {
        let log = self.log();
        let (status, category, format, message) = log.last().cloned().expect("a logged message");
        assert_eq!(
            (status, category.as_str(), format.as_str()),
            (ERROR, "logStatusError", "%s")
        );
        message
    }

    /// fmi2SetDebugLogging(c, on, categories).
    fn debug_logging(&self, on: bool, categories: &[&str]) -> c_int {
        let names: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let pointers: Vec<*const c_char> = names.iter().map(|c| c.as_ptr()).collect();
        unsafe {
            (self.api.debug_logging)(
                self.c,
                c_int::from(on),
                pointers.len(),
                if pointers.is_empty() {
                    std::ptr::null()
                } else {
                    pointers.as_ptr()
                },
            )
        }
    }

    fn terminated(&self) -> bool {
        let mut v = 0;
        assert_eq!(unsafe { (self.api.boolean_status)(self.c, 3, &mut v) }, OK);
        v != 0
    }
}

impl Drop for Session<'_> {
    fn drop(&mut self) {
        unsafe { (self.api.free)(self.c) }
    }
}

fn coordinate_vrs(fmu: &Unpacked, suffix: &str) -> Vec<c_uint> {
    fmu.package
        .model
        .coordinates()
        .iter()
        .map(|c| fmu.vr(&format!("{}.{suffix}", c.name)))
        .collect()
}

#[test]
fn a_pd_run_through_the_c_api_equals_the_rust_simulator() {
    let api = Api::load();
    assert_eq!(
        unsafe { CStr::from_ptr((api.version)()) }.to_str().unwrap(),
        "2.0"
    );
    let fmu = Unpacked::new("normal", "seed_finger", Controller::Pd);
    let s = Session::new(&api, &fmu);
    s.start(Some(0.1));
    let refs = [0.1, 0.6, 0.4, 0.2];
    assert_eq!(s.set(&coordinate_vrs(&fmu, "q_ref"), &refs), OK);
    let settings = &fmu.package.settings;
    let n = fmu.package.model.nq();
    let (kp, kd) = (settings.kp.per_coordinate(n), settings.kd.per_coordinate(n));
    let mut sim = Simulator::new(
        fmu.package.model.clone(),
        settings.integrator,
        settings.step,
    )
    .unwrap();
    assert_eq!(settings.integrator, IntegratorKind::ImplicitVelocity);
    // The FMU gives the PD gains to the implicit step as its linear feedback.
    sim.set_linear_feedback(&kp, &kd).unwrap();
    let q0 = hand_fmu::engine::start_posture(&fmu.package.model);
    sim.set_state(&q0, &vec![0.0; q0.len()]).unwrap();
    let traj = sim
        .run(0.1, |_t, q, qd, tau| {
            for i in 0..q.len() {
                tau[i] = kp[i] * (refs[i] - q[i]) - kd[i] * qd[i];
            }
        })
        .unwrap();
    let q_vrs = coordinate_vrs(&fmu, "q");
    let h = 1e-3;
    let substeps = (h / settings.step).round() as usize;
    for k in 0..100 {
        assert_eq!(s.step(k as f64 * h, h), OK, "{:?}", s.log());
        let q = s.get(&q_vrs);
        let expected = &traj.q[(k + 1) * substeps];
        for i in 0..4 {
            assert!(
                (q[i] - expected[i]).abs() < 1e-12,
                "step {k} q{i}: {} vs {}",
                q[i],
                expected[i]
            );
        }
    }
    let mut t = 0.0;
    assert_eq!(unsafe { (api.real_status)(s.c, 2, &mut t) }, OK);
    assert!((t - 0.1).abs() < 1e-12);
    let q2 = traj.q.last().unwrap()[1];
    assert!(
        q2 > 0.3 && q2 < 0.9,
        "the PD drives j2 towards q_ref = 0.6: {q2}"
    );
    assert_eq!(unsafe { (api.terminate)(s.c) }, OK);
    assert!(s.terminated());
    assert!(s.log().is_empty(), "{:?}", s.log());
}

#[test]
fn wrong_call_order_nan_input_and_a_wrong_time_are_errors_with_reasons() {
    let api = Api::load();
    let fmu = Unpacked::new("errors", "seed_finger", Controller::None);
    let s = Session::new(&api, &fmu);
    assert_eq!(s.step(0.0, 1e-3), ERROR);
    assert!(s
        .last_error()
        .contains("fmi2DoStep: DoStep is not allowed in mode Instantiated"));
    assert!(s.terminated(), "an error reports terminated");
    assert_eq!(unsafe { (api.reset)(s.c) }, OK);
    assert!(!s.terminated());
    s.start(None);
    let tau = fmu.vr("j2.tau");
    assert_eq!(s.set(&[tau], &[f64::NAN]), ERROR);
    let message = s.last_error();
    assert!(
        message.contains("j2.tau") && message.contains("NaN"),
        "{message}"
    );
    assert_eq!(unsafe { (api.reset)(s.c) }, OK);
    s.start(None);
    assert_eq!(s.step(0.0, 1e-3), OK);
    assert_eq!(s.step(0.5, 1e-3), ERROR);
    assert!(s.last_error().contains("differs from the FMU time"));
    assert_eq!(unsafe { (api.reset)(s.c) }, OK);
    s.start(Some(0.002));
    assert_eq!(s.step(0.0, 0.002), OK);
    assert_eq!(s.step(0.002, 1e-3), ERROR);
    assert!(s.last_error().contains("stop time"));
    assert_eq!(unsafe { (api.reset)(s.c) }, OK);
    s.start(None);
    assert_eq!(s.step(0.0, -1.0), ERROR);
    // Types without variables, unsupported functions, NULL component.
    unsafe {
        let mut v = 0;
        assert_eq!((api.get_integer)(s.c, std::ptr::null(), 0, &mut v), OK);
        assert_eq!((api.get_integer)(s.c, [7u32].as_ptr(), 1, &mut v), ERROR);
        assert_eq!(
            (api.directional)(
                s.c,
                std::ptr::null(),
                0,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null_mut()
            ),
            ERROR
        );
        assert!(s.last_error().contains("model exchange only"));
        assert_eq!((api.enter)(std::ptr::null_mut()), ERROR);
    }
}

#[test]
fn a_bad_guid_type_or_resource_location_gives_null_and_a_logged_reason() {
    let api = Api::load();
    let fmu = Unpacked::new("guid", "seed_finger", Controller::None);
    let s = Session::try_new(&api, &fmu, "{not-the-guid}", 1);
    assert!(s.c.is_null());
    assert!(s.last_error().contains("fmuGUID"));
    let s = Session::try_new(&api, &fmu, &fmi2_guid(&fmu.package), 0);
    assert!(s.c.is_null());
    assert!(s.last_error().contains("built for CoSimulation"));
    let other = Unpacked::new("guid other", "seed_finger", Controller::Pd);
    let s = Session::try_new(&api, &fmu, &fmi2_guid(&other.package), 1);
    assert!(s.c.is_null(), "a GUID of another package is refused");
    std::fs::remove_file(fmu.dir.join("resources/model.json")).unwrap();
    let s = Session::try_new(&api, &fmu, &fmi2_guid(&fmu.package), 1);
    assert!(s.c.is_null());
    assert!(s.last_error().contains("model.json"));
}

#[test]
fn fmu_states_restore_and_deserialize_bit_for_bit() {
    let api = Api::load();
    let fmu = Unpacked::new("state", "seed_hand", Controller::Pd);
    let s = Session::new(&api, &fmu);
    s.start(None);
    let refs: Vec<f64> = (0..20).map(|i| 0.02 * i as f64).collect();
    assert_eq!(s.set(&coordinate_vrs(&fmu, "q_ref"), &refs), OK);
    let h = 1e-3;
    for k in 0..5 {
        assert_eq!(s.step(k as f64 * h, h), OK);
    }
    let all: Vec<c_uint> =
        (0..hand_fmu::VariableTable::new(&fmu.package.model, &fmu.package.settings).len()
            as c_uint)
            .collect();
    unsafe {
        let mut state: *mut c_void = std::ptr::null_mut();
        assert_eq!((api.get_state)(s.c, &mut state), OK);
        let mut size = 0;
        assert_eq!((api.state_size)(s.c, state, &mut size), OK);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!((api.serialize)(s.c, state, bytes.as_mut_ptr(), size), OK);
        let run = |s: &Session| {
            for k in 5..15 {
                assert_eq!(s.step(k as f64 * h, h), OK);
            }
            s.get(&all)
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<u64>>()
        };
        let first = run(&s);
        assert_eq!((api.terminate)(s.c), OK);
        assert_eq!((api.set_state)(s.c, state), OK);
        assert_eq!(run(&s), first, "restored state");
        // Deserialized into a second instance.
        let t = Session::new(&api, &fmu);
        let mut copy: *mut c_void = std::ptr::null_mut();
        assert_eq!((api.deserialize)(t.c, bytes.as_ptr(), size, &mut copy), OK);
        assert_eq!((api.set_state)(t.c, copy), OK);
        assert_eq!(run(&t), first, "deserialized state");
        assert_eq!(
            (api.deserialize)(t.c, bytes.as_ptr(), size - 1, &mut copy),
            ERROR
        );
        assert_eq!((api.free_state)(s.c, &mut state), OK);
        assert!(state.is_null());
        assert_eq!((api.free_state)(t.c, &mut copy), OK);
    }
}

#[test]
fn two_interleaved_instances_match_separate_runs() {
    let api = Api::load();
    let fmu = Unpacked::new("two", "seed_finger", Controller::None);
    let tau = fmu.vr("j2.tau");
    let q = coordinate_vrs(&fmu, "q");
    let alone = |torque: f64| {
        let s = Session::new(&api, &fmu);
        s.start(None);
        assert_eq!(s.set(&[tau], &[torque]), OK);
        for k in 0..50 {
            assert_eq!(s.step(k as f64 * 1e-3, 1e-3), OK);
        }
        s.get(&q)
    };
    let (qa, qb) = (alone(0.02), alone(0.05));
    let a = Session::new(&api, &fmu);
    let b = Session::new(&api, &fmu);
    a.start(None);
    b.start(None);
    assert_eq!(a.set(&[tau], &[0.02]), OK);
    assert_eq!(b.set(&[tau], &[0.05]), OK);
    for k in 0..50 {
        assert_eq!(b.step(k as f64 * 1e-3, 1e-3), OK);
        assert_eq!(a.step(k as f64 * 1e-3, 1e-3), OK);
    }
    assert_eq!(a.get(&q), qa);
    assert_eq!(b.get(&q), qb);
    assert_ne!(qa, qb);
}

#[test]
fn library_path_is_the_one_packaging_uses() {
    let found = library_path();
    assert_eq!(
        found.file_name().unwrap(),
        Path::new(hand_fmu::package::LIBRARY_FILE)
    );
}

#[test]
fn a_tampered_model_json_gives_null_and_a_logged_reason_naming_the_problem() {
    let api = Api::load();
    type Tamper = (&'static str, fn(&mut serde_json::Value));
    let cases: [Tamper; 4] = [
        ("parent of joint `j3`", |m| {
            m["joints"][2]["parent"] = 9.into()
        }),
        ("inertia of body `j2_link`", |m| {
            m["joints"][1]["inertia"]["mass"] = (-0.5).into()
        }),
        ("coupling of joint `j4`", |m| {
            m["joints"][3]["coupling"]["coordinate"] = 7.into()
        }),
        ("finger `finger`", |m| {
            m["fingers"][0]["tip_frame"] = 50.into()
        }),
    ];
    for (what, tamper) in cases {
        let fmu = Unpacked::new("tampered", "seed_finger", Controller::None);
        let file = fmu.dir.join("resources/model.json");
        let mut json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
        tamper(&mut json["model"]);
        std::fs::write(&file, json.to_string()).unwrap();
        let s = Session::try_new(&api, &fmu, &fmi2_guid(&fmu.package), 1);
        assert!(s.c.is_null(), "{what}: instantiated a tampered model");
        let message = s.last_error();
        assert!(
            // Refused while reading (serde validates a Model), naming it.
            message.contains("model.json") && message.contains(what),
            "{what}: {message}"
        );
    }
    // A mass no JSON number can hold (1e999) fails at parsing, also named.
    let fmu = Unpacked::new("tampered", "seed_finger", Controller::None);
    let file = fmu.dir.join("resources/model.json");
    let text = std::fs::read_to_string(&file).unwrap();
    std::fs::write(&file, text.replacen("\"mass\":0.02", "\"mass\":1e999", 1)).unwrap();
    assert_ne!(std::fs::read_to_string(&file).unwrap(), text);
    let s = Session::try_new(&api, &fmu, &fmi2_guid(&fmu.package), 1);
    assert!(s.c.is_null());
    assert!(s.last_error().contains("model.json"), "{:?}", s.log());
}

/// Independent Jᵀ F of fingertip forces (N, world axes; one [x, y, z] per
/// finger) at q, by RNEA with external wrenches: RNEA(q, 0, 0; F) = G − Jᵀ F.
fn jt_f(model: &hand_kinematics::Model, q: &[f64], forces: &[[f64; 3]]) -> Vec<f64> {
    let mut data = DynamicsData::new(model);
    let zero = vec![0.0; model.nq()];
    let g = gravity(model, &mut data, q).unwrap().to_vec();
    let wrenches: Vec<ExternalWrench> = model
        .fingers()
        .iter()
        .zip(forces)
        .map(|(finger, f)| ExternalWrench {
            frame: finger.tip_frame,
            force: Vector3::from(*f),
            torque: Vector3::zeros(),
        })
        .collect();
    let with = rnea_with_wrenches(model, &mut data, q, &zero, &zero, &wrenches).unwrap();
    g.iter().zip(with).map(|(g, w)| g - w).collect()
}

/// Sets q₀ (and any other parameters) in Instantiated mode, then starts.
fn start_at(s: &Session, fmu: &Unpacked, q0: &[f64], parameters: &[(&str, f64)]) {
    assert_eq!(s.set(&coordinate_vrs(fmu, "q0"), q0), OK, "{:?}", s.log());
    for (name, value) in parameters {
        assert_eq!(s.set(&[fmu.vr(name)], &[*value]), OK, "{name}");
    }
    s.start(None);
}

fn force_vrs(fmu: &Unpacked, group: &str) -> Vec<c_uint> {
    let finger = &fmu.package.model.fingers()[0].name;
    ["x", "y", "z"]
        .iter()
        .map(|a| fmu.vr(&format!("{finger}.{group}_{a}")))
        .collect()
}

#[test]
fn computed_torque_follows_the_linear_error_dynamics_where_pd_keeps_an_error() {
    let api = Api::load();
    // seed_finger has no passive damping: with computed torque the error
    // e = q_ref − q obeys ë + k_d ė + k_p e = 0 exactly but for the
    // sub-step's zero-order hold; k_p = ω², k_d = 2ω (critical): e(t) =
    // e₀ (1 + ω t) e^(−ω t).
    let q0 = [0.05, 0.3, 0.4, 0.3];
    let q_ref = [-0.1, 0.8, 0.9, 0.6];
    let run = |controller: Controller, step: f64| {
        let fmu = Unpacked::new("tracking", "seed_finger", controller);
        assert!(fmu
            .package
            .model
            .joints()
            .iter()
            .all(|j| j.dynamics.damping == 0.0 && j.dynamics.friction == 0.0));
        let s = Session::new(&api, &fmu);
        start_at(&s, &fmu, &q0, &[("step", step)]);
        assert_eq!(s.set(&coordinate_vrs(&fmu, "q_ref"), &q_ref), OK);
        let q_vrs = coordinate_vrs(&fmu, "q");
        let gains = (
            fmu.package.settings.kp.per_coordinate(1)[0],
            fmu.package.settings.kd.per_coordinate(1)[0],
        );
        let trajectory: Vec<Vec<f64>> = (0..500)
            .map(|k| {
                assert_eq!(s.step(k as f64 * 1e-3, 1e-3), OK, "{:?}", s.log());
                s.get(&q_vrs)
            })
            .collect();
        (trajectory, gains)
    };
    let (ct, (kp, kd)) = run(Controller::ComputedTorque, 1e-4);
    let omega = kp.sqrt();
    assert!(
        (kd - 2.0 * omega).abs() < 1e-12,
        "default gains are critical"
    );
    // Largest |e − closed form| over the run, per rad of |e₀| ≤ 0.5 rad.
    let deviation = |trajectory: &[Vec<f64>]| {
        let mut worst: f64 = 0.0;
        for (k, q) in trajectory.iter().enumerate() {
            let t = (k + 1) as f64 * 1e-3;
            for i in 0..4 {
                let e0 = q_ref[i] - q0[i];
                let expected = e0 * (1.0 + omega * t) * (-omega * t).exp();
                worst = worst.max(((q_ref[i] - q[i]) - expected).abs() / 0.5);
            }
        }
        worst
    };
    let worst = deviation(&ct);
    // ω·step = 2·10⁻³ bounds the hold's effect; it is first order in the
    // step: a 4× finer step brings the run 4× closer to the closed form.
    assert!(worst < 2e-3, "computed torque vs closed form: {worst:e}");
    let fine = deviation(&run(Controller::ComputedTorque, 2.5e-5).0);
    assert!(
        fine < worst / 3.0,
        "step 2.5e-5: {fine:e}, step 1e-4: {worst:e}"
    );
    let final_error = |q: &[f64]| (0..4).map(|i| (q_ref[i] - q[i]).abs()).fold(0.0, f64::max);
    let ct_error = final_error(ct.last().unwrap());
    let (pd, _) = run(Controller::Pd, 1e-4);
    let pd_error = final_error(pd.last().unwrap());
    // Closed form at 0.5 s: 0.5·11·e^(−10) = 2.5e-4 rad.
    assert!(ct_error < 5e-4, "computed torque after 0.5 s: {ct_error}");
    assert!(
        pd_error > 10.0 * ct_error,
        "PD keeps a gravity error: {pd_error} vs computed torque {ct_error}"
    );
}

#[test]
fn an_external_fingertip_force_at_rest_accelerates_as_the_forward_dynamics_says() {
    let api = Api::load();
    for (name, q0) in [
        ("seed_finger", vec![0.1, 0.5, 0.6, 0.4]),
        ("seed_finger_coupled", vec![0.1, 0.5, 0.6]),
    ] {
        let fmu = Unpacked::new("external force", name, Controller::None);
        let model = &fmu.package.model;
        let n = model.nq();
        assert_eq!(q0.len(), n);
        let force = [0.2, -0.1, 0.3];
        let h = 1e-6;
        let s = Session::new(&api, &fmu);
        start_at(&s, &fmu, &q0, &[("step", h)]);
        assert_eq!(s.set(&force_vrs(&fmu, "f_ext"), &force), OK);
        // τ_ext = Jᵀ F against RNEA with the external wrench.
        let jtf = jt_f(model, &q0, &[force]);
        let tau_ext = s.get(&coordinate_vrs(&fmu, "tau_ext"));
        for i in 0..n {
            assert!(
                (tau_ext[i] - jtf[i]).abs() < 1e-14,
                "{name} {i}: {tau_ext:?} vs {jtf:?}"
            );
        }
        assert!(
            jtf.iter().any(|t| t.abs() > 1e-3),
            "the force matters: {jtf:?}"
        );
        assert_eq!(s.get(&coordinate_vrs(&fmu, "tau_applied")), vec![0.0; n]);
        // One RK4 step of h from rest: q̇(h) / h = q̈(0) + O(h), with
        // q̈ = M⁻¹ (Jᵀ F − C q̇ − G) and q̇ = 0.
        let mut data = DynamicsData::new(model);
        let m = crba(model, &mut data, &q0).unwrap().clone();
        let g = DVector::from_column_slice(gravity(model, &mut data, &q0).unwrap());
        let qdd = m
            .clone()
            .cholesky()
            .unwrap()
            .solve(&(DVector::from_vec(jtf) - &g));
        let gravity_only = m.cholesky().unwrap().solve(&(-g));
        assert!((&qdd - &gravity_only).amax() > 0.1 * qdd.amax());
        assert_eq!(s.step(0.0, h), OK);
        let qd = s.get(&coordinate_vrs(&fmu, "qd"));
        for i in 0..n {
            assert!(
                (qd[i] / h - qdd[i]).abs() < 1e-4 * qdd.amax(),
                "{name} q̈{i}: FMU {} vs M⁻¹(JᵀF − G) {}",
                qd[i] / h,
                qdd[i]
            );
        }
    }
}

#[test]
fn force_setpoints_add_jt_fd_to_the_pd_and_computed_torque_laws() {
    let api = Api::load();
    let q0 = [0.1, 0.5, 0.6, 0.4];
    let q_ref = [0.0, 0.7, 0.5, 0.5];
    let f_ref = [0.05, 0.02, -0.03];
    let f_ext = [-0.04, 0.01, 0.06];
    for controller in [Controller::Pd, Controller::ComputedTorque] {
        let fmu = Unpacked::new("force set-point", "seed_finger", controller);
        let model = &fmu.package.model;
        let (kp, kd) = (
            fmu.package.settings.kp.per_coordinate(1)[0],
            fmu.package.settings.kd.per_coordinate(1)[0],
        );
        let s = Session::new(&api, &fmu);
        start_at(&s, &fmu, &q0, &[]);
        assert_eq!(s.set(&coordinate_vrs(&fmu, "q_ref"), &q_ref), OK);
        assert_eq!(s.set(&force_vrs(&fmu, "f_ref"), &f_ref), OK);
        assert_eq!(s.set(&force_vrs(&fmu, "f_ext"), &f_ext), OK);
        let (qd_ref, qdd_ref) = ([0.1, -0.2, 0.3, 0.0], [1.0, 0.0, -2.0, 0.5]);
        if controller == Controller::ComputedTorque {
            assert_eq!(s.set(&coordinate_vrs(&fmu, "qd_ref"), &qd_ref), OK);
            assert_eq!(s.set(&coordinate_vrs(&fmu, "qdd_ref"), &qdd_ref), OK);
        }
        for k in 0..7 {
            assert_eq!(s.step(k as f64 * 1e-3, 1e-3), OK, "{:?}", s.log());
        }
        let q = s.get(&coordinate_vrs(&fmu, "q"));
        let qd = s.get(&coordinate_vrs(&fmu, "qd"));
        assert!(qd.iter().any(|v| v.abs() > 1e-3), "moving: {qd:?}");
        let law: Vec<f64> = match controller {
            Controller::Pd => (0..4)
                .map(|i| kp * (q_ref[i] - q[i]) - kd * qd[i])
                .collect(),
            _ => {
                let qdd_des: Vec<f64> = (0..4)
                    .map(|i| qdd_ref[i] + kp * (q_ref[i] - q[i]) + kd * (qd_ref[i] - qd[i]))
                    .collect();
                let mut data = DynamicsData::new(model);
                rnea(model, &mut data, &q, &qd, &qdd_des).unwrap().to_vec()
            }
        };
        let jt_fd = jt_f(model, &q, &[f_ref]);
        let applied = s.get(&coordinate_vrs(&fmu, "tau_applied"));
        let ext = s.get(&coordinate_vrs(&fmu, "tau_ext"));
        let jt_fe = jt_f(model, &q, &[f_ext]);
        for i in 0..4 {
            let expected = law[i] + jt_fd[i];
            assert!(
                (applied[i] - expected).abs() < 1e-12 * (1.0 + expected.abs()),
                "{controller:?} tau_applied {i}: {} vs law + JᵀF_d {expected}",
                applied[i]
            );
            assert!(
                (ext[i] - jt_fe[i]).abs() < 1e-14,
                "{controller:?} tau_ext {i}"
            );
        }
        assert!(jt_fd.iter().any(|t| t.abs() > 1e-4), "{jt_fd:?}");
    }
}

/// Runs `body` on another thread and fails (instead of hanging) when it
/// has not finished after a generous 120 s: a deadlock guard, not a timing
/// assertion (the body takes milliseconds).
fn deadlock_guard<T: Send + 'static>(what: &str, body: impl FnOnce() -> T + Send + 'static) -> T {
    let (done, result) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = done.send(body());
    });
    result
        .recv_timeout(std::time::Duration::from_secs(120))
        .unwrap_or_else(|_| panic!("{what}: no answer after 120 s (deadlock?)"))
}

/// What the calling-back logger needs: the API, the instance, the value
/// reference it reads and what it saw.
struct CallBack {
    get_real: unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> c_int,
    c: std::sync::atomic::AtomicPtr<c_void>,
    vr: c_uint,
    /// (category, status of the nested fmi2GetReal, value read)
    seen: Mutex<Vec<(String, c_int, f64)>>,
}

thread_local! {
    /// Set while the calling-back logger runs (its nested GetReal logs a
    /// trace line too, which must not recurse).
    static IN_LOGGER: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// A logger that calls fmi2GetReal on the instance that is logging.
unsafe extern "C" fn call_back(
    env: *mut c_void,
    _name: *const c_char,
    _status: c_int,
    category: *const c_char,
    _format: *const c_char,
    _message: *const c_char,
) {
    let cb = &*(env as *const CallBack);
    let category = CStr::from_ptr(category).to_string_lossy().into_owned();
    if IN_LOGGER.with(|f| f.replace(true)) {
        return;
    }
    let c = cb.c.load(std::sync::atomic::Ordering::SeqCst);
    let mut value = f64::NAN;
    let status = (cb.get_real)(c, &cb.vr, 1, &mut value);
    cb.seen.lock().unwrap().push((category, status, value));
    IN_LOGGER.with(|f| f.set(false));
}

/// A logger that calls back into the FMU (fmi2GetReal from inside the
/// callback) neither deadlocks nor is refused: the FMU never calls its
/// logger while the instance lock is held. Exercised on the trace line
/// of every call and on an error message.
#[test]
fn a_logger_that_calls_back_into_the_fmu_does_not_deadlock() {
    let seen = deadlock_guard("logger calling fmi2GetReal", || {
        let api = Api::load();
        let fmu = Unpacked::new("callback", "seed_finger", Controller::None);
        let vr = fmu.vr("j2.q");
        let cb = Box::new(CallBack {
            get_real: api.get_real,
            c: std::sync::atomic::AtomicPtr::new(std::ptr::null_mut()),
            vr,
            seen: Mutex::new(Vec::new()),
        });
        let callbacks = Box::new(Fmi2CallbackFunctions {
            logger: Some(unsafe {
                std::mem::transmute::<*const (), hand_fmu::fmi2::Fmi2Logger>(call_back as *const ())
            }),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*cb as *const CallBack as *mut c_void,
        });
        let name = CString::new("callback").unwrap();
        let guid = CString::new(fmi2_guid(&fmu.package)).unwrap();
        let uri = fmu.uri();
        unsafe {
            let c = (api.instantiate)(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                uri.as_ptr(),
                &*callbacks,
                0,
                1,
            );
            assert!(!c.is_null());
            cb.c.store(c, std::sync::atomic::Ordering::SeqCst);
            assert_eq!((api.setup)(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((api.enter)(c), OK);
            assert_eq!((api.exit)(c), OK);
            // Traced from here on (a read before initialization would be
            // refused, and would put the instance in error).
            let on = [c"logCalls".as_ptr(), c"logStatusError".as_ptr()];
            assert_eq!((api.debug_logging)(c, 1, 2, on.as_ptr()), OK);
            for k in 0..5 {
                assert_eq!((api.do_step)(c, k as f64 * 1e-3, 1e-3, 1), OK);
            }
            // An error: its message goes out after the lock is released.
            assert_eq!((api.do_step)(c, 9.0, 1e-3, 1), ERROR);
            (api.free)(c);
        }
        let seen = cb.seen.lock().unwrap().clone();
        seen
    });
    // 6 steps: a trace line each, plus the error of the last.
    assert_eq!(
        seen.iter().filter(|s| s.0 == "logCalls").count(),
        6,
        "{seen:?}"
    );
    assert_eq!(seen.iter().filter(|s| s.0 == "logStatusError").count(), 1);
    // Every nested GetReal was answered (no deadlock, no refusal).
    assert!(
        seen.iter().all(|s| s.1 == OK && s.2.is_finite()),
        "{seen:?}"
    );
}

/// Logger calls counted: none over a successful run by default or with
/// logging on and no category named (the per-call trace `logCalls` is a
/// category of its own, off unless named); exactly one per call with
/// `logCalls` selected; only the selected categories go out.
#[test]
fn only_the_selected_log_categories_reach_the_logger() {
    let api = Api::load();
    let fmu = Unpacked::new("categories", "seed_finger", Controller::None);
    let q = coordinate_vrs(&fmu, "q");
    let s = Session::new(&api, &fmu);
    s.start(None);
    let mut t = 0.0;
    let run = |t: &mut f64, steps: usize| {
        for _ in 0..steps {
            assert_eq!(s.step(*t, 1e-3), OK);
            *t += 1e-3;
            s.get(&q);
        }
    };
    run(&mut t, 100);
    assert_eq!(s.log().len(), 0, "default: silent on success");
    assert_eq!(s.debug_logging(true, &[]), OK);
    run(&mut t, 100);
    assert_eq!(s.log().len(), 0, "logging on, no category named: no trace");
    assert_eq!(s.debug_logging(true, &["logCalls"]), OK);
    run(&mut t, 100);
    let log = s.log();
    assert_eq!(
        log.len(),
        200,
        "one line per call: 100 DoStep + 100 GetReal"
    );
    assert!(log.iter().all(|m| m.1 == "logCalls" && m.0 == OK));
    assert_eq!(log.iter().filter(|m| m.3 == "fmi2DoStep").count(), 100);
    assert_eq!(log.iter().filter(|m| m.3 == "fmi2GetReal").count(), 100);
    // logStatusError not selected: a failing call leaves only its trace.
    assert_eq!(s.step(99.0, 1e-3), ERROR);
    let log = s.log();
    assert_eq!(log.len(), 201);
    assert_eq!(log[200].3, "fmi2DoStep");
    // An unknown category is an error (logged: the error category is on
    // again after logging off) and keeps the selection.
    assert_eq!(s.debug_logging(false, &[]), OK);
    assert_eq!(s.debug_logging(true, &["logNothing"]), ERROR);
    assert!(s.last_error().contains("logNothing"));
    let before = s.log().len();
    assert_eq!(unsafe { (api.reset)(s.c) }, OK);
    assert_eq!(
        s.log().len(),
        before,
        "still the default selection: no trace"
    );
    // Logging off: errors still reported, nothing else.
    assert_eq!(s.step(0.0, 1e-3), ERROR);
    assert_eq!(s.log().len(), before + 1);
    assert_eq!(s.log()[before].1, "logStatusError");
}

/// fmi2FreeFMUstate frees a state after the instance has failed (Error
/// mode), and sets the pointer to NULL.
#[test]
fn fmu_states_are_freed_in_error_mode() {
    let api = Api::load();
    let fmu = Unpacked::new("free in error", "seed_finger", Controller::None);
    let s = Session::new(&api, &fmu);
    s.start(None);
    unsafe {
        let mut state: *mut c_void = std::ptr::null_mut();
        assert_eq!((api.get_state)(s.c, &mut state), OK);
        assert!(!state.is_null());
        assert_eq!(s.step(5.0, 1e-3), ERROR);
        assert!(s.terminated(), "in Error mode");
        assert_eq!((api.free_state)(s.c, &mut state), OK);
        assert!(state.is_null());
        let mut none: *mut c_void = std::ptr::null_mut();
        assert_eq!(
            (api.free_state)(s.c, &mut none),
            OK,
            "NULL state: nothing to do"
        );
    }
}

/// Two instances stepped at the same time on two threads give, bit for
/// bit, what each gives alone (instances share nothing; the model
/// description says canBeInstantiatedOnlyOncePerProcess="false").
#[test]
fn two_instances_on_two_threads_equal_sequential_runs() {
    let api = Api::load();
    let fmu = Unpacked::new("threads", "seed_hand", Controller::Pd);
    let description = hand_fmu::model_description::fmi2_model_description(&fmu.package);
    assert!(description.contains(r#"canBeInstantiatedOnlyOncePerProcess="false""#));
    let all: Vec<c_uint> =
        (0..hand_fmu::VariableTable::new(&fmu.package.model, &fmu.package.settings).len()
            as c_uint)
            .collect();
    let q_ref = coordinate_vrs(&fmu, "q_ref");
    let run = |offset: f64, barrier: Option<&std::sync::Barrier>| {
        let s = Session::new(&api, &fmu);
        s.start(None);
        let refs: Vec<f64> = (0..q_ref.len()).map(|i| offset + 0.01 * i as f64).collect();
        assert_eq!(s.set(&q_ref, &refs), OK);
        if let Some(b) = barrier {
            b.wait();
        }
        let mut trace = Vec::new();
        for k in 0..200 {
            assert_eq!(s.step(k as f64 * 1e-3, 1e-3), OK);
            trace.extend(s.get(&all).into_iter().map(f64::to_bits));
        }
        trace
    };
    let alone = (run(0.2, None), run(0.5, None));
    assert_ne!(alone.0, alone.1);
    let barrier = std::sync::Barrier::new(2);
    let together = std::thread::scope(|scope| {
        let a = scope.spawn(|| run(0.2, Some(&barrier)));
        let b = scope.spawn(|| run(0.5, Some(&barrier)));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(together.0 == alone.0 && together.1 == alone.1);
}

/// A model-exchange session of a package offering both interfaces,
/// initialised and in continuous-time mode.
fn model_exchange_session<'a>(api: &'a Api, fmu: &Unpacked, inputs: &[(&str, f64)]) -> Session<'a> {
    let s = Session::try_new(api, fmu, &fmi2_guid(&fmu.package), 0);
    assert!(!s.c.is_null(), "{:?}", s.log());
    unsafe {
        assert_eq!((api.setup)(s.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((api.enter)(s.c), OK);
        for (name, value) in inputs {
            assert_eq!(s.set(&[fmu.vr(name)], &[*value]), OK, "{name}");
        }
        assert_eq!((api.exit)(s.c), OK);
        let mut info = std::mem::zeroed::<Fmi2EventInfo>();
        assert_eq!((api.new_discrete_states)(s.c, &mut info), OK);
        assert_eq!(info.values_of_continuous_states_changed, 0);
        assert_eq!((api.enter_continuous)(s.c), OK);
    }
    s
}

fn both(tag: &str, model: &str, controller: Controller) -> Unpacked {
    let mut settings = Settings::for_controller(controller);
    settings.interface = Interface::Both;
    Unpacked::with_settings(tag, model, settings)
}

impl Session<'_> {
    fn derivatives(&self, t: f64, x: &[f64]) -> Vec<f64> {
        let mut dx = vec![0.0; x.len()];
        unsafe {
            assert_eq!((self.api.set_time)(self.c, t), OK);
            assert_eq!((self.api.set_states)(self.c, x.as_ptr(), x.len()), OK);
            assert_eq!(
                (self.api.get_derivatives)(self.c, dx.as_mut_ptr(), dx.len()),
                OK,
                "{:?}",
                self.log()
            );
        }
        dx
    }

    fn directional(&self, unknowns: &[c_uint], knowns: &[c_uint], seed: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; unknowns.len()];
        let status = unsafe {
            (self.api.directional)(
                self.c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        assert_eq!(status, OK, "{:?}", self.log());
        out
    }
}

/// GetDerivatives is (q̇, q̈) of the forward dynamics under the PD law at
/// the state set, the event indicators are q − lower and upper − q, and
/// fmi2GetContinuousStates / Nominals return x and ones.
#[test]
fn model_exchange_derivatives_are_the_forward_dynamics_of_the_pd_law() {
    let api = Api::load();
    let fmu = both("me pd", "seed_finger", Controller::Pd);
    let model = fmu.package.model.clone();
    let n = model.nq();
    let q_ref = [0.1, 0.4, 0.3, 0.2];
    let inputs: Vec<(String, f64)> = model
        .coordinates()
        .iter()
        .zip(q_ref)
        .map(|(c, v)| (format!("{}.q_ref", c.name), v))
        .collect();
    let named: Vec<(&str, f64)> = inputs.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    let s = model_exchange_session(&api, &fmu, &named);
    let q = [0.05, 0.2, 0.35, 0.1];
    let qd = [0.3, -0.2, 0.5, 0.1];
    let x: Vec<f64> = q.iter().chain(&qd).copied().collect();
    let dx = s.derivatives(0.01, &x);
    let kp = fmu.package.settings.kp.per_coordinate(n);
    let kd = fmu.package.settings.kd.per_coordinate(n);
    let tau: Vec<f64> = (0..n)
        .map(|i| kp[i] * (q_ref[i] - q[i]) - kd[i] * qd[i])
        .collect();
    let mut data = DynamicsData::new(&model);
    let qdd = hand_dynamics::forward_dynamics(&model, &mut data, &q, &qd, &tau).unwrap();
    for i in 0..n {
        assert_eq!(dx[i], qd[i]);
        assert!(
            (dx[n + i] - qdd[i]).abs() <= 1e-12 * (1.0 + qdd[i].abs()),
            "q̈{i}: {} vs {}",
            dx[n + i],
            qdd[i]
        );
    }
    let mut z = vec![0.0; 2 * n];
    let mut back = vec![0.0; 2 * n];
    let mut nominal = vec![0.0; 2 * n];
    unsafe {
        assert_eq!((api.get_indicators)(s.c, z.as_mut_ptr(), z.len()), OK);
        assert_eq!((api.get_states)(s.c, back.as_mut_ptr(), 2 * n), OK);
        assert_eq!((api.get_nominals)(s.c, nominal.as_mut_ptr(), 2 * n), OK);
    }
    assert_eq!(back, x);
    assert!(nominal.iter().all(|v| *v == 1.0));
    for (i, c) in model.coordinates().iter().enumerate() {
        assert_eq!(z[2 * i], q[i] - c.limits.lower, "{}", c.name);
        assert_eq!(z[2 * i + 1], c.limits.upper - q[i], "{}", c.name);
    }
    // The derivatives are also readable as variables.
    let der: Vec<u32> = model
        .coordinates()
        .iter()
        .map(|c| fmu.vr(&format!("der({}.qd)", c.name)))
        .collect();
    let read = s.get(&der);
    for i in 0..n {
        assert!((read[i] - dx[n + i]).abs() <= 1e-12 * (1.0 + dx[n + i].abs()));
    }
}

/// A coordinate past its upper stop and moving outward makes its
/// indicator negative; the event update clamps it onto the stop, removes
/// the outward velocity, reports the change and adds no kinetic energy.
#[test]
fn a_joint_stop_is_a_state_event_handled_by_the_event_update() {
    let api = Api::load();
    let fmu = both("me stop", "seed_finger", Controller::None);
    let model = fmu.package.model.clone();
    let n = model.nq();
    let s = model_exchange_session(&api, &fmu, &[]);
    let upper = model.coordinates()[1].limits.upper;
    let mut x = vec![0.0, upper + 1e-4, 0.3, 0.2, 0.1, 0.8, -0.2, 0.1];
    let _ = s.derivatives(0.1, &x);
    let mut z = vec![0.0; 2 * n];
    unsafe {
        assert_eq!((api.get_indicators)(s.c, z.as_mut_ptr(), z.len()), OK);
    }
    assert!(z[3] < 0.0, "the upper indicator of j2 crossed 0: {z:?}");
    let mut data = DynamicsData::new(&model);
    let m = crba(&model, &mut data, &x[..n]).unwrap().clone();
    let energy =
        |v: &[f64]| 0.5 * DVector::from_column_slice(v).dot(&(&m * DVector::from_column_slice(v)));
    let before = energy(&x[n..]);
    let mut info = unsafe { std::mem::zeroed::<Fmi2EventInfo>() };
    let (mut enter_event, mut terminate) = (1, 1);
    unsafe {
        assert_eq!(
            (api.completed_step)(s.c, 1, &mut enter_event, &mut terminate),
            OK
        );
        assert_eq!((enter_event, terminate), (0, 0));
        assert_eq!((api.enter_event_mode)(s.c), OK);
        assert_eq!((api.new_discrete_states)(s.c, &mut info), OK);
        assert_eq!(info.values_of_continuous_states_changed, 1);
        assert_eq!(
            (
                info.new_discrete_states_needed,
                info.terminate_simulation,
                info.next_event_time_defined
            ),
            (0, 0, 0)
        );
        assert_eq!((api.get_states)(s.c, x.as_mut_ptr(), 2 * n), OK);
    }
    assert_eq!(x[1], upper);
    assert!(x[n + 1] <= 0.0, "no velocity into the stop: {}", x[n + 1]);
    assert!(energy(&x[n..]) <= before + 1e-15);
    // On the stop and pushed outward, it is held: q̈ = 0 there.
    unsafe { assert_eq!((api.enter_continuous)(s.c), OK) };
    x[n + 1] = 0.0;
    let tau = fmu.vr("j2.tau");
    assert_eq!(s.set(&[tau], &[0.05]), OK);
    let dx = s.derivatives(0.1, &x);
    assert_eq!(dx[n + 1], 0.0);
}

/// Directional derivatives of the state derivatives against central
/// differences of fmi2GetDerivatives, for every state and input as known:
/// PD (closed form), computed torque with an external fingertip force and
/// no controller with force seeds (the controller's difference).
#[test]
fn directional_derivatives_match_central_differences_of_the_derivatives() {
    let api = Api::load();
    for (tag, controller, force) in [
        ("dd pd", Controller::Pd, 0.0),
        ("dd ct", Controller::ComputedTorque, 0.3),
        ("dd none", Controller::None, 0.2),
    ] {
        let fmu = both(tag, "seed_finger", controller);
        let table = hand_fmu::VariableTable::new(&fmu.package.model, &fmu.package.settings);
        let n = fmu.package.model.nq();
        let inputs: Vec<&hand_fmu::engine::Variable> = table
            .variables()
            .iter()
            .filter(|v| v.causality == hand_fmu::engine::Causality::Input)
            .collect();
        let mut start: Vec<(&str, f64)> = inputs
            .iter()
            .enumerate()
            .map(|(k, v)| (v.name.as_str(), 0.1 + 0.02 * k as f64))
            .collect();
        for entry in start.iter_mut() {
            if entry.0.contains(".f_") {
                entry.1 = if entry.0.contains("f_ext") {
                    force
                } else {
                    0.0
                };
            }
        }
        let s = model_exchange_session(&api, &fmu, &start);
        let x = vec![0.05, 0.2, 0.35, 0.1, 0.3, -0.2, 0.5, 0.1];
        let unknowns: Vec<u32> = table.derivatives().map(|v| v.value_reference).collect();
        let states: Vec<u32> = table.states().map(|v| v.value_reference).collect();
        let mut worst: f64 = 0.0;
        for (j, &known) in states
            .iter()
            .chain(inputs.iter().map(|v| &v.value_reference))
            .enumerate()
        {
            s.derivatives(0.0, &x);
            let dd = s.directional(&unknowns, &[known], &[1.0]);
            let fd: Vec<f64> = if j < 2 * n {
                let h = 1e-6 * (1.0 + x[j].abs());
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[j] += h;
                xm[j] -= h;
                let (p, m) = (s.derivatives(0.0, &xp), s.derivatives(0.0, &xm));
                p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
            } else {
                let base = start[j - 2 * n].1;
                let h = 1e-6 * (1.0 + base.abs());
                assert_eq!(s.set(&[known], &[base + h]), OK);
                let p = s.derivatives(0.0, &x);
                assert_eq!(s.set(&[known], &[base - h]), OK);
                let m = s.derivatives(0.0, &x);
                assert_eq!(s.set(&[known], &[base]), OK);
                p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
            };
            let scale = fd.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
            for (a, b) in dd.iter().zip(&fd) {
                worst = worst.max((a - b).abs() / scale);
            }
        }
        assert!(worst < 1e-6, "{tag}: worst relative error {worst:e}");
        // A seed on several knowns is the sum of their columns (to the
        // controller difference's rounding, ~1e-10 of τ over h).
        let two = s.directional(&unknowns, &[states[0], states[n]], &[1.0, 2.0]);
        let (a, b) = (
            s.directional(&unknowns, &[states[0]], &[1.0]),
            s.directional(&unknowns, &[states[n]], &[2.0]),
        );
        for k in 0..two.len() {
            assert!(
                (two[k] - a[k] - b[k]).abs() <= 1e-7 * (1.0 + two[k].abs()),
                "{tag}"
            );
        }
    }
}

/// With a coordinate held on its stop (j2 on its upper stop, moving and
/// pushed outward), the directional derivatives are those of the held
/// dynamics: its row of der(c.qd) is 0 and the others match central
/// differences of fmi2GetDerivatives for every known that keeps it held
/// (all but q₂ itself: lowering it frees the joint).
#[test]
fn directional_derivatives_hold_a_coordinate_on_its_stop() {
    let api = Api::load();
    let fmu = both("dd held", "seed_finger", Controller::None);
    let table = hand_fmu::VariableTable::new(&fmu.package.model, &fmu.package.settings);
    let n = fmu.package.model.nq();
    let upper = fmu.package.model.coordinates()[1].limits.upper;
    let torques: Vec<u32> = (1..=n).map(|j| fmu.vr(&format!("j{j}.tau"))).collect();
    let tau = [0.02, 0.5, -0.01, 0.03];
    let s = model_exchange_session(&api, &fmu, &[]);
    assert_eq!(s.set(&torques, &tau), OK);
    let x = vec![0.05, upper, 0.35, 0.1, 0.3, 0.5, -0.2, 0.1];
    assert_eq!(s.derivatives(0.0, &x)[n + 1], 0.0, "j2 is held");
    let unknowns: Vec<u32> = table.derivatives().map(|v| v.value_reference).collect();
    let states: Vec<u32> = table.states().map(|v| v.value_reference).collect();
    let mut worst: f64 = 0.0;
    for (j, &known) in states.iter().chain(&torques).enumerate() {
        if j == 1 {
            continue;
        }
        s.derivatives(0.0, &x);
        let dd = s.directional(&unknowns, &[known], &[1.0]);
        assert_eq!(dd[n + 1], 0.0, "known {j} moves the held joint");
        let h = 1e-6;
        let (p, m) = if j < 2 * n {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[j] += h;
            xm[j] -= h;
            (s.derivatives(0.0, &xp), s.derivatives(0.0, &xm))
        } else {
            let base = tau[j - 2 * n];
            assert_eq!(s.set(&[known], &[base + h]), OK);
            let p = s.derivatives(0.0, &x);
            assert_eq!(s.set(&[known], &[base - h]), OK);
            let m = s.derivatives(0.0, &x);
            assert_eq!(s.set(&[known], &[base]), OK);
            (p, m)
        };
        let fd: Vec<f64> = p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect();
        let scale = fd.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
        for (a, b) in dd.iter().zip(&fd) {
            worst = worst.max((a - b).abs() / scale);
        }
    }
    assert!(worst < 1e-6, "worst relative error {worst:e}");
}

/// Wrong lengths, unknown value references, non-knowns and calls in the
/// wrong mode or of the other interface: fmi2Error with a message naming
/// the problem, and nothing crashes.
#[test]
fn bad_model_exchange_calls_are_errors_with_reasons() {
    let api = Api::load();
    let fmu = both("me bad", "seed_finger", Controller::Pd);
    let s = model_exchange_session(&api, &fmu, &[]);
    let mut x = [0.0; 8];
    let der = fmu.vr("der(j1.qd)");
    let mut out = [0.0; 1];
    unsafe {
        assert_eq!((api.set_states)(s.c, x.as_ptr(), 7), ERROR);
        assert!(s
            .last_error()
            .contains("nx has 7 continuous states, expected 8"));
    }
    let s = model_exchange_session(&api, &fmu, &[]);
    unsafe {
        assert_eq!((api.get_derivatives)(s.c, x.as_mut_ptr(), 9), ERROR);
        assert!(
            s.last_error()
                .contains("nx has 9 state derivatives, expected 8"),
            "{:?}",
            s.log()
        );
    }
    let cases: [(&[u32], &[u32], &str); 3] = [
        (&[9999], &[0], "unknown value reference 9999"),
        (
            &[der],
            &[fmu.vr("finger.tip_x")],
            "not a continuous state or an input",
        ),
        (
            &[fmu.vr("j1.q")],
            &[fmu.vr("j1.q")],
            "not a state derivative",
        ),
    ];
    for (unknowns, knowns, expected) in cases {
        let s = model_exchange_session(&api, &fmu, &[]);
        let status = unsafe {
            (api.directional)(
                s.c,
                unknowns.as_ptr(),
                1,
                knowns.as_ptr(),
                1,
                [1.0].as_ptr(),
                out.as_mut_ptr(),
            )
        };
        assert_eq!(status, ERROR);
        assert!(s.last_error().contains(expected), "{:?}", s.log());
    }
    let s = model_exchange_session(&api, &fmu, &[]);
    unsafe {
        let mut info = std::mem::zeroed::<Fmi2EventInfo>();
        assert_eq!((api.new_discrete_states)(s.c, &mut info), ERROR);
        assert!(s
            .last_error()
            .contains("not allowed in mode ContinuousTimeMode"));
    }
    let s = model_exchange_session(&api, &fmu, &[]);
    assert_eq!(s.step(0.0, 1e-3), ERROR);
    assert!(s.last_error().contains("DoStep is not allowed"));
    // Before initialization, and on a co-simulation instance.
    let early = Session::try_new(&api, &fmu, &fmi2_guid(&fmu.package), 0);
    unsafe {
        assert_eq!((api.get_derivatives)(early.c, x.as_mut_ptr(), 8), ERROR);
        assert!(early
            .last_error()
            .contains("not allowed in mode Instantiated"));
    }
    let cs = Session::new(&api, &fmu);
    cs.start(None);
    unsafe {
        assert_eq!((api.get_derivatives)(cs.c, x.as_mut_ptr(), 8), ERROR);
        assert!(cs.last_error().contains("co-simulation instance"));
        assert_eq!((api.set_time)(std::ptr::null_mut(), 0.0), ERROR);
    }
    // A co-simulation-only package refuses model exchange.
    let cs_only = Unpacked::new("me refused", "seed_finger", Controller::Pd);
    let refused = Session::try_new(&api, &cs_only, &fmi2_guid(&cs_only.package), 0);
    assert!(refused.c.is_null());
    assert!(refused
        .log()
        .last()
        .unwrap()
        .3
        .contains("built for CoSimulation"));
}
