//! A brushed DC motor behind a gearbox, driving one joint.
//!
//! Motor side (shaft speed ω_m, current I, terminal voltage V):
//!
//! - torque T_m = K_t I, back-EMF e = K_e ω_m;
//! - armature circuit V = R I + K_e ω_m + L dI/dt;
//! - shaft J_m ω̇_m = K_t I − B ω_m − τ_f sgn ω_m − τ_L / (η N);
//!
//! with the gear ratio N (ω_m = N ω for the joint speed ω), the gear
//! efficiency η and the joint load torque τ_L. The joint receives
//! τ = η N (K_t I − B ω_m − τ_f sgn ω_m): η is applied to the torque the
//! motor pushes through the gears (motoring; back-driving losses are not
//! modelled separately).
//!
//! The modular hand paper (`shared/papers/003`) writes the finger's current
//! as I = (J_s α + B ω_s + τ_f + R F_s) / K_t, with J_s the inertia of the
//! transmission, ω_s the motor speed, α its acceleration, B and τ_f viscous
//! and static friction, and R F_s the torque of the fingertip force F_s at
//! the distance R from the joint axis to the fingertip. That is the shaft
//! equation above solved for I with τ_L = R F_s; for its direct drive
//! (N = 1, η = 1) [`DcMotor::finger_current`] is that formula exactly.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use hand_check::{check_finite_value, check_non_negative, check_positive, invalid};

/// Parameters of a [`DcMotor`], all SI and all at the motor shaft unless
/// the name says joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DcMotorParameters {
    /// Torque constant K_t (N·m/A), > 0.
    pub torque_constant: f64,
    /// Back-EMF constant K_e (V·s/rad), > 0 (= K_t in consistent SI units).
    pub back_emf_constant: f64,
    /// Winding resistance R (Ω), > 0.
    pub resistance: f64,
    /// Winding inductance L (H), ≥ 0 (0: the current follows the voltage at once).
    pub inductance: f64,
    /// Rotor plus transmission inertia J_m referred to the shaft (kg·m²), ≥ 0.
    pub rotor_inertia: f64,
    /// Viscous friction B (N·m·s/rad), ≥ 0.
    pub viscous_friction: f64,
    /// Static (Coulomb) friction τ_f (N·m), ≥ 0.
    pub static_friction: f64,
    /// Gear ratio N = ω_m / ω (> 0; 1 for direct drive).
    pub gear_ratio: f64,
    /// Gear efficiency η ∈ (0, 1].
    pub gear_efficiency: f64,
}

/// Power flow of a motor at current I and shaft speed ω_m (dI/dt = 0), W.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PowerBalance {
    /// Electrical input V I = I² R + K_e ω_m I (what the paper calls P_loss).
    pub electrical: f64,
    /// Copper (Joule) loss I² R.
    pub copper_loss: f64,
    /// Power converted at the air gap K_t I ω_m.
    pub converted: f64,
    /// Friction loss (B ω_m + τ_f sgn ω_m) ω_m.
    pub friction_loss: f64,
    /// Gear loss (1 − η) times the power entering the gears.
    pub gear_loss: f64,
    /// Mechanical output τ ω at the joint.
    pub output: f64,
}

/// A DC motor with gearbox; see the module documentation for the equations.
///
/// ```
/// use hand_dynamics::actuator::{DcMotor, DcMotorParameters};
/// let motor = DcMotor::new(DcMotorParameters {
///     torque_constant: 0.01, back_emf_constant: 0.01, resistance: 5.0, inductance: 0.0,
///     rotor_inertia: 0.0, viscous_friction: 0.0, static_friction: 0.0,
///     gear_ratio: 1.0, gear_efficiency: 1.0,
/// }).unwrap();
/// assert!((motor.no_load_speed(6.0) - 600.0).abs() < 1e-9);  // ω₀ = V / K_e
/// assert!((motor.stall_torque(6.0) - 0.012).abs() < 1e-15); // K_t V / R
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DcMotor {
    p: DcMotorParameters,
}

