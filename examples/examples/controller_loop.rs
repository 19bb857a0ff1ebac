//! Closing a control loop of hand-control on a simulated finger: the seed
//! finger (4 joints) integrated by semi-implicit Euler at 1 kHz on
//! hand-dynamics' forward dynamics, q̇ ← q̇ + h q̈(q, q̇, τ), q ← q + h q̇,
//! follows a 0.5 s minimum-jerk move under computed torque
//! τ = M (q̈_d + K_d ė + K_p e) + C q̇ + G, and, for comparison, under PD
//! with gravity compensation at the model's default gains. Any law of
//! hand-control runs in the same loop through the `Controller` trait.
//!
//! `cargo run --release -p dexhand-examples --example controller_loop`

use hand_control::trajectory::MinimumJerk;
use hand_control::{model_pd_gains, ComputedTorque, Controller, Pid, Reference, State};
use hand_dynamics::{forward_dynamics, DynamicsData};
use hand_kinematics::{builtin, Model};

/// Simulation step h (s): 1 kHz.
const STEP: f64 = 1e-3;

/// Largest tracking error max |q_d − q| over the move and the error at the
/// end of a settle of `settle` seconds after it (rad).
fn track(
    model: &Model,
    law: &mut dyn Controller,
    move_: &MinimumJerk,
    settle: f64,
) -> Result<(f64, f64), Box<dyn std::error::Error>> {
    let n = model.nq();
    let mut data = DynamicsData::new(model);
    let mut reference = Reference::new(model);
    let (mut q, mut qd, mut tau) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    move_.sample(0.0, &mut q, &mut qd, &mut reference.qdd)?;
    let steps = ((move_.end_time() + settle) / STEP).round() as usize;
    let mut worst = 0.0_f64;
    for k in 0..steps {
        let t = k as f64 * STEP;
        let r = &mut reference;
        move_.sample(t.min(move_.end_time()), &mut r.q, &mut r.qd, &mut r.qdd)?;
        for (q_d, q) in r.q.iter().zip(&q) {
            worst = worst.max((q_d - q).abs());
        }
        law.torque(
            model,
            &mut data,
            &State::new(t, &q, &qd),
            &reference,
            &mut tau,
        )?;
        // Semi-implicit Euler: the new velocity moves the position.
        let qdd = forward_dynamics(model, &mut data, &q, &qd, &tau)?;
        for i in 0..n {
            qd[i] += STEP * qdd[i];
            q[i] += STEP * qd[i];
        }
    }
    let last = reference.q.iter().zip(&q).map(|(d, q)| (d - q).abs());
    Ok((worst, last.fold(0.0, f64::max)))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = builtin::seed_finger()?;
    let start = [0.0, 0.1, 0.1, 0.05];
    let goal = [0.3, 0.9, 0.7, 0.4];
    let move_ = MinimumJerk::rest_to_rest(&start, &goal, 0.0, 0.5)?;
    let settle = 0.2;

    let mut computed_torque = ComputedTorque::critically_damped(&model, 40.0)?;
    let gains = model_pd_gains(&model, Default::default())?;
    let mut pd = Pid::pd_gravity(&model, &gains.kp, &gains.kd)?;

    println!(
        "{}: 0.5 s minimum-jerk move, {settle} s settle, 1 kHz",
        model.name
    );
    let mut results = Vec::new();
    for (name, law) in [
        ("PD + gravity, ω = 20 rad/s", &mut pd as &mut dyn Controller),
        ("computed torque, ω = 40 rad/s", &mut computed_torque),
    ] {
        let (worst, last) = track(&model, law, &move_, settle)?;
        println!("{name:<30} max error {worst:.3e} rad, final error {last:.3e} rad");
        results.push((worst, last));
    }

    // Computed torque cancels the dynamics exactly; what it leaves along the
    // move is the lag of the 1 ms Euler step, which its feedback removes.
    let (worst, last) = results[1];
    if worst > 1e-3 || last > 1e-5 {
        return Err(format!(
            "computed torque tracks poorly: max {worst:e} rad, final {last:e} rad"
        )
        .into());
    }
    Ok(())
}
