//! URDF loading: a `<robot>` description (parsed by `urdf-rs`) as a [`Model`].
//!
//! The mapping:
//!
//! - The root link (the one link that is nobody's child) is the base.
//! - `revolute`, `continuous` (a revolute joint with infinite limits) and
//!   `prismatic` joints become [`Joint`](crate::Joint)s, added in depth-first
//!   order from the root (children in file order), moving a body named after
//!   their child link. Joint placement = ᵇT_p · T(origin), where ᵇT_p is the
//!   pose of the parent link in its body frame (the identity unless the parent
//!   link hangs on fixed joints), T(origin) = Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll).
//! - `fixed` joints are merged: the child link sits in its parent's body at
//!   the composed placement ᵇT_c = ᵇT_p · T(origin); its inertia is
//!   re-expressed there (c' = R c + p, I' = R I Rᵀ) and merged into the body,
//!   its collision shapes are attached to the body.
//! - `floating`, `planar` and `spherical` joints are rejected.
//! - `<inertial>`: com = origin xyz, I = R(rpy) I_urdf R(rpy)ᵀ in the link frame.
//! - `<collision>`: box, cylinder (along local z), sphere, capsule, and
//!   meshes as the (scaled) vertices of their Wavefront OBJ or STL (binary or
//!   ASCII) file, as a [`Shape::ConvexHull`]. Named `<collision name=…>` when
//!   the name is given and unused, else `<link>/collision<k>`.
//! - A mesh that cannot be used (file missing or unreadable, malformed, of
//!   another format) does not stop the loading: that collision element is
//!   left out and a warning naming the file and the link is returned
//!   ([`UrdfLoad::warnings`]); with [`UrdfOptions::strict_meshes`] it is an
//!   error naming them.
//! - `<mimic joint multiplier offset>`: θ = multiplier · θ_leader + offset.
//! - Frames: every link gets a frame named after it, at its (composed)
//!   placement in its body. Fingers and their tips follow the rule of
//!   [`crate::Finger`]: one finger per leaf body (a body carrying no
//!   movable joint); its tip link is a fixed leaf link past the last movable
//!   joint ([`FrameKind::Fingertip`]), or, without one, an estimated tip at
//!   the far end of the distal geometry. Other leaf links on fixed joints
//!   (palm sensors, an `ee_link`) are [`FrameKind::Operational`] frames;
//!   every other link frame is a [`FrameKind::Body`] frame. The finger is
//!   named after its tip link, without a trailing `_tip_head` or `_tip`
//!   (LEAP's `index_tip_head` gives finger `index`, Allegro's `link_3.0_tip`
//!   gives `link_3.0`); if that name is taken, the full link name.
//! - URDF 1.0 cannot state an unknown bound: a bound written as ±`f64::MAX`
//!   (what [`Model::to_urdf_string`] writes for ±∞) reads as ±∞.

use crate::Pose;
use hand_check::InputError;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};

use crate::error::{check_finite, KinematicsError, Result};
use crate::fingertip::estimate_tip;
use crate::frame::FrameKind;

pub mod visual;
use crate::geometry::{Geometry, Shape};
use crate::inertia::LinkInertia;
use crate::joint::{JointDynamics, JointKind, JointLimits};
use crate::mesh::{read_obj_vertices, read_stl_vertices};
use crate::model::{JointSpec, Model, ModelBuilder};

/// How [`Model::from_urdf_file_with`] treats meshes and inertias.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct UrdfOptions {
    /// When true, a collision mesh that cannot be used (missing, unreadable,
    /// malformed or of an unsupported format) is an error naming the file and
    /// the link; when false (the default) it is a warning and the link gets
    /// no collision shape for that element.
    pub strict_meshes: bool,
    /// When true, a link inertia that breaks the triangle inequality
    /// ([`LinkInertia::triangle_violation`]) is an error naming the link;
    /// when false (the default) the inertia is kept as written, with one
    /// warning naming the links (public URDFs such as Allegro's break it by
    /// up to 16 % of tr(I); MuJoCo refuses them unless told to balance them).
    /// An inertia that is not symmetric positive semi-definite is always an
    /// error.
    pub strict_inertias: bool,
}

/// A loaded URDF and what the loader had to leave out.
#[derive(Debug, Clone)]
pub struct UrdfLoad {
    /// The model.
    pub model: Model,
    /// One line per collision mesh left out, naming the file and the link,
    /// and one naming the links whose inertias no rigid body has.
    pub warnings: Vec<String>,
}

