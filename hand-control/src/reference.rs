//! What a controller tracks: joint references and fingertip references,
//! sized once from a model and updated in place by the caller.

use hand_kinematics::Model;
use nalgebra::Vector3;

use crate::error::{check_len, check_slice, invalid, Result};

/// The reference of one fingertip (world frame, SI): desired position x_d,
/// velocity ẋ_d, acceleration ẍ_d and force F_d that the finger applies at
/// its tip frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TipReference {
    /// x_d (m).
    pub position: Vector3<f64>,
    /// ẋ_d (m/s).
    pub velocity: Vector3<f64>,
    /// ẍ_d (m/s²).
    pub acceleration: Vector3<f64>,
    /// F_d (N), the force the fingertip exerts on what it touches.
    pub force: Vector3<f64>,
}

/// The reference of every controller: the joint trajectory (q_d, q̇_d, q̈_d,
/// length nq) and one [`TipReference`] per finger of the model (in
/// `Model::fingers` order). Each law reads the parts it tracks; the rest is
/// ignored. Built once, then written in place (no allocation per step).
///
/// ```
/// use hand_control::Reference;
/// let model = hand_kinematics::builtin::seed_hand().unwrap();
/// let mut reference = Reference::hold(&model, model.neutral().as_slice()).unwrap();
/// reference.tips[0].force.z = -1.0; // the first finger pushes down with 1 N
/// assert_eq!(reference.q.len(), model.nq());
/// assert_eq!(reference.tips.len(), model.fingers().len());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Desired coordinates q_d.
    pub q: Vec<f64>,
    /// Desired velocities q̇_d.
    pub qd: Vec<f64>,
    /// Desired accelerations q̈_d.
    pub qdd: Vec<f64>,
    /// Fingertip references, one per finger.
    pub tips: Vec<TipReference>,
}

impl Reference {
    /// The neutral posture at rest, fingertips at the origin with no force.
    pub fn new(model: &Model) -> Self {
        let n = model.nq();
        Self {
            q: model.neutral().as_slice().to_vec(),
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            tips: vec![TipReference::default(); model.fingers().len()],
        }
    }

    /// Holding the posture `q` (length nq, finite): q_d = q, q̇_d = q̈_d = 0,
    /// fingertip positions at their forward kinematics, no force.
    pub fn hold(model: &Model, q: &[f64]) -> Result<Self> {
        check_slice("held posture q", model.nq(), q)?;
        let mut reference = Self::new(model);
        reference.q.copy_from_slice(q);
        let mut data = hand_kinematics::Data::new(model);
        hand_kinematics::forward_kinematics(model, &mut data, q)?;
        for (tip, finger) in reference.tips.iter_mut().zip(model.fingers()) {
            tip.position = data.frame_poses[finger.tip_frame].translation.vector;
        }
        Ok(reference)
    }

    /// True when the lengths match `model` (nq joint entries, one tip per
    /// finger).
    #[inline]
    pub fn fits(&self, model: &Model) -> bool {
        let n = model.nq();
        self.q.len() == n
            && self.qd.len() == n
            && self.qdd.len() == n
            && self.tips.len() == model.fingers().len()
    }

    /// True when every entry is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        finite(&self.q)
            && finite(&self.qd)
            && finite(&self.qdd)
            && self.tips.iter().all(|t| {
                finite(t.position.as_slice())
                    && finite(t.velocity.as_slice())
                    && finite(t.acceleration.as_slice())
                    && finite(t.force.as_slice())
            })
    }

    /// Checks lengths and finiteness; errors name the entry
    /// (`reference qd[3]`, `reference tip `index` force`).
    pub fn check(&self, model: &Model) -> Result<()> {
        let n = model.nq();
        check_slice("reference q", n, &self.q)?;
        check_slice("reference qd", n, &self.qd)?;
        check_slice("reference qdd", n, &self.qdd)?;
        check_len("reference tips", model.fingers().len(), self.tips.len())?;
        for (tip, finger) in self.tips.iter().zip(model.fingers()) {
            for (what, v) in [
                ("position", tip.position),
                ("velocity", tip.velocity),
                ("acceleration", tip.acceleration),
                ("force", tip.force),
            ] {
                if !v.iter().all(|x| x.is_finite()) {
                    return Err(invalid(
                        format!("reference tip `{}` {what}", finger.name),
                        format!("{v:?} is not finite"),
                    )
                    .into());
                }
            }
        }
        Ok(())
    }
}
