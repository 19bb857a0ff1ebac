//! One grasp in progress: the world with the hand and the object, and the
//! closed loop that drives the hand (a hand-control law tracking the
//! minimum-jerk close of [`crate::grasp`], torques clamped to the joints'
//! effort limits; under `CurrentFeedback` the finger motors of
//! [`crate::finger_motors`] on the flexion coordinates), stepped one time
//! step at a time. [`crate::grasp::run_grasp`]
//! drives it through the protocol; a bench steps it directly.

use hand_control::trajectory::JointTrajectory;
use hand_control::{Controller, HybridPostureForce, Pid, Reference, State};
use hand_dynamics::DynamicsData;
use hand_kinematics::{forward_kinematics, Model};
use nalgebra::{Isometry3, Vector3};

use crate::contacts::ObjectContacts;
use crate::error::Result;
use crate::finger_motors::{FingerMotor, FingerMotors};
use crate::grasp::{
    check_config, clear_start, control, kinematics, quaternion_wxyz, stable_gains, ContactSample,
    GraspConfig, GraspController, GraspPhase, GraspPlacement, GraspSample,
};
use crate::object::SimObject;
use crate::world::{HandHandle, ObjectHandle, SimWorld};

/// A grasp in progress (see the module).
pub struct GraspTrial {
    world: SimWorld,
    object: ObjectHandle,
    hand: HandHandle,
    /// The hand's model with gravity in the palm frame, as the law sees it.
    control_model: Model,
    controller: Box<dyn Controller>,
    reference: Reference,
    closing: JointTrajectory,
    data: DynamicsData,
    q: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
    effort: Vec<f64>,
    contacts: ObjectContacts,
    gains: (f64, f64),
    motors: Option<FingerMotors>,
    /// Under `Hybrid`: the fingertip force F_d (N) and the ramp time (s).
    squeeze: Option<(f64, f64)>,
}

impl GraspTrial {
    /// The hand `model` open at `placement` with `object` in it, at rest
    /// (errors for a bad configuration, a start pose that interpenetrates
    /// the hand, or gains that cannot be made stable).
    pub fn new(
        model: &Model,
        object: &SimObject,
        placement: &GraspPlacement,
        config: &GraspConfig,
    ) -> Result<Self> {
        check_config(config)?;
        let palm = placement.palm_pose(&config.gravity);
        let driven;
        let model = match config.controller {
            GraspController::Pd | GraspController::Hybrid => model,
            GraspController::CurrentFeedback => {
                driven = FingerMotors::with_rotor_armature(model, placement)?;
                &driven
            }
        };
        let (world, object_handle, hand) = clear_start(model, object, placement, config, &palm)?;
        let mut control_model = model.clone();
        control_model
            .set_gravity(palm.rotation.inverse() * config.gravity)
            .map_err(|e| kinematics(model, e))?;
        let nq = model.nq();
        let (stiffness, damping) = stable_gains(&control_model, &placement.open, config)?;
        // The PD law drives every coordinate; under `CurrentFeedback` the
        // motors then replace its torques on the flexion coordinates.
        let (kp, kd) = (vec![stiffness; nq], vec![damping; nq]);
        let controller: Box<dyn Controller> = match config.controller {
            GraspController::Hybrid => {
                Box::new(HybridPostureForce::new(&control_model, &kp, &kd, true).map_err(control)?)
            }
            _ => Box::new(Pid::pd_gravity(&control_model, &kp, &kd).map_err(control)?),
        };
        let squeeze = (config.controller == GraspController::Hybrid)
            .then_some((config.target_force, config.close_duration));
        let motors = match config.controller {
            GraspController::Pd | GraspController::Hybrid => None,
            GraspController::CurrentFeedback => Some(FingerMotors::new(
                &control_model,
                placement,
                config.target_force,
                config.dt,
            )?),
        };
        let reference = Reference::hold(&control_model, &placement.open).map_err(control)?;
        let closing = JointTrajectory::rest_to_rest(
            &control_model,
            &placement.open,
            &placement.closed,
            0.0,
            config.close_duration,
        )
        .map_err(control)?;
        let data = DynamicsData::new(&control_model);
        let effort = model
            .coordinates()
            .iter()
            .map(|c| c.limits.effort)
            .collect();
        Ok(Self {
            world,
            object: object_handle,
            hand,
            control_model,
            controller,
            reference,
            closing,
            data,
            q: vec![0.0; nq],
            qd: vec![0.0; nq],
            tau: vec![0.0; nq],
            effort,
            contacts: ObjectContacts::new(),
            gains: (stiffness, damping),
            motors,
            squeeze,
        })
    }

