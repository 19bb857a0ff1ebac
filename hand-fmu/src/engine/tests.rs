//! Unit tests of the engine: table, state machine, checks, stepping
//! against the Rust `Simulator`, FMU state and reset.

use hand_dynamics::{IntegratorKind, Simulator};
use hand_kinematics::builtin;

use crate::engine::{Causality, FmuState, Instance, Mode, Quantity, Variability};
use crate::error::FmuError;
use crate::settings::{Controller, Package, Settings};

fn instance(controller: Controller) -> Instance {
    let model = builtin::seed_finger().unwrap();
    Instance::new(Package::new(model, Settings::for_controller(controller)).unwrap()).unwrap()
}

fn vr(fmu: &Instance, name: &str) -> u32 {
    fmu.table().by_name(name).unwrap().value_reference
}

fn get(fmu: &mut Instance, name: &str) -> f64 {
    let r = vr(fmu, name);
    let mut out = [0.0];
    fmu.get_real(&[r], &mut out).unwrap();
    out[0]
}

fn started(controller: Controller) -> Instance {
    let mut fmu = instance(controller);
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    fmu
}

#[test]
fn table_lists_every_quantity_with_units_and_sequential_references() {
    let fmu = instance(Controller::None);
    let t = fmu.table();
    // 4 coordinates × (tau, q, qd, tau_applied, tau_ext, damping, q0)
    // + 3 f_ext + 3 tip + T + g + step + time.
    assert_eq!(t.len(), 4 * 7 + 3 + 3 + 4);
    for (k, v) in t.variables().iter().enumerate() {
        assert_eq!(v.value_reference as usize, k);
        assert_eq!(
            v.start.is_none(),
            matches!(v.causality, Causality::Output | Causality::Independent),
            "{}",
            v.name
        );
    }
    let mut names: Vec<_> = t.variables().iter().map(|v| v.name.clone()).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), t.len());
    let tau = t.by_name("j1.tau").unwrap();
    assert_eq!((tau.causality, tau.unit), (Causality::Input, "N.m"));
    assert_eq!(t.by_name("j3.qd").unwrap().unit, "rad/s");
    assert_eq!(t.by_name("finger.tip_z").unwrap().unit, "m");
    assert_eq!(t.by_name("kinetic_energy").unwrap().unit, "J");
    assert_eq!(t.by_name("gravity_z").unwrap().start, Some(-9.81));
    assert!(t.by_name("kp").is_none());
    let pd = instance(Controller::Pd);
    let q_ref = pd.table().by_name("j2.q_ref").unwrap();
    assert_eq!((q_ref.causality, q_ref.unit), (Causality::Input, "rad"));
    let kp = pd.table().by_name("kp").unwrap();
    assert_eq!(kp.variability, Variability::Tunable);
    assert!(pd.table().by_name("j1.tau").is_none());
    let f_ext = t.by_name("finger.f_ext_y").unwrap();
    assert_eq!(
        (f_ext.causality, f_ext.unit, f_ext.start),
        (Causality::Input, "N", Some(0.0))
    );
    assert!(
        t.by_name("finger.f_ref_x").is_none(),
        "no force set-point without a controller"
    );
    assert_eq!(pd.table().by_name("finger.f_ref_x").unwrap().unit, "N");
    assert_eq!(pd.table().len(), t.len() + 3 + 2, "f_ref and the gains");
    assert_eq!(
        t.by_name("j4.tau_ext").unwrap().causality,
        Causality::Output
    );
    // Computed torque: q_ref, qd_ref, qdd_ref, gains in 1/s2 and 1/s.
    let ct = instance(Controller::ComputedTorque);
    let ct = ct.table();
    assert_eq!(ct.len(), pd.table().len() + 2 * 4);
    for (name, unit) in [
        ("j1.q_ref", "rad"),
        ("j1.qd_ref", "rad/s"),
        ("j4.qdd_ref", "rad/s2"),
        ("finger.f_ref_z", "N"),
    ] {
        let v = ct.by_name(name).unwrap();
        assert_eq!(
            (v.causality, v.variability, v.unit),
            (Causality::Input, Variability::Continuous, unit),
            "{name}"
        );
    }
    assert_eq!(ct.by_name("j1.qd_ref").unwrap().start, Some(0.0));
    assert_eq!(
        (
            ct.by_name("kp").unwrap().unit,
            ct.by_name("kp").unwrap().start
        ),
        ("1/s2", Some(400.0))
    );
    assert_eq!(ct.by_name("kd").unwrap().unit, "1/s");
    // Inputs come first (value references 0 …).
    let inputs = ct
        .variables()
        .iter()
        .take_while(|v| v.causality == Causality::Input)
        .count();
    assert_eq!(
        inputs,
        ct.variables()
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .count()
    );
}

