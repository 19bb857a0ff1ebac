//! One grasp in progress: the world with the hand and the object, and the
//! closed loop that drives the hand (a [`GraspLaw`]: a hand-control law
//! tracking its reference schedule, torques clamped to the joints' effort
//! limits; under `CurrentFeedback` the finger motors of
//! [`crate::finger_motors`] on the flexion coordinates), stepped one time
//! step at a time. [`crate::grasp::run_grasp`] drives it through the
//! protocol; a bench steps it directly.

use hand_control::{Reference, State};
use hand_dynamics::DynamicsData;
use hand_kinematics::Model;
use nalgebra::{Isometry3, Vector3};

use crate::contacts::ObjectContacts;
use crate::error::Result;
use crate::finger_motors::{FingerMotor, FingerMotors};
use crate::grasp::{
    check_config, clear_start, control, quaternion_wxyz, stable_gains, ContactSample, GraspConfig,
    GraspController, GraspPhase, GraspPlacement, GraspSample,
};
use crate::grasp_law::{control_model, GraspLaw, ScheduleView};
use crate::object::SimObject;
use crate::world::{HandHandle, ObjectHandle, SimWorld};

/// A grasp in progress (see the module).
pub struct GraspTrial {
    world: SimWorld,
    object: ObjectHandle,
    hand: HandHandle,
    /// The hand's model with gravity in the palm frame, as the law sees it.
    control_model: Model,
    placement: GraspPlacement,
    law: GraspLaw,
    reference: Reference,
    data: DynamicsData,
    q: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
    effort: Vec<f64>,
    contacts: ObjectContacts,
}

impl GraspTrial {
    /// The hand `model` open at `placement` with `object` in it, at rest,
    /// driven by the ready-made law `config.controller` (errors for a bad
    /// configuration, a start pose that interpenetrates the hand, or gains
    /// that cannot be made stable).
    pub fn new(
        model: &Model,
        object: &SimObject,
        placement: &GraspPlacement,
        config: &GraspConfig,
    ) -> Result<Self> {
        check_config(config)?;
        let driven;
        let model = match config.controller {
            GraspController::Pd | GraspController::Hybrid => model,
            GraspController::CurrentFeedback => {
                driven = FingerMotors::with_rotor_armature(model, placement)?;
                &driven
            }
        };
        let control_model = control_model(model, placement, config)?;
        let gains = stable_gains(&control_model, &placement.open, config)?;
        let law =
            GraspLaw::ready_made(config.controller, &control_model, placement, config, gains)?;
        Self::build(model, control_model, object, placement, config, law)
    }

    /// The hand `model` open at `placement` with `object` in it, at rest,
    /// driven by `law` (`config.controller`, the gains and the target force
    /// are not used). The law's controller is called with the model whose
    /// gravity is in the palm frame ([`ScheduleView::model`]).
    pub fn with_law(
        model: &Model,
        object: &SimObject,
        placement: &GraspPlacement,
        config: &GraspConfig,
        law: GraspLaw,
    ) -> Result<Self> {
        check_config(config)?;
        let control_model = control_model(model, placement, config)?;
        Self::build(model, control_model, object, placement, config, law)
    }

    fn build(
        model: &Model,
        control_model: Model,
        object: &SimObject,
        placement: &GraspPlacement,
        config: &GraspConfig,
        law: GraspLaw,
    ) -> Result<Self> {
        let palm = placement.palm_pose(&config.gravity);
        let (world, object_handle, hand) = clear_start(model, object, placement, config, &palm)?;
        let nq = model.nq();
        let reference = Reference::hold(&control_model, &placement.open).map_err(control)?;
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
            placement: placement.clone(),
            law,
            reference,
            data,
            q: vec![0.0; nq],
            qd: vec![0.0; nq],
            tau: vec![0.0; nq],
            effort,
            contacts: ObjectContacts::new(),
        })
    }

    /// One time step with the push `push` (N, world axes) on the object:
    /// the schedule's reference and the law's torques at the current
    /// state, the world step, then the object's contacts.
    pub fn step(&mut self, push: &Vector3<f64>) -> Result<()> {
        let world = &mut self.world;
        world.push_object(self.object, push, &Vector3::zeros());
        world.hand_state(self.hand, &mut self.q, &mut self.qd)?;
        let time = world.time();
        let palm = world.hand_base_pose(self.hand);
        let view = ScheduleView {
            time,
            q: &self.q,
            qd: &self.qd,
            model: &self.control_model,
            placement: &self.placement,
            object_in_palm: palm.inverse() * world.pose(self.object),
        };
        self.law.schedule.update(&view, &mut self.reference)?;
        self.law
            .controller
            .torque(
                &self.control_model,
                &mut self.data,
                &State::new(time, &self.q, &self.qd),
                &self.reference,
                &mut self.tau,
            )
            .map_err(control)?;
        if let Some(motors) = &mut self.law.motors {
            motors.step(time, &self.q, &self.qd, &mut self.tau)?;
        }
        for (t, limit) in self.tau.iter_mut().zip(&self.effort) {
            if limit.is_finite() {
                *t = t.clamp(-limit, *limit);
            }
        }
        let world = &mut self.world;
        world.set_hand_torques(self.hand, &self.tau)?;
        world.step()?;
        world.object_contacts(self.object, &mut self.contacts);
        Ok(())
    }

    /// The law's name.
    pub fn law_name(&self) -> &str {
        self.law.name()
    }

    /// The finger motors under `CurrentFeedback`, in the model's finger
    /// order (empty under `Pd`).
    pub fn finger_motors(&self) -> &[FingerMotor] {
        self.law.motors.as_ref().map_or(&[], |m| m.motors())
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

    /// The PD gains (K_p, K_d) of a ready-made law (none for a caller's
    /// law).
    pub fn gains(&self) -> Option<(f64, f64)> {
        self.law.gains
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
