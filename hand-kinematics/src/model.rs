//! The immutable description of a hand: a kinematic tree in topological order.

use crate::Pose;
use hand_check::InputError;
use std::collections::HashMap;

use nalgebra::{DMatrix, DVector, Unit, Vector3};
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::error::{check_finite, check_len, KinematicsError, Result};
use crate::frame::{Finger, Frame, FrameKind};
use crate::geometry::Geometry;
use crate::inertia::LinkInertia;
use crate::joint::{Coupling, Joint, JointDynamics, JointKind, JointLimits};

/// An independent coordinate qᵢ: the position of a leader joint, which its
/// mimic (follower) joints follow through their [`Coupling`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coordinate {
    /// The leader joint's name.
    pub name: String,
    /// The leader joint's index.
    pub joint: usize,
    /// Limits of qᵢ (the leader joint's limits).
    pub limits: JointLimits,
}

/// A hand: `nj` physical joints in topological order (every parent index is
/// smaller than its child's), `nq ≤ nj` independent coordinates, named frames,
/// fingers and collision geometry.
///
/// Build one with [`ModelBuilder`], from a D-H hand file
/// ([`crate::HandFile`]), from a URDF ([`Model::from_urdf_file`]) or take a
/// built-in one ([`crate::builtin`]). A model is immutable and cheap to share
/// (`Clone + Send + Sync`); per-call buffers live in [`crate::Data`].
///
/// Deserializing validates: a `Model` read by serde (a `model.json`, say)
/// goes through [`Model::validate`] (`#[serde(try_from = …)]`), so a
/// tampered file is an error naming the offending item, never a model that
/// panics on an out-of-range index later.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "UncheckedModel")]
pub struct Model {
    /// Model name.
    pub name: String,
    pub(crate) base_name: String,
    pub(crate) base_inertia: LinkInertia,
    pub(crate) joints: Vec<Joint>,
    pub(crate) coordinates: Vec<Coordinate>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) fingers: Vec<Finger>,
    pub(crate) geometries: Vec<Geometry>,
    pub(crate) gravity: Vector3<f64>,
}

/// The fields of a [`Model`] as serde reads them, before
/// [`Model::validate`]; only [`TryFrom`] turns one into a `Model`.
#[derive(Deserialize)]
struct UncheckedModel {
    name: String,
    base_name: String,
    base_inertia: LinkInertia,
    joints: Vec<Joint>,
    coordinates: Vec<Coordinate>,
    frames: Vec<Frame>,
    fingers: Vec<Finger>,
    geometries: Vec<Geometry>,
    gravity: Vector3<f64>,
}

impl TryFrom<UncheckedModel> for Model {
    type Error = KinematicsError;

    /// The model of the deserialized fields if [`Model::validate`] accepts
    /// it, else its error.
    fn try_from(m: UncheckedModel) -> Result<Self> {
        let model = Model {
            name: m.name,
            base_name: m.base_name,
            base_inertia: m.base_inertia,
            joints: m.joints,
            coordinates: m.coordinates,
            frames: m.frames,
            fingers: m.fingers,
            geometries: m.geometries,
            gravity: m.gravity,
        };
        model.validate()?;
        Ok(model)
    }
}

impl Model {
    /// Number of physical joints nj.
    pub fn nj(&self) -> usize {
        self.joints.len()
    }

    /// Number of independent coordinates nq (the length of `q`).
    pub fn nq(&self) -> usize {
        self.coordinates.len()
    }

    /// Name of the fixed base (palm) link.
    pub fn base_name(&self) -> &str {
        &self.base_name
    }

    /// Inertia of the base link (not moved by any joint).
    pub fn base_inertia(&self) -> &LinkInertia {
        &self.base_inertia
    }

    /// Physical joints in topological order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Independent coordinates, in the order of `q`.
    pub fn coordinates(&self) -> &[Coordinate] {
        &self.coordinates
    }

    /// Named frames (bodies, fingertips, operational frames).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Fingers, each a chain from the palm to a fingertip frame.
    pub fn fingers(&self) -> &[Finger] {
        &self.fingers
    }

    /// Collision geometry.
    pub fn geometries(&self) -> &[Geometry] {
        &self.geometries
    }

    /// Gravity in the base frame (m/s²), default (0, 0, −9.81).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Sets gravity in the base frame (m/s²).
    pub fn set_gravity(&mut self, gravity: Vector3<f64>) -> Result<()> {
        check_finite("gravity", gravity.as_slice())?;
        self.gravity = gravity;
        Ok(())
    }