#[test]
fn wrong_call_order_is_an_error_and_enters_error_mode() {
    let mut fmu = instance(Controller::None);
    let err = fmu.do_step(0.0, 1e-3).unwrap_err();
    assert!(
        matches!(
            err,
            FmuError::CallOrder {
                function: "DoStep",
                ..
            }
        ),
        "{err}"
    );
    assert_eq!(fmu.mode(), Mode::Error);
    fmu.reset();
    assert_eq!(fmu.mode(), Mode::Instantiated);
    assert!(
        fmu.get_real(&[0], &mut [0.0]).is_err(),
        "GetReal before initialization"
    );
    fmu.reset();
    assert!(fmu.exit_initialization_mode().is_err());
    fmu.reset();
    let mut fmu = started(Controller::None);
    assert!(fmu.enter_initialization_mode().is_err());
    let mut fmu = started(Controller::None);
    fmu.terminate().unwrap();
    assert_eq!(fmu.mode(), Mode::Terminated);
    assert!(
        get(&mut fmu, "j1.q").is_finite(),
        "getters work after Terminate"
    );
    assert!(fmu.do_step(0.0, 1e-3).is_err());
}

#[test]
fn bad_values_are_rejected_with_the_variable_named() {
    let mut fmu = started(Controller::None);
    let tau = vr(&fmu, "j2.tau");
    let err = fmu.set_real(&[tau], &[f64::NAN]).unwrap_err();
    assert!(
        err.to_string().contains("j2.tau") && err.to_string().contains("NaN"),
        "{err}"
    );
    assert_eq!(fmu.mode(), Mode::Error);

    let mut fmu = started(Controller::None);
    let q = vr(&fmu, "j2.q");
    assert!(fmu
        .set_real(&[q], &[0.1])
        .unwrap_err()
        .to_string()
        .contains("j2.q"));
    let mut fmu = started(Controller::None);
    let g = vr(&fmu, "gravity_z");
    assert!(
        fmu.set_real(&[g], &[0.0]).is_err(),
        "fixed parameter in step mode"
    );
    let mut fmu = instance(Controller::None);
    assert!(matches!(
        fmu.set_real(&[999], &[0.0]),
        Err(FmuError::UnknownValueReference(999))
    ));
    let mut fmu = instance(Controller::None);
    let q0 = vr(&fmu, "j2.q0");
    assert!(fmu
        .set_real(&[q0], &[100.0])
        .unwrap_err()
        .to_string()
        .contains("limits"));
    let mut fmu = instance(Controller::Pd);
    let kp = vr(&fmu, "kp");
    assert!(fmu.set_real(&[kp], &[-1.0]).is_err());
    // Atomic: a bad value anywhere sets nothing.
    let mut fmu = started(Controller::None);
    let (t1, t2) = (vr(&fmu, "j1.tau"), vr(&fmu, "j2.tau"));
    assert!(fmu.set_real(&[t1, t2], &[1.0, f64::INFINITY]).is_err());
    assert_eq!(fmu.save_state().inputs[0], 0.0);
}

#[test]
fn do_step_rejects_wrong_time_bad_step_and_passing_the_stop_time() {
    let mut fmu = started(Controller::None);
    fmu.do_step(0.0, 1e-3).unwrap();
    let err = fmu.do_step(0.5, 1e-3).unwrap_err();
    assert!(
        err.to_string().contains("differs from the FMU time"),
        "{err}"
    );
    assert_eq!(fmu.mode(), Mode::Error);
    for h in [0.0, -1e-3, f64::NAN] {
        let mut fmu = started(Controller::None);
        assert!(fmu.do_step(0.0, h).is_err(), "h = {h}");
    }
    let mut fmu = instance(Controller::None);
    fmu.setup_experiment(0.0, Some(0.01)).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    fmu.do_step(0.0, 0.01).unwrap();
    let err = fmu.do_step(0.01, 1e-3).unwrap_err();
    assert!(err.to_string().contains("stop time"), "{err}");
}