impl UrdfLoad {
    /// The model, each warning sent to `log::warn!` with `source` named.
    fn logged(self, source: &str) -> Model {
        for warning in &self.warnings {
            log::warn!(target: "hand_kinematics::urdf", "{source}: {warning}");
        }
        self.model
    }
}

impl Model {
    /// Loads a model from a URDF file; relative mesh file names are resolved
    /// against the file's directory. See [`Model::from_urdf_str`].
    ///
    /// ```no_run
    /// use hand_kinematics::Model;
    /// let hand = Model::from_urdf_file("allegro_hand_right.urdf".as_ref()).unwrap();
    /// println!("{} joints, {} fingers", hand.nj(), hand.fingers().len());
    /// ```
    ///
    /// A mesh that cannot be used is left out with a warning, and an
    /// inertia no rigid body has is kept with one; this function sends each
    /// warning to the [`log`] facade (`log::warn!`, target
    /// `hand_kinematics::urdf`, the file named), where any logger the
    /// program installs shows it. [`Model::from_urdf_file_with`] returns the
    /// warnings instead and can make them errors.
    pub fn from_urdf_file(path: &Path) -> Result<Model> {
        let load = Model::from_urdf_file_with(path, &UrdfOptions::default())?;
        Ok(load.logged(&path.display().to_string()))
    }

    /// [`Model::from_urdf_file`] with options, returning the warnings.
    ///
    /// ```no_run
    /// use hand_kinematics::{Model, UrdfOptions};
    /// let load = Model::from_urdf_file_with("hand.urdf".as_ref(), &UrdfOptions::default()).unwrap();
    /// for w in &load.warnings {
    ///     eprintln!("warning: {w}");
    /// }
    /// ```
    pub fn from_urdf_file_with(path: &Path, options: &UrdfOptions) -> Result<UrdfLoad> {
        let (xml, dir) = read_urdf_file(path)?;
        Model::from_urdf_str_with(&xml, Some(&dir), &path.display().to_string(), options)
    }

    /// Builds a model from URDF text (see [`crate::urdf`] for the
    /// mapping). `mesh_dir` is the directory that relative mesh file names
    /// (and the path part of `package://<pkg>/<path>`) are resolved against;
    /// `source_name` names the text in parse errors.
    ///
    /// Errors name the offending item: malformed XML
    /// ([`KinematicsError::Parse`]), unknown parent or child link, a link with
    /// two parents, several or no root links, a cycle, a non-finite number,
    /// an unsupported joint type, a mimic of a missing joint. A mesh that
    /// cannot be used is left out (see [`Model::from_urdf_str_with`]).
    ///
    /// ```
    /// use hand_kinematics::Model;
    /// let xml = r#"<robot name="r">
    ///   <link name="palm"/> <link name="tip"/>
    ///   <joint name="j" type="revolute"><parent link="palm"/><child link="tip"/>
    ///     <origin xyz="0 0 0.05"/><axis xyz="0 1 0"/>
    ///     <limit lower="-1" upper="1" effort="2" velocity="3"/></joint>
    /// </robot>"#;
    /// let model = Model::from_urdf_str(xml, None, "inline").unwrap();
    /// assert_eq!((model.nj(), model.fingers()[0].name.as_str()), (1, "tip"));
    /// ```
    ///
    /// Its warnings go to the [`log`] facade, as those of
    /// [`Model::from_urdf_file`] do.
    pub fn from_urdf_str(xml: &str, mesh_dir: Option<&Path>, source_name: &str) -> Result<Model> {
        let load = Model::from_urdf_str_with(xml, mesh_dir, source_name, &UrdfOptions::default())?;
        Ok(load.logged(source_name))
    }

    /// [`Model::from_urdf_str`] with options, returning the warnings (one
    /// per collision mesh left out, naming the file and the link); with
    /// [`UrdfOptions::strict_meshes`] such a mesh is an error instead.
    pub fn from_urdf_str_with(
        xml: &str,
        mesh_dir: Option<&Path>,
        source_name: &str,
        options: &UrdfOptions,
    ) -> Result<UrdfLoad> {
        let robot = urdf_rs::read_from_string(xml).map_err(|e| KinematicsError::Syntax {
            source_name: source_name.to_string(),
            source: Box::new(e),
        })?;
        let name = if robot.name.is_empty() {
            source_name.to_string()
        } else {
            robot.name.clone()
        };
        let mut loader = Loader::new(&robot, mesh_dir, options);
        let model = loader.build(name)?;
        if let Some(warning) = loader.inertia_warning() {
            loader.warnings.push(warning);
        }
        Ok(UrdfLoad {
            model,
            warnings: loader.warnings,
        })
    }
}

