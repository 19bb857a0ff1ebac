//! Communication steps per second through the C ABI: `fmi2DoStep` of the
//! 20-joint seed hand (PD controller) at h = 1 ms (one step of the default
//! implicit integrator), called through libloading as an importer would;
//! and the same step on the engine directly (the ABI overhead is the
//! difference). Model exchange on the engine: one GetDerivatives (the
//! derivative an importer's integrator evaluates per stage) and one
//! directional derivative of the 40 state derivatives along one state.

use std::ffi::{c_char, c_int, c_void, CString};

use criterion::{criterion_group, criterion_main, Criterion};
use hand_fmu::fmi2::Fmi2CallbackFunctions;
use hand_fmu::model_description::fmi2_guid;
use hand_fmu::{Controller, Instance, Interface, Package, Settings};

fn package() -> Package {
    let mut settings = Settings::default();
    settings.controller = Controller::Pd;
    Package::new(hand_kinematics::builtin::seed_hand().unwrap(), settings).unwrap()
}

fn bench(c: &mut Criterion) {
    let package = package();
    // The cdylib this cargo invocation built, beside the bench executable.
    let exe = std::env::current_exe().unwrap();
    let lib_path = exe.parent().unwrap().join("libhand_fmu.so");
    let lib = unsafe { libloading::Library::new(&lib_path).unwrap() };
    let dir = std::env::temp_dir().join(format!("dexhand-bench-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("resources")).unwrap();
    std::fs::write(dir.join("resources/model.json"), package.to_json().unwrap()).unwrap();
    let uri = CString::new(format!("file://{}", dir.join("resources").display())).unwrap();
    type Inst = unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const Fmi2CallbackFunctions,
        c_int,
        c_int,
    ) -> *mut c_void;
    type Plain = unsafe extern "C" fn(*mut c_void) -> c_int;
    type Step = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;
    unsafe {
        let instantiate = *lib.get::<Inst>(b"fmi2Instantiate\0").unwrap();
        let enter = *lib.get::<Plain>(b"fmi2EnterInitializationMode\0").unwrap();
        let exit = *lib.get::<Plain>(b"fmi2ExitInitializationMode\0").unwrap();
        let do_step = *lib.get::<Step>(b"fmi2DoStep\0").unwrap();
        let free = *lib
            .get::<unsafe extern "C" fn(*mut c_void)>(b"fmi2FreeInstance\0")
            .unwrap();
        let callbacks = Fmi2CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        };
        let name = CString::new("bench").unwrap();
        let guid = CString::new(fmi2_guid(&package)).unwrap();
        let fmu = instantiate(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            uri.as_ptr(),
            &callbacks,
            0,
            0,
        );
        assert!(!fmu.is_null());
        assert_eq!(enter(fmu), 0);
        assert_eq!(exit(fmu), 0);
        let mut t = 0.0;
        c.bench_function("fmi2DoStep seed_hand pd h=1ms (one implicit step)", |b| {
            b.iter(|| {
                assert_eq!(do_step(fmu, t, 1e-3, 1), 0);
                t += 1e-3;
            })
        });
        free(fmu);
    }
    let mut engine = Instance::new(package).unwrap();
    engine.enter_initialization_mode().unwrap();
    engine.exit_initialization_mode().unwrap();
    let mut t = 0.0;
    c.bench_function("Instance::do_step seed_hand pd h=1ms", |b| {
        b.iter(|| {
            engine.do_step(t, 1e-3).unwrap();
            t += 1e-3;
        })
    });
    let mut me_package = engine.package().clone();
    me_package.settings.interface = Interface::ModelExchange;
    let mut me = Instance::new_model_exchange(me_package).unwrap();
    me.enter_initialization_mode().unwrap();
    me.exit_initialization_mode().unwrap();
    me.update_discrete_states().unwrap();
    me.enter_continuous_time_mode().unwrap();
    let nx = me.number_of_continuous_states();
    let mut x = vec![0.0; nx];
    me.continuous_states(&mut x).unwrap();
    x[nx / 2..].iter_mut().for_each(|v| *v = 0.1);
    me.set_continuous_states(&x).unwrap();
    let mut dx = vec![0.0; nx];
    c.bench_function("Instance::derivatives seed_hand pd (model exchange)", |b| {
        b.iter(|| me.derivatives(&mut dx).unwrap())
    });
    let unknowns: Vec<u32> = me
        .table()
        .derivatives()
        .map(|v| v.value_reference)
        .collect();
    let known = [me.table().states().next().unwrap().value_reference];
    let mut sensitivity = vec![0.0; unknowns.len()];
    c.bench_function(
        "Instance::directional_derivative seed_hand pd, 40 derivatives along one state",
        |b| {
            b.iter(|| {
                me.directional_derivative(&unknowns, &known, &[1.0], &mut sensitivity)
                    .unwrap()
            })
        },
    );
    let _ = std::fs::remove_dir_all(dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
