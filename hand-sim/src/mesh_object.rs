//! Objects from a triangle mesh (a Wavefront OBJ or an STL file, binary or
//! ASCII): the convex parts of parry's VHACD decomposition for the
//! contacts, and the mass properties of the mesh itself, a uniform solid.
//!
//! Mass properties by the divergence theorem over the triangles (parry's
//! `MassProperties::from_trimesh`): V = Σ_t (a_t · (b_t × c_t)) / 6 over the
//! tetrahedra from the origin, the centre and the inertia likewise, at the
//! density ρ = m / V (a given mass) or ρ given (m = ρ V). That needs a
//! closed surface, faces counter-clockwise seen from outside.
//!
//! A mesh as it comes is repaired: vertices at one
//! position merged, degenerate and repeated faces left out, faces wound
//! against their neighbours (or a mesh inside out) reversed. Where no closed
//! surface remains (holes, edges of an odd number of faces, a one-sided
//! piece), the mesh's convex hull stands for it: one convex part for the
//! contacts and the hull's volume, centre and inertia for the mass
//! properties. Each repair is a warning naming the file, what was wrong and
//! what was used ([`SimObject::warnings`]). With
//! [`MeshOptions::strict_meshes`] the mesh must be closed as it is: every
//! edge shared by exactly two faces that run it in opposite directions,
//! with V > 0. An empty mesh, one without faces or with a non-finite
//! vertex is an error either way.

use std::path::Path;

use hand_kinematics::mesh::{read_obj_mesh, read_stl_mesh, TriangleMesh};
use nalgebra::{Isometry3, Matrix3, Vector3};
use parry3d_f64::glamx::DVec3;
use parry3d_f64::shape::SharedShape;

use crate::error::{Result, SimError};
use crate::mesh_surface::{close_surface, Closure};
use crate::object::{Part, Primitive, SimObject, SolidMesh};
use crate::parry_conversion::{pose_from_parry, vector_from_parry, vector_to_parry};

/// How much of the object a mesh names: its mass or its density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MeshMass {
    /// The mass m (kg).
    Mass(f64),
    /// The density ρ (kg/m³).
    Density(f64),
}

/// How [`mesh_object`] treats a mesh that is not a closed, consistently
/// oriented surface.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct MeshOptions {
    /// When true, such a mesh is an error naming the file and the edge;
    /// when false (the default) it is repaired or replaced by its convex
    /// hull, with a warning.
    pub strict_meshes: bool,
}

impl MeshOptions {
    /// Meshes that are not closed refused (`true`) or repaired (`false`).
    pub fn with_strict_meshes(strict_meshes: bool) -> Self {
        Self { strict_meshes }
    }
}