/// sgn with the static-friction convention: at rest, the sign of the torque
/// the friction resists.
fn friction_sign(speed: f64, drive: f64) -> f64 {
    if speed > 0.0 || (speed == 0.0 && drive >= 0.0) {
        1.0
    } else {
        -1.0
    }
}

impl DcMotor {
    /// Checks the parameters (errors name the first bad one).
    pub fn new(parameters: DcMotorParameters) -> Result<Self> {
        let p = parameters;
        check_positive("motor torque constant", p.torque_constant)?;
        check_positive("motor back-EMF constant", p.back_emf_constant)?;
        check_positive("motor resistance", p.resistance)?;
        check_non_negative("motor inductance", p.inductance)?;
        check_non_negative("motor rotor inertia", p.rotor_inertia)?;
        check_non_negative("motor viscous friction", p.viscous_friction)?;
        check_non_negative("motor static friction", p.static_friction)?;
        check_positive("motor gear ratio", p.gear_ratio)?;
        if !(p.gear_efficiency > 0.0 && p.gear_efficiency <= 1.0) {
            return Err(invalid(
                "motor gear efficiency",
                format!("{} is not in (0, 1]", p.gear_efficiency),
            )
            .into());
        }
        Ok(Self { p })
    }

    /// The parameters.
    pub fn parameters(&self) -> &DcMotorParameters {
        &self.p
    }

    /// Shaft speed ω_m = N ω of the joint speed ω (rad/s).
    pub fn motor_speed(&self, joint_speed: f64) -> f64 {
        self.p.gear_ratio * joint_speed
    }

    /// Electromagnetic torque T_m = K_t I at the shaft (N·m).
    pub fn motor_torque(&self, current: f64) -> f64 {
        self.p.torque_constant * current
    }

    /// Back-EMF e = K_e N ω (V).
    pub fn back_emf(&self, joint_speed: f64) -> f64 {
        self.p.back_emf_constant * self.motor_speed(joint_speed)
    }

    /// Terminal voltage V = R I + K_e N ω + L dI/dt (V).
    pub fn voltage(&self, current: f64, joint_speed: f64, current_rate: f64) -> f64 {
        self.p.resistance * current + self.back_emf(joint_speed) + self.p.inductance * current_rate
    }

    /// Steady-state current I = (V − K_e N ω) / R (A).
    pub fn steady_state_current(&self, voltage: f64, joint_speed: f64) -> f64 {
        (voltage - self.back_emf(joint_speed)) / self.p.resistance
    }

    /// dI/dt = (V − R I − K_e N ω) / L; errors when L = 0 (the current is
    /// then algebraic, [`DcMotor::steady_state_current`]).
    pub fn current_rate(&self, voltage: f64, current: f64, joint_speed: f64) -> Result<f64> {
        if self.p.inductance == 0.0 {
            return Err(invalid(
                "motor inductance",
                "dI/dt is undefined for L = 0 (use steady_state_current)",
            )
            .into());
        }
        Ok(
            (voltage - self.p.resistance * current - self.back_emf(joint_speed))
                / self.p.inductance,
        )
    }

    /// The current after `dt` seconds at voltage V with the speed held:
    /// the exact solution of L dI/dt = V − R I − K_e ω_m,
    /// I(dt) = I_ss + (I − I_ss) e^(−R dt / L), I_ss = (V − K_e ω_m) / R
    /// (I_ss at once when L = 0). Errors for dt ≤ 0 or non-finite input.
    pub fn step_current(
        &self,
        voltage: f64,
        current: f64,
        joint_speed: f64,
        dt: f64,
    ) -> Result<f64> {
        check_positive("motor current step dt", dt)?;
        check_finite_value("motor voltage", voltage)?;
        check_finite_value("motor current", current)?;
        check_finite_value("motor joint speed", joint_speed)?;
        let steady = self.steady_state_current(voltage, joint_speed);
        if self.p.inductance == 0.0 {
            return Ok(steady);
        }
        let decay = (-self.p.resistance * dt / self.p.inductance).exp();
        Ok(steady + (current - steady) * decay)
    }

