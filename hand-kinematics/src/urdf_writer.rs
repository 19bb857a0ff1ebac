//! URDF writing: any [`Model`] as a URDF 1.0 `<robot>` that
//! [`Model::from_urdf_str`] (and Pinocchio, MuJoCo) read back.

use crate::Pose;
use hand_check::InputError;
use quick_xml::escape::escape;
use std::collections::HashSet;
use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Rotation3, Vector3};

use crate::error::{KinematicsError, Result};
use crate::geometry::{Geometry, Shape};
use crate::inertia::LinkInertia;
use crate::joint::JointKind;
use crate::mesh::obj_from_vertices;
use crate::model::Model;

impl Model {
    /// This model as URDF 1.0 text (the mapping is below). Errors: a frame
    /// whose link or joint name is already taken by a body or joint ([`KinematicsError::DuplicateName`]), a coupling whose
    /// leader has ratio 0 ([`InputError::InvalidParameter`](crate::InputError::InvalidParameter)).
    ///
    /// ```
    /// use hand_kinematics::{builtin, Model};
    /// let finger = builtin::seed_finger_coupled().unwrap();
    /// let urdf = finger.to_urdf_string().unwrap();
    /// let back = Model::from_urdf_str(&urdf, None, "seed").unwrap();
    /// assert_eq!((back.nj(), back.nq()), (4, 3));
    /// ```
    ///
    /// - One link per body (named `body_name`) plus the base link; each joint
    ///   with its `origin` (the placement, rpy by R = Rz(yaw) Ry(pitch) Rx(roll)),
    ///   `axis`, `limit` (velocity and effort included), `dynamics` (damping,
    ///   friction; URDF has no armature, which is dropped).
    /// - Revolute joints with both position limits infinite are `continuous`;
    ///   other infinite bounds are written as ±`f64::MAX`, which the loader
    ///   reads back as ±∞ (URDF 1.0 has no way to say "unbounded").
    /// - Couplings as `<mimic>`: with θ_f = r_f q + o_f and the coordinate's
    ///   leader θ_l = r_l q + o_l, θ_f = (r_f / r_l) θ_l + (o_f − (r_f / r_l) o_l).
    /// - Inertials at the centre of mass with rpy = 0 (the tensor is written in
    ///   body axes).
    /// - Collision shapes: box, cylinder, sphere, `<capsule>` (urdf-rs reads it;
    ///   urdfdom-based tools such as Pinocchio 4.1 skip such collisions with an
    ///   error message but load the kinematics and inertias), and convex hulls
    ///   as meshes `meshes/<k>_<name>.obj` whose files
    ///   [`Model::urdf_mesh_files`] gives and [`Model::write_urdf`] writes.
    /// - Frames other than a body's own frame (fingertips, operational frames,
    ///   merged links) as massless links on fixed joints `<frame>_joint`. The
    ///   loader gives them back as fingertip frames when they are leaves of a
    ///   moving body and as body frames otherwise (an operational frame's kind
    ///   is not kept).
    ///
    /// Numbers are written in the shortest decimal form that reads back to the
    /// same `f64`, so a model survives the round trip up to the rounding of the
    /// rotation ↔ rpy conversion (≈ 1e-16).
    pub fn to_urdf_string(&self) -> Result<String> {
        self.check_urdf_names()?;
        let mut out = String::new();
        let _ = writeln!(out, "<?xml version=\"1.0\"?>");
        let _ = writeln!(
            out,
            "<!-- written by hand-kinematics from model `{}` -->",
            escape(&self.name)
        );
        let _ = writeln!(out, "<robot name=\"{}\">", escape(&self.name));
        let meshes = self.mesh_names();
        self.write_link(&mut out, &self.base_name, None, &self.base_inertia, &meshes);
        for (j, joint) in self.joints.iter().enumerate() {
            self.write_link(&mut out, &joint.body_name, Some(j), &joint.inertia, &meshes);
            let continuous = joint.kind == JointKind::Revolute
                && joint.limits.lower == f64::NEG_INFINITY
                && joint.limits.upper == f64::INFINITY;
            let kind = match (joint.kind, continuous) {
                (JointKind::Revolute, true) => "continuous",
                (JointKind::Revolute, false) => "revolute",
                (JointKind::Prismatic, _) => "prismatic",
            };
            let _ = writeln!(
                out,
                "  <joint name=\"{}\" type=\"{kind}\">",
                escape(&joint.name)
            );
            let _ = writeln!(
                out,
                "    <parent link=\"{}\"/>\n    <child link=\"{}\"/>",
                escape(self.body_link(joint.parent)),
                escape(&joint.body_name)
            );
            let _ = writeln!(out, "    {}", origin(&joint.placement));
            let _ = writeln!(out, "    <axis xyz=\"{}\"/>", vec3(&joint.axis));
            let l = &joint.limits;
            if continuous {
                let _ = writeln!(
                    out,
                    "    <limit effort=\"{}\" velocity=\"{}\"/>",
                    num(l.effort),
                    num(l.velocity)
                );
            } else {
                let _ = writeln!(
                    out,
                    "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
                    num(l.lower),
                    num(l.upper),
                    num(l.effort),
                    num(l.velocity)
                );
            }
            let d = &joint.dynamics;
            if d.damping != 0.0 || d.friction != 0.0 {
                let _ = writeln!(
                    out,
                    "    <dynamics damping=\"{}\" friction=\"{}\"/>",
                    num(d.damping),
                    num(d.friction)
                );
            }
            let leader = self.coordinates[joint.coupling.coordinate].joint;
            if leader != j {
                let lead = &self.joints[leader].coupling;
                if lead.ratio == 0.0 {
                    return Err(KinematicsError::Input(InputError::InvalidParameter {
                        what: format!("coupling of joint `{}`", joint.name),
                        reason: format!("its leader `{}` has ratio 0", self.joints[leader].name),
                    }));
                }
                let multiplier = joint.coupling.ratio / lead.ratio;
                let offset = joint.coupling.offset - multiplier * lead.offset;
                let _ = writeln!(
                    out,
                    "    <mimic joint=\"{}\" multiplier=\"{}\" offset=\"{}\"/>",
                    escape(&self.joints[leader].name),
                    num(multiplier),
                    num(offset)
                );
            }
            let _ = writeln!(out, "  </joint>");
        }
        for frame in self.frames.iter().filter(|f| !self.is_own_body_frame(f)) {
            let _ = writeln!(out, "  <link name=\"{}\"/>", escape(&frame.name));
            let _ = writeln!(
                out,
                "  <joint name=\"{}_joint\" type=\"fixed\">\n    <parent link=\"{}\"/>\n    \
                 <child link=\"{}\"/>\n    {}\n  </joint>",
                escape(&frame.name),
                escape(self.body_link(frame.parent)),
                escape(&frame.name),
                origin(&frame.placement)
            );
        }
        let _ = writeln!(out, "</robot>");
        Ok(out)
    }

