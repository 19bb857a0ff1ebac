//! The grasp matrix G (contact forces → object wrench) and the hand Jacobian
//! J_h (joint velocities → contact-frame fingertip velocities).

use hand_kinematics::{frame_jacobian, Data, Model};
use nalgebra::{DMatrix, Matrix6xX, Vector3, Vector6};

use crate::error::{check_len, invalid, Result};
use crate::grasp::contact::{contact_rotation, Contact, ContactModel};

/// Contact i's force components in its contact frame, in the order used by
/// [`grasp_matrix`] and [`hand_jacobian`]: (f_n, f_t1, f_t2) for a point
/// contact, (f_n, f_t1, f_t2, m_n) for a soft finger.
pub fn contact_force_offsets(contacts: &[Contact]) -> Vec<usize> {
    let mut offsets = Vec::with_capacity(contacts.len() + 1);
    let mut offset = 0;
    offsets.push(0);
    for contact in contacts {
        offset += contact.model.force_dimension();
        offsets.push(offset);
    }
    offsets
}

/// The object wrench [f; p × f + m_n n] (N, N·m, about the object origin) of
/// one contact's force components c = (f_n, f_t1, f_t2[, m_n]), with
/// f = R (f_n, f_t1, f_t2) and R = [n t1 t2].
pub fn contact_wrench(contact: &Contact, components: &[f64]) -> Result<Vector6<f64>> {
    let normal = contact.checked_normal("contact")?;
    let expected = contact.model.force_dimension();
    check_len("contact force components", expected, components.len())?;
    let rotation = contact_rotation(&normal);
    let force = rotation * Vector3::new(components[0], components[1], components[2]);
    let mut torque = contact.position.cross(&force);
    if expected == 4 {
        torque += normal * components[3];
    }
    Ok(Vector6::new(
        force.x, force.y, force.z, torque.x, torque.y, torque.z,
    ))
}

/// The grasp matrix G = [G_1 … G_k], 6 × Σd_i (d_i = 3 point contact, 4 soft
/// finger), in the object frame at the origin, so that G c = w with w =
/// [force; torque] the net wrench the contact forces c apply to the object:
///
/// G_i = [R_i 0; \[p_i\]× R_i n_i], R_i = [n_i t1_i t2_i] (last column only for
/// a soft finger).
///
/// Errors name the first bad contact; an empty list is refused.
pub fn grasp_matrix(contacts: &[Contact]) -> Result<DMatrix<f64>> {
    check_contacts(contacts)?;
    let offsets = contact_force_offsets(contacts);
    let mut g = DMatrix::zeros(6, offsets[contacts.len()]);
    for (i, contact) in contacts.iter().enumerate() {
        let normal = contact.checked_normal(&format!("contact {i}"))?;
        let rotation = contact_rotation(&normal);
        let moment_arm = contact.position.cross_matrix() * rotation;
        let column = offsets[i];
        g.view_mut((0, column), (3, 3)).copy_from(&rotation);
        g.view_mut((3, column), (3, 3)).copy_from(&moment_arm);
        if let ContactModel::SoftFinger { .. } = contact.model {
            g.view_mut((3, column + 3), (3, 1)).copy_from(&normal);
        }
    }
    Ok(g)
}

/// The hand Jacobian J_h, Σd_i × nq, with contact i at the tip frame of
/// finger i of `model` (at the posture of the last forward-kinematics call
/// on `data`): rows R_iᵀ J_v,i for the force components and, for a soft
/// finger, n_iᵀ J_ω,i for the moment, where [J_v,i; J_ω,i] is the
/// world-aligned [`frame_jacobian()`] of the tip. Then J_h q̇ are the
/// fingertip velocities in the contact frames and J_hᵀ c = τ the joint
/// torques that apply contact forces c. The contact normals must be given in
/// world-aligned axes (the object frame is world-aligned).
pub fn hand_jacobian(model: &Model, data: &Data, contacts: &[Contact]) -> Result<DMatrix<f64>> {
    check_contacts(contacts)?;
    let fingers = model.fingers();
    if contacts.len() > fingers.len() {
        return Err(invalid(
            "contacts",
            format!(
                "{} contacts but the model has {} fingers (contact i is at finger i's tip)",
                contacts.len(),
                fingers.len()
            ),
        )
        .into());
    }
    let offsets = contact_force_offsets(contacts);
    let mut hand = DMatrix::zeros(offsets[contacts.len()], model.nq());
    let mut tip = Matrix6xX::zeros(model.nq());
    for (i, (contact, finger)) in contacts.iter().zip(fingers).enumerate() {
        let normal = contact.checked_normal(&format!("contact {i}"))?;
        let rotation = contact_rotation(&normal);
        frame_jacobian(model, data, finger.tip_frame, &mut tip)?;
        let row = offsets[i];
        let linear = rotation.transpose() * tip.fixed_rows::<3>(0);
        hand.rows_mut(row, 3).copy_from(&linear);
        if let ContactModel::SoftFinger { .. } = contact.model {
            let angular = normal.transpose() * tip.fixed_rows::<3>(3);
            hand.row_mut(row + 3).copy_from(&angular);
        }
    }
    Ok(hand)
}