    /// Sets the damping, friction and armature of joint `joint`; each must be
    /// finite and ≥ 0.
    pub fn set_joint_dynamics(&mut self, joint: usize, dynamics: JointDynamics) -> Result<()> {
        let name = match self.joints.get(joint) {
            Some(j) => j.name.clone(),
            None => {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what: "joint index".into(),
                    reason: format!("{joint} ≥ {} joints", self.joints.len()),
                }))
            }
        };
        let values = [dynamics.damping, dynamics.friction, dynamics.armature];
        check_finite(&format!("dynamics of joint `{name}`"), &values)?;
        if values.iter().any(|v| *v < 0.0) {
            return Err(KinematicsError::Input(InputError::InvalidParameter {
                what: format!("dynamics of joint `{name}`"),
                reason: "damping, friction and armature must be ≥ 0".into(),
            }));
        }
        self.joints[joint].dynamics = dynamics;
        Ok(())
    }

    /// Sets the inertia of the body moved by joint `joint` (mass ≥ 0, centre
    /// of mass and rotational inertia finite, as [`ModelBuilder`] requires):
    /// for payloads and parameter studies on a built model.
    pub fn set_link_inertia(&mut self, joint: usize, inertia: LinkInertia) -> Result<()> {
        let Some(j) = self.joints.get(joint) else {
            return Err(KinematicsError::Input(InputError::InvalidParameter {
                what: "joint index".into(),
                reason: format!("{joint} ≥ {} joints", self.joints.len()),
            }));
        };
        validate_inertia(&format!("inertia of body `{}`", j.body_name), &inertia)?;
        self.joints[joint].inertia = inertia;
        Ok(())
    }

    /// Re-checks what [`ModelBuilder::build`] guarantees, for a model that
    /// did not come out of it (deserialized from JSON, say): joints in
    /// topological order (parent index < own index), unique joint and body
    /// names, finite placements with orthonormal rotations, finite unit
    /// axes, ordered limits, finite inertias with mass ≥ 0, finite dynamics,
    /// couplings θ_j = ratio·q\[coordinate\] + offset with a coordinate < nq
    /// and finite ratio and offset, coordinates whose leader joint exists and
    /// maps onto them with ratio 1 and offset 0, frames and geometries on
    /// existing bodies, fingers whose tip frame exists and whose joint and
    /// coordinate lists are the tip's chain, and finite gravity. The error
    /// names the offending item.
    pub fn validate(&self) -> Result<()> {
        let invalid = |what: String, reason: String| {
            KinematicsError::Input(InputError::InvalidParameter { what, reason })
        };
        let nj = self.joints.len();
        let nq = self.coordinates.len();
        let mut names: HashMap<&str, usize> = HashMap::new();
        let mut bodies: HashMap<&str, usize> = HashMap::new();
        bodies.insert(self.base_name.as_str(), usize::MAX);
        for (j, joint) in self.joints.iter().enumerate() {
            let what = format!("joint `{}`", joint.name);
            if names.insert(joint.name.as_str(), j).is_some() {
                return Err(KinematicsError::DuplicateName {
                    kind: "joint",
                    name: joint.name.clone(),
                });
            }
            if bodies.insert(joint.body_name.as_str(), j).is_some() {
                return Err(KinematicsError::DuplicateName {
                    kind: "body",
                    name: joint.body_name.clone(),
                });
            }
            if let Some(p) = joint.parent {
                if p >= j {
                    return Err(invalid(
                        format!("parent of {what}"),
                        format!("joint index {p} is not before joint {j} (topological order)"),
                    ));
                }
            }
            validate_joint_data(
                &what,
                &joint.body_name,
                &joint.placement,
                &joint.axis,
                &joint.limits,
                &joint.inertia,
                &joint.dynamics,
            )?;
            if (joint.axis.norm() - 1.0).abs() > 1e-9 {
                return Err(invalid(
                    format!("axis of {what}"),
                    format!("norm {} is not 1", joint.axis.norm()),
                ));
            }
            let c = joint.coupling;
            if c.coordinate >= nq {
                return Err(invalid(
                    format!("coupling of {what}"),
                    format!("coordinate {} ≥ {nq} coordinates", c.coordinate),
                ));
            }
            check_finite(&format!("coupling of {what}"), &[c.ratio, c.offset])?;
        }
        for (i, coordinate) in self.coordinates.iter().enumerate() {
            let what = format!("coordinate `{}`", coordinate.name);
            let leader = self.joints.get(coordinate.joint).ok_or_else(|| {
                invalid(
                    what.clone(),
                    format!("leader joint index {} ≥ {nj} joints", coordinate.joint),
                )
            })?;
            let c = leader.coupling;
            if leader.name != coordinate.name
                || c.coordinate != i
                || c.ratio != 1.0
                || c.offset != 0.0
            {
                return Err(invalid(
                    what,
                    format!(
                        "its leader joint `{}` does not map onto it (coupling {c:?})",
                        leader.name
                    ),
                ));
            }
            validate_limits(&what, &coordinate.limits)?;
        }
        validate_inertia("inertia of the base", &self.base_inertia)?;
        let mut frame_names: HashMap<&str, usize> = HashMap::new();
        for (k, f) in self.frames.iter().enumerate() {
            if frame_names.insert(f.name.as_str(), k).is_some() {
                return Err(KinematicsError::DuplicateName {
                    kind: "frame",
                    name: f.name.clone(),
                });
            }
            validate_pose(&format!("placement of frame `{}`", f.name), &f.placement)?;
            if matches!(f.parent, Some(p) if p >= nj) {
                return Err(invalid(
                    format!("frame `{}`", f.name),
                    format!("parent joint index {:?} ≥ {nj} joints", f.parent),
                ));
            }
        }
        for g in &self.geometries {
            validate_pose(&format!("placement of geometry `{}`", g.name), &g.placement)?;
            if matches!(g.parent, Some(p) if p >= nj) {
                return Err(invalid(
                    format!("geometry `{}`", g.name),
                    format!("parent joint index {:?} ≥ {nj} joints", g.parent),
                ));
            }
        }
        for finger in &self.fingers {
            let what = format!("finger `{}`", finger.name);
            let tip = self.frames.get(finger.tip_frame).ok_or_else(|| {
                invalid(
                    what.clone(),
                    format!(
                        "tip frame {} ≥ {} frames",
                        finger.tip_frame,
                        self.frames.len()
                    ),
                )
            })?;
            let chain = self.chain_to(tip.parent);
            let mut coordinates: Vec<usize> = chain
                .iter()
                .map(|&j| self.joints[j].coupling.coordinate)
                .collect();
            coordinates.sort_unstable();
            coordinates.dedup();
            if finger.joints != chain || finger.coordinates != coordinates {
                return Err(invalid(
                    what,
                    format!(
                        "joints {:?} / coordinates {:?} are not the chain {chain:?} / {coordinates:?} of its tip frame",
                        finger.joints, finger.coordinates
                    ),
                ));
            }
        }
        Ok(check_finite("gravity", self.gravity.as_slice())?)
    }

    /// Index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| KinematicsError::UnknownJoint(name.to_string()))
    }

    /// Index of the frame called `name`.
    pub fn frame_index(&self, name: &str) -> Result<usize> {
        self.frames
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| KinematicsError::UnknownFrame(name.to_string()))
    }

    /// Indices of the fingertip frames, one per finger, in finger order.
    pub fn fingertip_frames(&self) -> impl Iterator<Item = usize> + '_ {
        self.fingers.iter().map(|f| f.tip_frame)
    }

    /// Checks that `q` has length nq and is finite.
    pub fn check_configuration(&self, what: &str, q: &[f64]) -> Result<()> {
        check_len(what, self.nq(), q.len())?;
        Ok(check_finite(what, q)?)
    }

    /// Checks that a frame index exists.
    pub fn check_frame(&self, frame: usize) -> Result<()> {
        if frame < self.frames.len() {
            Ok(())
        } else {
            Err(KinematicsError::FrameIndexOutOfRange {
                index: frame,
                count: self.frames.len(),
            })
        }
    }

    /// Physical joint positions θ = S q + offset, written into `theta`.
    /// `q` must have length nq and `theta` length nj, else a
    /// [`InputError::LengthMismatch`](crate::InputError::LengthMismatch) naming it.
    #[inline]
    pub fn joint_positions_into(&self, q: &[f64], theta: &mut [f64]) -> Result<()> {
        check_len("q", self.nq(), q.len())?;
        check_len("joint positions θ", self.nj(), theta.len())?;
        for (t, joint) in theta.iter_mut().zip(&self.joints) {
            *t = joint.coupling.position(q[joint.coupling.coordinate]);
        }
        Ok(())
    }

    /// The coupling matrix S (nj × nq), θ̇ = S q̇: S\[j, coord(j)\] = ratio(j).
    pub fn coupling_matrix(&self) -> DMatrix<f64> {
        let mut s = DMatrix::zeros(self.nj(), self.nq());
        for (j, joint) in self.joints.iter().enumerate() {
            s[(j, joint.coupling.coordinate)] = joint.coupling.ratio;
        }
        s
    }

    /// True when some joint follows another (nj > nq or a ratio ≠ 1).
    pub fn has_couplings(&self) -> bool {
        self.joints
            .iter()
            .enumerate()
            .any(|(j, joint)| self.coordinates[joint.coupling.coordinate].joint != j)
    }

    /// Lower limits of q (length nq).
    pub fn lower_limits(&self) -> DVector<f64> {
        DVector::from_iterator(self.nq(), self.coordinates.iter().map(|c| c.limits.lower))
    }

    /// Upper limits of q (length nq).
    pub fn upper_limits(&self) -> DVector<f64> {
        DVector::from_iterator(self.nq(), self.coordinates.iter().map(|c| c.limits.upper))
    }

    /// The neutral posture: q = 0 clamped into the limits.
    pub fn neutral(&self) -> DVector<f64> {
        DVector::from_iterator(
            self.nq(),
            self.coordinates.iter().map(|c| c.limits.clamp(0.0)),
        )
    }

    /// A posture drawn uniformly within the limits (continuous coordinates
    /// within ±π).
    pub fn random_configuration<R: Rng + ?Sized>(&self, rng: &mut R) -> DVector<f64> {
        DVector::from_iterator(
            self.nq(),
            self.coordinates.iter().map(|c| {
                let lo = if c.limits.lower.is_finite() {
                    c.limits.lower
                } else {
                    -std::f64::consts::PI
                };
                let hi = if c.limits.upper.is_finite() {
                    c.limits.upper
                } else {
                    std::f64::consts::PI
                };
                if hi > lo {
                    rng.random_range(lo..=hi)
                } else {
                    lo
                }
            }),
        )
    }

    /// True when joint `ancestor` is `joint` or lies on its path to the base.
    pub fn is_ancestor(&self, ancestor: usize, joint: usize) -> bool {
        let mut cursor = Some(joint);
        while let Some(j) = cursor {
            if j == ancestor {
                return true;
            }
            cursor = self.joints[j].parent;
        }
        false
    }

    /// Joints from the base to `body`, in order (empty for the base).
    pub fn chain_to(&self, body: Option<usize>) -> Vec<usize> {
        let mut chain = Vec::new();
        let mut cursor = body;
        while let Some(j) = cursor {
            chain.push(j);
            cursor = self.joints[j].parent;
        }
        chain.reverse();
        chain
    }
}

