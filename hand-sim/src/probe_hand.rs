//! A hand of straight fingertips for contact experiments: each finger is a
//! sphere on a prismatic joint that moves along a given direction, so a
//! joint force is the fingertip's push along it (a two-finger pinch, or
//! random fingertip grasps to compare with a force-closure prediction).

use hand_kinematics::{
    FrameKind, Geometry, JointDynamics, JointKind, JointLimits, JointSpec, LinkInertia, Model,
    ModelBuilder, Pose, Shape,
};
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};

use crate::error::{Result, SimError};

/// A fingertip of a [`probe_hand`]: where its sphere starts (base frame,
/// m) and the unit direction it moves in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// Start centre of the sphere.
    pub start: Vector3<f64>,
    /// Direction of travel (normalised by [`probe_hand`]).
    pub direction: Vector3<f64>,
}

/// The probe hand `name`: one prismatic finger per probe (joint `probe{i}`,
/// q = travel along the direction from the start point, within ±`travel`
/// (0 locks the fingertips in place, as rigid fingers)), each a solid sphere of radius `tip_radius` and mass
/// `tip_mass` (inertia 2/5 m r²), its fingertip frame at the sphere's
/// centre.
pub fn probe_hand(
    name: &str,
    probes: &[Probe],
    tip_radius: f64,
    tip_mass: f64,
    travel: f64,
) -> Result<Model> {
    let bad = |what: String, reason: String| SimError::InvalidHand {
        hand: name.into(),
        what,
        reason,
    };
    if !(travel.is_finite() && travel >= 0.0) {
        return Err(bad(
            "travel".into(),
            format!("{travel} m is not finite and ≥ 0"),
        ));
    }
    if !(tip_radius.is_finite() && tip_radius > 0.0 && tip_mass.is_finite() && tip_mass > 0.0) {
        return Err(bad(
            "fingertip".into(),
            format!("radius {tip_radius} m and mass {tip_mass} kg must be finite and > 0"),
        ));
    }
    let kinematics = |e: hand_kinematics::KinematicsError| bad("model".into(), e.to_string());
    let mut builder = ModelBuilder::new(name);
    for (i, probe) in probes.iter().enumerate() {
        let norm = probe.direction.norm();
        if !(norm.is_finite() && norm > 0.0 && probe.start.iter().all(|v| v.is_finite())) {
            return Err(bad(
                format!("probe {i}"),
                "needs a finite start and a non-zero finite direction".into(),
            ));
        }
        let spin = 0.4 * tip_mass * tip_radius * tip_radius;
        let joint = builder
            .add_joint(JointSpec {
                name: format!("probe{i}"),
                body_name: format!("probe{i}_tip"),
                parent: None,
                placement: Pose::from_parts(Translation3::from(probe.start), Rotation3::identity()),
                kind: JointKind::Prismatic,
                axis: probe.direction / norm,
                limits: JointLimits::position(-travel, travel),
                inertia: LinkInertia {
                    mass: tip_mass,
                    com: Vector3::zeros(),
                    inertia: Matrix3::identity() * spin,
                },
                dynamics: JointDynamics::default(),
            })
            .map_err(kinematics)?;
        builder
            .add_geometry(Geometry {
                name: format!("probe{i}_sphere"),
                parent: Some(joint),
                placement: Pose::identity(),
                shape: Shape::Sphere { radius: tip_radius },
            })
            .map_err(kinematics)?;
        let tip = builder
            .add_frame(
                format!("probe{i}_tipframe"),
                Some(joint),
                Pose::identity(),
                FrameKind::Fingertip,
            )
            .map_err(kinematics)?;
        builder
            .add_finger(format!("probe{i}"), tip)
            .map_err(kinematics)?;
    }
    builder.build().map_err(kinematics)
}