/// The text of the URDF file at `path` and the directory its mesh names
/// are resolved against (the file's own).
fn read_urdf_file(path: &Path) -> Result<(String, PathBuf)> {
    let xml = std::fs::read_to_string(path).map_err(|source| KinematicsError::Io {
        what: "URDF file".into(),
        path: path.display().to_string(),
        source,
    })?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((xml, dir))
}

/// The mesh file formats read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum MeshFormat {
    Obj,
    Stl,
}

/// Where a link sits: the body that carries it (`None`: the base) and its
/// pose in that body's frame.
#[derive(Clone, Copy)]
struct Placed {
    body: Option<usize>,
    pose: Pose,
}

struct Loader<'a> {
    robot: &'a urdf_rs::Robot,
    mesh_dir: Option<&'a Path>,
    strict: bool,
    strict_inertias: bool,
    warnings: Vec<String>,
    /// The links whose inertias break the triangle inequality, with the
    /// violation as a fraction of tr(I).
    inconsistent_inertias: Vec<(String, f64)>,
}

/// The kinematic tree of a URDF: the root link and the joints in depth-first
/// order, with each link's parent joint and child joints.
struct Tree {
    root: usize,
    order: Vec<usize>,
    child_link: Vec<usize>,
    parent_link: Vec<usize>,
    children: Vec<Vec<usize>>,
}

impl<'a> Loader<'a> {
    fn new(robot: &'a urdf_rs::Robot, mesh_dir: Option<&'a Path>, options: &UrdfOptions) -> Self {
        Loader {
            robot,
            mesh_dir,
            strict: options.strict_meshes,
            strict_inertias: options.strict_inertias,
            warnings: Vec::new(),
            inconsistent_inertias: Vec::new(),
        }
    }