/// Everything needed to add one joint with [`ModelBuilder::add_joint`].
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    /// Joint name, unique.
    pub name: String,
    /// Name of the body it moves, unique.
    pub body_name: String,
    /// Parent joint index, `None` for the base.
    pub parent: Option<usize>,
    /// Joint frame in the parent body frame.
    pub placement: Pose,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Motion axis in the joint frame (normalised by the builder).
    pub axis: Vector3<f64>,
    /// Physical limits.
    pub limits: JointLimits,
    /// Body inertia in the body frame.
    pub inertia: LinkInertia,
    /// Damping, friction, armature.
    pub dynamics: JointDynamics,
}

impl JointSpec {
    /// A revolute joint about `axis` with limits `[lower, upper]` and no mass.
    pub fn revolute(
        name: impl Into<String>,
        parent: Option<usize>,
        placement: Pose,
        axis: Vector3<f64>,
        lower: f64,
        upper: f64,
    ) -> Self {
        let name = name.into();
        Self {
            body_name: format!("{name}_link"),
            name,
            parent,
            placement,
            kind: JointKind::Revolute,
            axis,
            limits: JointLimits::position(lower, upper),
            inertia: LinkInertia::zero(),
            dynamics: JointDynamics::default(),
        }
    }
}

#[derive(Debug, Clone)]
struct MimicSpec {
    follower: String,
    leader: String,
    ratio: f64,
    offset: f64,
}

