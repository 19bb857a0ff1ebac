//! Vertices of Wavefront OBJ (read and write) and STL (read) collision meshes.
//!
//! Collision meshes become [`crate::Shape::ConvexHull`]s, so only the vertex
//! positions matter: the reader keeps the `v x y z` lines (ignoring an
//! optional `w` or per-vertex colour after the first three numbers) and
//! skips every other statement (faces, normals, groups, materials).

use nalgebra::{Point3, Vector3};

use crate::error::{KinematicsError, Result};

/// A triangle mesh for drawing: vertex positions and index triples
/// (counter-clockwise seen from outside, as the file gives them).
#[derive(Debug, Clone, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions (scaled).
    pub vertices: Vec<Point3<f64>>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

/// The error of line `number` (0-based) of `source_name`.
fn line_error(source_name: &str, number: usize, message: String) -> KinematicsError {
    KinematicsError::Parse {
        source_name: source_name.to_string(),
        message: format!("line {}: {message}", number + 1),
    }
}

/// The point scale ⊙ (x, y, z) of the words after `v` (an optional `w` or
/// colour after the first three numbers is ignored).
fn obj_vertex<'a>(
    mut words: impl Iterator<Item = &'a str>,
    scale: Vector3<f64>,
    source_name: &str,
    number: usize,
) -> Result<Point3<f64>> {
    let mut xyz = [0.0; 3];
    for c in &mut xyz {
        let word = words.next().ok_or_else(|| {
            line_error(
                source_name,
                number,
                "a vertex needs three coordinates".into(),
            )
        })?;
        *c = word
            .parse::<f64>()
            .map_err(|e| line_error(source_name, number, format!("`{word}`: {e}")))?;
        if !c.is_finite() {
            return Err(line_error(
                source_name,
                number,
                format!("non-finite coordinate `{word}`"),
            ));
        }
    }
    Ok(Point3::new(
        xyz[0] * scale.x,
        xyz[1] * scale.y,
        xyz[2] * scale.z,
    ))
}

/// The error for a mesh without vertices.
fn no_vertices(source_name: &str) -> KinematicsError {
    KinematicsError::Parse {
        source_name: source_name.to_string(),
        message: "the mesh has no vertices".into(),
    }
}

/// The vertex positions pᵢ = scale ⊙ (xᵢ, yᵢ, zᵢ) of the `v` lines of an OBJ
/// text, in file order. `source_name` names the file in errors.
///
/// Errors: a `v` line with fewer than three numbers, a non-finite
/// coordinate, or a file without any vertex ([`KinematicsError::Parse`]).
///
/// ```
/// use hand_kinematics::mesh::read_obj_vertices;
/// use nalgebra::Vector3;
/// let v = read_obj_vertices("v 1 2 3\nf 1 1 1\n", Vector3::new(2.0, 1.0, 1.0), "tip.obj").unwrap();
/// assert_eq!(v[0].x, 2.0);
/// ```
pub fn read_obj_vertices(
    text: &str,
    scale: Vector3<f64>,
    source_name: &str,
) -> Result<Vec<Point3<f64>>> {
    let mut vertices = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() == Some("v") {
            vertices.push(obj_vertex(words, scale, source_name, number)?);
        }
    }
    if vertices.is_empty() {
        return Err(no_vertices(source_name));
    }
    Ok(vertices)
}

/// The triangle mesh of an OBJ text: the `v` lines as in
/// [`read_obj_vertices`] and the `f` lines (`i`, `i/t`, `i//n` or `i/t/n`
/// per corner, 1-based or negative = from the last vertex read), a polygon
/// split into a fan of triangles. Errors name the file and line: a face of
/// fewer than three corners or with an index outside the vertices read so
/// far, a file without vertices.
pub fn read_obj_mesh(text: &str, scale: Vector3<f64>, source_name: &str) -> Result<TriangleMesh> {
    let mut mesh = TriangleMesh {
        vertices: Vec::new(),
        triangles: Vec::new(),
    };
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => mesh
                .vertices
                .push(obj_vertex(words, scale, source_name, number)?),
            Some("f") => {
                let count = mesh.vertices.len() as i64;
                let corners = words
                    .map(|word| {
                        let index = word.split('/').next().unwrap_or_default();
                        let i: i64 = index.parse().map_err(|_| {
                            line_error(source_name, number, format!("face corner `{word}`"))
                        })?;
                        let zero_based = if i < 0 { count + i } else { i - 1 };
                        if !(0..count).contains(&zero_based) {
                            return Err(line_error(
                                source_name,
                                number,
                                format!("face index {i} with {count} vertices read"),
                            ));
                        }
                        Ok(zero_based as u32)
                    })
                    .collect::<Result<Vec<u32>>>()?;
                if corners.len() < 3 {
                    return Err(line_error(
                        source_name,
                        number,
                        "a face needs three corners".into(),
                    ));
                }
                for k in 1..corners.len() - 1 {
                    mesh.triangles
                        .push([corners[0], corners[k], corners[k + 1]]);
                }
            }
            _ => {}
        }
    }
    if mesh.vertices.is_empty() {
        return Err(no_vertices(source_name));
    }
    Ok(mesh)
}

