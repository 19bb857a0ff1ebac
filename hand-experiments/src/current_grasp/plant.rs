//! The plant of the current-feedback experiment: one finger of a hand
//! model whose first joint is driven by a [`DcMotor`] at a commanded
//! voltage, closing on a [`CompliantObject`] at its fingertip.

use hand_check::{check_non_negative, check_positive, invalid};
use hand_control::current_feedback::MODULAR_HAND_STICK_SPEED;
use hand_control::{add_transpose_force, Controller, Pid, Reference, Result, State, TipForceMap};
use hand_dynamics::actuator::DcMotor;
use hand_dynamics::{gravity, DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::{forward_kinematics, Model};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::compliant_object::CompliantObject;

/// Where the object is and how the rest of the hand is held: start from
/// [`FingerPlantConfig::modular_hand`] and set the fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct FingerPlantConfig {
    /// The finger whose first joint the motor drives (a `Model::fingers` name).
    pub finger: String,
    /// Drive-joint travel θ_c (rad, > 0) from the start posture (the
    /// model's neutral posture) to the posture where the fingertip touches
    /// the object's surface.
    pub contact_angle: f64,
    /// Object stiffness k (N/m, > 0).
    pub object_stiffness: f64,
    /// Object damping c (N·s/m, ≥ 0).
    pub object_damping: f64,
    /// Stiffness of the posture servo (PD + gravity) holding every other
    /// coordinate at its start value (N·m/rad, ≥ 0).
    pub hold_stiffness: f64,
    /// Its damping (N·m·s/rad, ≥ 0).
    pub hold_damping: f64,
    /// Stick band ε (rad/s, ≥ 0) of the gear friction: joint speeds with
    /// |ω| < ε count as rest for the motor's friction (see
    /// [`MotorFingerPlant`]).
    pub stick_speed: f64,
    /// Simulation step (s, > 0); RK4.
    pub dt: f64,
}

impl FingerPlantConfig {
    /// The index finger of `modular_hand` closing θ_c = 30° onto a foam
    /// block of k = 2·10³ N/m, c = 20 N·s/m; the other joints held by
    /// k = 2 N·m/rad, d = 0.02 N·m·s/rad; the drive's stick band
    /// ε = 10 mrad/s ([`MODULAR_HAND_STICK_SPEED`]); dt = 0.1 ms.
    pub fn modular_hand() -> Self {
        Self {
            finger: "index".into(),
            contact_angle: 30f64.to_radians(),
            object_stiffness: 2e3,
            object_damping: 20.0,
            hold_stiffness: 2.0,
            hold_damping: 0.02,
            stick_speed: MODULAR_HAND_STICK_SPEED,
            dt: 1e-4,
        }
    }
}

/// One finger, motor-driven, closing on a compliant object.
///
/// Per step of dt, at voltage V held over the step:
/// 1. the armature current advances by the exact solution of
///    L dI/dt = V − R I − K_e N ω with the joint speed ω held
///    ([`DcMotor::step_current`]);
/// 2. the joint torques τ_d = η N (K_t I − B N ω − τ_f sgn ω)
///    ([`DcMotor::joint_torque`]) on the driven coordinate, a PD + gravity
///    servo ([`Pid::pd_gravity`]) on every other coordinate, and the object
///    force τ += J_linᵀ (−F n) ([`CompliantObject::force`] at the fingertip)
///    are held over the step while the rigid-body dynamics of the whole
///    model advance by one RK4 step (the motor's rotor inertia J_m N² is
///    added to the driven joint's armature).
///
/// Friction at the stall: the motor's τ_f sgn ω with a zero-width sign
/// chatters once the finger presses on the object (ω crosses 0 every few
/// steps), and the chatter ratchets the finger forwards until the force is
/// the friction-free η N K_t I / r: 0.26 N above the squeezing law with the
/// built-in motor (we measured 1.25 N for a 1 N target). So speeds below
/// the stick band ε are treated as rest (Karnopp's regularisation), where
/// [`DcMotor::joint_torque`] applies its at-rest rule: the static friction
/// opposes the motor's drive, at most |K_t I|. The held force is then the
/// one the squeeze calibration measures; the hysteresis of a real stuck
/// gear (any force inside ±η N τ_f / r holds) is not modelled.
///
/// The object's surface passes through the fingertip at the contact
/// posture q_c (driven coordinate at start + θ_c) with normal n along the
/// driven column of the tip Jacobian there, so the finger pushes straight
/// into it; the lever arm r = |J_lin,d(q_c)|.
#[derive(Debug, Clone)]
pub struct MotorFingerPlant {
    sim: Simulator,
    motor: DcMotor,
    object: CompliantObject,
    finger: usize,
    tip: usize,
    drive: usize,
    start_angle: f64,
    contact_angle: f64,
    lever_arm: f64,
    gravity_at_contact: f64,
    hold: Pid,
    stick_speed: f64,
    reference: Reference,
    data: DynamicsData,
    kinematics: hand_kinematics::Data,
    map: TipForceMap,
    tau: Vec<f64>,
    current: f64,
    force: f64,
    depth: f64,
    first_contact: Option<(f64, f64)>,
}

