//! The paper's calibration procedure repeated on the simulated finger: 20
//! force/current pairs at stall against a rigid force sensor at the contact
//! posture, fitted by a cubic, and the no-load speed at 7 … 12 V (its
//! Table 2), fitted by a quadratic.

use hand_dynamics::actuator::{CalibrationFit, CurrentCalibration, DcMotor};

use super::plant::MotorFingerPlant;
use crate::error::{check_positive, Result};

/// Drive voltages of the paper's Table 2 (V).
pub const TABLE_2_VOLTAGES: [f64; 6] = [7.0, 8.0, 9.0, 10.0, 11.0, 12.0];

/// One row of our Table 2: (voltage V, no-load current A, no-load speed rad/s).
pub fn no_load_table(plant: &MotorFingerPlant) -> [(f64, f64, f64); 6] {
    motor_no_load_table(plant.motor())
}

/// [`no_load_table`] of a bare motor: at each voltage V of Table 2 the
/// no-load speed ω₀(V) ([`DcMotor::no_load_speed`]) and the current
/// I = (V − K_e N ω₀) / R it draws there.
pub fn motor_no_load_table(motor: &DcMotor) -> [(f64, f64, f64); 6] {
    TABLE_2_VOLTAGES.map(|v| {
        let speed = motor.no_load_speed(v);
        (v, motor.steady_state_current(v, speed), speed)
    })
}

/// Calibrates `plant` as the paper calibrated its finger, with currents up
/// to the stall current at `supply_voltage`:
///
/// - force: the finger stalled against a rigid sensor at the contact
///   posture, F_k = [`MotorFingerPlant::static_force`] at 20 currents
///   evenly from the dead zone I₀ (the current whose torque
///   η N (K_t I₀ − τ_f) just balances gravity, G_d(q_c) ≥ 0, or breaks the
///   static friction) to V_s / R; a cubic (the paper's degree) through them;
/// - speed: the no-load runs at 7 … 12 V of [`no_load_table`] (the finger's
///   plane horizontal, no gravity load), a quadratic (the paper's degree).
///
/// The plant's stall law is linear in I, so the cubic's higher terms come
/// out near zero; the no-load current is affine in the speed,
/// I = (τ_f + B N ω) / K_t, so the quadratic is a line. Errors for
/// V_s ≤ 0 or a supply too low to pass the dead zone.
pub fn calibrate_plant(plant: &MotorFingerPlant, supply_voltage: f64) -> Result<CalibrationFit> {
    calibrate_motor(
        plant.motor(),
        supply_voltage,
        plant.gravity_at_contact().max(0.0),
        |i| plant.static_force(i),
    )
}

/// The procedure of [`calibrate_plant`] for any finger driven by `motor`:
/// the dead zone I₀ is the current whose stall torque balances the load
/// `load_torque` (≥ 0, joint side) at the contact posture, the 20 force
/// pairs are (I_k, `static_force`(I_k)) for I_k evenly from I₀ to V_s / R,
/// fitted by a cubic, and the speed law is the quadratic through
/// [`motor_no_load_table`].
pub fn calibrate_motor(
    motor: &DcMotor,
    supply_voltage: f64,
    load_torque: f64,
    static_force: impl Fn(f64) -> f64,
) -> Result<CalibrationFit> {
    check_positive("supply voltage", supply_voltage)?;
    let dead_zone = motor.current_for_torque(load_torque, 0.0);
    let top = motor.stall_current(supply_voltage);
    if top <= dead_zone {
        return Err(crate::error::invalid(
            "supply voltage",
            format!(
                "{supply_voltage} V drives at most {top} A, not above the dead zone {dead_zone} A"
            ),
        )
        .into());
    }
    let force_pairs: Vec<(f64, f64)> = (0..20)
        .map(|k| {
            let i = dead_zone + (top - dead_zone) * k as f64 / 19.0;
            (i, static_force(i))
        })
        .collect();
    let speed_pairs: Vec<(f64, f64)> = motor_no_load_table(motor)
        .iter()
        .map(|&(_, current, speed)| (current, speed))
        .collect();
    Ok(CurrentCalibration::from_measurements(
        &force_pairs,
        3,
        dead_zone,
        &speed_pairs,
        2,
    )?)
}
