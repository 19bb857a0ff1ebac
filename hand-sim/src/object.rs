//! Graspable objects: a shape in the object's own frame, mass, friction and
//! restitution, and their mass properties (centre of mass, inertia about it)
//! from parry at the uniform density ρ = m / V.
//!
//! Frame: the object's origin is the centre of its bounding box; cylinders,
//! capsules and cups stand along +z (a cup opens towards +z).

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::mass_properties::MassProperties as ParryMass;
use parry3d_f64::shape::SharedShape;
use serde::{Deserialize, Serialize};

use crate::error::{Result, SimError};
use crate::parry_conversion::{
    cylinder_z_to_parry, matrix_from_parry, pose_to_parry, vector_from_parry, vector_to_parry,
};

/// A convex piece of an object, in the object frame (serialised with its
/// kind as `shape`: `{"shape": "cylinder", "radius": …, "height": …}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "kebab-case")]
pub enum Primitive {
    /// A ball of radius r (m).
    Sphere {
        /// r (m).
        radius: f64,
    },
    /// A solid cylinder along z, radius r and height h (m).
    Cylinder {
        /// r (m).
        radius: f64,
        /// h (m).
        height: f64,
    },
    /// A box of full edge lengths (x, y, z) (m).
    Cuboid {
        /// Edge lengths (m).
        size: Vector3<f64>,
    },
    /// A capsule along z: a cylinder of radius r and length l between two
    /// hemispheres (total length l + 2r) (m).
    Capsule {
        /// r (m).
        radius: f64,
        /// l, the length of the cylindrical part (m).
        length: f64,
    },
    /// The convex hull of points (m), at least four not in one plane (a
    /// part of a mesh's convex decomposition, [`crate::mesh_object`]).
    ConvexHull {
        /// The points, in the part's frame (m).
        points: Vec<Vector3<f64>>,
    },
}

impl Primitive {
    /// The parry shape (parry's cylinders stand along y: turned onto z by
    /// [`Part::parry_pose`]).
    fn parry_shape(&self) -> SharedShape {
        match *self {
            // Checked to have a hull by `SimObject::new`; a hull edited
            // into a flat one afterwards becomes a point.
            Self::ConvexHull { ref points } => {
                let points: Vec<_> = points.iter().map(vector_to_parry).collect();
                SharedShape::convex_hull(&points).unwrap_or_else(|| SharedShape::ball(0.0))
            }
            Self::Sphere { radius } => SharedShape::ball(radius),
            Self::Cylinder { radius, height } => SharedShape::cylinder(0.5 * height, radius),
            Self::Cuboid { size } => SharedShape::cuboid(0.5 * size.x, 0.5 * size.y, 0.5 * size.z),
            Self::Capsule { radius, length } => SharedShape::capsule_z(0.5 * length, radius),
        }
    }

    /// Every dimension, named, for the range checks.
    fn dimensions(&self) -> Vec<(&'static str, f64)> {
        match *self {
            Self::Sphere { radius } => vec![("radius", radius)],
            Self::Cylinder { radius, height } => vec![("radius", radius), ("height", height)],
            Self::Cuboid { size } => {
                vec![("size x", size.x), ("size y", size.y), ("size z", size.z)]
            }
            Self::Capsule { radius, length } => vec![("radius", radius), ("length", length)],
            Self::ConvexHull { .. } => Vec::new(),
        }
    }
}

/// A primitive placed in the object frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The primitive's centre and orientation in the object frame.
    pub pose: Isometry3<f64>,
    /// The primitive.
    pub primitive: Primitive,
}

impl Part {
    /// A primitive at `centre`, unrotated.
    pub fn at(centre: Vector3<f64>, primitive: Primitive) -> Self {
        Self {
            pose: Isometry3::from_parts(Translation3::from(centre), UnitQuaternion::identity()),
            primitive,
        }
    }

    /// The parry pose: this part's pose, with parry's y-axis cylinders
    /// turned onto z.
    fn parry_pose(&self) -> Isometry3<f64> {
        match self.primitive {
            Primitive::Cylinder { .. } => self.pose * cylinder_z_to_parry(),
            _ => self.pose,
        }
    }
}

/// Mass properties in the object frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass m (kg).
    pub mass: f64,
    /// Centre of mass c in the object frame (m).
    pub center_of_mass: Vector3<f64>,
    /// Inertia tensor about c, in the object's axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

/// The mass properties of a closed mesh at unit density (object frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SolidMesh {
    /// Enclosed volume V (m³).
    pub volume: f64,
    /// Centre of the volume (m).
    pub center_of_mass: Vector3<f64>,
    /// Inertia about it at ρ = 1 kg/m³ (kg·m²).
    pub unit_inertia: Matrix3<f64>,
}