    /// Friction at the shaft B ω_m + τ_f sgn ω_m; at rest the static part
    /// opposes `drive` and is at most |drive| (it cannot turn the shaft).
    pub fn friction_torque(&self, motor_speed: f64, drive: f64) -> f64 {
        let viscous = self.p.viscous_friction * motor_speed;
        if motor_speed == 0.0 {
            drive.clamp(-self.p.static_friction, self.p.static_friction)
        } else {
            viscous + self.p.static_friction * friction_sign(motor_speed, drive)
        }
    }

    /// Joint torque τ = η N (K_t I − B ω_m − τ_f sgn ω_m) at joint speed ω
    /// (inertia of the rotor excluded: see [`DcMotor::current_for_motion`]).
    pub fn joint_torque(&self, current: f64, joint_speed: f64) -> f64 {
        let drive = self.motor_torque(current);
        let shaft = drive - self.friction_torque(self.motor_speed(joint_speed), drive);
        self.p.gear_efficiency * self.p.gear_ratio * shaft
    }

    /// [`DcMotor::joint_torque`] with a joint slower than `stick_speed`
    /// (rad/s) taken as at rest, so that the static friction opposes the
    /// drive (a stuck gear) instead of following the sign of a speed that
    /// is numerical noise.
    pub fn joint_torque_with_stiction(
        &self,
        current: f64,
        joint_speed: f64,
        stick_speed: f64,
    ) -> f64 {
        let speed = if joint_speed.abs() < stick_speed {
            0.0
        } else {
            joint_speed
        };
        self.joint_torque(current, speed)
    }

    /// The current for joint torque τ at joint speed ω, the inverse of
    /// [`DcMotor::joint_torque`] away from the stuck band at rest:
    /// I = (τ / (η N) + B ω_m + τ_f sgn ω_m) / K_t.
    pub fn current_for_torque(&self, joint_torque: f64, joint_speed: f64) -> f64 {
        self.current_for_motion(0.0, joint_speed, joint_torque)
    }

    /// The current that moves the joint with acceleration α and speed ω
    /// against a load torque τ_L at the joint:
    /// I = (J_m N α + B N ω + τ_f sgn(N ω) + τ_L / (η N)) / K_t.
    pub fn current_for_motion(
        &self,
        joint_acceleration: f64,
        joint_speed: f64,
        load_torque: f64,
    ) -> f64 {
        let p = &self.p;
        let omega = self.motor_speed(joint_speed);
        let demand = p.rotor_inertia * p.gear_ratio * joint_acceleration
            + load_torque / (p.gear_efficiency * p.gear_ratio);
        let friction =
            p.viscous_friction * omega + p.static_friction * friction_sign(omega, demand);
        (demand + friction) / p.torque_constant
    }

    /// Joint acceleration of the motor-driven joint alone, the inverse of
    /// [`DcMotor::current_for_motion`]: α = (K_t I − B ω_m − τ_f sgn ω_m −
    /// τ_L / (η N)) / (J_m N); errors when J_m = 0 (the shaft has no
    /// dynamics of its own).
    pub fn joint_acceleration(
        &self,
        current: f64,
        joint_speed: f64,
        load_torque: f64,
    ) -> Result<f64> {
        check_positive("motor rotor inertia", self.p.rotor_inertia)?;
        let p = &self.p;
        let omega = self.motor_speed(joint_speed);
        let net = self.motor_torque(current) - load_torque / (p.gear_efficiency * p.gear_ratio);
        let friction = p.viscous_friction * omega + p.static_friction * friction_sign(omega, net);
        Ok((net - friction) / (p.rotor_inertia * p.gear_ratio))
    }