    /// The mesh files that [`Model::to_urdf_string`] refers to, one per
    /// convex-hull geometry: (path relative to the URDF, OBJ text).
    pub fn urdf_mesh_files(&self) -> Vec<(String, String)> {
        let names = self.mesh_names();
        self.geometries
            .iter()
            .zip(names)
            .filter_map(|(g, name)| match (&g.shape, name) {
                (Shape::ConvexHull { vertices }, Some(name)) => {
                    Some((name, obj_from_vertices(vertices)))
                }
                _ => None,
            })
            .collect()
    }

    /// Writes [`Model::to_urdf_string`] to `path` and the
    /// [`Model::urdf_mesh_files`] beside it (creating `meshes/` if needed).
    pub fn write_urdf(&self, path: &Path) -> Result<()> {
        let io = |p: &Path, source: std::io::Error| KinematicsError::Io {
            what: "URDF output".into(),
            path: p.display().to_string(),
            source,
        };
        let text = self.to_urdf_string()?;
        let dir = path.parent().unwrap_or(Path::new("."));
        for (relative, obj) in self.urdf_mesh_files() {
            let file = dir.join(relative);
            if let Some(parent) = file.parent() {
                std::fs::create_dir_all(parent).map_err(|e| io(parent, e))?;
            }
            std::fs::write(&file, obj).map_err(|e| io(&file, e))?;
        }
        std::fs::write(path, text).map_err(|e| io(path, e))
    }

