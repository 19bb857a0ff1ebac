//! The `<visual>` elements of a URDF, for drawing: per link, each visual's
//! pose in the link frame (the model's frame of the same name) and its shape,
//! the primitives as for collision and meshes (OBJ, STL) as triangles.
//!
//! A visual that cannot be used (a mesh file missing, unreadable or of
//! another format) is left out with a warning naming it; a malformed
//! primitive or a non-finite origin is an error.

use std::path::Path;

use nalgebra::Vector3;

use super::{pose, read_urdf_file, Loader, MeshFormat, UrdfOptions};
use crate::error::{check_finite, KinematicsError, Result};
use crate::mesh::{read_obj_mesh, read_stl_mesh, TriangleMesh};
use crate::{Pose, Shape};

/// The shape of a visual.
#[derive(Debug, Clone, PartialEq)]
pub enum VisualShape {
    /// A box, cylinder, sphere or capsule.
    Primitive(Shape),
    /// A mesh, scaled.
    Mesh(TriangleMesh),
}

/// One `<visual>` of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct Visual {
    /// The link carrying it.
    pub link: String,
    /// Its pose in the link frame (`<origin>`).
    pub origin: Pose,
    /// Its shape.
    pub shape: VisualShape,
}

/// The visuals of a URDF and the warnings for those left out.
#[derive(Debug, Clone, PartialEq)]
pub struct VisualLoad {
    /// The usable visuals, in file order.
    pub visuals: Vec<Visual>,
    /// One message per visual left out, naming its file and link.
    pub warnings: Vec<String>,
}

/// The visuals of the URDF file at `path` (mesh names resolved as for
/// [`crate::Model::from_urdf_file`]).
pub fn read_visuals(path: &Path) -> Result<VisualLoad> {
    let (xml, dir) = read_urdf_file(path)?;
    let robot = urdf_rs::read_from_string(&xml).map_err(|e| KinematicsError::Syntax {
        source_name: path.display().to_string(),
        source: Box::new(e),
    })?;
    let loader = Loader::new(&robot, Some(&dir), &UrdfOptions::default());
    let mut load = VisualLoad {
        visuals: Vec::new(),
        warnings: Vec::new(),
    };
    for link in &robot.links {
        for (k, visual) in link.visual.iter().enumerate() {
            let what = format!("visual {k} of link `{}`", link.name);
            let origin = pose(&format!("origin of {what}"), &visual.origin)?;
            let shape = match &visual.geometry {
                urdf_rs::Geometry::Mesh { filename, scale } => {
                    let scale = scale.map_or(Vector3::repeat(1.0), |s| Vector3::from(s.0));
                    check_finite(&format!("mesh scale of {what}"), scale.as_slice())?;
                    loader
                        .visual_mesh(&what, filename, scale)
                        .map(VisualShape::Mesh)
                }
                other => loader.shape(&what, other)?.map(VisualShape::Primitive),
            };
            match shape {
                Ok(shape) => load.visuals.push(Visual {
                    link: link.name.clone(),
                    origin,
                    shape,
                }),
                Err(e) => load.warnings.push(format!("{what} left out: {e}")),
            }
        }
    }
    Ok(load)
}

impl Loader<'_> {
    /// The triangles of a mesh file (OBJ or STL), scaled.
    fn visual_mesh(&self, what: &str, filename: &str, scale: Vector3<f64>) -> Result<TriangleMesh> {
        let (source, format, bytes) = self.mesh_file(what, filename)?;
        match format {
            MeshFormat::Obj => read_obj_mesh(&String::from_utf8_lossy(&bytes), scale, &source),
            MeshFormat::Stl => read_stl_mesh(&bytes, scale, &source),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visuals_keep_primitives_and_meshes_and_warn_about_missing_files() {
        let dir =
            std::env::temp_dir().join(format!("hand-kinematics-visual-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("meshes")).unwrap();
        std::fs::write(
            dir.join("meshes/tip.obj"),
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        let urdf = dir.join("hand.urdf");
        std::fs::write(
            &urdf,
            r#"<robot name="r">
              <link name="palm"><visual><origin xyz="0 0 0.01"/><geometry><box size="0.02 0.04 0.06"/></geometry></visual></link>
              <link name="tip">
                <visual><geometry><mesh filename="meshes/tip.obj" scale="0.5 0.5 0.5"/></geometry></visual>
                <visual><geometry><mesh filename="meshes/gone.stl"/></geometry></visual>
              </link>
              <joint name="j" type="revolute"><parent link="palm"/><child link="tip"/><axis xyz="0 1 0"/>
                <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
            </robot>"#,
        )
        .unwrap();
        let load = read_visuals(&urdf).unwrap();
        assert_eq!(load.visuals.len(), 2);
        assert_eq!(load.visuals[0].link, "palm");
        assert_eq!(load.visuals[0].origin.translation.vector.z, 0.01);
        let VisualShape::Mesh(mesh) = &load.visuals[1].shape else {
            panic!("the tip's visual is a mesh");
        };
        assert_eq!(
            (mesh.vertices[1].x, mesh.triangles.clone()),
            (0.5, vec![[0, 1, 2]])
        );
        assert_eq!(load.warnings.len(), 1);
        assert!(
            load.warnings[0].contains("gone.stl") && load.warnings[0].contains("`tip`"),
            "{}",
            load.warnings[0]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
