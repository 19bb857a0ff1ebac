//! The engine's per-step calls (SetReal of inputs, DoStep, GetReal of every
//! variable, GetFMUstate into an existing state) allocate nothing once the
//! instance is initialised.

use dexhand_tests::allocation_count as allocations;
use hand_fmu::engine::Causality;
use hand_fmu::{Controller, Instance, Package, Settings};

#[test]
fn stepping_and_reading_allocate_nothing() {
    for (name, controller) in [
        ("seed_hand", Controller::Pd),
        ("seed_finger_coupled", Controller::None),
        ("seed_hand", Controller::ComputedTorque),
    ] {
        let model = hand_kinematics::builtin::by_name(name).unwrap();
        let settings = Settings::for_controller(controller);
        let mut fmu = Instance::new(Package::new(model, settings).unwrap()).unwrap();
        fmu.enter_initialization_mode().unwrap();
        fmu.exit_initialization_mode().unwrap();
        // Every input, fingertip forces included (the Jacobian path runs).
        let inputs: Vec<u32> = fmu
            .table()
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.value_reference)
            .collect();
        let values: Vec<f64> = (0..inputs.len())
            .map(|i| 0.01 * (1 + i % 3) as f64)
            .collect();
        let all: Vec<u32> = (0..fmu.table().len() as u32).collect();
        let mut out = vec![0.0; all.len()];
        let mut saved = fmu.save_state();
        let before = allocations();
        for k in 0..20 {
            fmu.set_real(&inputs, &values).unwrap();
            fmu.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            fmu.get_real(&all, &mut out).unwrap();
            fmu.save_state_into(&mut saved);
        }
        let count = allocations() - before;
        assert_eq!(count, 0, "{name}: {count} allocations");
        assert!(out.iter().all(|v| v.is_finite()));
        assert!((fmu.time() - 0.02).abs() < 1e-12);
        // The counter sees allocations: a fresh state copy allocates.
        let before = allocations();
        let copy = fmu.save_state();
        assert!(allocations() > before);
        assert_eq!(saved, copy);
    }
}
