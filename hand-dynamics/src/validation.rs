//! Checks that a model's dynamics are well posed before simulating it.

use hand_kinematics::Model;

use crate::crba::crba;
use crate::data::DynamicsData;
use crate::error::{DynamicsError, Result};
use crate::forward_dynamics::cholesky_factor;

/// Checks that the mass matrix M(q) is positive definite at the neutral
/// posture and at the two ends of the joint ranges (where finite), i.e. that
/// every coordinate moves some mass or rotor inertia. A link modelled as a
/// slender rod along its own joint axis (zero inertia about that axis) makes
/// M singular; the error names the first coordinate whose pivot vanishes.
pub fn check_mass_matrix(model: &Model) -> Result<()> {
    let mut data = DynamicsData::new(model);
    let neutral = model.neutral();
    let lower = model
        .lower_limits()
        .map(|v| if v.is_finite() { v } else { 0.0 });
    let upper = model
        .upper_limits()
        .map(|v| if v.is_finite() { v } else { 0.0 });
    for (label, q) in [
        ("neutral posture", &neutral),
        ("lower limits", &lower),
        ("upper limits", &upper),
    ] {
        crba(model, &mut data, q.as_slice())?;
        // Relative pivot test: a pivot below 1e-12 of the largest diagonal
        // entry is a rounding residue of zero, not an inertia.
        let scale = data.mass_matrix.diagonal().amax();
        if !(scale.is_finite() && scale > 0.0) {
            return Err(DynamicsError::Singular(format!(
                "mass matrix of `{}` at the {label} (no coordinate moves any mass)",
                model.name
            )));
        }
        for j in 0..model.nq() {
            data.mass_matrix[(j, j)] -= 1e-12 * scale;
        }
        cholesky_factor(model, &mut data).map_err(|e| match e {
            DynamicsError::Singular(message) => {
                DynamicsError::Singular(format!("{message} at the {label}"))
            }
            other => other,
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use hand_kinematics::{builtin, JointSpec, LinkInertia, ModelBuilder, Pose};
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn built_in_hands_are_well_posed() {
        for (name, _) in builtin::BUILTIN_MODELS {
            check_mass_matrix(&builtin::by_name(name).unwrap()).unwrap();
        }
    }

    #[test]
    fn a_rod_on_its_own_axis_is_named() {
        // Joint 2 spins a rod lying on its own axis: no inertia about z.
        let mut b = ModelBuilder::new("rod");
        let mut first =
            JointSpec::revolute("hinge", None, Pose::identity(), Vector3::y(), -1.0, 1.0);
        first.inertia = LinkInertia {
            mass: 0.1,
            com: Vector3::new(0.05, 0.0, 0.0),
            inertia: Matrix3::identity() * 1e-6,
        };
        let j = b.add_joint(first).unwrap();
        let mut spin = JointSpec::revolute(
            "spin",
            Some(j),
            Pose::translation(0.1, 0.0, 0.0),
            Vector3::z(),
            -1.0,
            1.0,
        );
        spin.inertia = LinkInertia {
            mass: 0.01,
            com: Vector3::new(0.0, 0.0, 0.02),
            inertia: Matrix3::from_diagonal(&Vector3::new(1e-7, 1e-7, 0.0)),
        };
        b.add_joint(spin).unwrap();
        let err = check_mass_matrix(&b.build().unwrap()).unwrap_err();
        assert!(err.to_string().contains("spin"), "{err}");
    }
}