    /// One time step with the push `push` (N, world axes) on the object:
    /// the law's torques at the current state, the world step, then the
    /// object's contacts.
    pub fn step(&mut self, push: &Vector3<f64>) -> Result<()> {
        let world = &mut self.world;
        world.push_object(self.object, push, &Vector3::zeros());
        world.hand_state(self.hand, &mut self.q, &mut self.qd)?;
        let reference = &mut self.reference;
        self.closing
            .trajectory()
            .sample(
                world.time(),
                &mut reference.q,
                &mut reference.qd,
                &mut reference.qdd,
            )
            .map_err(control)?;
        if let Some((force, ramp)) = self.squeeze {
            let time = self.world.time();
            self.aim_fingertips(force * (time / ramp).min(1.0))?;
        }
        let world = &mut self.world;
        let reference = &self.reference;
        self.controller
            .torque(
                &self.control_model,
                &mut self.data,
                &State::new(world.time(), &self.q, &self.qd),
                reference,
                &mut self.tau,
            )
            .map_err(control)?;
        if let Some(motors) = &mut self.motors {
            motors.step(world.time(), &self.q, &self.qd, &mut self.tau)?;
        }
        for (t, limit) in self.tau.iter_mut().zip(&self.effort) {
            if limit.is_finite() {
                *t = t.clamp(-limit, *limit);
            }
        }
        world.set_hand_torques(self.hand, &self.tau)?;
        world.step()?;
        world.object_contacts(self.object, &mut self.contacts);
        Ok(())
    }

    /// Sets each fingertip's force reference to `force` (N) towards the
    /// object's centre, in the palm frame of the control model: F_d,f =
    /// F (c − p_f) / ‖c − p_f‖ at the tip position p_f of the current q.
    fn aim_fingertips(&mut self, force: f64) -> Result<()> {
        let frames = &mut self.data.kinematics;
        forward_kinematics(&self.control_model, frames, &self.q)
            .map_err(|e| kinematics(&self.control_model, e))?;
        let palm = self.world.hand_base_pose(self.hand);
        let centre =
            palm.inverse_transform_point(&self.world.pose(self.object).translation.vector.into());
        let fingers = self.control_model.fingers();
        for (tip, finger) in self.reference.tips.iter_mut().zip(fingers) {
            let towards = centre.coords - frames.frame_poses[finger.tip_frame].translation.vector;
            tip.force = towards
                .try_normalize(1e-9)
                .map_or(Vector3::zeros(), |u| force * u);
        }
        Ok(())
    }

    /// The finger motors under `CurrentFeedback`, in the model's finger
    /// order (empty under `Pd`).
    pub fn finger_motors(&self) -> &[FingerMotor] {
        self.motors.as_ref().map_or(&[], |m| m.motors())
    }

    /// The object's contacts over the last step.
    pub fn contacts(&self) -> &ObjectContacts {
        &self.contacts
    }

    /// The object in the trial's world.
    pub fn object(&self) -> ObjectHandle {
        self.object
    }

    /// The object's pose in the world.
    pub fn object_pose(&self) -> Isometry3<f64> {
        self.world.pose(self.object)
    }

    /// The palm's pose in the world.
    pub fn palm_pose(&self) -> Isometry3<f64> {
        self.world.hand_base_pose(self.hand)
    }

    /// The simulated world.
    pub fn world(&self) -> &SimWorld {
        &self.world
    }

    /// The PD gains (K_p, K_d) in use.
    pub fn gains(&self) -> (f64, f64) {
        self.gains
    }

    /// The trial's state now, as a recorded sample.
    pub fn sample(&self, phase: GraspPhase) -> GraspSample {
        let model = self.world.hand(self.hand).model();
        let pose = self.object_pose();

        let mut finger_forces = vec![0.0; model.fingers().len()];
        let mut palm_force = 0.0;
        let mut links = Vec::with_capacity(self.contacts.links().len());
        for link in self.contacts.links() {
            match link.part.finger {
                Some(f) => finger_forces[f] += link.normal_force,
                None if link.part.joint.is_none() => palm_force += link.normal_force,
                None => {}
            }
            links.push(ContactSample {
                link: link.part.joint.map_or_else(
                    || "palm".to_string(),
                    |j| model.joints()[j].body_name.clone(),
                ),
                finger: link.part.finger.map(|f| model.fingers()[f].name.clone()),
                point: link.point.into(),
                force: link.force.into(),
                torque: link.torque.into(),
                normal_force: link.normal_force,
                friction_force: link.friction_force,
                touching: link.touching(),
            });
        }
        GraspSample {
            time: self.world.time(),
            phase,
            q: self.q.clone(),
            qd: self.qd.clone(),
            object_position: pose.translation.vector.into(),
            object_orientation: quaternion_wxyz(&pose.rotation),
            status: self.contacts.status(),
            finger_forces,
            palm_force,
            contacts: links,
        }
    }
}
