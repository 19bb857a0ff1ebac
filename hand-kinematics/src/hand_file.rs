//! The D-H hand file: a palm and fingers, each a D-H table, in TOML or JSON.
//!
//! ```toml
//! name = "seed_finger"
//! convention = "standard"      # or "modified" (Craig)
//! length_unit = "mm"           # m | cm | mm
//! angle_unit = "deg"           # rad | deg
//! mass_unit = "g"              # kg | g
//!
//! [palm]
//! size = [80, 85, 20]          # collision box, full edges
//! center = [0, 0, 0]
//! mass = 300
//!
//! [[fingers]]
//! name = "index"
//! origin = { xyz = [40, 27, 0], rpy = [0, 0, 0] }   # finger base in the palm frame
//! link_radius = 7
//! base = { size = [40, 16, 14], center = [20, 27, 0] }   # optional fixed box on the palm
//! [[fingers.joints]]
//! theta_offset = 0
//! d = 10
//! a = 0
//! alpha = 90
//! lower = -20
//! upper = 20
//! mass = 5
//! ```
//!
//! Every number may also be written with its own unit as a string, such as
//! `d = "1 cm"` or `alpha = "1.5708 rad"`; the file's units apply otherwise.
//! Optional per joint: `name`, `kind` (`revolute` | `prismatic`), `velocity`,
//! `effort`, `damping`, `friction`, `armature`, `radius` (collision radius),
//! `coupling = { leader = "...", ratio = k, offset = 0 }` meaning
//! θ = k·θ_leader + offset. Damping, friction and armature are bare SI
//! numbers (armature: kg·m² for a revolute joint, kg for a prismatic one, the
//! rotor inertia J_rotor·N² of the joint's motor reflected through a gear
//! ratio N; it must be ≥ 0).

use crate::Pose;
use hand_check::InputError;
use std::path::Path;

use nalgebra::{Rotation3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::dh::{DhConvention, DhRow};
use crate::error::{KinematicsError, Result};
use crate::frame::FrameKind;
use crate::geometry::{capsule_between, Geometry, Shape};
use crate::inertia::LinkInertia;
use crate::joint::{JointDynamics, JointKind, JointLimits};
use crate::model::{JointSpec, Model, ModelBuilder};

/// A number in the file's unit, or a string `"<value> <unit>"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Quantity {
    /// A bare number in the file's default unit.
    Number(f64),
    /// A number with its own unit, such as `"10 mm"` or `"90 deg"`.
    Text(String),
}

impl Default for Quantity {
    fn default() -> Self {
        Quantity::Number(0.0)
    }
}

/// A pose in the file's units: translation `xyz` then `rpy` (roll, pitch,
/// yaw; R = R_z(yaw) R_y(pitch) R_x(roll), as in URDF).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseSpec {
    /// Translation.
    #[serde(default)]
    pub xyz: [Quantity; 3],
    /// Roll, pitch, yaw.
    #[serde(default)]
    pub rpy: [Quantity; 3],
}

/// Coupling of a joint to a leader: θ = ratio · θ_leader + offset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CouplingSpec {
    /// Name of the leader joint.
    pub leader: String,
    /// dθ/dθ_leader.
    pub ratio: f64,
    /// Offset (angle or length unit).
    #[serde(default)]
    pub offset: Quantity,
}

/// One D-H row of a finger with its limits and mass.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointRowSpec {
    /// Joint name; default `<finger>_j<k>` (k from 1).
    pub name: Option<String>,
    /// `revolute` (default) or `prismatic`.
    pub kind: Option<JointKind>,
    /// Constant part of θ.
    #[serde(default)]
    pub theta_offset: Quantity,
    /// D-H d.
    #[serde(default)]
    pub d: Quantity,
    /// D-H a.
    #[serde(default)]
    pub a: Quantity,
    /// D-H α.
    #[serde(default)]
    pub alpha: Quantity,
    /// Lower limit of the joint variable; none: unbounded.
    pub lower: Option<Quantity>,
    /// Upper limit of the joint variable; none: unbounded.
    pub upper: Option<Quantity>,
    /// Speed limit (rad/s or m/s).
    pub velocity: Option<f64>,
    /// Effort limit (N·m or N).
    pub effort: Option<f64>,
    /// Link mass; inertia is that of a solid cylinder of `radius` along the link.
    pub mass: Option<Quantity>,
    /// Collision (and inertia) radius of this link; default the finger's.
    pub radius: Option<Quantity>,
    /// Viscous damping (SI).
    pub damping: Option<f64>,
    /// Coulomb friction (SI).
    pub friction: Option<f64>,
    /// Rotor armature, SI (kg·m² revolute, kg prismatic), ≥ 0: the
    /// reflected rotor inertia J_rotor·N² added to M's diagonal; default 0.
    pub armature: Option<f64>,
    /// Coupling to a leader joint.
    pub coupling: Option<CouplingSpec>,
}

