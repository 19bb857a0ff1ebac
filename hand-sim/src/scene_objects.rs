//! Object specs as kinematic scene objects (the obstacles of a collision
//! check and the objects of a view).
//!
//! An object is written in the grammar of [`crate::object_spec`]
//! (`SHAPE:key=value,…` with units, `mesh:PATH,…` or a built-in name),
//! plus its centre `px`, `py`, `pz` (lengths, default 0):
//! `sphere:r=5mm,px=10mm,py=20mm,pz=-30mm`. A mass is not needed (the
//! objects do not move). Each convex part of the object is one scene
//! object.
//!
//! Deprecated: the older form `sphere:x,y,z,r` / `box:x,y,z,hx,hy,hz` (all
//! numbers, in millimetres; a box by its half extents) is still read, with
//! a warning that names its replacement in the object grammar.

use hand_kinematics::{Pose, SceneObject, Shape};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::{Result, SimError};
use crate::object::{Primitive, SimObject};
use crate::object_spec::parse_length;

/// The keys of the object's centre.
const CENTRE_KEYS: [&str; 3] = ["px", "py", "pz"];

/// The scene objects of one spec, and a warning when the spec is in the
/// deprecated millimetre form.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneObjects {
    /// One object per convex part.
    pub objects: Vec<SceneObject>,
    /// The deprecation warning naming the spec in the object grammar.
    pub warning: Option<String>,
}

/// The scene objects of the `index`-th (0-based) spec of a list, named by
/// the object's kind and position in the list (`sphere1`, `cup2.1`, …).
/// A spec that cannot be read is [`SimError::ObjectSpec`].
pub fn scene_objects(index: usize, spec: &str) -> Result<SceneObjects> {
    if let Some((object, replacement)) = millimetre_form(index, spec)? {
        let warning = format!(
            "`sphere:x,y,z,r` / `box:x,y,z,hx,hy,hz` in mm is deprecated; write `{replacement}`"
        );
        return Ok(SceneObjects {
            objects: vec![object],
            warning: Some(warning),
        });
    }
    let (centre, object_spec) = split_centre(spec)?;
    let object = object_with_mass(&object_spec)?;
    let kind = object_spec
        .split_once(':')
        .map_or(object_spec.as_str(), |(kind, _)| kind)
        .trim();
    let base = format!("{kind}{}", index + 1);
    let placed = Isometry3::from_parts(Translation3::from(centre), UnitQuaternion::identity());
    let parts = object.parts();
    let several = parts.len() > 1;
    let objects = parts
        .iter()
        .enumerate()
        .map(|(k, part)| SceneObject {
            name: if several {
                format!("{base}.{}", k + 1)
            } else {
                base.clone()
            },
            shape: kinematic_shape(&part.primitive),
            pose: pose_matrix(&(placed * part.pose)),
        })
        .collect();
    Ok(SceneObjects {
        objects,
        warning: None,
    })
}

/// The object of `spec` as the grasp reads it; a shape given no mass gets
/// 1 kg (the scene objects have none).
fn object_with_mass(spec: &str) -> Result<SimObject> {
    let needs_mass = spec.split_once(':').is_some_and(|(kind, args)| {
        kind.trim() != "mesh"
            && !args
                .split(',')
                .any(|item| item.split_once('=').is_some_and(|(k, _)| k.trim() == "m"))
    });
    if needs_mass {
        format!("{spec},m=1kg").parse()
    } else {
        spec.parse()
    }
}

fn spec_error(spec: &str, reason: impl Into<String>) -> SimError {
    SimError::ObjectSpec {
        spec: spec.to_string(),
        reason: reason.into(),
    }
}

/// The centre `px`, `py`, `pz` (m) and the spec without them.
fn split_centre(spec: &str) -> Result<(Vector3<f64>, String)> {
    let Some((kind, args)) = spec.split_once(':') else {
        return Ok((Vector3::zeros(), spec.trim().to_string()));
    };
    let mut centre = Vector3::zeros();
    let mut rest = Vec::new();
    for item in args.split(',') {
        let key_value = item.split_once('=').map(|(k, v)| (k.trim(), v));
        match key_value
            .and_then(|(k, v)| CENTRE_KEYS.iter().position(|c| *c == k).map(|i| (i, k, v)))
        {
            Some((axis, key, value)) => {
                centre[axis] = parse_length(key, value).map_err(|e| spec_error(spec, e))?;
            }
            None => rest.push(item),
        }
    }
    Ok((centre, format!("{kind}:{}", rest.join(","))))
}