/// A started seed-finger instance with `controller`, `integrator` and the
/// internal `step`.
fn started_with(controller: Controller, integrator: IntegratorKind, step: f64) -> Instance {
    let model = builtin::seed_finger().unwrap();
    let settings = Settings {
        integrator,
        step,
        ..Settings::for_controller(controller)
    };
    let mut fmu = Instance::new(Package::new(model, settings).unwrap()).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    fmu
}

/// Plumbing: the FMU's sub-steps are the Rust `Simulator`'s steps with the
/// same law, bit for bit, for RK4 and for the implicit step (which is given
/// the PD gains as its linear feedback in both).
#[test]
fn pd_steps_equal_the_rust_simulator_bit_for_bit() {
    for (integrator, step) in [
        (IntegratorKind::Rk4, 1e-4),
        (IntegratorKind::ImplicitVelocity, 1e-3),
    ] {
        let mut fmu = started_with(Controller::Pd, integrator, step);
        let model = fmu.model().clone();
        let refs = [0.2, 0.5, 0.4, 0.3];
        let vrs: Vec<u32> = model
            .coordinates()
            .iter()
            .map(|c| vr(&fmu, &format!("{}.q_ref", c.name)))
            .collect();
        fmu.set_real(&vrs, &refs).unwrap();
        let n = model.nq();
        let (kp, kd) = (
            Settings::default().kp.per_coordinate(n),
            Settings::default().kd.per_coordinate(n),
        );
        let mut sim = Simulator::new(model.clone(), integrator, step).unwrap();
        if integrator == IntegratorKind::ImplicitVelocity {
            sim.set_linear_feedback(&kp, &kd).unwrap();
        }
        let q0 = crate::engine::start_posture(&model);
        sim.set_state(&q0, &vec![0.0; n]).unwrap();
        let traj = sim
            .run(50.0 * step, |_t, q, qd, tau| {
                for i in 0..q.len() {
                    tau[i] = kp[i] * (refs[i] - q[i]) - kd[i] * qd[i];
                }
            })
            .unwrap();
        for k in 1..traj.len() {
            fmu.do_step((k - 1) as f64 * step, step).unwrap();
            let state = fmu.save_state();
            assert_eq!(state.q, traj.q[k], "{integrator:?} sample {k}");
            assert_eq!(state.qd, traj.qd[k], "{integrator:?} sample {k}");
        }
        // Outputs at the final state.
        let kinetic = get(&mut fmu, "kinetic_energy");
        assert_eq!(kinetic, *traj.kinetic.last().unwrap());
        let applied = get(&mut fmu, "j3.tau_applied");
        assert_eq!(applied, traj.tau.last().unwrap()[2]);
    }
}

#[test]
fn a_long_step_equals_its_sub_steps() {
    for integrator in [IntegratorKind::Rk4, IntegratorKind::ImplicitVelocity] {
        let mut one = started_with(Controller::None, integrator, 1e-4);
        let mut many = started_with(Controller::None, integrator, 1e-4);
        let tau = vr(&one, "j1.tau");
        one.set_real(&[tau], &[0.01]).unwrap();
        many.set_real(&[tau], &[0.01]).unwrap();
        one.do_step(0.0, 1e-3).unwrap();
        for k in 0..10 {
            many.do_step(k as f64 * 1e-4, 1e-4).unwrap();
        }
        let (a, b) = (one.save_state(), many.save_state());
        for i in 0..4 {
            assert!(
                (a.q[i] - b.q[i]).abs() < 1e-12,
                "{integrator:?} {i}: {} vs {}",
                a.q[i],
                b.q[i]
            );
            assert!((a.qd[i] - b.qd[i]).abs() < 1e-10);
        }
        assert!((one.time() - 1e-3).abs() < 1e-15);
        assert!(a.q != Instance::new(one.package().clone()).unwrap().save_state().q);
    }
}

