//! The paper's calibration procedure repeated on the simulated finger
//! ([`calibrate_motor`] on a [`MotorFingerPlant`]) and its Table 2.

use hand_control::current_feedback::{calibrate_motor, motor_no_load_table};
use hand_control::Result;
use hand_dynamics::actuator::CalibrationFit;

use super::plant::MotorFingerPlant;

/// Our Table 2: (voltage V, no-load current A, no-load speed rad/s) of the
/// plant's motor at 7 … 12 V.
pub fn no_load_table(plant: &MotorFingerPlant) -> [(f64, f64, f64); 6] {
    motor_no_load_table(plant.motor())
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