impl MotorFingerPlant {
    /// The plant of `model` (at its neutral posture, at rest, I = 0).
    /// Errors name the bad item: an unknown finger, a contact posture
    /// outside the joint limits, a bad stiffness, damping or step.
    pub fn new(mut model: Model, motor: DcMotor, config: &FingerPlantConfig) -> Result<Self> {
        check_positive("object distance (contact angle)", config.contact_angle)?;
        check_non_negative("hold stiffness", config.hold_stiffness)?;
        check_non_negative("hold damping", config.hold_damping)?;
        check_non_negative("stick speed", config.stick_speed)?;
        check_positive("simulation step dt", config.dt)?;
        let finger = model
            .fingers()
            .iter()
            .position(|f| f.name == config.finger)
            .ok_or_else(|| {
                let names: Vec<&str> = model.fingers().iter().map(|f| f.name.as_str()).collect();
                invalid(
                    format!("finger `{}`", config.finger),
                    format!("model `{}` has the fingers {names:?}", model.name),
                )
            })?;
        let drive = *model.fingers()[finger].coordinates.first().ok_or_else(|| {
            invalid(
                format!("finger `{}`", config.finger),
                "it has no coordinates",
            )
        })?;
        let tip = model.fingers()[finger].tip_frame;
        // The rotor's inertia reflected through the gears.
        let joint = model.coordinates()[drive].joint;
        let mut dynamics = model.joints()[joint].dynamics;
        let p = motor.parameters();
        dynamics.armature += p.rotor_inertia * p.gear_ratio * p.gear_ratio;
        model.set_joint_dynamics(joint, dynamics)?;

        let start: Vec<f64> = model.neutral().as_slice().to_vec();
        let mut contact = start.clone();
        contact[drive] += config.contact_angle;
        let limits = model.coordinates()[drive].limits;
        if contact[drive] > limits.upper {
            return Err(invalid(
                "object distance (contact angle)",
                format!(
                    "the contact posture {} rad of `{}` is beyond its upper limit {} rad",
                    contact[drive],
                    model.coordinates()[drive].name,
                    limits.upper
                ),
            )
            .into());
        }
        let mut kinematics = hand_kinematics::Data::new(&model);
        let mut map = TipForceMap::new(&model);
        forward_kinematics(&model, &mut kinematics, &contact)?;
        let surface = kinematics.frame_poses[tip].translation.vector;
        let column: Vector3<f64> = map
            .jacobian(&model, &kinematics, finger)?
            .fixed_view::<3, 1>(0, drive)
            .into();
        let lever_arm = column.norm();
        if lever_arm.is_nan() || lever_arm <= 1e-9 {
            return Err(invalid(
                format!("finger `{}`", config.finger),
                "its fingertip does not move with the driven joint",
            )
            .into());
        }
        let object = CompliantObject::new(
            config.object_stiffness,
            config.object_damping,
            surface,
            column,
        )?;
        let mut data = DynamicsData::new(&model);
        let gravity_at_contact = gravity(&model, &mut data, &contact)?[drive];
        let n = model.nq();
        let mut kp = vec![config.hold_stiffness; n];
        let mut kd = vec![config.hold_damping; n];
        kp[drive] = 0.0;
        kd[drive] = 0.0;
        let hold = Pid::pd_gravity(&model, &kp, &kd)?;
        let reference = Reference::hold(&model, &start)?;
        let sim = Simulator::new(model.clone(), IntegratorKind::Rk4, config.dt)?;
        Ok(Self {
            sim,
            motor,
            object,
            finger,
            tip,
            drive,
            start_angle: start[drive],
            contact_angle: config.contact_angle,
            lever_arm,
            gravity_at_contact,
            hold,
            stick_speed: config.stick_speed,
            reference,
            data,
            kinematics,
            map,
            tau: vec![0.0; n],
            current: 0.0,
            force: 0.0,
            depth: f64::NEG_INFINITY,
            first_contact: None,
        })
    }

