//! Paper 003's current-feedback grasp on the simulated hand: one DC motor
//! per finger (hand-dynamics' [`DcMotor`]) and one hand-control
//! [`CurrentFeedbackGrasp`] per motor that sees only the motor current.
//!
//! Transmission: the motor of a finger drives its n flexion coordinates
//! q_j ([`GraspPlacement::flexion`]) at a fixed 1 : 1 ratio, the finger's
//! one degree of freedom θ = mean_j (q_j − q_j,open) (a tendon or linkage
//! finger; the modular hand has one motor per joint and no couplings, so
//! one motor per finger is our reading of its per-finger law):
//!
//! ω = θ̇ = r Σ_j q̇_j,  τ_j = r τ_d,  r = 1/n  (power τ_d ω = Σ_j τ_j q̇_j),
//!
//! with τ_d = η N (K_t I − B N ω − τ_f sgn ω) ([`DcMotor::joint_torque`]).
//! rapier's coordinates stay independent, so the ratio is held by a stiff
//! coupling on each deviation e_j = q_j − q_j,open − θ:
//! τ_j += −k_c e_j − d_c ė_j with k_c = 5 N·m/rad, d_c = 0.01 N·m·s/rad
//! (Σ_j e_j = 0: the coupling does no work on θ). Without it the light
//! distal link races to its joint limit first, and the current jump of that
//! stall reads as contact. The rotor inertia J_m N² r is added to each
//! driven joint's armature (n of them: J_m N² on θ, exactly).
//!
//! Each step of dt: the law reads the current I_k and answers a voltage V_k
//! held over the step; the armature current advances by the exact solution
//! of L dI/dt = V − R I − K_e N ω with ω of the sim held
//! ([`DcMotor::step_current`]); the joint torques r τ_d(I_{k+1}, ω) go to
//! the rapier step. Speeds below the stick band ε = 10 mrad/s count as rest
//! (Karnopp), as in hand-experiments' `MotorFingerPlant`.
//!
//! Calibration (the paper's, repeated on the model, [`calibrate_motor`]):
//! the finger stalled against a rigid fingertip sensor at the half-closed
//! posture q_c (flexion coordinates halfway from open to closed), palm up:
//! with the fingertip's lever arm ρ = |J_f 1| (J_f its linear Jacobian on
//! the flexion coordinates: the tip speed per unit θ̇) and the gravity load
//! on θ, G_θ = Σ_j G_j(q_c),
//!
//! F(I) = max(0, (τ_d(I, 0) − G_θ) / ρ),
//!
//! the force at the tip that balances the drive on θ (virtual work).
//!
//! What the law regulates is the drive torque, τ_d = G_θ + F_d ρ at the
//! calibration: a fingertip contact there carries F_d (the tests measure
//! it within the gear's static friction band η N τ_f / ρ); a contact at a
//! shorter lever arm ρ' (the proximal link near the knuckle in a power
//! grasp) carries about F_d ρ / ρ' instead. The law cannot tell a joint
//! limit from an object either: a finger that closes fully without being
//! stopped declares contact at the limit's current jump.

use hand_control::current_feedback::{
    calibrate_motor, modular_hand_motor, CurrentFeedbackConfig, CurrentFeedbackGrasp,
    MODULAR_HAND_STICK_SPEED,
};
use hand_dynamics::actuator::DcMotor;
use hand_dynamics::{gravity, DynamicsData};
use hand_kinematics::{finger_jacobian, forward_kinematics, Data, JacobianPart, Model};

use crate::error::kinematics;
use crate::error::{Result, SimError};
use crate::grasp_placement::GraspPlacement;

/// Supply voltage of the calibration and of the law (V).
const SUPPLY_VOLTAGE: f64 = 12.0;
/// Stiffness k_c of the coupling that holds the 1 : 1 ratio (N·m/rad).
pub const COUPLING_STIFFNESS: f64 = 5.0;
/// Damping d_c of the coupling (N·m·s/rad).
pub const COUPLING_DAMPING: f64 = 0.01;

/// One finger's motor, its state and its current-feedback law.
#[derive(Debug, Clone)]
pub struct FingerMotor {
    finger: usize,
    coordinates: Vec<usize>,
    open: Vec<f64>,
    ratio: f64,
    lever_arm: f64,
    gravity_load: f64,
    motor: DcMotor,
    law: CurrentFeedbackGrasp,
    current: f64,
    voltage: f64,
    drive_torque: f64,
}