/// One finger: base pose in the palm frame and its D-H rows. Start from
/// `Default` and set the fields.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct FingerSpec {
    /// Finger name.
    pub name: String,
    /// Base frame of the first row in the palm frame.
    #[serde(default)]
    pub origin: PoseSpec,
    /// Tool transform from the last D-H frame to the fingertip frame.
    #[serde(default)]
    pub tip: PoseSpec,
    /// Default collision radius of the links.
    #[serde(default)]
    pub link_radius: Quantity,
    /// A fixed finger base: a collision box on the palm body.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<BoxSpec>,
    /// D-H rows from the palm outwards.
    pub joints: Vec<JointRowSpec>,
}

/// A collision box fixed to the palm, its edges along the palm frame's axes.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Full edge lengths.
    pub size: [Quantity; 3],
    /// Box centre in the palm frame.
    #[serde(default)]
    pub center: [Quantity; 3],
}

/// The palm: a box for collisions and a mass.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PalmSpec {
    /// Link name, default `palm`.
    pub name: Option<String>,
    /// Full edge lengths of the collision box; none: no palm geometry.
    pub size: Option<[Quantity; 3]>,
    /// Box centre in the palm frame.
    #[serde(default)]
    pub center: [Quantity; 3],
    /// Palm mass (solid box inertia).
    pub mass: Option<Quantity>,
}

/// A whole D-H hand file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandFile {
    /// Model name.
    pub name: String,
    /// Free text: where the numbers come from.
    pub description: Option<String>,
    /// D-H convention of every row.
    #[serde(default)]
    pub convention: DhConvention,
    /// Unit of bare lengths: `m`, `cm` or `mm`.
    pub length_unit: String,
    /// Unit of bare angles: `rad` or `deg`.
    pub angle_unit: String,
    /// Unit of bare masses: `kg` or `g` (default `kg`).
    pub mass_unit: Option<String>,
    /// The palm.
    #[serde(default)]
    pub palm: PalmSpec,
    /// The fingers.
    pub fingers: Vec<FingerSpec>,
}

const LENGTH_UNITS: &str = "m, cm, mm";
const ANGLE_UNITS: &str = "rad, deg";
const MASS_UNITS: &str = "kg, g";

fn length_factor(unit: &str) -> Option<f64> {
    match unit {
        "m" => Some(1.0),
        "cm" => Some(0.01),
        "mm" => Some(0.001),
        _ => None,
    }
}

fn angle_factor(unit: &str) -> Option<f64> {
    match unit {
        "rad" => Some(1.0),
        "deg" => Some(std::f64::consts::PI / 180.0),
        _ => None,
    }
}

fn mass_factor(unit: &str) -> Option<f64> {
    match unit {
        "kg" => Some(1.0),
        "g" => Some(0.001),
        _ => None,
    }
}

#[derive(Clone, Copy)]
enum Dimension {
    Length,
    Angle,
    Mass,
}

impl Dimension {
    /// SI factor of `unit` for this dimension.
    fn factor(self, unit: &str) -> Option<f64> {
        match self {
            Dimension::Length => length_factor(unit),
            Dimension::Angle => angle_factor(unit),
            Dimension::Mass => mass_factor(unit),
        }
    }
}

struct Units {
    length: f64,
    angle: f64,
    mass: f64,
}