    /// The `<inertial>` of `link` ([`link_inertia`]); a triangle-inequality
    /// violation is an error with `strict_inertias`, else noted for the
    /// load's warning.
    fn link_inertia(&mut self, link: &urdf_rs::Link) -> Result<LinkInertia> {
        let inertia = link_inertia(link)?;
        if let Some(excess) = inertia.triangle_violation() {
            if self.strict_inertias {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what: format!("inertial of link `{}`", link.name),
                    reason: format!(
                        "its principal moments break the triangle inequality λ₁ + λ₂ ≥ λ₃ by {:.1} % of tr(I)",
                        100.0 * excess
                    ),
                }));
            }
            self.inconsistent_inertias.push((link.name.clone(), excess));
        }
        Ok(inertia)
    }

    /// The one warning for the links of `inconsistent_inertias`.
    fn inertia_warning(&self) -> Option<String> {
        let worst = self
            .inconsistent_inertias
            .iter()
            .map(|(_, excess)| *excess)
            .fold(0.0, f64::max);
        let names: Vec<String> = self
            .inconsistent_inertias
            .iter()
            .map(|(name, _)| format!("`{name}`"))
            .collect();
        (!names.is_empty()).then(|| {
            format!(
                "the inertias of {} link(s) ({}) break the triangle inequality λ₁ + λ₂ ≥ λ₃ of their principal moments, by up to {:.1} % of tr(I): no rigid body has them; they are used as written (strict inertias refuse them)",
                names.len(),
                names.join(", "),
                100.0 * worst
            )
        })
    }

    fn build(&mut self, name: String) -> Result<Model> {
        let tree = self.tree()?;
        let links = &self.robot.links;
        let joints = &self.robot.joints;
        let mut builder = ModelBuilder::new(name);
        let mut placed: Vec<Option<Placed>> = vec![None; links.len()];
        let root = &links[tree.root];
        builder.set_base(root.name.clone(), self.link_inertia(root)?);
        placed[tree.root] = Some(Placed {
            body: None,
            pose: Pose::identity(),
        });
        let mut link_order = vec![tree.root];
        // Per body (joint index): its own link and its joint placement.
        let mut body_link: Vec<usize> = Vec::new();
        let mut body_placement: Vec<Pose> = Vec::new();
        for &j in &tree.order {
            let joint = &joints[j];
            let parent = placed[tree.parent_link[j]].ok_or_else(|| {
                KinematicsError::NotATree(format!(
                    "joint `{}` is reached before its parent",
                    joint.name
                ))
            })?;
            let child = &links[tree.child_link[j]];
            let origin = pose(&format!("origin of joint `{}`", joint.name), &joint.origin)?;
            let placement = parent.pose * origin;
            let kind = match joint.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    Some(JointKind::Revolute)
                }
                urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic),
                urdf_rs::JointType::Fixed => None,
                ref other => {
                    return Err(KinematicsError::Unsupported(format!(
                        "joint `{}` is of type {other:?}; only revolute, continuous, prismatic \
                         and fixed joints are supported",
                        joint.name
                    )))
                }
            };
            let inertia = self.link_inertia(child)?;
            let here = match kind {
                Some(kind) => {
                    let index = builder.add_joint(JointSpec {
                        name: joint.name.clone(),
                        body_name: child.name.clone(),
                        parent: parent.body,
                        placement,
                        kind,
                        axis: axis(joint)?,
                        limits: limits(joint)?,
                        inertia,
                        dynamics: dynamics(joint)?,
                    })?;
                    body_link.push(tree.child_link[j]);
                    body_placement.push(placement);
                    Placed {
                        body: Some(index),
                        pose: Pose::identity(),
                    }
                }
                None => {
                    if inertia.mass > 0.0 {
                        builder.add_inertia(parent.body, &inertia.transformed(&placement))?;
                    }
                    Placed {
                        body: parent.body,
                        pose: placement,
                    }
                }
            };
            placed[tree.child_link[j]] = Some(here);
            link_order.push(tree.child_link[j]);
        }
        let nb = body_link.len();
        let mut carries_joint = vec![false; nb];
        for &j in &tree.order {
            if let (Some(Placed { body: Some(b), .. }), true) = (
                placed[tree.parent_link[j]],
                joints[j].joint_type != urdf_rs::JointType::Fixed,
            ) {
                carries_joint[b] = true;
            }
        }
        // The tip link of each leaf body (the rule of `Finger`).
        let mut tip_link: Vec<Option<usize>> = vec![None; nb];
        for (b, tip) in tip_link.iter_mut().enumerate() {
            if carries_joint[b] {
                continue;
            }
            let candidates: Vec<usize> = link_order
                .iter()
                .copied()
                .filter(|&l| {
                    l != body_link[b]
                        && tree.children[l].is_empty()
                        && matches!(placed[l], Some(Placed { body: Some(x), .. }) if x == b)
                })
                .collect();
            *tip = candidates
                .iter()
                .copied()
                .find(|&l| links[l].name.to_ascii_lowercase().contains("tip"))
                .or_else(|| {
                    candidates
                        .iter()
                        .copied()
                        .fold(None, |best: Option<usize>, l| {
                            let r = |l: usize| {
                                placed[l].map_or(0.0, |p| p.pose.translation.vector.norm())
                            };
                            match best {
                                Some(b) if r(b) >= r(l) => Some(b),
                                _ => Some(l),
                            }
                        })
                });
        }
        let mut geometry_names: HashSet<String> = HashSet::new();
        let mut body_shapes: Vec<Vec<(Pose, Shape)>> = vec![Vec::new(); nb];
        let mut link_frame = vec![usize::MAX; links.len()];
        for &l in &link_order {
            let link = &links[l];
            let Some(at) = placed[l] else { continue };
            let kind = if tip_link.contains(&Some(l)) {
                FrameKind::Fingertip
            } else if l != tree.root
                && at.body.is_none_or(|b| body_link[b] != l)
                && tree.children[l].is_empty()
            {
                FrameKind::Operational
            } else {
                FrameKind::Body
            };
            link_frame[l] = builder.add_frame(link.name.clone(), at.body, at.pose, kind)?;
            for (k, collision) in link.collision.iter().enumerate() {
                let name = match &collision.name {
                    Some(n) if !n.is_empty() && !geometry_names.contains(n) => n.clone(),
                    _ => format!("{}/collision{k}", link.name),
                };
                let what = format!("collision {k} of link `{}`", link.name);
                let origin = pose(&format!("origin of {what}"), &collision.origin)?;
                let shape = match self.shape(&what, &collision.geometry)? {
                    Ok(shape) => shape,
                    Err(e) if self.strict => return Err(e),
                    Err(e) => {
                        self.warnings.push(format!(
                            "{e}; link `{}` gets no collision shape for it",
                            link.name
                        ));
                        continue;
                    }
                };
                geometry_names.insert(name.clone());
                let placement = at.pose * origin;
                if let Some(b) = at.body {
                    body_shapes[b].push((placement, shape.clone()));
                }
                builder.add_geometry(Geometry {
                    name,
                    parent: at.body,
                    placement,
                    shape,
                })?;
            }
        }
        // Fingers, in the file order of their tip (or distal) link.
        let mut fingers: Vec<(usize, usize, bool)> = Vec::new();
        for b in (0..nb).filter(|&b| !carries_joint[b]) {
            let distal = body_link[b];
            let (frame, estimated, at_link) = match tip_link[b] {
                Some(l) => (link_frame[l], false, l),
                None => {
                    if body_shapes[b].is_empty() {
                        body_shapes[b] = self.visual_shapes(b, &placed, &link_order)?;
                    }
                    let shapes: Vec<(Pose, &Shape)> =
                        body_shapes[b].iter().map(|(p, s)| (*p, s)).collect();
                    let p = body_placement[b];
                    let fallback = p.rotation.inverse() * p.translation.vector;
                    let frame = match estimate_tip(&shapes, fallback) {
                        Some(tip) => {
                            let stem = &links[distal].name;
                            let taken = |n: &str| links.iter().any(|l| l.name == n);
                            let name = [format!("{stem}_tip"), format!("{stem}_estimated_tip")]
                                .into_iter()
                                .find(|n| !taken(n))
                                .unwrap_or_else(|| format!("{stem}_estimated_tip_{b}"));
                            builder.add_frame(
                                name,
                                Some(b),
                                Pose::translation(tip.x, tip.y, tip.z),
                                FrameKind::Fingertip,
                            )?
                        }
                        None => {
                            builder.set_frame_kind(link_frame[distal], FrameKind::Fingertip)?;
                            link_frame[distal]
                        }
                    };
                    (frame, true, distal)
                }
            };
            let position = link_order.iter().position(|&l| l == at_link).unwrap_or(0);
            fingers.push((position, frame, estimated));
        }
        fingers.sort_by_key(|f| f.0);
        let mut finger_names: HashSet<String> = HashSet::new();
        for (_, frame, estimated) in fingers {
            let tip_name = builder.frame_name(frame).to_string();
            let short = finger_name(&tip_name);
            let name = if finger_names.contains(&short) {
                tip_name
            } else {
                short
            };
            finger_names.insert(name.clone());
            builder.add_finger_with_tip(name, frame, estimated)?;
        }
        for joint in joints {
            let Some(mimic) = &joint.mimic else { continue };
            if joint.joint_type == urdf_rs::JointType::Fixed {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what: format!("mimic of joint `{}`", joint.name),
                    reason: "a fixed joint cannot follow another joint".into(),
                }));
            }
            let ratio = mimic.multiplier.unwrap_or(1.0);
            let offset = mimic.offset.unwrap_or(0.0);
            check_finite(
                &format!("mimic of joint `{}`", joint.name),
                &[ratio, offset],
            )?;
            builder.add_coupling(joint.name.clone(), mimic.joint.clone(), ratio, offset);
        }
        builder.build()
    }

    /// Checks that links and joints form one tree and orders the joints.
    fn tree(&self) -> Result<Tree> {
        let links = &self.robot.links;
        let joints = &self.robot.joints;
        let mut link_index: HashMap<&str, usize> = HashMap::new();
        for (i, link) in links.iter().enumerate() {
            if link_index.insert(link.name.as_str(), i).is_some() {
                return Err(KinematicsError::DuplicateName {
                    kind: "link",
                    name: link.name.clone(),
                });
            }
        }
        let mut joint_names: HashSet<&str> = HashSet::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        let mut children = vec![Vec::new(); links.len()];
        let mut child_link = Vec::with_capacity(joints.len());
        let mut parent_link = Vec::with_capacity(joints.len());
        for (j, joint) in joints.iter().enumerate() {
            if !joint_names.insert(joint.name.as_str()) {
                return Err(KinematicsError::DuplicateName {
                    kind: "joint",
                    name: joint.name.clone(),
                });
            }
            let parent = *link_index.get(joint.parent.link.as_str()).ok_or_else(|| {
                KinematicsError::UnknownParentLink {
                    joint: joint.name.clone(),
                    link: joint.parent.link.clone(),
                }
            })?;
            let child = *link_index.get(joint.child.link.as_str()).ok_or_else(|| {
                KinematicsError::UnknownChildLink {
                    joint: joint.name.clone(),
                    link: joint.child.link.clone(),
                }
            })?;
            if let Some(other) = parent_joint[child] {
                return Err(KinematicsError::NotATree(format!(
                    "link `{}` is the child of two joints, `{}` and `{}`",
                    links[child].name, joints[other].name, joint.name
                )));
            }
            parent_joint[child] = Some(j);
            children[parent].push(j);
            child_link.push(child);
            parent_link.push(parent);
        }
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let root = match roots.as_slice() {
            [root] => *root,
            [] if links.is_empty() => {
                return Err(KinematicsError::NotATree("the robot has no links".into()))
            }
            [] => return Err(cycle_through(0, &parent_joint, &parent_link, links)),
            several => {
                let names: Vec<String> = several
                    .iter()
                    .map(|&l| format!("`{}`", links[l].name))
                    .collect();
                return Err(KinematicsError::NotATree(format!(
                    "several root links (links that are nobody's child): {}",
                    names.join(", ")
                )));
            }
        };
        let mut order = Vec::with_capacity(joints.len());
        let mut reached = vec![false; links.len()];
        reached[root] = true;
        let mut stack: Vec<usize> = children[root].iter().rev().copied().collect();
        while let Some(j) = stack.pop() {
            order.push(j);
            reached[child_link[j]] = true;
            stack.extend(children[child_link[j]].iter().rev());
        }
        if let Some(l) = reached.iter().position(|r| !r) {
            return Err(cycle_through(l, &parent_joint, &parent_link, links));
        }
        Ok(Tree {
            root,
            order,
            child_link,
            parent_link,
            children,
        })
    }

    /// The shapes of the `<visual>` elements of the links of body `b` (in the
    /// body frame), for a distal body without collision geometry; visuals
    /// that cannot be used are skipped (they are not collision geometry).
    fn visual_shapes(
        &self,
        b: usize,
        placed: &[Option<Placed>],
        link_order: &[usize],
    ) -> Result<Vec<(Pose, Shape)>> {
        let mut shapes = Vec::new();
        for &l in link_order {
            let Some(at) = placed[l] else { continue };
            if at.body != Some(b) {
                continue;
            }
            let link = &self.robot.links[l];
            for (k, visual) in link.visual.iter().enumerate() {
                let what = format!("visual {k} of link `{}`", link.name);
                let origin = pose(&format!("origin of {what}"), &visual.origin)?;
                if let Ok(Ok(shape)) = self.shape(&what, &visual.geometry) {
                    shapes.push((at.pose * origin, shape));
                }
            }
        }
        Ok(shapes)
    }

    /// The shape of a `<geometry>`: `Err` for a bad primitive, `Ok(Err(e))`
    /// for a mesh that cannot be used (the caller warns or fails).
    fn shape(
        &self,
        what: &str,
        geometry: &urdf_rs::Geometry,
    ) -> Result<std::result::Result<Shape, KinematicsError>> {
        let positive = |name: &str, values: &[f64]| -> Result<()> {
            check_finite(&format!("{name} of {what}"), values)?;
            if values.iter().any(|&v| v <= 0.0) {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what: format!("{name} of {what}"),
                    reason: "must be positive".into(),
                }));
            }
            Ok(())
        };
        Ok(Ok(match geometry {
            urdf_rs::Geometry::Box { size } => {
                positive("box size", &size.0)?;
                Shape::Cuboid {
                    half_extents: Vector3::from(size.0) * 0.5,
                }
            }
            urdf_rs::Geometry::Cylinder { radius, length } => {
                positive("cylinder size", &[*radius, *length])?;
                Shape::Cylinder {
                    half_length: 0.5 * length,
                    radius: *radius,
                }
            }
            urdf_rs::Geometry::Capsule { radius, length } => {
                positive("capsule radius", &[*radius])?;
                check_finite(&format!("capsule length of {what}"), &[*length])?;
                if *length < 0.0 {
                    return Err(KinematicsError::Input(InputError::InvalidParameter {
                        what: format!("capsule length of {what}"),
                        reason: "must not be negative".into(),
                    }));
                }
                Shape::Capsule {
                    half_length: 0.5 * length,
                    radius: *radius,
                }
            }
            urdf_rs::Geometry::Sphere { radius } => {
                positive("sphere radius", &[*radius])?;
                Shape::Sphere { radius: *radius }
            }
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let scale = scale.map_or(Vector3::repeat(1.0), |s| Vector3::from(s.0));
                check_finite(&format!("mesh scale of {what}"), scale.as_slice())?;
                return Ok(self.mesh(what, filename, scale));
            }
        }))
    }

    /// The convex hull of a mesh file (OBJ or STL, by extension), scaled.
    /// Errors name the file and `what` (the element and its link).
    fn mesh(&self, what: &str, filename: &str, scale: Vector3<f64>) -> Result<Shape> {
        let (source, format, bytes) = self.mesh_file(what, filename)?;
        let vertices = match format {
            MeshFormat::Obj => read_obj_vertices(&String::from_utf8_lossy(&bytes), scale, &source)?,
            MeshFormat::Stl => read_stl_vertices(&bytes, scale, &source)?,
        };
        Ok(Shape::ConvexHull { vertices })
    }

    /// The path, format and bytes of the mesh file `filename` of `what`;
    /// errors name both: a file that cannot be found or read, a format other
    /// than OBJ and STL.
    fn mesh_file(&self, what: &str, filename: &str) -> Result<(String, MeshFormat, Vec<u8>)> {
        let path = self.resolve_mesh(what, filename)?;
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let format = match extension.as_deref() {
            Some("obj") => MeshFormat::Obj,
            Some("stl") => MeshFormat::Stl,
            _ => {
                return Err(KinematicsError::Unsupported(format!(
                    "mesh `{filename}` of {what}: only Wavefront OBJ and STL meshes are read"
                )))
            }
        };
        let source = path.display().to_string();
        let bytes = std::fs::read(&path).map_err(|e| KinematicsError::Io {
            what: format!("mesh `{filename}` of {what}"),
            path: source.clone(),
            source: e,
        })?;
        Ok((source, format, bytes))
    }

    /// The file a mesh name refers to: `file://` and absolute paths as they
    /// are; relative paths under `mesh_dir`; `package://<pkg>/<rest>` as the
    /// first existing of `mesh_dir/<rest>`, `mesh_dir/<pkg>/<rest>` and
    /// `A/<rest>` for the ancestors `A` of `mesh_dir` named `<pkg>`.
    fn resolve_mesh(&self, what: &str, filename: &str) -> Result<PathBuf> {
        let missing = |message: String| KinematicsError::Io {
            what: format!("mesh of {what}"),
            path: filename.to_string(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, message),
        };
        if let Some(path) = filename.strip_prefix("file://") {
            return Ok(PathBuf::from(path));
        }
        if Path::new(filename).is_absolute() {
            return Ok(PathBuf::from(filename));
        }
        let dir = self.mesh_dir.ok_or_else(|| {
            missing("a relative mesh path needs a mesh directory, and none was given".into())
        })?;
        let Some(package_path) = filename.strip_prefix("package://") else {
            return Ok(dir.join(filename));
        };
        let (package, rest) = package_path.split_once('/').unwrap_or(("", package_path));
        let mut candidates = vec![dir.join(rest), dir.join(package).join(rest)];
        candidates.extend(
            dir.ancestors()
                .filter(|a| !package.is_empty() && a.file_name().is_some_and(|n| n == package))
                .map(|a| a.join(rest)),
        );
        candidates
            .iter()
            .find(|c| c.is_file())
            .cloned()
            .ok_or_else(|| {
                let tried: Vec<String> =
                    candidates.iter().map(|c| c.display().to_string()).collect();
                missing(format!("not found (tried {})", tried.join(", ")))
            })
    }
}

