//! The engine's per-step calls (SetReal of inputs, DoStep, GetReal of every
//! variable, GetFMUstate into an existing state) allocate nothing once the
//! instance is initialised; nor do model exchange's (SetTime,
//! SetContinuousStates, GetDerivatives, GetEventIndicators, the event
//! update, directional derivatives by the closed form and by the
//! controller's difference).

use dexhand_tests::allocation_count as allocations;
use hand_fmu::engine::Causality;
use hand_fmu::{Controller, Instance, Interface, Package, Settings};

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

#[test]
fn model_exchange_calls_allocate_nothing() {
    for (name, controller) in [
        ("seed_hand", Controller::Pd),
        ("seed_finger_coupled", Controller::None),
        ("seed_hand", Controller::ComputedTorque),
    ] {
        let model = hand_kinematics::builtin::by_name(name).unwrap();
        let mut settings = Settings::for_controller(controller);
        settings.interface = Interface::ModelExchange;
        let mut fmu = Instance::new_model_exchange(Package::new(model, settings).unwrap()).unwrap();
        fmu.enter_initialization_mode().unwrap();
        fmu.exit_initialization_mode().unwrap();
        fmu.update_discrete_states().unwrap();
        fmu.enter_continuous_time_mode().unwrap();
        let table = fmu.table().clone();
        let inputs: Vec<u32> = table
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.value_reference)
            .collect();
        let states: Vec<u32> = table.states().map(|v| v.value_reference).collect();
        let derivatives: Vec<u32> = table.derivatives().map(|v| v.value_reference).collect();
        let mut knowns = states.clone();
        knowns.extend(&inputs);
        let seed: Vec<f64> = (0..knowns.len()).map(|k| 0.1 + 0.01 * k as f64).collect();
        let nx = fmu.number_of_continuous_states();
        let mut x = vec![0.0; nx];
        fmu.continuous_states(&mut x).unwrap();
        let (mut dx, mut z) = (vec![0.0; nx], vec![0.0; fmu.number_of_event_indicators()]);
        let mut sensitivity = vec![0.0; derivatives.len()];
        // The closed form (no force), then the difference (every input set).
        let values: Vec<f64> = (0..inputs.len())
            .map(|i| 0.01 * (1 + i % 3) as f64)
            .collect();
        for with_forces in [false, true] {
            if with_forces {
                fmu.set_real(&inputs, &values).unwrap();
            }
            let before = allocations();
            for k in 0..10 {
                let t = k as f64 * 1e-3;
                fmu.set_time(t).unwrap();
                x[nx / 2] = 0.01 * k as f64;
                fmu.set_continuous_states(&x).unwrap();
                fmu.derivatives(&mut dx).unwrap();
                fmu.event_indicators(&mut z).unwrap();
                fmu.directional_derivative(&derivatives, &knowns, &seed, &mut sensitivity)
                    .unwrap();
                fmu.enter_event_mode().unwrap();
                fmu.update_discrete_states().unwrap();
                fmu.enter_continuous_time_mode().unwrap();
            }
            let count = allocations() - before;
            assert_eq!(count, 0, "{name} {controller:?}: {count} allocations");
            assert!(dx.iter().chain(&sensitivity).all(|v| v.is_finite()));
            assert!(sensitivity.iter().any(|v| *v != 0.0));
        }
    }
}