impl Units {
    fn convert(&self, item: &str, dim: Dimension, value: &Quantity) -> Result<f64> {
        let (quantity, expected, default) = match dim {
            Dimension::Length => ("length", LENGTH_UNITS, self.length),
            Dimension::Angle => ("angle", ANGLE_UNITS, self.angle),
            Dimension::Mass => ("mass", MASS_UNITS, self.mass),
        };
        let si = match value {
            Quantity::Number(v) => v * default,
            Quantity::Text(text) => {
                let mut parts = text.split_whitespace();
                let number = parts.next().and_then(|n| n.parse::<f64>().ok());
                let unit = parts.next().unwrap_or("");
                let (Some(number), None) = (number, parts.next()) else {
                    return Err(KinematicsError::Parse {
                        source_name: item.to_string(),
                        message: format!("`{text}` is not `<number> <unit>`"),
                    });
                };
                let factor = dim.factor(unit).ok_or_else(|| KinematicsError::BadUnit {
                    item: item.to_string(),
                    quantity,
                    unit: unit.to_string(),
                    expected,
                })?;
                number * factor
            }
        };
        if si.is_finite() {
            Ok(si)
        } else {
            Err(KinematicsError::Input(InputError::NotFinite {
                what: item.to_string(),
                index: 0,
                value: si,
            }))
        }
    }

    /// A box centre (`{item} center[k]`), SI.
    fn box_center(&self, item: &str, center: &[Quantity; 3]) -> Result<Vector3<f64>> {
        let mut c = Vector3::zeros();
        for k in 0..3 {
            c[k] = self.convert(
                &format!("{item} center[{k}]"),
                Dimension::Length,
                &center[k],
            )?;
        }
        Ok(c)
    }

    /// A box's half edges from its full edges (`{item} size[k]`, each > 0), SI.
    fn box_half_extents(&self, item: &str, size: &[Quantity; 3]) -> Result<Vector3<f64>> {
        let mut half = Vector3::zeros();
        for k in 0..3 {
            let what = format!("{item} size[{k}]");
            let v = self.convert(&what, Dimension::Length, &size[k])?;
            if v <= 0.0 {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what,
                    reason: "must be positive".into(),
                }));
            }
            half[k] = 0.5 * v;
        }
        Ok(half)
    }

    fn pose(&self, item: &str, pose: &PoseSpec) -> Result<Pose> {
        let mut xyz = [0.0; 3];
        let mut rpy = [0.0; 3];
        for k in 0..3 {
            xyz[k] = self.convert(&format!("{item} xyz[{k}]"), Dimension::Length, &pose.xyz[k])?;
            rpy[k] = self.convert(&format!("{item} rpy[{k}]"), Dimension::Angle, &pose.rpy[k])?;
        }
        Ok(Pose::from_parts(
            Translation3::new(xyz[0], xyz[1], xyz[2]),
            Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        ))
    }
}