/// The error for a link that is not reached from the root: walking up its
/// parents must revisit a link, which lies on a cycle.
fn cycle_through(
    start: usize,
    parent_joint: &[Option<usize>],
    parent_link: &[usize],
    links: &[urdf_rs::Link],
) -> KinematicsError {
    let mut seen = vec![false; links.len()];
    let mut l = start;
    while !seen[l] {
        seen[l] = true;
        match parent_joint[l] {
            Some(j) => l = parent_link[j],
            None => break,
        }
    }
    KinematicsError::Cycle(links[l].name.clone())
}

/// The finger name of a tip link: its name without a trailing `_tip_head`
/// or `_tip` (when something is left).
fn finger_name(tip_link: &str) -> String {
    ["_tip_head", "_tip"]
        .iter()
        .find_map(|suffix| tip_link.strip_suffix(suffix).filter(|s| !s.is_empty()))
        .unwrap_or(tip_link)
        .to_string()
}

/// T(origin) = Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll).
fn pose(what: &str, origin: &urdf_rs::Pose) -> Result<Pose> {
    let (xyz, rpy) = (origin.xyz.0, origin.rpy.0);
    check_finite(what, &[xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]])?;
    Ok(Pose::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    ))
}

/// The `<inertial>` of a link in the link frame: com = origin xyz,
/// I = R I_urdf Rᵀ with R = R(rpy).
fn link_inertia(link: &urdf_rs::Link) -> Result<LinkInertia> {
    let what = format!("inertial of link `{}`", link.name);
    let inertial = &link.inertial;
    let frame = pose(&what, &inertial.origin)?;
    let i = &inertial.inertia;
    check_finite(
        &what,
        &[
            inertial.mass.value,
            i.ixx,
            i.ixy,
            i.ixz,
            i.iyy,
            i.iyz,
            i.izz,
        ],
    )?;
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let inertia = LinkInertia {
        mass: inertial.mass.value,
        com: Vector3::zeros(),
        inertia: tensor,
    };
    if let Some(reason) = inertia.definiteness_error() {
        return Err(KinematicsError::Input(InputError::InvalidParameter {
            what,
            reason,
        }));
    }
    Ok(inertia.transformed(&frame))
}