/// A graspable object, built by [`SimObject::new`] (or read from a spec,
/// a name or a mesh), whose checks its accessors keep: at least one part,
/// a finite mass > 0, friction ≥ 0, restitution in [0, 1].
#[derive(Debug, Clone, PartialEq)]
pub struct SimObject {
    /// Name (for errors and reports).
    pub(crate) name: String,
    /// Its convex parts (one for a primitive, several for a cup or an
    /// irregular object).
    pub(crate) parts: Vec<Part>,
    /// Mass m (kg), spread at uniform density over the parts.
    pub(crate) mass: f64,
    /// Coulomb friction coefficient μ against the fingers.
    pub(crate) friction: f64,
    /// Restitution coefficient e ∈ [0, 1].
    pub(crate) restitution: f64,
    /// A mesh object's own solid: its volume and inertia stand for the
    /// parts' (the convex decomposition only approximates it).
    solid: Option<SolidMesh>,
    /// What loading the object repaired or replaced ([`SimObject::warnings`]).
    warnings: Vec<String>,
}

/// Default friction coefficient of an object (dry plastic on rubber-like
/// fingertips).
pub const DEFAULT_FRICTION: f64 = 0.5;
/// Default restitution (a near-inelastic grasp contact).
pub const DEFAULT_RESTITUTION: f64 = 0.1;