/// The object of the mesh in the file `path` (`.stl`: STL, binary or
/// ASCII; otherwise Wavefront OBJ), its coordinates times `scale` in metres,
/// its frame origin moved to the centre of the mesh's bounding box, with
/// mass `mass`, friction μ and restitution e. See the [module
/// documentation](self) for the repairs and `options`. Errors name the
/// file: missing or unreadable, without vertices or faces, a non-finite
/// vertex, of no volume (strict: not closed); and the parameter out of
/// range.
pub fn mesh_object(
    path: &Path,
    mass: MeshMass,
    scale: f64,
    friction: f64,
    restitution: f64,
    options: &MeshOptions,
) -> Result<SimObject> {
    let name = path.display().to_string();
    let bad = |what: &str, reason: String| SimError::InvalidObject {
        object: name.clone(),
        what: what.into(),
        reason,
    };
    if !(scale.is_finite() && scale > 0.0) {
        return Err(bad("scale", format!("{scale} is not a finite value > 0")));
    }
    let mesh = read_mesh(path, scale, &name).map_err(|(what, reason)| bad(what, reason))?;
    if mesh.triangles.is_empty() {
        return Err(bad("mesh", "has no faces".into()));
    }
    if let Some(v) = mesh
        .vertices
        .iter()
        .find(|v| !v.iter().all(|c| c.is_finite()))
    {
        return Err(bad(
            "mesh",
            format!("has the non-finite vertex {v} after scaling"),
        ));
    }
    let (mut lo, mut hi) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(f64::NEG_INFINITY),
    );
    for v in &mesh.vertices {
        lo = lo.inf(&v.coords);
        hi = hi.sup(&v.coords);
    }
    let centre = 0.5 * (lo + hi);
    let mut warnings = Vec::new();
    let (surface, closed) = if options.strict_meshes {
        check_closed(&mesh.triangles).map_err(|reason| bad("mesh", reason))?;
        (mesh, true)
    } else {
        let surface = close_surface(&mesh, &centre);
        if surface.mesh.triangles.is_empty() {
            return Err(bad("mesh", "has only degenerate faces".into()));
        }
        let problems = surface.repairs.join("; ");
        let closed = match &surface.closure {
            Closure::Closed => {
                if !problems.is_empty() {
                    warnings.push(format!(
                        "mesh `{name}`: {problems}; mass properties from the repaired closed surface"
                    ));
                }
                true
            }
            Closure::Open(why) => {
                let problems = if problems.is_empty() {
                    String::new()
                } else {
                    format!("; {problems}")
                };
                warnings.push(format!(
                    "mesh `{name}`: {why}: not closed{problems}; contacts and mass properties from its convex hull"
                ));
                false
            }
        };
        (surface.mesh, closed)
    };
    let vertices: Vec<_> = surface
        .vertices
        .iter()
        .map(|v| vector_to_parry(&(v.coords - centre)))
        .collect();
    let (solid, parts) = if closed {
        let solid = solid_of(&vertices, &surface.triangles);
        if !(solid.volume.is_finite() && solid.volume > 0.0) {
            return Err(bad(
                "mesh",
                format!(
                    "encloses the volume {} m³ (faces must run counter-clockwise seen from outside)",
                    solid.volume
                ),
            ));
        }
        let decomposition = SharedShape::convex_decomposition(&vertices, &surface.triangles);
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
        (solid, parts)
    } else {
        let mut used: Vec<u32> = surface.triangles.iter().flatten().copied().collect();
        used.sort_unstable();
        used.dedup();
        let points: Vec<_> = used.iter().map(|&i| vertices[i as usize]).collect();
        let flat = || bad("mesh", "has no volume: its convex hull is flat".into());
        let hull = SharedShape::convex_hull(&points).ok_or_else(flat)?;
        let (hull_vertices, hull_faces) =
            hull.as_convex_polyhedron().ok_or_else(flat)?.to_trimesh();
        let solid = solid_of(&hull_vertices, &hull_faces);
        if !(solid.volume.is_finite() && solid.volume > 0.0) {
            return Err(flat());
        }
        (
            solid,
            hull_part(&Isometry3::identity(), &hull)
                .into_iter()
                .collect(),
        )
    };
    if parts.is_empty() {
        return Err(bad("mesh", "has no convex part after decomposition".into()));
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
            rho * solid.volume
        }
    };
    Ok(
        SimObject::new(name.clone(), parts, mass, friction, restitution)?
            .with_solid(solid)
            .with_warnings(warnings),
    )
}

/// The mesh of the file `path` at `scale`: STL for a `.stl` name, OBJ
/// otherwise; errors as (what, why).
fn read_mesh(
    path: &Path,
    scale: f64,
    name: &str,
) -> std::result::Result<TriangleMesh, (&'static str, String)> {
    let bytes = std::fs::read(path).map_err(|e| ("mesh file", e.to_string()))?;
    let scale = Vector3::repeat(scale);
    let stl = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("stl"));
    let mesh = if stl {
        read_stl_mesh(&bytes, scale, name)
    } else {
        let text = String::from_utf8(bytes).map_err(|e| ("mesh file", e.to_string()))?;
        read_obj_mesh(&text, scale, name)
    };
    mesh.map_err(|e| ("mesh", e.to_string()))
}

/// The solid enclosed by the oriented triangles over `vertices`, at unit
/// density, by the divergence theorem over the tetrahedra (0, a, b, c):
/// v = a · (b × c) / 6, V = Σ v, c = Σ v (a + b + c) / 4 / V, the second
/// moment C = Σ v (a aᵀ + b bᵀ + c cᵀ + s sᵀ) / 20 (s = a + b + c), and
/// about the centre I = tr(C) 1 − C − V (|c|² 1 − c cᵀ); all negated for a
/// surface wound inwards (V < 0).
fn solid_of(vertices: &[DVec3], triangles: &[[u32; 3]]) -> SolidMesh {
    let (mut volume, mut first, mut second) = (0.0, Vector3::zeros(), Matrix3::zeros());
    for t in triangles {
        let [a, b, c] = t.map(|i| vector_from_parry(vertices[i as usize]));
        let v = a.dot(&b.cross(&c)) / 6.0;
        let s = a + b + c;
        volume += v;
        first += s * (v / 4.0);
        second += (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose())
            * (v / 20.0);
    }
    let sign = volume.signum();
    let (volume, second) = (volume * sign, second * sign);
    let centre = first * sign / volume;
    let about_origin = Matrix3::identity() * second.trace() - second;
    let shift =
        (Matrix3::identity() * centre.norm_squared() - centre * centre.transpose()) * volume;
    SolidMesh {
        volume,
        center_of_mass: centre,
        unit_inertia: about_origin - shift,
    }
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
