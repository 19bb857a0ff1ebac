//! Objects from a closed triangle mesh (a Wavefront OBJ file): the convex
//! parts of parry's VHACD decomposition for the contacts, and the mass
//! properties of the mesh itself, a uniform solid.
//!
//! Mass properties by the divergence theorem over the triangles (parry's
//! `MassProperties::from_trimesh`): V = Σ_t (a_t · (b_t × c_t)) / 6 over the
//! tetrahedra from the origin, the centre and the inertia likewise, at the
//! density ρ = m / V (a given mass) or ρ given (m = ρ V). The mesh must be
//! closed: every edge shared by exactly two triangles that run it in
//! opposite directions, with V > 0 (faces counter-clockwise seen from
//! outside).

use std::path::Path;

use nalgebra::{Isometry3, Vector3};
use parry3d_f64::mass_properties::MassProperties as ParryMass;
use parry3d_f64::shape::SharedShape;

use crate::error::{Result, SimError};
use crate::object::{Part, Primitive, SimObject, SolidMesh};
use crate::parry_conversion::{
    matrix_from_parry, pose_from_parry, vector_from_parry, vector_to_parry,
};

/// How much of the object a mesh names: its mass or its density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MeshMass {
    /// The mass m (kg).
    Mass(f64),
    /// The density ρ (kg/m³).
    Density(f64),
}

/// The object of the closed mesh in the OBJ file `path` (coordinates in
/// metres), its frame origin moved to the centre of the mesh's bounding
/// box, with mass `mass`, friction μ and restitution e. Errors name the
/// file: missing or unreadable, without vertices or triangles, not closed,
/// of no volume; and the parameter out of range.
pub fn mesh_object(
    path: &Path,
    mass: MeshMass,
    friction: f64,
    restitution: f64,
) -> Result<SimObject> {
    let name = path.display().to_string();
    let bad = |what: &str, reason: String| SimError::InvalidObject {
        object: name.clone(),
        what: what.into(),
        reason,
    };
    let text = std::fs::read_to_string(path).map_err(|e| bad("mesh file", e.to_string()))?;
    let mesh = hand_kinematics::mesh::read_obj_mesh(&text, Vector3::new(1.0, 1.0, 1.0), &name)
        .map_err(|e| bad("mesh", e.to_string()))?;
    if mesh.triangles.is_empty() {
        return Err(bad("mesh", "has no faces".into()));
    }
    check_closed(&mesh.triangles).map_err(|reason| bad("mesh", reason))?;
    let (mut lo, mut hi) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(f64::NEG_INFINITY),
    );
    for v in &mesh.vertices {
        lo = lo.inf(&v.coords);
        hi = hi.sup(&v.coords);
    }
    let centre = 0.5 * (lo + hi);
    let vertices: Vec<_> = mesh
        .vertices
        .iter()
        .map(|v| vector_to_parry(&(v.coords - centre)))
        .collect();
    let unit = ParryMass::from_trimesh(1.0, &vertices, &mesh.triangles);
    let volume = unit.mass();
    if !(volume.is_finite() && volume > 0.0) {
        return Err(bad(
            "mesh",
            format!("encloses the volume {volume} m³ (faces must run counter-clockwise seen from outside)"),
        ));
    }
    let mass = match mass {
        MeshMass::Mass(m) => m,
        MeshMass::Density(rho) => {
            if !(rho.is_finite() && rho > 0.0) {
                return Err(bad(
                    "density",
                    format!("{rho} kg/m³ is not a finite value > 0"),
                ));
            }
            rho * volume
        }
    };
    let decomposition = SharedShape::convex_decomposition(&vertices, &mesh.triangles);
    let parts: Vec<Part> = match decomposition.as_compound() {
        Some(compound) => compound
            .shapes()
            .iter()
            .filter_map(|(pose, shape)| hull_part(&pose_from_parry(pose), shape))
            .collect(),
        None => hull_part(&Isometry3::identity(), &decomposition)
            .into_iter()
            .collect(),
    };
    if parts.is_empty() {
        return Err(bad("mesh", "has no convex part after decomposition".into()));
    }
    let solid = SolidMesh {
        volume,
        center_of_mass: vector_from_parry(unit.local_com),
        unit_inertia: matrix_from_parry(unit.reconstruct_inertia_matrix()),
    };
    Ok(SimObject::new(name.clone(), parts, mass, friction, restitution)?.with_solid(solid))
}

/// A convex piece of the decomposition as a hull part (`None` for a shape
/// that is not a convex polyhedron).
fn hull_part(pose: &Isometry3<f64>, shape: &SharedShape) -> Option<Part> {
    let hull = shape.as_convex_polyhedron()?;
    Some(Part {
        pose: *pose,
        primitive: Primitive::ConvexHull {
            points: hull
                .points()
                .iter()
                .map(|p| vector_from_parry(*p))
                .collect(),
        },
    })
}

/// Every directed edge once and its reverse once: a closed, consistently
/// oriented surface.
fn check_closed(triangles: &[[u32; 3]]) -> std::result::Result<(), String> {
    let mut edges: Vec<(u32, u32)> = triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    edges.sort_unstable();
    if let Some(w) = edges.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!(
            "is not a closed surface: the edge {} → {} runs the same way in two faces",
            w[0].0 + 1,
            w[0].1 + 1
        ));
    }
    for &(a, b) in &edges {
        if edges.binary_search(&(b, a)).is_err() {
            return Err(format!(
                "is not closed: the edge between vertices {} and {} belongs to one face only",
                a + 1,
                b + 1
            ));
        }
    }
    Ok(())
}