fn axis(joint: &urdf_rs::Joint) -> Result<Vector3<f64>> {
    let axis = Vector3::from(joint.axis.xyz.0);
    check_finite(&format!("axis of joint `{}`", joint.name), axis.as_slice())?;
    Ok(axis)
}

/// ±`f64::MAX` (URDF 1.0's stand-in for an unknown bound) as ±∞.
fn unbounded_if_max(v: f64) -> f64 {
    if v == f64::MAX {
        f64::INFINITY
    } else if v == -f64::MAX {
        f64::NEG_INFINITY
    } else {
        v
    }
}

fn limits(joint: &urdf_rs::Joint) -> Result<JointLimits> {
    let l = &joint.limit;
    let values = [l.lower, l.upper, l.velocity, l.effort];
    if let Some(index) = values.iter().position(|v| v.is_nan()) {
        return Err(KinematicsError::Input(InputError::NotFinite {
            what: format!("limit of joint `{}`", joint.name),
            index,
            value: values[index],
        }));
    }
    let (lower, upper) = if joint.joint_type == urdf_rs::JointType::Continuous {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (unbounded_if_max(l.lower), unbounded_if_max(l.upper))
    };
    Ok(JointLimits {
        lower,
        upper,
        velocity: unbounded_if_max(l.velocity),
        effort: unbounded_if_max(l.effort),
    })
}