/// A contact list must be non-empty and every contact valid.
pub(crate) fn check_contacts(contacts: &[Contact]) -> Result<()> {
    if contacts.is_empty() {
        return Err(invalid("contacts", "the contact list is empty").into());
    }
    for (i, contact) in contacts.iter().enumerate() {
        contact.checked_normal(&format!("contact {i}"))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use hand_kinematics::{builtin, forward_kinematics};

    #[test]
    fn g_times_forces_is_the_sum_of_the_contact_wrenches_by_hand() {
        let contacts = [
            Contact::point(Vector3::new(0.1, 0.0, 0.0), Vector3::new(-1.0, 0.0, 0.0)),
            Contact::soft_finger(
                Vector3::new(0.0, 0.05, 0.02),
                Vector3::new(0.0, -1.0, 0.0),
                0.01,
            ),
        ];
        let c = [2.0, 0.3, -0.4, 1.5, 0.2, 0.1, 0.05];
        let g = grasp_matrix(&contacts).unwrap();
        assert_eq!(g.shape(), (6, 7));
        let w = &g * nalgebra::DVector::from_column_slice(&c);
        // Contact 0: n = −x, e = y (|n_y| = 0 first of y, z), t1 = n × y = −z,
        // t2 = n × t1 = −y. Force = 2(−x) + 0.3(−z) − 0.4(−y) = (−2, 0.4, −0.3).
        let f0 = Vector3::new(-2.0, 0.4, -0.3);
        // Contact 1: n = −y, e = x, t1 = n × x = z, t2 = n × z = −x.
        // Force = 1.5(−y) + 0.2 z + 0.1(−x) = (−0.1, −1.5, 0.2), moment 0.05(−y).
        let f1 = Vector3::new(-0.1, -1.5, 0.2);
        let p0 = Vector3::new(0.1, 0.0, 0.0);
        let p1 = Vector3::new(0.0, 0.05, 0.02);
        let force = f0 + f1;
        let torque = p0.cross(&f0) + p1.cross(&f1) + Vector3::new(0.0, -0.05, 0.0);
        for k in 0..3 {
            assert!((w[k] - force[k]).abs() < 1e-14, "force {k}");
            assert!((w[k + 3] - torque[k]).abs() < 1e-14, "torque {k}");
        }
        let w0 = contact_wrench(&contacts[0], &c[..3]).unwrap();
        let w1 = contact_wrench(&contacts[1], &c[3..]).unwrap();
        assert!(((w0 + w1) - Vector6::from_column_slice(w.as_slice())).norm() < 1e-14);
    }

    #[test]
    fn hand_jacobian_transpose_maps_contact_forces_to_joint_torques() {
        let model = builtin::seed_hand().unwrap();
        let mut data = Data::new(&model);
        let q: Vec<f64> = model
            .coordinates()
            .iter()
            .map(|c| 0.3 * c.limits.lower + 0.7 * c.limits.upper)
            .collect();
        forward_kinematics(&model, &mut data, &q).unwrap();
        let contacts = [
            Contact::point(Vector3::zeros(), Vector3::new(0.0, 0.6, 0.8)),
            Contact::soft_finger(Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0), 0.02),
        ];
        let hand = hand_jacobian(&model, &data, &contacts).unwrap();
        assert_eq!(hand.shape(), (7, model.nq()));
        // τ = J_hᵀ c equals Σ J_v,iᵀ f_i + J_ω,iᵀ m_n n_i with f_i = R_i c_i.
        let c = [1.0, 0.2, -0.3, 0.7, 0.1, 0.4, 0.03];
        let tau = hand.transpose() * nalgebra::DVector::from_column_slice(&c);
        let mut expected = nalgebra::DVector::zeros(model.nq());
        let mut tip = Matrix6xX::zeros(model.nq());
        for (i, (contact, start)) in contacts.iter().zip([0, 3]).enumerate() {
            let n = contact.normal.normalize();
            let f = contact_rotation(&n) * Vector3::new(c[start], c[start + 1], c[start + 2]);
            frame_jacobian(&model, &data, model.fingers()[i].tip_frame, &mut tip).unwrap();
            expected += tip.fixed_rows::<3>(0).transpose() * f;
            if i == 1 {
                expected += tip.fixed_rows::<3>(3).transpose() * (n * c[6]);
            }
        }
        assert!((tau - &expected).norm() < 1e-12 * (1.0 + expected.norm()));
        assert!(expected.norm() > 1e-3);
        let too_many = vec![contacts[0]; model.fingers().len() + 1];
        assert!(hand_jacobian(&model, &data, &too_many).is_err());
    }

    #[test]
    fn empty_and_bad_contact_lists_are_refused() {
        assert!(grasp_matrix(&[])
            .unwrap_err()
            .to_string()
            .contains("contacts"));
        let bad = [
            Contact::point(Vector3::x(), -Vector3::x()),
            Contact::point(Vector3::y(), Vector3::zeros()),
        ];
        let e = grasp_matrix(&bad).unwrap_err().to_string();
        assert!(e.contains("contact 1 normal"), "{e}");
    }
}