impl SimObject {
    /// The name (for errors and reports).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The convex parts (at least one; several for a cup or an irregular
    /// object).
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }

    /// The mass m (kg), spread at uniform density over the parts.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The Coulomb friction coefficient μ against the fingers.
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// The restitution coefficient e ∈ [0, 1].
    pub fn restitution(&self) -> f64 {
        self.restitution
    }

    /// An object after the range checks: at least one part, every dimension
    /// finite and > 0, mass finite and > 0, friction finite and ≥ 0,
    /// restitution in [0, 1]; errors name the object and the parameter.
    pub fn new(
        name: impl Into<String>,
        parts: Vec<Part>,
        mass: f64,
        friction: f64,
        restitution: f64,
    ) -> Result<Self> {
        let name = name.into();
        let bad = |what: &str, reason: String| SimError::InvalidObject {
            object: name.clone(),
            what: what.into(),
            reason,
        };
        if parts.is_empty() {
            return Err(bad("shape", "has no parts".into()));
        }
        for part in &parts {
            for (what, value) in part.primitive.dimensions() {
                if !(value.is_finite() && value > 0.0) {
                    return Err(bad(what, format!("{value} m is not a finite length > 0")));
                }
            }
            if let Primitive::ConvexHull { points } = &part.primitive {
                let finite = points.iter().all(|p| p.iter().all(|v| v.is_finite()));
                if !finite
                    || part
                        .primitive
                        .parry_shape()
                        .as_convex_polyhedron()
                        .is_none()
                {
                    return Err(bad(
                        "convex hull",
                        format!("of {} points is not finite or has no volume", points.len()),
                    ));
                }
            }
            if !part.pose.translation.vector.iter().all(|v| v.is_finite()) {
                return Err(bad("part position", "is not finite".into()));
            }
        }
        if !(mass.is_finite() && mass > 0.0) {
            return Err(bad("mass", format!("{mass} kg is not a finite mass > 0")));
        }
        if !(friction.is_finite() && friction >= 0.0) {
            return Err(bad(
                "friction",
                format!("{friction} is not a finite value ≥ 0"),
            ));
        }
        if !(0.0..=1.0).contains(&restitution) {
            return Err(bad(
                "restitution",
                format!("{restitution} is not in [0, 1]"),
            ));
        }
        Ok(Self {
            name,
            parts,
            mass,
            friction,
            restitution,
            solid: None,
            warnings: Vec::new(),
        })
    }

    /// This object with the mass properties of the closed mesh `solid`.
    pub(crate) fn with_solid(mut self, solid: SolidMesh) -> Self {
        self.solid = Some(solid);
        self
    }

    /// This object with the warnings of its loading.
    pub(crate) fn with_warnings(mut self, warnings: Vec<String>) -> Self {
        self.warnings = warnings;
        self
    }

    /// What loading the object repaired or replaced, one line each, naming
    /// the file (a mesh wound inconsistently, not closed: see
    /// [`crate::mesh_object`]); empty for an object taken as given.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// True for a mesh object, whose mass properties are its mesh's.
    pub(crate) fn is_mesh(&self) -> bool {
        self.solid.is_some()
    }

    /// A one-part object.
    pub fn primitive(name: impl Into<String>, primitive: Primitive, mass: f64) -> Result<Self> {
        Self::new(
            name,
            vec![Part::at(Vector3::zeros(), primitive)],
            mass,
            DEFAULT_FRICTION,
            DEFAULT_RESTITUTION,
        )
    }

    /// A cup standing on its base: outer radius r, height h, wall thickness
    /// w and base thickness b (m), the wall approximated by `STAVES` boxes
    /// around the circumference (convex parts a contact solver can use),
    /// open at the top.
    pub fn cup(
        name: impl Into<String>,
        radius: f64,
        height: f64,
        wall: f64,
        base: f64,
        mass: f64,
    ) -> Result<Self> {
        let name = name.into();
        if !(wall < radius && base < height) {
            return Err(SimError::InvalidObject {
                object: name,
                what: "wall / base".into(),
                reason: format!(
                    "wall {wall} m must be below the radius {radius} m and base {base} m below the height {height} m"
                ),
            });
        }
        let mut parts = vec![Part::at(
            Vector3::new(0.0, 0.0, -0.5 * height + 0.5 * base),
            Primitive::Cylinder {
                radius,
                height: base,
            },
        )];
        // Staves: chord boxes whose outer faces are tangent-inscribed in the
        // circle of radius r, centred on the mid-wall radius.
        let mid = radius - 0.5 * wall;
        let width = 2.0 * mid * (std::f64::consts::PI / STAVES as f64).tan();
        let wall_height = height - base;
        for k in 0..STAVES {
            let angle = 2.0 * std::f64::consts::PI * k as f64 / STAVES as f64;
            let centre = Vector3::new(mid * angle.cos(), mid * angle.sin(), 0.5 * base);
            parts.push(Part {
                pose: Isometry3::from_parts(
                    Translation3::from(centre),
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
                ),
                primitive: Primitive::Cuboid {
                    size: Vector3::new(wall, width, wall_height),
                },
            });
        }
        Self::new(name, parts, mass, DEFAULT_FRICTION, DEFAULT_RESTITUTION)
    }

    /// The total volume V of the parts (m³; overlaps counted twice), or
    /// a mesh object's enclosed volume.
    pub fn volume(&self) -> f64 {
        match &self.solid {
            Some(solid) => solid.volume,
            None => ParryMass::from_compound(1.0, &self.parry_parts()).mass(),
        }
    }

    /// Mass, centre of mass and inertia about it at the uniform density
    /// ρ = m / V (parry's mass properties of each part, moved into the
    /// object frame and summed; a mesh object's from its mesh, see
    /// [`crate::mesh_object`]).
    pub fn mass_properties(&self) -> MassProperties {
        if let Some(solid) = &self.solid {
            return MassProperties {
                mass: self.mass,
                center_of_mass: solid.center_of_mass,
                inertia: solid.unit_inertia * (self.mass / solid.volume),
            };
        }
        let shapes = self.parry_parts();
        let density = self.mass / ParryMass::from_compound(1.0, &shapes).mass();
        let m = ParryMass::from_compound(density, &shapes);
        MassProperties {
            mass: m.mass(),
            center_of_mass: vector_from_parry(m.local_com),
            inertia: matrix_from_parry(m.reconstruct_inertia_matrix()),
        }
    }

    /// The parts as parry shapes at their parry poses.
    /// The edges of the object's bounding box in its own frame (m).
    pub fn local_extent(&self) -> Vector3<f64> {
        let aabb = self.local_aabb();
        vector_from_parry(aabb.maxs - aabb.mins)
    }

    /// The centre of the object's bounding box in its own frame (m).
    pub fn local_centre(&self) -> Vector3<f64> {
        let aabb = self.local_aabb();
        vector_from_parry(aabb.center())
    }

    fn local_aabb(&self) -> parry3d_f64::bounding_volume::Aabb {
        use parry3d_f64::bounding_volume::BoundingVolume;
        let mut parts = self.parry_parts().into_iter();
        let (pose, shape) = parts.next().expect("an object has at least one part");
        let mut aabb = shape.compute_aabb(&pose);
        for (pose, shape) in parts {
            aabb.merge(&shape.compute_aabb(&pose));
        }
        aabb
    }

    pub(crate) fn parry_parts(&self) -> Vec<(parry3d_f64::math::Pose, SharedShape)> {
        self.parts
            .iter()
            .map(|p| (pose_to_parry(&p.parry_pose()), p.primitive.parry_shape()))
            .collect()
    }
}

/// Boxes that make a cup's wall.
pub const STAVES: usize = 24;