impl HandFile {
    /// Parses a hand file from TOML text.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| KinematicsError::Syntax {
            source_name: source_name.to_string(),
            source: Box::new(e),
        })
    }

    /// Parses a hand file from JSON text.
    pub fn from_json_str(text: &str, source_name: &str) -> Result<Self> {
        serde_json::from_str(text).map_err(|e| KinematicsError::Syntax {
            source_name: source_name.to_string(),
            source: Box::new(e),
        })
    }

    /// Reads a `.toml` or `.json` hand file.
    pub fn from_path(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| KinematicsError::Io {
            what: "hand file".into(),
            path: path.display().to_string(),
            source,
        })?;
        let name = path.display().to_string();
        match path.extension().and_then(|e| e.to_str()) {
            Some("json") => Self::from_json_str(&text, &name),
            _ => Self::from_toml_str(&text, &name),
        }
    }

    fn units(&self) -> Result<Units> {
        let bad = |quantity, unit: &str, expected| KinematicsError::BadUnit {
            item: format!("hand file `{}`", self.name),
            quantity,
            unit: unit.to_string(),
            expected,
        };
        let mass_unit = self.mass_unit.as_deref().unwrap_or("kg");
        Ok(Units {
            length: length_factor(&self.length_unit)
                .ok_or_else(|| bad("length", &self.length_unit, LENGTH_UNITS))?,
            angle: angle_factor(&self.angle_unit)
                .ok_or_else(|| bad("angle", &self.angle_unit, ANGLE_UNITS))?,
            mass: mass_factor(mass_unit).ok_or_else(|| bad("mass", mass_unit, MASS_UNITS))?,
        })
    }

    /// The D-H rows of finger `finger` in SI units.
    pub fn dh_rows(&self, finger: usize) -> Result<Vec<DhRow>> {
        let units = self.units()?;
        let spec = self.fingers.get(finger).ok_or_else(|| {
            KinematicsError::Input(InputError::InvalidParameter {
                what: "finger index".into(),
                reason: format!("{finger} ≥ {} fingers", self.fingers.len()),
            })
        })?;
        spec.joints
            .iter()
            .enumerate()
            .map(|(k, row)| {
                let item = row_item(spec, k, row);
                Ok(DhRow {
                    theta_offset: units.convert(
                        &format!("{item} theta_offset"),
                        Dimension::Angle,
                        &row.theta_offset,
                    )?,
                    d: units.convert(&format!("{item} d"), Dimension::Length, &row.d)?,
                    a: units.convert(&format!("{item} a"), Dimension::Length, &row.a)?,
                    alpha: units.convert(&format!("{item} alpha"), Dimension::Angle, &row.alpha)?,
                    kind: row.kind.unwrap_or(JointKind::Revolute),
                })
            })
            .collect()
    }

    /// Base pose of finger `finger` in the palm frame (SI).
    pub fn finger_origin(&self, finger: usize) -> Result<Pose> {
        let units = self.units()?;
        let spec = &self.fingers[finger];
        units.pose(&format!("finger `{}` origin", spec.name), &spec.origin)
    }

    /// Tool transform of finger `finger` (SI).
    pub fn finger_tip(&self, finger: usize) -> Result<Pose> {
        let units = self.units()?;
        let spec = &self.fingers[finger];
        units.pose(&format!("finger `{}` tip", spec.name), &spec.tip)
    }

    /// Builds the model: per finger, joint k sits at
    /// `after_{k−1} · before_k` (the first at `origin · before_1`), where each
    /// row's transform is split as A_k(q) = before_k · Rot_z(q) · after_k;
    /// the fingertip frame `<finger>_tip` is `after_n · tip` on the last body.
    /// Each body gets a frame named after it, a capsule from its origin to
    /// the next joint (or the tip), and a solid-cylinder inertia if it has mass.
    pub fn to_model(&self) -> Result<Model> {
        let units = self.units()?;
        let mut builder = ModelBuilder::new(self.name.clone());
        let palm_name = self.palm.name.clone().unwrap_or_else(|| "palm".to_string());
        let center = units.box_center("palm", &self.palm.center)?;
        let half = match &self.palm.size {
            Some(size) => Some(units.box_half_extents("palm", size)?),
            None => None,
        };
        let size = half.map(|h| 2.0 * h);
        let palm_mass = match &self.palm.mass {
            Some(m) => positive_mass(units.convert("palm mass", Dimension::Mass, m)?, "palm mass")?,
            None => 0.0,
        };
        let palm_inertia = match size {
            Some(s) => LinkInertia::solid_box(palm_mass, s, center),
            None => LinkInertia {
                mass: palm_mass,
                com: center,
                ..LinkInertia::zero()
            },
        };
        builder.set_base(palm_name.clone(), palm_inertia);
        if let Some(half_extents) = half {
            builder.add_geometry(Geometry {
                name: palm_name.clone(),
                parent: None,
                placement: Pose::translation(center.x, center.y, center.z),
                shape: Shape::Cuboid { half_extents },
            })?;
        }
        let mut couplings = Vec::new();
        for (f, finger) in self.fingers.iter().enumerate() {
            if finger.joints.is_empty() {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what: format!("finger `{}`", finger.name),
                    reason: "has no joints".into(),
                }));
            }
            if let Some(base) = &finger.base {
                let item = format!("finger `{}` base", finger.name);
                let half_extents = units.box_half_extents(&item, &base.size)?;
                let center = units.box_center(&item, &base.center)?;
                builder.add_geometry(Geometry {
                    name: format!("{}_base", finger.name),
                    parent: None,
                    placement: Pose::translation(center.x, center.y, center.z),
                    shape: Shape::Cuboid { half_extents },
                })?;
            }
            let rows = self.dh_rows(f)?;
            let origin = self.finger_origin(f)?;
            let tip = self.finger_tip(f)?;
            let finger_radius = units.convert(
                &format!("finger `{}` link_radius", finger.name),
                Dimension::Length,
                &finger.link_radius,
            )?;
            let mut parent = None;
            let mut carry = origin;
            let mut bodies = Vec::with_capacity(rows.len());
            for (k, (row, spec)) in rows.iter().zip(&finger.joints).enumerate() {
                let item = row_item(finger, k, spec);
                let (before, after) = row.split(self.convention);
                let name = spec
                    .name
                    .clone()
                    .unwrap_or_else(|| format!("{}_j{}", finger.name, k + 1));
                let angle_or_length = match row.kind {
                    JointKind::Revolute => Dimension::Angle,
                    JointKind::Prismatic => Dimension::Length,
                };
                let lower = match &spec.lower {
                    Some(v) => units.convert(&format!("{item} lower"), angle_or_length, v)?,
                    None => f64::NEG_INFINITY,
                };
                let upper = match &spec.upper {
                    Some(v) => units.convert(&format!("{item} upper"), angle_or_length, v)?,
                    None => f64::INFINITY,
                };
                let radius = match &spec.radius {
                    Some(r) => units.convert(&format!("{item} radius"), Dimension::Length, r)?,
                    None => finger_radius,
                };
                let mass = match &spec.mass {
                    Some(m) => positive_mass(
                        units.convert(&format!("{item} mass"), Dimension::Mass, m)?,
                        &item,
                    )?,
                    None => 0.0,
                };
                let armature = spec.armature.unwrap_or(0.0);
                if !(armature.is_finite() && armature >= 0.0) {
                    return Err(KinematicsError::Input(InputError::InvalidParameter {
                        what: format!("{item} armature"),
                        reason: format!("{armature} is not a finite value ≥ 0 (kg·m² or kg)"),
                    }));
                }
                let mut limits = JointLimits::position(lower, upper);
                limits.velocity = spec.velocity.unwrap_or(f64::INFINITY);
                limits.effort = spec.effort.unwrap_or(f64::INFINITY);
                let joint = builder.add_joint(JointSpec {
                    body_name: format!("{name}_link"),
                    name: name.clone(),
                    parent,
                    placement: carry * before,
                    kind: row.kind,
                    axis: Vector3::z(),
                    limits,
                    inertia: LinkInertia::zero(),
                    dynamics: JointDynamics {
                        damping: spec.damping.unwrap_or(0.0),
                        friction: spec.friction.unwrap_or(0.0),
                        armature,
                    },
                })?;
                if let Some(c) = &spec.coupling {
                    let offset = units.convert(
                        &format!("{item} coupling offset"),
                        angle_or_length,
                        &c.offset,
                    )?;
                    couplings.push((name.clone(), c.leader.clone(), c.ratio, offset));
                }
                bodies.push((joint, name, radius, mass));
                parent = Some(joint);
                carry = after;
            }
            // Segment ends: the next joint origin, or the fingertip.
            let tip_pose = carry * tip;
            for (k, (joint, name, radius, mass)) in bodies.iter().enumerate() {
                let end = if k + 1 < rows.len() {
                    let (before_next, _) = rows[k + 1].split(self.convention);
                    let (_, after_this) = rows[k].split(self.convention);
                    (after_this * before_next).translation.vector
                } else {
                    tip_pose.translation.vector
                };
                builder.add_frame(
                    format!("{name}_link"),
                    Some(*joint),
                    Pose::identity(),
                    FrameKind::Body,
                )?;
                if *mass > 0.0 {
                    builder.add_inertia(
                        Some(*joint),
                        &LinkInertia::solid_cylinder(*mass, *radius, Vector3::zeros(), end),
                    )?;
                }
                if *radius > 0.0 {
                    let (placement, shape) = capsule_between(Vector3::zeros(), end, *radius);
                    builder.add_geometry(Geometry {
                        name: format!("{name}_link"),
                        parent: Some(*joint),
                        placement,
                        shape,
                    })?;
                }
            }
            let last = bodies.last().map(|b| b.0);
            let tip_frame = builder.add_frame(
                format!("{}_tip", finger.name),
                last,
                tip_pose,
                FrameKind::Fingertip,
            )?;
            builder.add_finger(finger.name.clone(), tip_frame)?;
        }
        for (follower, leader, ratio, offset) in couplings {
            builder.add_coupling(follower, leader, ratio, offset);
        }
        builder.build()
    }
}

fn row_item(finger: &FingerSpec, k: usize, row: &JointRowSpec) -> String {
    match &row.name {
        Some(n) => format!("finger `{}` row {} (`{n}`)", finger.name, k + 1),
        None => format!("finger `{}` row {}", finger.name, k + 1),
    }
}

fn positive_mass(mass: f64, item: &str) -> Result<f64> {
    if mass < 0.0 {
        Err(KinematicsError::Input(InputError::InvalidParameter {
            what: item.to_string(),
            reason: format!("negative mass {mass}"),
        }))
    } else {
        Ok(mass)
    }
}
