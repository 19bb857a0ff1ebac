//! Contacts between a fingertip and the grasped object, and the contact frame
//! they share with the friction cones and the grasp matrix.

use nalgebra::{Matrix3, Vector3};

use crate::error::{check_non_negative, invalid, Result};

/// How a contact transmits force to the object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactModel {
    /// Point contact with friction: a force f = f_n n + f_t1 t1 + f_t2 t2
    /// inside the friction cone, no moment.
    PointWithFriction,
    /// Soft finger: a point contact with friction plus a moment m_n about the
    /// normal with |m_n| ≤ γ f_n.
    SoftFinger {
        /// Torsional friction coefficient γ (m): the largest moment about the
        /// normal per newton of normal force.
        torsional_friction: f64,
    },
}

impl ContactModel {
    /// Number of contact-force components: 3 for a point contact
    /// (f_n, f_t1, f_t2), 4 for a soft finger (… , m_n).
    pub fn force_dimension(&self) -> usize {
        match self {
            Self::PointWithFriction => 3,
            Self::SoftFinger { .. } => 4,
        }
    }
}

/// A contact on the object: position p (m) in the object frame (origin at
/// the object's reference point, axes world-aligned), inward unit normal n
/// (pointing into the object, the direction a pushing finger applies force)
/// and the contact model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Contact point p in the object frame (m).
    pub position: Vector3<f64>,
    /// Inward unit normal n; the analyses normalise it and reject a zero or
    /// non-finite one.
    pub normal: Vector3<f64>,
    /// Point contact with friction or soft finger.
    pub model: ContactModel,
}

impl Contact {
    /// A point contact with friction at `position` with inward `normal`.
    pub fn point(position: Vector3<f64>, normal: Vector3<f64>) -> Self {
        Self {
            position,
            normal,
            model: ContactModel::PointWithFriction,
        }
    }

    /// A soft-finger contact with torsional friction coefficient γ (m).
    pub fn soft_finger(position: Vector3<f64>, normal: Vector3<f64>, gamma: f64) -> Self {
        Self {
            position,
            normal,
            model: ContactModel::SoftFinger {
                torsional_friction: gamma,
            },
        }
    }

    /// Checks the contact (`what` names it, e.g. `contact 2`): finite
    /// position, finite non-zero normal, finite γ ≥ 0; returns the unit
    /// normal n / ‖n‖.
    pub fn checked_normal(&self, what: &str) -> Result<Vector3<f64>> {
        for (axis, value) in self.position.iter().enumerate() {
            if !value.is_finite() {
                return Err(invalid(
                    format!("{what} position[{axis}]"),
                    format!("{value} is not finite"),
                )
                .into());
            }
        }
        for (axis, value) in self.normal.iter().enumerate() {
            if !value.is_finite() {
                return Err(invalid(
                    format!("{what} normal[{axis}]"),
                    format!("{value} is not finite"),
                )
                .into());
            }
        }
        let length = self.normal.norm();
        if length < 1e-12 {
            return Err(invalid(
                format!("{what} normal"),
                format!("has length {length}, it must be non-zero"),
            )
            .into());
        }
        if let ContactModel::SoftFinger { torsional_friction } = self.model {
            check_non_negative(&format!("{what} torsional friction γ"), torsional_friction)?;
        }
        Ok(self.normal / length)
    }
}

/// The contact frame of a unit normal n: t1 = normalise(n × e) with e the
/// world axis least aligned with n (smallest |n_k|, first on ties), and
/// t2 = n × t1, so (n, t1, t2) is right-handed orthonormal.
pub fn tangent_basis(normal: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let mut axis = 0;
    for k in 1..3 {
        if normal[k].abs() < normal[axis].abs() {
            axis = k;
        }
    }
    let mut e = Vector3::zeros();
    e[axis] = 1.0;
    let t1 = normal.cross(&e).normalize();
    let t2 = normal.cross(&t1);
    (t1, t2)
}

/// The rotation R = [n t1 t2] from contact-frame force components
/// (f_n, f_t1, f_t2) to the object frame.
pub fn contact_rotation(normal: &Vector3<f64>) -> Matrix3<f64> {
    let (t1, t2) = tangent_basis(normal);
    Matrix3::from_columns(&[*normal, t1, t2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_contact_frame_is_right_handed_and_orthonormal() {
        for n in [
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(-1.0, 0.0, 0.0),
            Vector3::new(0.3, -0.5, 0.8).normalize(),
        ] {
            let r = contact_rotation(&n);
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
            assert!((r.determinant() - 1.0).abs() < 1e-14);
        }
        // n = z: e = x (first of the two zero components), t1 = z × x = y.
        let (t1, t2) = tangent_basis(&Vector3::z());
        assert!((t1 - Vector3::y()).norm() < 1e-15);
        assert!((t2 - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn bad_contacts_are_named() {
        let zero = Contact::point(Vector3::zeros(), Vector3::zeros());
        let e = zero.checked_normal("contact 4").unwrap_err().to_string();
        assert!(e.contains("contact 4 normal"), "{e}");
        let nan = Contact::point(Vector3::new(0.0, f64::NAN, 0.0), Vector3::z());
        let e = nan.checked_normal("contact 1").unwrap_err().to_string();
        assert!(e.contains("contact 1 position[1]"), "{e}");
        let soft = Contact::soft_finger(Vector3::zeros(), Vector3::z(), -0.1);
        let e = soft.checked_normal("contact 0").unwrap_err().to_string();
        assert!(e.contains("torsional friction"), "{e}");
        let n = Contact::point(Vector3::zeros(), Vector3::new(0.0, 0.0, 2.0))
            .checked_normal("contact 0")
            .unwrap();
        assert_eq!(n, Vector3::z());
    }
}
