//! One grasp in progress: the world with the hand and the object, and the
//! closed loop that drives the hand (a [`GraspLaw`]: a hand-control law
//! tracking its reference schedule, torques clamped to the joints' effort
//! limits; under `CurrentFeedback` the finger motors of
//! [`crate::finger_motors`] on the flexion coordinates), stepped one time
//! step at a time. [`crate::grasp::run_grasp_trial`] drives it through the
//! palm-up protocol and [`crate::pick::run_pick`] through the pick
//! protocol, whose palm moves along a [`PalmPath`] (simulated in the
//! frame that moves with the palm, see [`crate::palm_path`]) and whose law
//! starts when the close does; a bench steps it directly.

use hand_control::{Reference, State};
use hand_dynamics::DynamicsData;
use hand_kinematics::Model;
use nalgebra::{Isometry3, Vector3};

use crate::contacts::ObjectContacts;
use crate::error::control;
use crate::error::Result;
use crate::finger_motors::{FingerMotor, FingerMotors};
use crate::grasp_config::{check_config, stable_gains};
use crate::grasp_config::{GraspConfig, GraspController};
use crate::grasp_law::{gravity_in_palm, GraspLaw, ScheduleView};
use crate::grasp_placement::clear_start;
use crate::grasp_placement::GraspPlacement;
use crate::grasp_record::quaternion_wxyz;
use crate::grasp_record::{ContactSample, TrialPhase, TrialSample};
use crate::object::SimObject;
use crate::palm_path::PalmPath;
use crate::pick_scene::PickScene;
use crate::world::{HandHandle, ObjectHandle, SimWorld};

/// How a trial's world starts.
#[derive(Clone, Copy)]
enum Start<'a> {
    /// The palm facing up at the world origin, the object at the
    /// placement's pose in it, cleared of the open hand (no table).
    PalmUp,
    /// The pick scene: the object on the table, the palm at its pre-grasp.
    Pick(&'a PickScene),
}

impl Start<'_> {
    fn palm(&self, placement: &GraspPlacement, gravity: &Vector3<f64>) -> Isometry3<f64> {
        match self {
            Self::PalmUp => placement.palm_pose(gravity),
            Self::Pick(scene) => scene.palm,
        }
    }
}

/// The hand a ready-made law `config.controller` runs (`model`, with the
/// finger motors' rotor armature under `CurrentFeedback`) and its control
/// model (gravity in the frame of the palm at `palm`).
fn ready_made_models(
    model: &Model,
    placement: &GraspPlacement,
    config: &GraspConfig,
    palm: &Isometry3<f64>,
) -> Result<(Model, Model)> {
    let model = match config.controller {
        GraspController::Pd | GraspController::Hybrid => model.clone(),
        GraspController::CurrentFeedback => FingerMotors::with_rotor_armature(model, placement)?,
    };
    let control_model = gravity_in_palm(&model, palm, &config.gravity)?;
    Ok((model, control_model))
}

