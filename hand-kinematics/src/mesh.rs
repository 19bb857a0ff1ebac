//! Vertices of Wavefront OBJ (read and write) and STL (read) collision meshes.
//!
//! Collision meshes become [`crate::Shape::ConvexHull`]s, so only the vertex
//! positions matter: the reader keeps the `v x y z` lines (ignoring an
//! optional `w` or per-vertex colour after the first three numbers) and
//! skips every other statement (faces, normals, groups, materials).

use nalgebra::{Point3, Vector3};

use crate::error::{KinematicsError, Result};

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
        if words.next() != Some("v") {
            continue;
        }
        let bad = |message: String| KinematicsError::Parse {
            source_name: source_name.to_string(),
            message: format!("line {}: {message}", number + 1),
        };
        let mut xyz = [0.0; 3];
        for c in &mut xyz {
            let word = words
                .next()
                .ok_or_else(|| bad("a vertex needs three coordinates".into()))?;
            *c = word
                .parse::<f64>()
                .map_err(|e| bad(format!("`{word}`: {e}")))?;
            if !c.is_finite() {
                return Err(bad(format!("non-finite coordinate `{word}`")));
            }
        }
        vertices.push(Point3::new(
            xyz[0] * scale.x,
            xyz[1] * scale.y,
            xyz[2] * scale.z,
        ));
    }
    if vertices.is_empty() {
        return Err(KinematicsError::Parse {
            source_name: source_name.to_string(),
            message: "the mesh has no vertices".into(),
        });
    }
    Ok(vertices)
}

/// The vertex positions pᵢ = scale ⊙ (xᵢ, yᵢ, zᵢ) of an STL file, binary or
/// ASCII (read by `stl_io`; the f32 coordinates are widened exactly, then
/// scaled), each distinct vertex once in first-use order. `source_name`
/// names the file in errors.
///
/// Errors: a file `stl_io` cannot read, a non-finite coordinate, or a mesh
/// without any vertex ([`KinematicsError::Parse`]).
pub fn read_stl_vertices(
    bytes: &[u8],
    scale: Vector3<f64>,
    source_name: &str,
) -> Result<Vec<Point3<f64>>> {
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
        return Err(bad("the mesh has no vertices".into()));
    }
    Ok(vertices)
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