/// Builds a [`Model`] joint by joint; [`ModelBuilder::build`] validates it.
///
/// ```
/// use hand_kinematics::{ModelBuilder, JointSpec, FrameKind, Pose};
/// use nalgebra::Vector3;
/// let mut b = ModelBuilder::new("pendulum");
/// let j = b.add_joint(JointSpec::revolute("hinge", None, Pose::identity(), Vector3::z(), -1.0, 1.0)).unwrap();
/// let tip = b.add_frame("tip", Some(j), Pose::translation(0.1, 0.0, 0.0), FrameKind::Fingertip).unwrap();
/// b.add_finger("only", tip).unwrap();
/// let model = b.build().unwrap();
/// assert_eq!((model.nj(), model.nq()), (1, 1));
/// ```
#[derive(Debug, Clone)]
pub struct ModelBuilder {
    name: String,
    base_name: String,
    base_inertia: LinkInertia,
    joints: Vec<JointSpec>,
    frames: Vec<Frame>,
    fingers: Vec<(String, usize, bool)>,
    geometries: Vec<Geometry>,
    mimics: Vec<MimicSpec>,
    gravity: Vector3<f64>,
}

impl ModelBuilder {
    /// An empty model whose base link is called `palm`.
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            base_name: "palm".to_string(),
            base_inertia: LinkInertia::zero(),
            joints: Vec::new(),
            frames: Vec::new(),
            fingers: Vec::new(),
            geometries: Vec::new(),
            mimics: Vec::new(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
        }
    }

    /// Names the base link and sets its inertia.
    pub fn set_base(&mut self, name: impl Into<String>, inertia: LinkInertia) -> &mut Self {
        self.base_name = name.into();
        self.base_inertia = inertia;
        self
    }

    /// Sets gravity in the base frame.
    pub fn set_gravity(&mut self, gravity: Vector3<f64>) -> &mut Self {
        self.gravity = gravity;
        self
    }

    /// Number of joints added so far.
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// Index of a joint added so far.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Adds the inertia of a rigidly attached part (a merged fixed link,
    /// expressed in the body frame) to body `parent` (`None`: the base).
    pub fn add_inertia(&mut self, parent: Option<usize>, inertia: &LinkInertia) -> Result<()> {
        match parent {
            None => self.base_inertia = self.base_inertia.merged(inertia),
            Some(j) => {
                let spec = self.joints.get_mut(j).ok_or_else(|| {
                    KinematicsError::Input(InputError::InvalidParameter {
                        what: "inertia parent".into(),
                        reason: format!("joint index {j} does not exist"),
                    })
                })?;
                spec.inertia = spec.inertia.merged(inertia);
            }
        }
        Ok(())
    }

    /// Adds a joint; its parent must already exist. Returns its index.
    pub fn add_joint(&mut self, spec: JointSpec) -> Result<usize> {
        if let Some(p) = spec.parent {
            if p >= self.joints.len() {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what: format!("parent of joint `{}`", spec.name),
                    reason: format!("joint index {p} does not exist yet"),
                }));
            }
        }
        if self.joints.iter().any(|j| j.name == spec.name) {
            return Err(KinematicsError::DuplicateName {
                kind: "joint",
                name: spec.name,
            });
        }
        self.joints.push(spec);
        Ok(self.joints.len() - 1)
    }

    /// Adds a named frame on body `parent`. Returns its index.
    pub fn add_frame(
        &mut self,
        name: impl Into<String>,
        parent: Option<usize>,
        placement: Pose,
        kind: FrameKind,
    ) -> Result<usize> {
        let name = name.into();
        if self.frames.iter().any(|f| f.name == name) {
            return Err(KinematicsError::DuplicateName {
                kind: "frame",
                name,
            });
        }
        self.frames.push(Frame {
            name,
            parent,
            placement,
            kind,
        });
        Ok(self.frames.len() - 1)
    }

    /// Changes the kind of frame `frame` (an index from
    /// [`ModelBuilder::add_frame`]; an index past the frames added so far is
    /// a [`KinematicsError::FrameIndexOutOfRange`]).
    pub fn set_frame_kind(&mut self, frame: usize, kind: FrameKind) -> Result<()> {
        let count = self.frames.len();
        let f = self
            .frames
            .get_mut(frame)
            .ok_or(KinematicsError::FrameIndexOutOfRange {
                index: frame,
                count,
            })?;
        f.kind = kind;
        Ok(())
    }

    /// The name of frame `frame` added so far (empty when out of range).
    pub fn frame_name(&self, frame: usize) -> &str {
        self.frames.get(frame).map_or("", |f| f.name.as_str())
    }

    /// Declares a finger ending at frame `tip_frame`.
    pub fn add_finger(&mut self, name: impl Into<String>, tip_frame: usize) -> Result<()> {
        self.add_finger_with_tip(name, tip_frame, false)
    }

    /// Declares a finger ending at frame `tip_frame`, whose tip is flagged
    /// as estimated when `estimated` ([`Finger::tip_estimated`]).
    pub fn add_finger_with_tip(
        &mut self,
        name: impl Into<String>,
        tip_frame: usize,
        estimated: bool,
    ) -> Result<()> {
        let name = name.into();
        if tip_frame >= self.frames.len() {
            return Err(KinematicsError::FrameIndexOutOfRange {
                index: tip_frame,
                count: self.frames.len(),
            });
        }
        if self.fingers.iter().any(|(n, _, _)| *n == name) {
            return Err(KinematicsError::DuplicateName {
                kind: "finger",
                name,
            });
        }
        self.fingers.push((name, tip_frame, estimated));
        Ok(())
    }

    /// Attaches collision geometry to a body.
    pub fn add_geometry(&mut self, geometry: Geometry) -> Result<()> {
        if self.geometries.iter().any(|g| g.name == geometry.name) {
            return Err(KinematicsError::DuplicateName {
                kind: "geometry",
                name: geometry.name,
            });
        }
        self.geometries.push(geometry);
        Ok(())
    }

    /// Couples joint `follower` to `leader`: θ_f = ratio · θ_l + offset
    /// (URDF `<mimic>`). Chains of mimics are resolved at build time.
    pub fn add_coupling(
        &mut self,
        follower: impl Into<String>,
        leader: impl Into<String>,
        ratio: f64,
        offset: f64,
    ) -> &mut Self {
        self.mimics.push(MimicSpec {
            follower: follower.into(),
            leader: leader.into(),
            ratio,
            offset,
        });
        self
    }

    /// Validates and freezes the model: finite numbers, unit axes, positive
    /// masses, resolved couplings (each follower maps to a root leader's
    /// coordinate), fingers with their joint chains.
    pub fn build(self) -> Result<Model> {
        let names: HashMap<&str, usize> = self
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.name.as_str(), i))
            .collect();
        let mut body_names: HashMap<&str, usize> = HashMap::new();
        body_names.insert(self.base_name.as_str(), usize::MAX);
        for (i, j) in self.joints.iter().enumerate() {
            if body_names.insert(j.body_name.as_str(), i).is_some() {
                return Err(KinematicsError::DuplicateName {
                    kind: "body",
                    name: j.body_name.clone(),
                });
            }
        }
        // Direct leader of each joint.
        let mut direct: Vec<Option<(usize, f64, f64)>> = vec![None; self.joints.len()];
        for m in &self.mimics {
            let f = *names
                .get(m.follower.as_str())
                .ok_or_else(|| KinematicsError::UnknownJoint(m.follower.clone()))?;
            let l = *names.get(m.leader.as_str()).ok_or_else(|| {
                KinematicsError::MimicOfMissingJoint {
                    joint: m.follower.clone(),
                    leader: m.leader.clone(),
                }
            })?;
            check_finite(
                &format!("coupling of joint `{}`", m.follower),
                &[m.ratio, m.offset],
            )?;
            if f == l {
                return Err(KinematicsError::CircularMimic(m.follower.clone()));
            }
            if self.joints[f].kind != self.joints[l].kind {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what: format!("coupling of joint `{}`", m.follower),
                    reason: format!("leader `{}` is of a different joint type", m.leader),
                }));
            }
            direct[f] = Some((l, m.ratio, m.offset));
        }
        // Resolve chains to a root leader: θ_f = r θ_root + o.
        let mut resolved: Vec<(usize, f64, f64)> = Vec::with_capacity(self.joints.len());
        for j in 0..self.joints.len() {
            let (mut root, mut ratio, mut offset) = (j, 1.0, 0.0);
            let mut steps = 0;
            while let Some((l, r, o)) = direct[root] {
                // θ_root = r θ_l + o  ⇒ θ_j = ratio (r θ_l + o) + offset
                offset += ratio * o;
                ratio *= r;
                root = l;
                steps += 1;
                if steps > self.joints.len() {
                    return Err(KinematicsError::CircularMimic(self.joints[j].name.clone()));
                }
            }
            resolved.push((root, ratio, offset));
        }
        let mut coordinate_of_leader = vec![usize::MAX; self.joints.len()];
        let mut coordinates = Vec::new();
        for (j, spec) in self.joints.iter().enumerate() {
            if resolved[j].0 == j {
                coordinate_of_leader[j] = coordinates.len();
                coordinates.push(Coordinate {
                    name: spec.name.clone(),
                    joint: j,
                    limits: spec.limits,
                });
            }
        }
        let mut joints = Vec::with_capacity(self.joints.len());
        for (j, spec) in self.joints.into_iter().enumerate() {
            let what = format!("joint `{}`", spec.name);
            validate_joint_data(
                &what,
                &spec.body_name,
                &spec.placement,
                &spec.axis,
                &spec.limits,
                &spec.inertia,
                &spec.dynamics,
            )?;
            if spec.axis.norm() < 1e-9 {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what: format!("axis of {what}"),
                    reason: "zero vector".into(),
                }));
            }
            let (root, ratio, offset) = resolved[j];
            joints.push(Joint {
                name: spec.name,
                body_name: spec.body_name,
                parent: spec.parent,
                placement: spec.placement,
                kind: spec.kind,
                axis: Unit::new_normalize(spec.axis),
                limits: spec.limits,
                coupling: Coupling {
                    coordinate: coordinate_of_leader[root],
                    ratio,
                    offset,
                },
                inertia: spec.inertia,
                dynamics: spec.dynamics,
            });
        }
        validate_inertia("inertia of the base", &self.base_inertia)?;
        for f in &self.frames {
            validate_pose(&format!("placement of frame `{}`", f.name), &f.placement)?;
            if let Some(p) = f.parent {
                if p >= joints.len() {
                    return Err(KinematicsError::Input(InputError::InvalidParameter {
                        what: format!("frame `{}`", f.name),
                        reason: format!("parent joint index {p} does not exist"),
                    }));
                }
            }
        }
        for g in &self.geometries {
            validate_pose(&format!("placement of geometry `{}`", g.name), &g.placement)?;
            if matches!(g.parent, Some(p) if p >= joints.len()) {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what: format!("geometry `{}`", g.name),
                    reason: "parent joint does not exist".into(),
                }));
            }
        }
        check_finite("gravity", self.gravity.as_slice())?;
        let mut model = Model {
            name: self.name,
            base_name: self.base_name,
            base_inertia: self.base_inertia,
            joints,
            coordinates,
            frames: self.frames,
            fingers: Vec::new(),
            geometries: self.geometries,
            gravity: self.gravity,
        };
        for (name, tip_frame, tip_estimated) in self.fingers {
            let joints = model.chain_to(model.frames[tip_frame].parent);
            let mut coordinates: Vec<usize> = joints
                .iter()
                .map(|&j| model.joints[j].coupling.coordinate)
                .collect();
            coordinates.sort_unstable();
            coordinates.dedup();
            model.fingers.push(Finger {
                name,
                tip_frame,
                joints,
                coordinates,
                tip_estimated,
            });
        }
        Ok(model)
    }
}