/// The PD gains (K_p, K_d) the ready-made law `config.controller` runs
/// with from `placement` under the palm-up protocol: the configured ones,
/// halved until the 1 ms step is stable for the hand it drives.
pub(crate) fn ready_made_gains(
    model: &Model,
    placement: &GraspPlacement,
    config: &GraspConfig,
) -> Result<(f64, f64)> {
    check_config(config)?;
    let palm = placement.palm_pose(&config.gravity);
    let (_, control_model) = ready_made_models(model, placement, config, &palm)?;
    stable_gains(&control_model, &placement.open, config)
}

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
    /// Gravity in the world (m/s²).
    gravity: Vector3<f64>,
    /// The palm's path under the pick protocol.
    path: Option<PalmPath>,
    /// World time (s) at which the law's clock starts (the close).
    law_start: f64,
    /// The palm's translation d(t) now.
    offset: Vector3<f64>,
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
        Self::ready_made(model, object, placement, config, Start::PalmUp)
    }

    /// The pick protocol's trial: `scene`'s object on the table and the
    /// hand open at `placement.open` at the pre-grasp, driven by the
    /// ready-made law `config.controller`, whose close starts at
    /// `close_start` (s); before it the law holds the open posture and the
    /// finger motors are off.
    pub fn picking(
        model: &Model,
        object: &SimObject,
        placement: &GraspPlacement,
        scene: &PickScene,
        config: &GraspConfig,
        close_start: f64,
    ) -> Result<Self> {
        let mut trial = Self::ready_made(model, object, placement, config, Start::Pick(scene))?;
        trial.law_start = close_start;
        Ok(trial)
    }

    /// [`GraspTrial::picking`] driven by `law` (see [`GraspTrial::with_law`]);
    /// its schedule sees the time since the close started.
    pub fn picking_with_law(
        model: &Model,
        object: &SimObject,
        placement: &GraspPlacement,
        scene: &PickScene,
        config: &GraspConfig,
        close_start: f64,
        law: GraspLaw,
    ) -> Result<Self> {
        check_config(config)?;
        let control_model = gravity_in_palm(model, &scene.palm, &config.gravity)?;
        let mut trial = Self::build(
            model,
            control_model,
            object,
            placement,
            config,
            law,
            Start::Pick(scene),
        )?;
        trial.law_start = close_start;
        Ok(trial)
    }

    fn ready_made(
        model: &Model,
        object: &SimObject,
        placement: &GraspPlacement,
        config: &GraspConfig,
        start: Start<'_>,
    ) -> Result<Self> {
        check_config(config)?;
        let palm = start.palm(placement, &config.gravity);
        let (model, control_model) = ready_made_models(model, placement, config, &palm)?;
        let gains = stable_gains(&control_model, &placement.open, config)?;
        let law =
            GraspLaw::ready_made(config.controller, &control_model, placement, config, gains)?;
        Self::build(&model, control_model, object, placement, config, law, start)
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
        let palm = placement.palm_pose(&config.gravity);
        let control_model = gravity_in_palm(model, &palm, &config.gravity)?;
        Self::build(
            model,
            control_model,
            object,
            placement,
            config,
            law,
            Start::PalmUp,
        )
    }

    fn build(
        model: &Model,
        control_model: Model,
        object: &SimObject,
        placement: &GraspPlacement,
        config: &GraspConfig,
        law: GraspLaw,
        start: Start<'_>,
    ) -> Result<Self> {
        let (world, object_handle, hand, path) = match start {
            Start::PalmUp => {
                let palm = placement.palm_pose(&config.gravity);
                let (world, object, hand) = clear_start(model, object, placement, config, &palm)?;
                (world, object, hand, None)
            }
            Start::Pick(scene) => {
                let [retreat, _, _] = scene.path.sample(0.0)?;
                let mut world = SimWorld::with_table(config.gravity, config.dt)?;
                world.place_table(&-retreat)?;
                let pose = nalgebra::Translation3::from(-retreat) * scene.object;
                let object_handle = world.add_object(object, &pose)?;
                let hand = world.add_hand(model, &scene.palm, &placement.open)?;
                world.check_start_overlap(object_handle, &object.name)?;
                (world, object_handle, hand, Some(scene.path.clone()))
            }
        };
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
            gravity: config.gravity,
            offset: match &path {
                Some(path) => path.sample(0.0)?[0],
                None => Vector3::zeros(),
            },
            path,
            law_start: 0.0,
        })
    }

    /// One time step with the push `push` (N, world axes) on the object:
    /// the schedule's reference and the law's torques at the current
    /// state, the world step, then the object's contacts.
    pub fn step(&mut self, push: &Vector3<f64>) -> Result<()> {
        let world = &mut self.world;
        world.push_object(self.object, push, &Vector3::zeros());
        world.hand_state(self.hand, &mut self.q, &mut self.qd)?;
        if let Some(path) = &self.path {
            let (now, dt) = (world.time(), world.dt());
            let [next, _, _] = path.sample(now + dt)?;
            let [_, _, acceleration] = path.sample(now + 0.5 * dt)?;
            world.move_table(&-next)?;
            world.set_gravity(&(self.gravity - acceleration))?;
            self.offset = next;
        }
        let started = world.time() >= self.law_start;
        let time = (world.time() - self.law_start).max(0.0);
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
        if let Some(motors) = self.law.motors.as_mut().filter(|_| started) {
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

    /// The object's pose in the simulated world: the world's, less the
    /// palm's translation [`GraspTrial::palm_offset`] under the pick
    /// protocol (so relative to the palm).
    pub fn object_pose(&self) -> Isometry3<f64> {
        self.world.pose(self.object)
    }

    /// The palm's pose in the simulated world (at the grasp, under the
    /// pick protocol).
    pub fn palm_pose(&self) -> Isometry3<f64> {
        self.world.hand_base_pose(self.hand)
    }

    /// The palm's translation d(t) from its pose at the grasp now (zero
    /// under the palm-up protocol).
    pub fn palm_offset(&self) -> Vector3<f64> {
        self.offset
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
    pub fn sample(&self, phase: TrialPhase) -> TrialSample {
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
        TrialSample {
            time: self.world.time(),
            phase,
            q: self.q.clone(),
            qd: self.qd.clone(),
            object_position: pose.translation.vector.into(),
            object_orientation: quaternion_wxyz(&pose.rotation),
            palm_offset: self.offset.into(),
            status: self.contacts.status(),
            finger_forces,
            palm_force,
            contacts: links,
        }
    }
}