impl FingerMotor {
    /// The finger's index in the model.
    pub fn finger(&self) -> usize {
        self.finger
    }

    /// The flexion coordinates the motor drives.
    pub fn coordinates(&self) -> &[usize] {
        &self.coordinates
    }

    /// r = 1/n: θ = r Σ_j (q_j − q_j,open).
    pub fn ratio(&self) -> f64 {
        self.ratio
    }

    /// The calibration's lever arm ρ = |J_f 1| at q_c (m).
    pub fn lever_arm(&self) -> f64 {
        self.lever_arm
    }

    /// The calibration's gravity load G_θ at q_c (N·m).
    pub fn gravity_load(&self) -> f64 {
        self.gravity_load
    }

    /// The finger's drive angle θ at coordinates `q` (rad).
    pub fn drive_angle(&self, q: &[f64]) -> f64 {
        self.ratio
            * self
                .coordinates
                .iter()
                .zip(&self.open)
                .map(|(&c, o)| q[c] - o)
                .sum::<f64>()
    }

    /// The motor.
    pub fn motor(&self) -> &DcMotor {
        &self.motor
    }

    /// The finger's current-feedback law (phase, contact record, force
    /// estimate F(C_f)).
    pub fn law(&self) -> &CurrentFeedbackGrasp {
        &self.law
    }

    /// The armature current I after the last step (A).
    pub fn current(&self) -> f64 {
        self.current
    }

    /// The voltage held over the last step (V).
    pub fn voltage(&self) -> f64 {
        self.voltage
    }

    /// The joint-side drive torque τ_d of the last step (N·m); each driven
    /// coordinate received r τ_d.
    pub fn drive_torque(&self) -> f64 {
        self.drive_torque
    }
}

/// The motors of a hand, one per finger (see the module).
#[derive(Debug, Clone)]
pub struct FingerMotors {
    motors: Vec<FingerMotor>,
    stick_speed: f64,
    dt: f64,
}

impl FingerMotors {
    /// `model` with each flexion joint's armature raised by J_m N² r, its
    /// share of its finger's rotor inertia. Errors name a finger with
    /// no flexion coordinate.
    pub fn with_rotor_armature(model: &Model, placement: &GraspPlacement) -> Result<Model> {
        let motor = modular_hand_motor();
        let p = *motor.parameters();
        let mut out = model.clone();
        for f in 0..model.fingers().len() {
            let coordinates = flexion_coordinates(model, placement, f)?;
            let ratio = 1.0 / coordinates.len() as f64;
            for &c in &coordinates {
                let joint = model.coordinates()[c].joint;
                let mut dynamics = model.joints()[joint].dynamics;
                dynamics.armature += p.rotor_inertia * p.gear_ratio * p.gear_ratio * ratio;
                out.set_joint_dynamics(joint, dynamics)
                    .map_err(|e| kinematics(model, e))?;
            }
        }
        Ok(out)
    }