    fn body_link(&self, body: Option<usize>) -> &str {
        match body {
            Some(j) => &self.joints[j].body_name,
            None => &self.base_name,
        }
    }

    /// A frame that the body's link itself stands for: named after the body,
    /// at its origin (a body frame, or the fingertip frame of a leaf link).
    fn is_own_body_frame(&self, frame: &crate::frame::Frame) -> bool {
        frame.name == self.body_link(frame.parent) && frame.placement == Pose::identity()
    }

    fn check_urdf_names(&self) -> Result<()> {
        let mut links: HashSet<&str> = HashSet::new();
        links.insert(&self.base_name);
        links.extend(self.joints.iter().map(|j| j.body_name.as_str()));
        let mut joints: HashSet<String> = self.joints.iter().map(|j| j.name.clone()).collect();
        for frame in self.frames.iter().filter(|f| !self.is_own_body_frame(f)) {
            if !links.insert(&frame.name) {
                return Err(KinematicsError::DuplicateName {
                    kind: "URDF link (frame)",
                    name: frame.name.clone(),
                });
            }
            if !joints.insert(format!("{}_joint", frame.name)) {
                return Err(KinematicsError::DuplicateName {
                    kind: "URDF joint (frame)",
                    name: format!("{}_joint", frame.name),
                });
            }
        }
        Ok(())
    }

    /// Mesh file name of every geometry that is a convex hull.
    fn mesh_names(&self) -> Vec<Option<String>> {
        self.geometries
            .iter()
            .enumerate()
            .map(|(k, g)| match g.shape {
                Shape::ConvexHull { .. } => {
                    let safe: String = g
                        .name
                        .chars()
                        .map(|c| {
                            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                                c
                            } else {
                                '_'
                            }
                        })
                        .collect();
                    Some(format!("meshes/{k}_{safe}.obj"))
                }
                _ => None,
            })
            .collect()
    }

    fn write_link(
        &self,
        out: &mut String,
        name: &str,
        body: Option<usize>,
        inertia: &LinkInertia,
        meshes: &[Option<String>],
    ) {
        let has_inertia = inertia.mass != 0.0 || inertia.inertia != nalgebra::Matrix3::zeros();
        if !has_inertia && !self.geometries.iter().any(|g| g.parent == body) {
            let _ = writeln!(out, "  <link name=\"{}\"/>", escape(name));
            return;
        }
        let _ = writeln!(out, "  <link name=\"{}\">", escape(name));
        if has_inertia {
            let i = &inertia.inertia;
            let _ = writeln!(
                out,
                "    <inertial>\n      <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n      \
                 <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" \
                 iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>",
                vec3(&inertia.com),
                num(inertia.mass),
                num(i[(0, 0)]),
                num(i[(0, 1)]),
                num(i[(0, 2)]),
                num(i[(1, 1)]),
                num(i[(1, 2)]),
                num(i[(2, 2)])
            );
        }
        for (g, mesh) in self.geometries.iter().zip(meshes) {
            if g.parent == body {
                write_collision(out, g, mesh.as_deref());
            }
        }
        let _ = writeln!(out, "  </link>");
    }
}