    /// One step of dt at drive voltage `voltage` (V); allocates nothing.
    pub fn step(&mut self, voltage: f64) -> Result<()> {
        if !voltage.is_finite() {
            return Err(invalid("drive voltage", format!("{voltage} is not finite")).into());
        }
        let dt = self.sim.dt();
        let model = self.sim.model();
        let (q, qd) = (self.sim.q(), self.sim.qd());
        let speed = qd[self.drive];
        self.current = self.motor.step_current(voltage, self.current, speed, dt)?;
        let state = State::new(self.sim.time(), q, qd);
        self.hold.torque(
            model,
            &mut self.data,
            &state,
            &self.reference,
            &mut self.tau,
        )?;
        self.tau[self.drive] =
            self.motor
                .joint_torque_with_stiction(self.current, speed, self.stick_speed);
        forward_kinematics(model, &mut self.kinematics, q)?;
        let jacobian = self.map.jacobian(model, &self.kinematics, self.finger)?;
        let x = self.kinematics.frame_poses[self.tip].translation.vector;
        let mut v = Vector3::zeros();
        for (column, rate) in jacobian.column_iter().zip(qd) {
            v += column.fixed_rows::<3>(0) * *rate;
        }
        let (depth, force) = self.object.force(&x, &v);
        self.depth = depth;
        self.force = force;
        if depth > 0.0 && self.first_contact.is_none() {
            self.first_contact = Some((self.sim.time(), q[self.drive] - self.start_angle));
        }
        if force > 0.0 {
            add_transpose_force(jacobian, &(-force * self.object.normal), &mut self.tau)?;
        }
        self.sim.step(&self.tau)?;
        Ok(())
    }

    /// Simulation time (s).
    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Simulation step (s).
    pub fn dt(&self) -> f64 {
        self.sim.dt()
    }

    /// The armature current I (A) after the last step.
    pub fn current(&self) -> f64 {
        self.current
    }

    /// The object's normal force F (N) at the start of the last step.
    pub fn force(&self) -> f64 {
        self.force
    }

    /// The penetration δ (m) at the start of the last step (< 0: a gap).
    pub fn penetration(&self) -> f64 {
        self.depth
    }

    /// The driven joint's travel from the start posture (rad).
    pub fn drive_angle(&self) -> f64 {
        self.sim.q()[self.drive] - self.start_angle
    }

    /// The driven joint's speed (rad/s).
    pub fn drive_speed(&self) -> f64 {
        self.sim.qd()[self.drive]
    }

    /// (time, drive travel) at the first step with δ > 0: the true contact.
    pub fn first_contact(&self) -> Option<(f64, f64)> {
        self.first_contact
    }

    /// θ_c, the travel at which the fingertip reaches the surface (rad).
    pub fn contact_angle(&self) -> f64 {
        self.contact_angle
    }

    /// Lever arm r = |J_lin,d(q_c)| of the driven joint to the fingertip (m).
    pub fn lever_arm(&self) -> f64 {
        self.lever_arm
    }

    /// The gravity torque G_d(q_c) on the driven joint at the contact
    /// posture (N·m).
    pub fn gravity_at_contact(&self) -> f64 {
        self.gravity_at_contact
    }

    /// The static fingertip force at stall against the object at current I:
    /// F = (η N (K_t I − τ_f) − G_d(q_c)) / r, clamped at 0 — the law the
    /// controller's force calibration has to learn (N).
    pub fn static_force(&self, current: f64) -> f64 {
        ((self.motor.joint_torque(current, 0.0) - self.gravity_at_contact) / self.lever_arm)
            .max(0.0)
    }

    /// The motor.
    pub fn motor(&self) -> &DcMotor {
        &self.motor
    }

    /// The object.
    pub fn object(&self) -> &CompliantObject {
        &self.object
    }

    /// The model (with the rotor armature on the driven joint).
    pub fn model(&self) -> &Model {
        self.sim.model()
    }

    /// The driven coordinate.
    pub fn drive_coordinate(&self) -> usize {
        self.drive
    }
}