    /// One motor per finger of `model` (the built-in modular-hand motor,
    /// [`modular_hand_motor`]), each calibrated at its
    /// half-closed posture and squeezing to `target_force` (N) with
    /// `CurrentFeedbackConfig::modular_hand`; step `dt` (s). Errors name
    /// a finger without flexion coordinates or whose calibration or law
    /// cannot be built (a target force beyond its stall force).
    pub fn new(
        model: &Model,
        placement: &GraspPlacement,
        target_force: f64,
        dt: f64,
    ) -> Result<Self> {
        let motor = modular_hand_motor();
        let mut data = Data::new(model);
        let mut dynamics = DynamicsData::new(model);
        let mut motors = Vec::with_capacity(model.fingers().len());
        for (f, finger) in model.fingers().iter().enumerate() {
            let coordinates = flexion_coordinates(model, placement, f)?;
            let ratio = 1.0 / coordinates.len() as f64;
            let mut posture = placement.open.clone();
            for &c in &coordinates {
                posture[c] = 0.5 * (placement.open[c] + placement.closed[c]);
            }
            forward_kinematics(model, &mut data, &posture).map_err(|e| kinematics(model, e))?;
            let jacobian = finger_jacobian(model, &data, f, JacobianPart::Translational)
                .map_err(|e| kinematics(model, e))?;
            // The flexion coordinates' columns of the finger's Jacobian.
            let columns: Vec<usize> = (0..finger.coordinates.len())
                .filter(|&k| coordinates.contains(&finger.coordinates[k]))
                .collect();
            let bad = |reason: String| SimError::InvalidGrasp {
                what: format!("current-feedback finger `{}`", finger.name),
                reason,
            };
            let lever_arm = jacobian.select_columns(&columns).column_sum().norm();
            if !(lever_arm.is_finite() && lever_arm > 1e-9) {
                return Err(bad(
                    "its fingertip does not move with its flexion coordinates".into(),
                ));
            }
            let what = format!("current-feedback finger `{}`", finger.name);
            // The finger named with the upstream error as the source, also
            // for a bad argument (a force the motor cannot reach).
            let load =
                gravity(model, &mut dynamics, &posture).map_err(|source| SimError::Dynamics {
                    what: what.clone(),
                    source,
                })?;
            let gravity_load: f64 = coordinates.iter().map(|&c| load[c]).sum();
            let fit = calibrate_motor(&motor, SUPPLY_VOLTAGE, gravity_load.max(0.0), |i| {
                ((motor.joint_torque(i, 0.0) - gravity_load) / lever_arm).max(0.0)
            })
            .map_err(|source| SimError::Control {
                what: what.clone(),
                source,
            })?;
            let law = CurrentFeedbackGrasp::new(
                CurrentFeedbackConfig::modular_hand(target_force),
                fit.calibration,
            )
            .map_err(|source| SimError::Control { what, source })?;
            motors.push(FingerMotor {
                finger: f,
                open: coordinates.iter().map(|&c| placement.open[c]).collect(),
                coordinates,
                ratio,
                lever_arm,
                gravity_load,
                motor,
                law,
                current: 0.0,
                voltage: 0.0,
                drive_torque: 0.0,
            });
        }
        Ok(Self {
            motors,
            stick_speed: MODULAR_HAND_STICK_SPEED,
            dt,
        })
    }

    /// One step at `time` with the hand's coordinates `q` and velocities
    /// `qd`: each law reads its motor's current, the motor advances by dt,
    /// and its torques r τ_d plus the coupling's replace `tau` on the
    /// driven coordinates.
    pub fn step(&mut self, time: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) -> Result<()> {
        for m in &mut self.motors {
            m.voltage = m
                .law
                .update(time, m.current)
                .map_err(crate::error::control)?;
            let angle = m.drive_angle(q);
            let speed = m.ratio * m.coordinates.iter().map(|&c| qd[c]).sum::<f64>();
            m.current = m
                .motor
                .step_current(m.voltage, m.current, speed, self.dt)
                .map_err(|e| SimError::Dynamics {
                    what: "finger motor".into(),
                    source: e,
                })?;
            m.drive_torque = m
                .motor
                .joint_torque_with_stiction(m.current, speed, self.stick_speed);
            for (&c, open) in m.coordinates.iter().zip(&m.open) {
                let deviation = q[c] - open - angle;
                let rate = qd[c] - speed;
                tau[c] = m.ratio * m.drive_torque
                    - COUPLING_STIFFNESS * deviation
                    - COUPLING_DAMPING * rate;
            }
        }
        Ok(())
    }

    /// The motors, in the model's finger order.
    pub fn motors(&self) -> &[FingerMotor] {
        &self.motors
    }
}

/// The flexion coordinates of finger `f`; an error naming it when it has
/// none, or when another finger's motor drives one of them too (a shared
/// palm joint).
fn flexion_coordinates(model: &Model, placement: &GraspPlacement, f: usize) -> Result<Vec<usize>> {
    let is_flexion = |c: &usize| placement.flexion.get(*c).copied().unwrap_or(false);
    let finger = &model.fingers()[f];
    let coordinates: Vec<usize> = finger
        .coordinates
        .iter()
        .copied()
        .filter(is_flexion)
        .collect();
    if coordinates.is_empty() {
        return Err(SimError::InvalidGrasp {
            what: format!("finger `{}`", finger.name),
            reason: "has no flexion coordinate for a current-feedback motor to drive".into(),
        });
    }
    for (g, other) in model.fingers().iter().enumerate() {
        if let Some(&c) = coordinates
            .iter()
            .find(|c| g != f && other.coordinates.contains(c))
        {
            return Err(SimError::InvalidGrasp {
                what: format!("finger `{}`", finger.name),
                reason: format!(
                    "shares the flexion coordinate `{}` with finger `{}`: one motor per coordinate",
                    model.coordinates()[c].name,
                    other.name
                ),
            });
        }
    }
    Ok(coordinates)
}