/// The deprecated `sphere:x,y,z,r` / `box:x,y,z,hx,hy,hz` (mm), when `spec`
/// is a sphere or box given by numbers alone, and the same object in the
/// object grammar.
fn millimetre_form(index: usize, spec: &str) -> Result<Option<(SceneObject, String)>> {
    let Some((kind, numbers)) = spec.split_once(':') else {
        return Ok(None);
    };
    let kind = kind.trim();
    if !matches!(kind, "sphere" | "box") || numbers.contains('=') {
        return Ok(None);
    }
    let v = numbers
        .split(',')
        .enumerate()
        .map(|(i, entry)| {
            let entry = entry.trim();
            match entry.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                Ok(_) => Err(spec_error(spec, format!("entry {i} is not finite"))),
                Err(_) => Err(spec_error(
                    spec,
                    format!("entry {i} `{entry}` is not a number"),
                )),
            }
        })
        .collect::<Result<Vec<f64>>>()?;
    let expected = if kind == "sphere" { 4 } else { 6 };
    if v.len() != expected {
        return Err(spec_error(
            spec,
            format!("a {kind} takes {expected} numbers, got {}", v.len()),
        ));
    }
    if v[3..].iter().any(|&x| x <= 0.0) {
        return Err(spec_error(spec, "sizes must be positive"));
    }
    let mm = |x: f64| x * 1e-3;
    let shape = if kind == "sphere" {
        Shape::Sphere { radius: mm(v[3]) }
    } else {
        Shape::Cuboid {
            half_extents: Vector3::new(mm(v[3]), mm(v[4]), mm(v[5])),
        }
    };
    let centre = format!("px={}mm,py={}mm,pz={}mm", v[0], v[1], v[2]);
    let replacement = if kind == "sphere" {
        format!("sphere:r={}mm,{centre}", v[3])
    } else {
        format!(
            "box:x={}mm,y={}mm,z={}mm,{centre}",
            2.0 * v[3],
            2.0 * v[4],
            2.0 * v[5]
        )
    };
    let object = SceneObject {
        name: format!("{kind}{}", index + 1),
        shape,
        pose: Pose::translation(mm(v[0]), mm(v[1]), mm(v[2])),
    };
    Ok(Some((object, replacement)))
}

/// The kinematic shape of a simulated object's part.
fn kinematic_shape(primitive: &Primitive) -> Shape {
    match primitive {
        Primitive::Sphere { radius } => Shape::Sphere { radius: *radius },
        Primitive::Cylinder { radius, height } => Shape::Cylinder {
            half_length: 0.5 * height,
            radius: *radius,
        },
        Primitive::Cuboid { size } => Shape::Cuboid {
            half_extents: 0.5 * size,
        },
        Primitive::Capsule { radius, length } => Shape::Capsule {
            half_length: 0.5 * length,
            radius: *radius,
        },
        Primitive::ConvexHull { points } => Shape::ConvexHull {
            vertices: points.iter().map(|p| (*p).into()).collect(),
        },
    }
}

/// A rotation-matrix pose of a quaternion pose.
fn pose_matrix(pose: &Isometry3<f64>) -> Pose {
    Pose::from_parts(pose.translation, pose.rotation.to_rotation_matrix())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(index: usize, spec: &str) -> SceneObject {
        let mut parsed = scene_objects(index, spec).unwrap();
        assert!(parsed.warning.is_none(), "{spec}: {:?}", parsed.warning);
        assert_eq!(parsed.objects.len(), 1, "{spec}");
        parsed.objects.remove(0)
    }

    #[test]
    fn objects_take_the_grasp_grammar_with_a_centre() {
        let sphere = one(0, "sphere:r=5mm,px=10mm,py=2cm,pz=-0.03");
        assert_eq!(sphere.name, "sphere1");
        assert_eq!(sphere.shape, Shape::Sphere { radius: 0.005 });
        assert!((sphere.pose.translation.vector - Vector3::new(0.01, 0.02, -0.03)).norm() < 1e-15);
        let cuboid = one(1, "box:x=2mm,y=4mm,z=6mm");
        assert_eq!(cuboid.name, "box2");
        assert_eq!(
            cuboid.shape,
            Shape::Cuboid {
                half_extents: Vector3::new(0.001, 0.002, 0.003)
            }
        );
        assert_eq!(cuboid.pose, Pose::identity());
        let cylinder = one(2, "cylinder:r=20mm,h=60mm,m=50g,pz=1cm");
        assert_eq!(
            cylinder.shape,
            Shape::Cylinder {
                half_length: 0.03,
                radius: 0.02
            }
        );
        // A cup is several convex parts, each one object, all placed at
        // the centre given.
        let cup = scene_objects(3, "cup:r=4cm,h=9cm,wall=3mm,base=4mm,px=1").unwrap();
        assert!(cup.objects.len() > 2);
        assert_eq!(cup.objects[0].name, "cup4.1");
        assert!(cup
            .objects
            .iter()
            .all(|part| (part.pose.translation.vector.x - 1.0).abs() < 0.05));
        for bad in [
            "sphere:r=5mm,px=1 furlong",
            "sphere:r=-5mm",
            "sphere:px=0",
            "cone:r=1",
        ] {
            assert!(scene_objects(0, bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_millimetre_form_still_reads_with_a_warning_naming_its_replacement() {
        let parsed = scene_objects(0, "sphere:10, 20,-30,5").unwrap();
        let objects = parsed.objects;
        assert_eq!(objects[0].name, "sphere1");
        assert_eq!(objects[0].shape, Shape::Sphere { radius: 0.005 });
        assert_eq!(
            objects[0].pose.translation.vector,
            Vector3::new(0.01, 0.02, -0.03)
        );
        let warning = parsed.warning.unwrap();
        assert!(
            warning.contains("sphere:r=5mm,px=10mm,py=20mm,pz=-30mm"),
            "{warning}"
        );
        // The replacement reads back to the same object.
        let box_old = scene_objects(1, "box:0,0,7,1,2,3").unwrap();
        let warning = box_old.warning.unwrap();
        let replacement = warning.rsplit('`').nth(1).unwrap().to_string();
        assert_eq!(one(1, &replacement), box_old.objects[0]);
        for bad in [
            "sphere:0,0,0,inf",
            "sphere 0,0,0,1",
            "sphere:1,2,3",
            "box:0,0,0,1,2,-3",
        ] {
            assert!(scene_objects(0, bad).is_err(), "{bad}");
        }
    }
}