#[test]
fn outputs_are_the_forward_kinematics_and_energy_of_the_state() {
    let mut fmu = started(Controller::None);
    let tau = vr(&fmu, "j2.tau");
    fmu.set_real(&[tau], &[0.05]).unwrap();
    for k in 0..20 {
        fmu.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let s = fmu.save_state();
    let model = fmu.model().clone();
    let mut data = hand_kinematics::Data::new(&model);
    hand_kinematics::forward_kinematics(&model, &mut data, &s.q).unwrap();
    let tip = data.frame_poses[model.fingers()[0].tip_frame]
        .translation
        .vector;
    assert_eq!(get(&mut fmu, "finger.tip_x"), tip.x);
    assert_eq!(get(&mut fmu, "finger.tip_y"), tip.y);
    assert_eq!(get(&mut fmu, "finger.tip_z"), tip.z);
    let mut dd = hand_dynamics::DynamicsData::new(&model);
    let t = hand_dynamics::kinetic_energy(&model, &mut dd, &s.q, &s.qd).unwrap();
    assert!(t > 0.0);
    assert_eq!(get(&mut fmu, "kinetic_energy"), t);
    assert_eq!(get(&mut fmu, "j2.qd"), s.qd[1]);
}

#[test]
fn zero_gravity_and_damping_parameters_reach_the_dynamics() {
    let mut fmu = instance(Controller::None);
    let g = vr(&fmu, "gravity_z");
    fmu.set_real(&[g], &[0.0]).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    assert_eq!(fmu.model().gravity().z, 0.0);
    let q0 = fmu.save_state().q;
    fmu.do_step(0.0, 0.05).unwrap();
    assert_eq!(fmu.save_state().q, q0, "no gravity, no torque: at rest");
    // Damping slows a torque-driven joint.
    let run = |damping: f64| {
        let mut fmu = instance(Controller::None);
        let (d, tau) = (vr(&fmu, "j1.damping"), vr(&fmu, "j1.tau"));
        fmu.set_real(&[d, g], &[damping, 0.0]).unwrap();
        fmu.enter_initialization_mode().unwrap();
        fmu.exit_initialization_mode().unwrap();
        fmu.set_real(&[tau], &[1e-3]).unwrap();
        fmu.do_step(0.0, 0.01).unwrap();
        fmu.save_state().qd[0]
    };
    let (free, damped) = (run(0.0), run(0.01));
    assert!(
        free > 0.0 && damped > 0.0 && damped < free,
        "{free} {damped}"
    );
}

#[test]
fn saved_states_restore_bit_for_bit_and_serialize_round_trip() {
    let mut fmu = started(Controller::Pd);
    let r = vr(&fmu, "j2.q_ref");
    fmu.set_real(&[r], &[0.9]).unwrap();
    let forces = [vr(&fmu, "finger.f_ext_x"), vr(&fmu, "finger.f_ref_z")];
    fmu.set_real(&forces, &[0.05, -0.02]).unwrap();
    for k in 0..5 {
        fmu.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let saved = fmu.save_state();
    let id = fmu.identity();
    let bytes = saved.serialize();
    assert_eq!(bytes.len(), FmuState::serialized_len(4, 1));
    assert_eq!(FmuState::deserialize(&bytes, id, 4, 1).unwrap(), saved);
    assert!(FmuState::deserialize(&bytes, id, 3, 1).is_err());
    assert!(FmuState::deserialize(&bytes, id, 4, 2).is_err());
    assert_eq!((saved.f_ext[0], saved.f_ref[2]), (0.05, -0.02));
    assert!(FmuState::deserialize(&bytes[1..], id, 4, 1).is_err());
    let run = |fmu: &mut Instance| {
        for k in 5..15 {
            fmu.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        fmu.save_state()
    };
    let first = run(&mut fmu);
    fmu.terminate().unwrap();
    let restored = FmuState::deserialize(&bytes, id, 4, 1).unwrap();
    fmu.restore_state(&restored).unwrap();
    assert_eq!(fmu.mode(), Mode::StepMode);
    assert_eq!(fmu.time(), saved.time);
    let second = run(&mut fmu);
    assert_eq!(first.serialize(), second.serialize());
    // Corrupt values are refused, and the instance keeps its state.
    let mut corrupt = saved.clone();
    corrupt.step = 0.0;
    assert!(fmu.restore_state(&corrupt).is_err());
    corrupt = saved.clone();
    corrupt.qd[2] = f64::NAN;
    let corrupt_bytes = corrupt.serialize();
    let mut fresh = started(Controller::Pd);
    let before = fresh.save_state();
    let decoded = FmuState::deserialize(&corrupt_bytes, id, 4, 1).unwrap();
    assert!(fresh.restore_state(&decoded).is_err());
    assert_eq!(fresh.save_state().q, before.q);
    // A state of another model is refused.
    let mut hand =
        Instance::new(Package::new(builtin::seed_hand().unwrap(), Settings::default()).unwrap())
            .unwrap();
    assert!(hand.restore_state(&saved).is_err());
}

/// The seed finger's PD and computed-torque FMUs have states of the same
/// sizes; one refuses the other's, saved or serialized, naming why, and
/// another instance of the same package takes it.
#[test]
fn a_state_saved_by_another_fmu_of_the_same_sizes_is_refused() {
    let pd = started(Controller::Pd);
    let mut ct = started(Controller::ComputedTorque);
    assert_ne!(pd.identity(), ct.identity());
    let saved = pd.save_state();
    let before = ct.save_state();
    let error = ct.restore_state(&saved).unwrap_err().to_string();
    assert!(error.contains("another FMU"), "{error}");
    // An error status leaves the instance in the error state, its values kept.
    assert_eq!(ct.mode(), Mode::Error);
    assert_eq!(
        (ct.save_state().q, ct.save_state().kp),
        (before.q, before.kp)
    );
    let bytes = saved.serialize();
    let error = FmuState::deserialize(&bytes, ct.identity(), 4, 1)
        .unwrap_err()
        .to_string();
    assert!(error.contains("saved by another FMU"), "{error}");
    let mut twin = started(Controller::Pd);
    assert_eq!(twin.identity(), pd.identity());
    let decoded = FmuState::deserialize(&bytes, twin.identity(), 4, 1).unwrap();
    twin.restore_state(&decoded).unwrap();
    assert_eq!(twin.save_state(), pd.save_state());
}

#[test]
fn reset_returns_to_the_start_values() {
    let mut fmu = instance(Controller::None);
    let fresh = fmu.save_state();
    let g = vr(&fmu, "gravity_z");
    fmu.set_real(&[g], &[-1.0]).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    fmu.do_step(0.0, 0.01).unwrap();
    fmu.reset();
    assert_eq!(fmu.save_state(), fresh);
    assert_eq!(fmu.model(), &fmu.package().model);
    assert_eq!(fmu.table().variables()[0].quantity, Quantity::Torque(0));
}

/// The damping parameters reach the implicit step: with b = 0.5 N·m·s/rad
/// on every joint set before initialisation, the FMU steps as the Rust
/// `Simulator` on the model with that damping, bit for bit (the damping is
/// read from the model at every step, not frozen when the instance is
/// built).
#[test]
fn damping_parameters_reach_the_implicit_step() {
    let model = builtin::seed_finger().unwrap();
    let mut fmu = Instance::new(Package::new(model.clone(), Settings::default()).unwrap()).unwrap();
    let names: Vec<String> = model
        .coordinates()
        .iter()
        .map(|c| format!("{}.damping", c.name))
        .collect();
    let vrs: Vec<u32> = names.iter().map(|n| vr(&fmu, n)).collect();
    fmu.set_real(&vrs, &vec![0.5; vrs.len()]).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    let mut damped = model.clone();
    for c in model.coordinates() {
        let mut dynamics = damped.joints()[c.joint].dynamics;
        dynamics.damping = 0.5;
        damped.set_joint_dynamics(c.joint, dynamics).unwrap();
    }
    let mut sim = Simulator::new(damped, IntegratorKind::ImplicitVelocity, 1e-3).unwrap();
    let q0 = crate::engine::start_posture(&model);
    sim.set_state(&q0, &vec![0.0; q0.len()]).unwrap();
    let traj = sim.run(0.02, |_t, _q, _qd, tau| tau.fill(0.0)).unwrap();
    let undamped = {
        let mut free = started(Controller::None);
        for k in 0..20 {
            free.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        free.save_state().qd
    };
    for k in 0..20 {
        fmu.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let state = fmu.save_state();
    assert_eq!(state.q, *traj.q.last().unwrap());
    assert_eq!(state.qd, *traj.qd.last().unwrap());
    assert_ne!(state.qd, undamped, "the damping changed the motion");
}

/// The model-derived PD gains are one tunable `c.kp` and `c.kd` per
/// coordinate, started at `hand_control::model_pd_gains`; setting one moves
/// that coordinate's gain only and survives a saved state; a package whose
/// per-coordinate gains have the wrong length is refused naming the gain.
#[test]
fn per_coordinate_gains_are_one_parameter_each() {
    let model = builtin::seed_finger().unwrap();
    let design = hand_control::GainDesign::default();
    let (settings, derived) = Settings::for_model(
        &model,
        Controller::Pd,
        IntegratorKind::ImplicitVelocity,
        design,
    )
    .unwrap();
    let derived = derived.unwrap();
    let mut fmu = Instance::new(Package::new(model.clone(), settings.clone()).unwrap()).unwrap();
    fmu.enter_initialization_mode().unwrap();
    assert!(fmu.table().by_name("kp").is_none());
    for (i, c) in model.coordinates().iter().enumerate() {
        let v = fmu.table().by_name(&format!("{}.kp", c.name)).unwrap();
        assert_eq!(v.variability, Variability::Tunable);
        assert_eq!(v.start, Some(derived.kp[i]));
        assert_eq!(get(&mut fmu, &format!("{}.kd", c.name)), derived.kd[i]);
    }
    let j2 = vr(&fmu, "j2.kp");
    fmu.set_real(&[j2], &[0.5]).unwrap();
    let saved = fmu.save_state();
    assert_eq!(saved.kp[1], 0.5);
    assert_eq!(saved.kp[0], derived.kp[0]);
    let bytes = saved.serialize();
    let back = FmuState::deserialize(&bytes, saved.fmu, 4, 1).unwrap();
    assert_eq!(back.kp, saved.kp);
    assert_eq!(back.kd, saved.kd);
    let mut short = settings;
    short.kp = crate::Gains::PerCoordinate(vec![1.0; 3]);
    let err = Package::new(model, short).unwrap_err().to_string();
    assert!(err.contains("settings.kp"), "{err}");
}

fn model_exchange(controller: Controller) -> Instance {
    let mut settings = Settings::for_controller(controller);
    settings.interface = crate::Interface::ModelExchange;
    let model = builtin::seed_finger().unwrap();
    let mut fmu = Instance::new_model_exchange(Package::new(model, settings).unwrap()).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    assert_eq!(fmu.mode(), Mode::EventMode);
    fmu
}

/// Model exchange's modes: inputs settable in both running modes, tunable
/// parameters only in event mode; a saved state restores x and the mode,
/// and a co-simulation state is refused naming its mode.
#[test]
fn model_exchange_modes_parameters_and_fmu_states() {
    let mut fmu = model_exchange(Controller::Pd);
    let (q_ref, kp) = (vr(&fmu, "j2.q_ref"), vr(&fmu, "kp"));
    fmu.set_real(&[kp], &[0.5]).unwrap();
    fmu.enter_continuous_time_mode().unwrap();
    fmu.set_real(&[q_ref], &[0.3]).unwrap();
    let err = fmu.set_real(&[kp], &[0.6]).unwrap_err().to_string();
    assert!(
        err.contains("kp") && err.contains("ContinuousTimeMode"),
        "{err}"
    );
    let mut fmu = model_exchange(Controller::Pd);
    fmu.update_discrete_states().unwrap();
    fmu.enter_continuous_time_mode().unwrap();
    let x: Vec<f64> = (0..8).map(|k| 0.01 * k as f64).collect();
    fmu.set_continuous_states(&x).unwrap();
    let saved = fmu.save_state();
    fmu.set_continuous_states(&[0.2; 8]).unwrap();
    fmu.restore_state(&saved).unwrap();
    let mut back = [0.0; 8];
    fmu.continuous_states(&mut back).unwrap();
    assert_eq!(back.to_vec(), x);
    assert_eq!(fmu.mode(), Mode::ContinuousTimeMode);
    let cs = started(Controller::Pd).save_state();
    let mut me_state = cs.clone();
    me_state.fmu = fmu.identity();
    let err = fmu.restore_state(&me_state).unwrap_err().to_string();
    assert!(err.contains("StepMode"), "{err}");
    // A co-simulation instance has no model-exchange calls.
    let mut cs_fmu = started(Controller::Pd);
    let err = cs_fmu.set_time(0.1).unwrap_err().to_string();
    assert!(err.contains("co-simulation instance"), "{err}");
}