fn dynamics(joint: &urdf_rs::Joint) -> Result<JointDynamics> {
    let Some(d) = &joint.dynamics else {
        return Ok(JointDynamics::default());
    };
    check_finite(
        &format!("dynamics of joint `{}`", joint.name),
        &[d.damping, d.friction],
    )?;
    Ok(JointDynamics {
        damping: d.damping,
        friction: d.friction,
        armature: 0.0,
    })
}

#[cfg(test)]
mod tests {
    use super::finger_name;
    use crate::Model;
    use std::sync::Mutex;

    /// The `log` records of this process.
    struct Recorder(Mutex<Vec<(String, String)>>);

    impl log::Log for Recorder {
        fn enabled(&self, _: &log::Metadata) -> bool {
            true
        }
        fn log(&self, record: &log::Record) {
            let line = (record.target().to_string(), record.args().to_string());
            self.0.lock().unwrap().push(line);
        }
        fn flush(&self) {}
    }

    static RECORDER: Recorder = Recorder(Mutex::new(Vec::new()));

    #[test]
    fn the_bare_loaders_send_their_warnings_to_the_log() {
        log::set_logger(&RECORDER).unwrap();
        log::set_max_level(log::LevelFilter::Warn);
        let xml = r#"<robot name="r">
          <link name="palm"/>
          <link name="tip"><collision><geometry><mesh filename="gone.stl"/></geometry></collision></link>
          <joint name="j" type="revolute"><parent link="palm"/><child link="tip"/>
            <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="2" velocity="3"/></joint>
        </robot>"#;
        let model = Model::from_urdf_str(xml, None, "inline hand").unwrap();
        assert_eq!(model.nj(), 1);
        let lines = RECORDER.0.lock().unwrap().clone();
        assert!(
            lines
                .iter()
                .any(|(target, text)| target == "hand_kinematics::urdf"
                    && text.starts_with("inline hand: ")
                    && text.contains("gone.stl")),
            "{lines:?}"
        );
    }

    #[test]
    fn finger_names_drop_tip_suffixes() {
        assert_eq!(finger_name("index_tip_head"), "index");
        assert_eq!(finger_name("link_3.0_tip"), "link_3.0");
        assert_eq!(finger_name("_tip"), "_tip");
        assert_eq!(finger_name("fingertip"), "fingertip");
    }
}
