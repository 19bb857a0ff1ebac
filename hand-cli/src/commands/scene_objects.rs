//! The `--object` values of `collide` and `view`: `sphere:x,y,z,r` or
//! `box:x,y,z,hx,hy,hz`, all in millimetres, as kinematic scene objects.

use hand_kinematics::{Pose, Shape};
use hand_view::SceneObject;
use nalgebra::Vector3;

use crate::commands::parse_list;
use crate::error::{CliError, CliResult};

/// The objects of `--object`.
pub fn parse_objects(specs: &[String]) -> CliResult<Vec<SceneObject>> {
    specs
        .iter()
        .enumerate()
        .map(|(i, s)| parse_object(i, s))
        .collect()
}

/// Parses the `index`-th (0-based) `--object` value: `sphere:x,y,z,r` or
/// `box:x,y,z,hx,hy,hz`, all in millimetres.
pub fn parse_object(index: usize, spec: &str) -> CliResult<SceneObject> {
    let argument = format!("--object `{spec}`");
    let (kind, numbers) = spec.split_once(':').ok_or_else(|| {
        CliError::argument(
            &argument,
            "expected `sphere:x,y,z,r` or `box:x,y,z,hx,hy,hz`",
        )
    })?;
    let v = parse_list(&argument, numbers)?;
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(CliError::argument(
            &argument,
            format!("entry {i} is not finite"),
        ));
    }
    let expected = match kind {
        "sphere" => 4,
        "box" => 6,
        _ => {
            return Err(CliError::argument(
                &argument,
                format!("unknown object kind `{kind}` (expected sphere or box)"),
            ))
        }
    };
    if v.len() != expected {
        return Err(CliError::argument(
            &argument,
            format!("a {kind} takes {expected} numbers, got {}", v.len()),
        ));
    }
    let mm = |x: f64| x * 1e-3;
    if v[3..].iter().any(|&x| x <= 0.0) {
        return Err(CliError::argument(&argument, "sizes must be positive"));
    }
    let shape = match kind {
        "sphere" => Shape::Sphere { radius: mm(v[3]) },
        _ => Shape::Cuboid {
            half_extents: Vector3::new(mm(v[3]), mm(v[4]), mm(v[5])),
        },
    };
    Ok(SceneObject {
        name: format!("{kind}{}", index + 1),
        shape,
        pose: Pose::translation(mm(v[0]), mm(v[1]), mm(v[2])),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objects_are_given_in_millimetres_and_named_by_kind_and_position() {
        let sphere = parse_object(0, "sphere:10, 20,-30,5").unwrap();
        assert_eq!(sphere.name, "sphere1");
        assert_eq!(sphere.shape, Shape::Sphere { radius: 0.005 });
        assert_eq!(
            sphere.pose.translation.vector,
            Vector3::new(0.01, 0.02, -0.03)
        );
        let cuboid = parse_object(1, "box:0,0,0,1,2,3").unwrap();
        assert_eq!(cuboid.name, "box2");
        assert_eq!(
            cuboid.shape,
            Shape::Cuboid {
                half_extents: Vector3::new(0.001, 0.002, 0.003)
            }
        );
        assert!(parse_object(0, "sphere:0,0,0,inf").is_err());
        assert!(parse_object(0, "sphere 0,0,0,1").is_err());
    }
}
