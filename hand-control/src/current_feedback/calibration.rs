//! The paper's calibration procedure for a finger driven by a DC motor: 20
//! force/current pairs at stall against a rigid force sensor at the contact
//! posture, fitted by a cubic, and the no-load speed at 7 … 12 V (its
//! Table 2), fitted by a quadratic.

use hand_dynamics::actuator::{CalibrationFit, CurrentCalibration, DcMotor};

use crate::error::{check_positive, Result};

/// Drive voltages of the paper's Table 2 (V).
pub const TABLE_2_VOLTAGES: [f64; 6] = [7.0, 8.0, 9.0, 10.0, 11.0, 12.0];

/// The no-load table of `motor` at the voltages V of Table 2: (V, the
/// no-load current I = (V − K_e N ω₀) / R A, the no-load speed ω₀(V) rad/s
/// of [`DcMotor::no_load_speed`]).
pub fn motor_no_load_table(motor: &DcMotor) -> [(f64, f64, f64); 6] {
    TABLE_2_VOLTAGES.map(|v| {
        let speed = motor.no_load_speed(v);
        (v, motor.steady_state_current(v, speed), speed)
    })
}

/// Calibrates a finger driven by `motor` as the paper calibrated its
/// finger, with currents up to the stall current at `supply_voltage`:
///
/// - force: the finger stalled against a rigid sensor at the contact
///   posture; the dead zone I₀ is the current whose stall torque balances
///   the load `load_torque` (≥ 0, joint side) there, and the 20 force pairs
///   (I_k, `static_force`(I_k)) for I_k evenly from I₀ to V_s / R are
///   fitted by a cubic (the paper's degree);
/// - speed: the no-load runs at 7 … 12 V of [`motor_no_load_table`] (no
///   gravity load), a quadratic (the paper's degree).
///
/// Errors for V_s ≤ 0 or a supply too low to pass the dead zone.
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
