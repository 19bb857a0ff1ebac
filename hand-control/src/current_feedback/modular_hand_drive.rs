//! The drive of the built-in `modular_hand`'s joints: its DC motor and the
//! stick band of its gear's friction (our choices; paper 003 gives no motor
//! data), shared by every finger that runs the current-feedback law on that
//! hand.

use hand_dynamics::actuator::{DcMotor, DcMotorParameters};

/// Stick band ε (rad/s) of the gear friction of the modular hand's drive:
/// joint speeds with |ω| < ε count as rest for the motor's friction
/// (Karnopp's regularisation, [`DcMotor::joint_torque_with_stiction`]).
pub const MODULAR_HAND_STICK_SPEED: f64 = 1e-2;

/// A micro gear motor for the modular hand's joints: K_t = K_e =
/// 0.018 N·m/A, R = 15 Ω, L = 5 mH, J_m = 2·10⁻⁹ kg·m²,
/// B = 1.26·10⁻⁵ N·m·s/rad, τ_f = 5.4·10⁻⁴ N·m (30 mA), N = 300, η = 0.12
/// (a lossy 3D-printed compound gear). At 9 V it runs free at 1.00 rad/s
/// (57.3 °/s) drawing 240 mA, the paper's 9 V row of Table 2 (57 °/s,
/// 242 mA); its stall current at 9 V is 600 mA and the stall force at the
/// 76 mm fingertip ≈ 4.6 N, the scale of the paper's force law (3.4 N at
/// 584 mA).
///
/// ```
/// let motor = hand_control::current_feedback::modular_hand_motor();
/// assert!((motor.no_load_speed(9.0) - 1.0).abs() < 5e-3);
/// ```
pub fn modular_hand_motor() -> DcMotor {
    DcMotor::new(DcMotorParameters {
        torque_constant: 0.018,
        back_emf_constant: 0.018,
        resistance: 15.0,
        inductance: 5e-3,
        rotor_inertia: 2e-9,
        viscous_friction: 1.26e-5,
        static_friction: 5.4e-4,
        gear_ratio: 300.0,
        gear_efficiency: 0.12,
    })
    .expect("the built-in motor parameters are valid")
}