/// The triangle mesh of an STL file, binary or ASCII (read by `stl_io`; the
/// f32 coordinates are widened exactly, then scaled), each distinct vertex
/// once in first-use order. `source_name` names the file in errors.
///
/// Errors: a file `stl_io` cannot read, a non-finite coordinate, or a mesh
/// without any vertex ([`KinematicsError::Parse`]).
pub fn read_stl_mesh(bytes: &[u8], scale: Vector3<f64>, source_name: &str) -> Result<TriangleMesh> {
    let bad = |message: String| KinematicsError::Parse {
        source_name: source_name.to_string(),
        message,
    };
    let mesh = stl_io::read_stl(&mut std::io::Cursor::new(bytes))
        .map_err(|e| bad(format!("not a readable STL file: {e}")))?;
    let mut vertices = Vec::with_capacity(mesh.vertices.len());
    for (k, v) in mesh.vertices.iter().enumerate() {
        let [x, y, z] = v.0.map(f64::from);
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err(bad(format!("vertex {k} is not finite ({x}, {y}, {z})")));
        }
        vertices.push(Point3::new(x * scale.x, y * scale.y, z * scale.z));
    }
    if vertices.is_empty() {
        return Err(no_vertices(source_name));
    }
    let triangles = mesh
        .faces
        .iter()
        .map(|f| f.vertices.map(|i| i as u32))
        .collect();
    Ok(TriangleMesh {
        vertices,
        triangles,
    })
}

/// The vertex positions of an STL file ([`read_stl_mesh`]'s vertices).
pub fn read_stl_vertices(
    bytes: &[u8],
    scale: Vector3<f64>,
    source_name: &str,
) -> Result<Vec<Point3<f64>>> {
    Ok(read_stl_mesh(bytes, scale, source_name)?.vertices)
}

/// An OBJ text holding only the `v x y z` lines of `vertices` (shortest
/// round-trip decimal form, so [`read_obj_vertices`] gives them back exactly).
pub fn obj_from_vertices(vertices: &[Point3<f64>]) -> String {
    let mut text = String::from("# convex hull vertices written by hand-kinematics\n");
    for p in vertices {
        text.push_str(&format!("v {:?} {:?} {:?}\n", p.x, p.y, p.z));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_vertices_with_colours_and_skips_other_lines() {
        let text = "# c\no g\nv 0.1 0.2 0.3 0.5 0.5 0.5\nvn 0 0 1\nv -1 0 2\nf 1 2 1\n";
        let v = read_obj_vertices(text, Vector3::new(1.0, 2.0, 3.0), "m.obj").unwrap();
        assert_eq!(
            v,
            vec![
                Point3::new(0.1, 0.2 * 2.0, 0.3 * 3.0),
                Point3::new(-1.0, 0.0, 6.0)
            ]
        );
    }

    #[test]
    fn faces_split_into_fans_with_relative_and_slashed_indices() {
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2//2 3/3/3 4\nf -4 -3 -1\n";
        let mesh = read_obj_mesh(text, Vector3::repeat(1.0), "quad.obj").unwrap();
        assert_eq!(mesh.vertices.len(), 4);
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 1, 3]]);
        for (text, line) in [
            ("v 0 0 0\nf 1 2 3\n", "line 2"),
            ("v 0 0 0\nf 1 1\n", "line 2"),
        ] {
            let e = read_obj_mesh(text, Vector3::repeat(1.0), "bad.obj")
                .unwrap_err()
                .to_string();
            assert!(e.contains("bad.obj") && e.contains(line), "{e}");
        }
    }

    #[test]
    fn round_trips_exactly() {
        let v = vec![
            Point3::new(0.1, 1e-7, -3.25),
            Point3::new(1.0 / 3.0, 2.0, 0.0),
        ];
        let back = read_obj_vertices(&obj_from_vertices(&v), Vector3::repeat(1.0), "x").unwrap();
        assert_eq!(back, v);
    }

    #[test]
    fn rejects_short_nan_and_empty() {
        for text in ["v 1 2\n", "v 1 nan 2\n", "f 1 2 3\n", "v 1 x 2\n"] {
            let err = read_obj_vertices(text, Vector3::repeat(1.0), "bad.obj").unwrap_err();
            assert!(
                matches!(&err, KinematicsError::Parse { source_name, .. } if source_name == "bad.obj"),
                "{text}: {err}"
            );
        }
    }
}