/// The checks of one joint shared by [`ModelBuilder::build`] and
/// [`Model::validate`]: finite placement with an orthonormal rotation,
/// finite axis, ordered limits, a finite, symmetric, positive semi-definite
/// inertia with mass ≥ 0 (see [`LinkInertia::definiteness_error`]) and finite
/// dynamics (`what` names the joint, `body_name` its body).
fn validate_joint_data(
    what: &str,
    body_name: &str,
    placement: &Pose,
    axis: &Vector3<f64>,
    limits: &JointLimits,
    inertia: &LinkInertia,
    dynamics: &JointDynamics,
) -> Result<()> {
    validate_pose(&format!("placement of {what}"), placement)?;
    check_finite(&format!("axis of {what}"), axis.as_slice())?;
    validate_limits(what, limits)?;
    validate_inertia(&format!("inertia of body `{body_name}`"), inertia)?;
    let d = dynamics;
    Ok(check_finite(
        &format!("dynamics of {what}"),
        &[d.damping, d.friction, d.armature],
    )?)
}

fn validate_pose(what: &str, pose: &Pose) -> Result<()> {
    check_finite(what, pose.translation.vector.as_slice())?;
    let r = pose.rotation.matrix();
    check_finite(what, r.as_slice())?;
    let error = (r * r.transpose() - nalgebra::Matrix3::identity()).amax();
    if error > 1e-9 || r.determinant() < 0.0 {
        return Err(KinematicsError::Input(InputError::InvalidParameter {
            what: what.to_string(),
            reason: format!(
                "rotation is not orthonormal (‖R Rᵀ − 1‖ = {error:e}) or is a reflection"
            ),
        }));
    }
    Ok(())
}