    /// The paper's finger relation I = (J_s α + B ω + τ_f + R F_s) / K_t:
    /// [`DcMotor::current_for_motion`] with the load τ_L = R F_s of the
    /// fingertip force F_s at lever arm R (m) from the joint axis to the
    /// fingertip. With N = 1 and η = 1 it is the published formula
    /// (J_s = rotor inertia, static friction taken in the direction of motion
    /// or, at rest, of the demand).
    pub fn finger_current(
        &self,
        joint_acceleration: f64,
        joint_speed: f64,
        lever_arm: f64,
        fingertip_force: f64,
    ) -> f64 {
        self.current_for_motion(joint_acceleration, joint_speed, lever_arm * fingertip_force)
    }

    /// The fingertip force F_s = (K_t I − J_s α − B ω − τ_f) η N / R the
    /// current I implies, the inverse of [`DcMotor::finger_current`] (errors
    /// for R ≤ 0).
    pub fn fingertip_force(
        &self,
        current: f64,
        joint_acceleration: f64,
        joint_speed: f64,
        lever_arm: f64,
    ) -> Result<f64> {
        check_positive("finger lever arm", lever_arm)?;
        let p = &self.p;
        let omega = self.motor_speed(joint_speed);
        let inertial = p.rotor_inertia * p.gear_ratio * joint_acceleration;
        let drive = self.motor_torque(current) - inertial - p.viscous_friction * omega;
        let shaft = drive - p.static_friction * friction_sign(omega, drive);
        Ok(shaft * p.gear_efficiency * p.gear_ratio / lever_arm)
    }

    /// Steady joint speed at voltage V against joint load τ_L: the shaft
    /// balance K_t (V − K_e ω_m)/R = B ω_m + τ_f sgn ω_m + τ_L/(η N) gives
    /// ω_m = (D − τ_f sgn D) / (B + K_t K_e / R) with D = K_t V / R − τ_L/(η N),
    /// and 0 when |D| ≤ τ_f (stalled). Returns ω = ω_m / N.
    pub fn steady_state_speed(&self, voltage: f64, load_torque: f64) -> f64 {
        let p = &self.p;
        let drive = p.torque_constant * voltage / p.resistance
            - load_torque / (p.gear_efficiency * p.gear_ratio);
        if drive.abs() <= p.static_friction {
            return 0.0;
        }
        let damping = p.viscous_friction + p.torque_constant * p.back_emf_constant / p.resistance;
        (drive - p.static_friction * drive.signum()) / damping / p.gear_ratio
    }

    /// No-load joint speed [`DcMotor::steady_state_speed`] with τ_L = 0;
    /// ω₀ = V / (K_e N) without friction.
    pub fn no_load_speed(&self, voltage: f64) -> f64 {
        self.steady_state_speed(voltage, 0.0)
    }

    /// Stall current I_s = V / R (A).
    pub fn stall_current(&self, voltage: f64) -> f64 {
        voltage / self.p.resistance
    }

    /// Stall torque at the joint τ_s = η N (K_t V / R − τ_f sgn V), 0 when
    /// the static friction holds the shaft; K_t V / R without friction and
    /// gears.
    pub fn stall_torque(&self, voltage: f64) -> f64 {
        let drive = self.motor_torque(self.stall_current(voltage));
        self.p.gear_efficiency * self.p.gear_ratio * (drive - self.friction_torque(0.0, drive))
    }

    /// Copper loss I² R (W).
    pub fn copper_loss(&self, current: f64) -> f64 {
        current * current * self.p.resistance
    }

    /// The paper's P_loss = I² R_m + K_e ω_m I: the electrical power V I the
    /// motor draws at steady current (W).
    pub fn electrical_power(&self, current: f64, joint_speed: f64) -> f64 {
        self.copper_loss(current) + self.back_emf(joint_speed) * current
    }