fn write_collision(out: &mut String, g: &Geometry, mesh: Option<&str>) {
    let shape = match (&g.shape, mesh) {
        (Shape::Cuboid { half_extents }, _) => {
            format!("<box size=\"{}\"/>", vec3(&(half_extents * 2.0)))
        }
        (
            Shape::Cylinder {
                half_length,
                radius,
            },
            _,
        ) => format!(
            "<cylinder radius=\"{}\" length=\"{}\"/>",
            num(*radius),
            num(2.0 * half_length)
        ),
        (
            Shape::Capsule {
                half_length,
                radius,
            },
            _,
        ) => format!(
            "<capsule radius=\"{}\" length=\"{}\"/>",
            num(*radius),
            num(2.0 * half_length)
        ),
        (Shape::Sphere { radius }, _) => format!("<sphere radius=\"{}\"/>", num(*radius)),
        (Shape::ConvexHull { .. }, Some(file)) => format!("<mesh filename=\"{}\"/>", escape(file)),
        (Shape::ConvexHull { .. }, None) => return,
    };
    let _ = writeln!(
        out,
        "    <collision name=\"{}\">\n      {}\n      <geometry>\n        {shape}\n      \
         </geometry>\n    </collision>",
        escape(&g.name),
        origin(&g.placement)
    );
}

/// `<origin xyz rpy/>` of a pose.
fn origin(pose: &Pose) -> String {
    let rpy = rpy(&pose.rotation);
    format!(
        "<origin xyz=\"{}\" rpy=\"{}\"/>",
        vec3(&pose.translation.vector),
        vec3(&rpy)
    )
}

/// Roll, pitch, yaw with R = Rz(yaw) Ry(pitch) Rx(roll), computed so that the
/// product reproduces R to rounding even near pitch = ±π/2: pitch =
/// atan2(−r₃₁, ‖(r₁₁, r₂₁)‖), yaw = atan2(r₂₁, r₁₁), and roll from the
/// remainder M = Ry(pitch)ᵀ Rz(yaw)ᵀ R = Rx(roll).
pub(crate) fn rpy(r: &Rotation3<f64>) -> Vector3<f64> {
    let m = r.matrix();
    let pitch = (-m[(2, 0)]).atan2(m[(0, 0)].hypot(m[(1, 0)]));
    let yaw = m[(1, 0)].atan2(m[(0, 0)]);
    let rest = Rotation3::from_axis_angle(&Vector3::y_axis(), pitch).transpose()
        * Rotation3::from_axis_angle(&Vector3::z_axis(), yaw).transpose()
        * r;
    let rm = rest.matrix();
    let roll = (rm[(2, 1)] - rm[(1, 2)]).atan2(rm[(1, 1)] + rm[(2, 2)]);
    Vector3::new(roll, pitch, yaw)
}

/// A number in its shortest round-trip form; ±∞ as ±`f64::MAX`.
fn num(v: f64) -> String {
    let v = if v == f64::INFINITY {
        f64::MAX
    } else if v == f64::NEG_INFINITY {
        -f64::MAX
    } else {
        v
    };
    // Debug prints the shortest representation that parses back to `v`.
    let text = format!("{v:?}");
    if text == "-0.0" {
        "0.0".to_string()
    } else {
        text
    }
}

fn vec3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_reproduces_rotations_also_at_gimbal_lock() {
        // nalgebra's `euler_angles` misses these rotations by up to 1e-1 at
        // pitch = ±π/2 and by ~6e-9 at π/2 − 3e-8 (measured); ours by < 1e-15.
        let pitches = [
            0.3,
            std::f64::consts::FRAC_PI_2,
            -std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2 - 3e-8,
            2.9,
        ];
        for &p in &pitches {
            for (roll, yaw) in [(0.4, -1.2), (3.0, 0.1), (-2.5, 2.8)] {
                let r = Rotation3::from_euler_angles(roll, p, yaw);
                let a = rpy(&r);
                let back = Rotation3::from_euler_angles(a.x, a.y, a.z);
                let err = (back.matrix() - r.matrix()).amax();
                assert!(err < 1e-15, "pitch {p}: {a} error {err:e}");
            }
        }
    }

    #[test]
    fn numbers_round_trip_and_infinity_becomes_max() {
        for v in [0.1, 1e-7, -3.0, 1.0 / 3.0, 6.02e23] {
            assert_eq!(num(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(num(f64::INFINITY).parse::<f64>().unwrap(), f64::MAX);
        assert_eq!(num(-0.0), "0.0");
    }

    #[test]
    fn names_are_escaped() {
        assert_eq!(escape("a<&\"b"), "a&lt;&amp;&quot;b");
    }
}