fn validate_limits(what: &str, limits: &JointLimits) -> Result<()> {
    if limits.lower.is_nan() || limits.upper.is_nan() || limits.lower > limits.upper {
        return Err(KinematicsError::Input(InputError::InvalidParameter {
            what: format!("limits of {what}"),
            reason: format!(
                "lower {} must not exceed upper {}",
                limits.lower, limits.upper
            ),
        }));
    }
    if limits.velocity.is_nan()
        || limits.velocity < 0.0
        || limits.effort.is_nan()
        || limits.effort < 0.0
    {
        return Err(KinematicsError::Input(InputError::InvalidParameter {
            what: format!("limits of {what}"),
            reason: "velocity and effort limits must be ≥ 0".into(),
        }));
    }
    Ok(())
}

fn validate_inertia(what: &str, inertia: &LinkInertia) -> Result<()> {
    check_finite(what, &[inertia.mass])?;
    check_finite(what, inertia.com.as_slice())?;
    check_finite(what, inertia.inertia.as_slice())?;
    if inertia.mass < 0.0 {
        return Err(KinematicsError::Input(InputError::InvalidParameter {
            what: what.to_string(),
            reason: format!("negative mass {}", inertia.mass),
        }));
    }
    match inertia.definiteness_error() {
        Some(reason) => Err(KinematicsError::Input(InputError::InvalidParameter {
            what: what.to_string(),
            reason,
        })),
        None => Ok(()),
    }
}