    /// Where the power goes at current I and joint speed ω, dI/dt = 0:
    /// V I = I² R + K_e ω_m I; K_t I ω_m = friction loss + gear loss + τ ω.
    pub fn power_balance(&self, current: f64, joint_speed: f64) -> PowerBalance {
        let omega = self.motor_speed(joint_speed);
        let drive = self.motor_torque(current);
        let friction = self.friction_torque(omega, drive);
        let into_gears = (drive - friction) * omega;
        let output = self.joint_torque(current, joint_speed) * joint_speed;
        PowerBalance {
            electrical: self.electrical_power(current, joint_speed),
            copper_loss: self.copper_loss(current),
            converted: drive * omega,
            friction_loss: friction * omega,
            gear_loss: into_gears - output,
            output,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parameters() -> DcMotorParameters {
        // A 12 V micro gear motor of the size the modular hand uses.
        DcMotorParameters {
            torque_constant: 0.0125,
            back_emf_constant: 0.0125,
            resistance: 8.0,
            inductance: 1.2e-3,
            rotor_inertia: 4e-7,
            viscous_friction: 2e-6,
            static_friction: 1.5e-4,
            gear_ratio: 100.0,
            gear_efficiency: 0.7,
        }
    }

    fn ideal() -> DcMotor {
        DcMotor::new(DcMotorParameters {
            inductance: 0.0,
            rotor_inertia: 0.0,
            viscous_friction: 0.0,
            static_friction: 0.0,
            gear_ratio: 1.0,
            gear_efficiency: 1.0,
            ..parameters()
        })
        .unwrap()
    }

    #[test]
    fn stall_torque_and_no_load_speed_closed_forms() {
        let m = ideal();
        let (kt, ke, r) = (0.0125, 0.0125, 8.0);
        for v in [3.0, 7.0, 12.0] {
            assert!((m.no_load_speed(v) - v / ke).abs() < 1e-9 * v / ke);
            assert!((m.stall_torque(v) - kt * v / r).abs() < 1e-15);
            // The torque–speed line passes through both ends.
            let half = m.steady_state_speed(v, 0.5 * kt * v / r);
            assert!((half - 0.5 * v / ke).abs() < 1e-9 * v / ke);
        }
        let geared = DcMotor::new(DcMotorParameters {
            gear_ratio: 50.0,
            gear_efficiency: 0.8,
            ..*ideal().parameters()
        })
        .unwrap();
        assert!((geared.no_load_speed(12.0) - 12.0 / (ke * 50.0)).abs() < 1e-12);
        assert!((geared.stall_torque(12.0) - 0.8 * 50.0 * kt * 12.0 / r).abs() < 1e-12);
    }

    #[test]
    fn friction_lowers_both_ends_by_the_closed_form() {
        let m = DcMotor::new(parameters()).unwrap();
        let p = parameters();
        let v = 12.0;
        let drive = p.torque_constant * v / p.resistance;
        let expect = (drive - p.static_friction)
            / (p.viscous_friction + p.torque_constant * p.back_emf_constant / p.resistance)
            / p.gear_ratio;
        assert!((m.no_load_speed(v) - expect).abs() < 1e-12);
        assert!(m.no_load_speed(v) < v / (p.back_emf_constant * p.gear_ratio));
        let stall = p.gear_efficiency * p.gear_ratio * (drive - p.static_friction);
        assert!((m.stall_torque(v) - stall).abs() < 1e-12);
        // A voltage too small to break the static friction leaves it stalled.
        let tiny = 0.5 * p.static_friction * p.resistance / p.torque_constant;
        assert_eq!(m.no_load_speed(tiny), 0.0);
        assert_eq!(m.stall_torque(tiny), 0.0);
    }

    #[test]
    fn power_balance_holds_at_steady_state() {
        let m = DcMotor::new(parameters()).unwrap();
        for (v, load) in [(12.0, 0.05), (7.0, 0.0), (9.0, 0.1)] {
            let w = m.steady_state_speed(v, load);
            let i = m.steady_state_current(v, w);
            let b = m.power_balance(i, w);
            // V I = I² R + K_e ω I.
            assert!((v * i - b.electrical).abs() < 1e-12, "V I");
            assert!((b.electrical - b.copper_loss - b.converted).abs() < 1e-12);
            // K_t I ω_m = friction + gear + output, and the output is τ_L ω.
            assert!((b.converted - b.friction_loss - b.gear_loss - b.output).abs() < 1e-12);
            assert!((b.output - load * w).abs() < 1e-9 * b.converted.max(1e-12));
            assert!(b.gear_loss >= 0.0 && b.friction_loss >= 0.0 && b.copper_loss > 0.0);
        }
    }

    #[test]
    fn voltage_equation_and_current_step() {
        let m = DcMotor::new(parameters()).unwrap();
        let (i, w, di) = (0.2, 1.5, 30.0);
        let v = m.voltage(i, w, di);
        assert!((v - (8.0 * i + 0.0125 * 100.0 * w + 1.2e-3 * di)).abs() < 1e-12);
        assert!((m.current_rate(v, i, w).unwrap() - di).abs() < 1e-9);
        // The exact RL step against a fine explicit integration of dI/dt.
        let dt = 2e-3;
        let exact = m.step_current(12.0, 0.0, w, dt).unwrap();
        let mut current = 0.0;
        let n = 200_000;
        for _ in 0..n {
            current += m.current_rate(12.0, current, w).unwrap() * dt / n as f64;
        }
        assert!((exact - current).abs() < 1e-6, "{exact} vs {current}");
        assert!(m.step_current(12.0, 0.0, w, 0.0).is_err());
        assert!(ideal().current_rate(1.0, 0.0, 0.0).is_err());
        assert_eq!(
            ideal().step_current(4.0, 1.0, 0.0, 1e-3).unwrap(),
            4.0 / 8.0
        );
    }

    #[test]
    fn finger_current_is_the_published_formula_and_inverts() {
        let p = DcMotorParameters {
            gear_ratio: 1.0,
            gear_efficiency: 1.0,
            ..parameters()
        };
        let m = DcMotor::new(p).unwrap();
        let (alpha, omega, r, f) = (3.0, 0.8, 0.09, 2.5);
        let by_hand =
            (p.rotor_inertia * alpha + p.viscous_friction * omega + p.static_friction + r * f)
                / p.torque_constant;
        let i = m.finger_current(alpha, omega, r, f);
        assert!((i - by_hand).abs() < 1e-12);
        assert!((m.fingertip_force(i, alpha, omega, r).unwrap() - f).abs() < 1e-12);
        // Geared: the round trip holds too, and the torque inverse matches.
        let g = DcMotor::new(parameters()).unwrap();
        let i = g.finger_current(alpha, omega, r, f);
        assert!((g.fingertip_force(i, alpha, omega, r).unwrap() - f).abs() < 1e-12);
        let i = g.current_for_torque(0.3, 0.4);
        assert!((g.joint_torque(i, 0.4) - 0.3).abs() < 1e-12);
        assert!(g.fingertip_force(i, 0.0, 0.0, 0.0).is_err());
        // Acceleration ↔ current round trip, moving and from rest.
        for (alpha, omega) in [(40.0, 0.5), (-25.0, -0.2), (15.0, 0.0)] {
            let i = g.current_for_motion(alpha, omega, 0.02);
            let back = g.joint_acceleration(i, omega, 0.02).unwrap();
            assert!(
                (back - alpha).abs() < 1e-9 * alpha.abs(),
                "{alpha} → {back}"
            );
        }
        assert!(ideal().joint_acceleration(0.1, 0.0, 0.0).is_err());
    }

    #[test]
    fn bad_parameters_are_named() {
        let err = |p: DcMotorParameters| DcMotor::new(p).unwrap_err().to_string();
        let p = parameters();
        assert!(err(DcMotorParameters {
            resistance: 0.0,
            ..p
        })
        .contains("motor resistance"));
        assert!(err(DcMotorParameters {
            torque_constant: f64::NAN,
            ..p
        })
        .contains("torque constant"));
        assert!(err(DcMotorParameters {
            gear_efficiency: 1.5,
            ..p
        })
        .contains("gear efficiency"));
        assert!(err(DcMotorParameters {
            static_friction: -1.0,
            ..p
        })
        .contains("static friction"));
    }
}