#[cfg(test)]
mod validate_tests {
    use super::*;

    /// A model read by serde is validated: a tampered `model.json` (an
    /// out-of-range index in each of joints, coordinates, frames and
    /// fingers) is an error naming the item, where the unvalidated model
    /// would panic on an index later; the untouched text reads back equal.
    #[test]
    fn deserializing_a_tampered_model_is_an_error_naming_the_item() {
        let good = crate::builtin::seed_finger().unwrap();
        let text = serde_json::to_string(&good).unwrap();
        assert_eq!(serde_json::from_str::<Model>(&text).unwrap(), good);
        type Tamper = (&'static str, fn(&mut serde_json::Value));
        let cases: [Tamper; 5] = [
            ("parent of joint `j3`", |m| {
                m["joints"][2]["parent"] = 9.into()
            }),
            ("coupling of joint `j4`", |m| {
                m["joints"][3]["coupling"]["coordinate"] = 7.into()
            }),
            ("coordinate `j1`", |m| {
                m["coordinates"][0]["joint"] = 10_000.into()
            }),
            ("frame `finger_tip`", |m| {
                let frames = m["frames"].as_array_mut().unwrap();
                let tip = frames
                    .iter_mut()
                    .find(|f| f["name"] == "finger_tip")
                    .unwrap();
                tip["parent"] = 10_000.into();
            }),
            ("finger `finger`", |m| {
                m["fingers"][0]["tip_frame"] = 50.into()
            }),
        ];
        for (what, tamper) in cases {
            let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
            tamper(&mut value);
            let err = serde_json::from_value::<Model>(value.clone())
                .expect_err(what)
                .to_string();
            assert!(err.contains(what), "{what}: {err}");
            let err = serde_json::from_str::<Model>(&value.to_string())
                .expect_err(what)
                .to_string();
            assert!(err.contains(what), "{what} (from text): {err}");
        }
    }

    /// `validate` accepts every built-in model and refuses one corruption
    /// of each kind, naming the item.
    #[test]
    fn validate_accepts_built_models_and_names_each_corruption() {
        for (name, _) in crate::builtin::BUILTIN_MODELS {
            let model = crate::builtin::by_name(name).unwrap();
            model.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        let shared = dexhand_tests::shared_path("models").unwrap_or_else(|e| panic!("{e}"));
        for urdf in [
            "allegro_hand/allegro_hand_right.urdf",
            "leap_hand/leap_hand_right.urdf",
        ] {
            let model = Model::from_urdf_file(&shared.join(urdf)).unwrap();
            model.validate().unwrap_or_else(|e| panic!("{urdf}: {e}"));
        }
        let good = crate::builtin::by_name("seed_finger_coupled").unwrap();
        assert!(good.has_couplings());
        type Corruption = (&'static str, fn(&mut Model));
        let corruptions: [Corruption; 12] = [
            ("parent of joint `j2`", |m| m.joints[1].parent = Some(1)),
            ("parent of joint `j2`", |m| m.joints[1].parent = Some(7)),
            ("inertia of body `j2_link`", |m| {
                m.joints[1].inertia.mass = f64::NAN
            }),
            ("inertia of body `j2_link`", |m| {
                m.joints[1].inertia.mass = -1.0
            }),
            ("coupling of joint `j4`", |m| {
                m.joints[3].coupling.coordinate = 9
            }),
            ("coupling of joint `j4`", |m| {
                m.joints[3].coupling.ratio = f64::INFINITY
            }),
            ("coordinate `j2`", |m| m.coordinates[1].joint = 2),
            ("placement of joint `j3`", |m| {
                m.joints[2].placement.translation.vector.x = f64::NAN
            }),
            ("placement of frame `finger_tip`", |m| {
                let f = m
                    .frames
                    .iter_mut()
                    .find(|f| f.name == "finger_tip")
                    .unwrap();
                f.placement.rotation =
                    nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::identity() * 2.0);
            }),
            ("limits of joint `j1`", |m| {
                m.joints[0].limits.lower = 1.0;
                m.joints[0].limits.upper = -1.0;
            }),
            ("finger `finger`", |m| m.fingers[0].tip_frame = 99),
            ("finger `finger`", |m| m.fingers[0].joints = vec![0, 2]),
        ];
        for (k, (what, corrupt)) in corruptions.iter().enumerate() {
            let mut model = good.clone();
            corrupt(&mut model);
            let err = model.validate().expect_err(what).to_string();
            assert!(
                err.contains(what),
                "corruption {k}: `{err}` should name {what}"
            );
            // The same corruption in JSON is refused by serde, naming the
            // item too (NaN and ∞ do not survive JSON: serde_json writes
            // null, which fails as a type error instead).
            let text = serde_json::to_string(&model).unwrap();
            let err = serde_json::from_str::<Model>(&text)
                .expect_err(what)
                .to_string();
            let non_finite = [2, 5, 7].contains(&k);
            assert!(
                non_finite || err.contains(what),
                "corruption {k} through JSON: `{err}` should name {what}"
            );
        }
        let mut model = good.clone();
        model.joints[0].axis = Unit::new_unchecked(Vector3::new(0.0, 0.0, 2.0));
        assert!(model
            .validate()
            .unwrap_err()
            .to_string()
            .contains("axis of joint `j1`"));
        let mut model = good;
        model.frames[0].parent = Some(40);
        let err = model.validate().unwrap_err().to_string();
        assert!(err.contains("parent joint index"), "{err}");
    }
}
