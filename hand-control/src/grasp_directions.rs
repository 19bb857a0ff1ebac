//! How one EMG force estimate becomes a force vector at every fingertip.

use hand_kinematics::{forward_kinematics, Data, Model};
use nalgebra::{SymmetricEigen, Vector3};

use crate::error::{check_len, check_non_negative, check_slice, invalid, Result};
use crate::tip_forces::TipForceMap;

/// Per finger f a unit direction n_f and a share s_f of the estimated grip
/// force F: the force set-point of the finger is
///
/// F_d,f = s_f · F · n_f.
///
/// Paper 000 predicts one force, the thumb's fingertip force, from the
/// flexor pollicis longus EMG. With p_f the fingertip positions at the
/// grasp posture and c = (1/n) Σ_f p_f their centroid:
///
/// - [`GraspDirections::towards_centroid`]: every fingertip pushes towards
///   the centroid, n_f = (c − p_f)/‖c − p_f‖; for an opposition grasp the
///   thumb pad's inward normal towards the object.
/// - [`GraspDirections::thumb_opposed`] (used by `dexhand control
///   hybrid`): the thumb towards the centroid with share 1 (it presses
///   with the estimated force); each other finger with share 1/(n − 1)
///   (together they oppose the thumb with the same magnitude) along its
///   direction of greatest leverage, the unit eigenvector of the largest
///   eigenvalue of J_f,lin J_f,linᵀ (the n maximising |J_f,linᵀ n|, the
///   torque per newton), signed along the finger's curl (the tip motion
///   J_f,lin 1 for a unit rate of each of its coordinates: pushing means
///   flexing; towards the centroid when the curl is orthogonal). A finger's
///   direction towards the centroid can lie almost along its links, where
///   the joints have little leverage and the posture gains eat the push
///   (the wall force is F_d a/(a + k_p/k) with a = |Jᵀ n|²); the
///   greatest-leverage direction is the pad normal of the curled finger.
///
/// The thumb is the finger whose name contains `thumb`, else the first
/// finger.
///
/// ```
/// use hand_control::GraspDirections;
/// let model = hand_kinematics::builtin::seed_hand().unwrap();
/// let q = hand_control::glove::seed_hand_fist_posture();
/// let d = GraspDirections::thumb_opposed(&model, &q).unwrap();
/// assert_eq!(d.thumb(), 0);
/// assert_eq!(d.shares()[0], 1.0);
/// assert_eq!(d.shares()[1], 0.25);
/// assert!((d.force(0, 4.0).norm() - 4.0).abs() < 1e-12);
/// assert!((d.force(2, 4.0).norm() - 1.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GraspDirections {
    directions: Vec<Vector3<f64>>,
    shares: Vec<f64>,
    thumb: usize,
}

/// A fingertip closer to the centroid than this (m) has no direction.
const MIN_DISTANCE: f64 = 1e-6;

impl GraspDirections {
    /// Given unit `directions` (one per finger of `model`, normalised here;
    /// the error names a zero or non-finite one) and `shares` (each ≥ 0).
    pub fn new(model: &Model, directions: &[Vector3<f64>], shares: &[f64]) -> Result<Self> {
        let n = model.fingers().len();
        check_len("grasp force directions", n, directions.len())?;
        check_len("grasp force shares", n, shares.len())?;
        let mut unit = Vec::with_capacity(n);
        for (d, finger) in directions.iter().zip(model.fingers()) {
            let norm = d.norm();
            if !(norm.is_finite() && norm > 0.0) {
                return Err(invalid(
                    format!("grasp force direction of finger `{}`", finger.name),
                    format!("{d:?} is not a finite non-zero vector"),
                )
                .into());
            }
            unit.push(d / norm);
        }
        for (s, finger) in shares.iter().zip(model.fingers()) {
            check_non_negative(
                &format!("grasp force share of finger `{}`", finger.name),
                *s,
            )?;
        }
        Ok(Self {
            directions: unit,
            shares: shares.to_vec(),
            thumb: thumb_index(model),
        })
    }

    /// Every fingertip towards the centroid of the fingertips at the grasp
    /// posture `q_grasp`, with `shares`. Errors for fewer than two fingers
    /// or a fingertip at the centroid, naming the finger.
    pub fn towards_centroid(model: &Model, q_grasp: &[f64], shares: &[f64]) -> Result<Self> {
        check_slice("grasp posture", model.nq(), q_grasp)?;
        let fingers = model.fingers();
        if fingers.len() < 2 {
            return Err(invalid(
                format!("grasp force directions of model `{}`", model.name),
                format!(
                    "it has {} finger(s); pushing towards the fingertips' centroid needs at least 2",
                    fingers.len()
                ),
            ).into());
        }
        let tips = fingertips(model, q_grasp)?;
        let centroid = tips.iter().sum::<Vector3<f64>>() / tips.len() as f64;
        let mut directions = Vec::with_capacity(tips.len());
        for (p, finger) in tips.iter().zip(fingers) {
            let d = centroid - p;
            if d.norm() < MIN_DISTANCE {
                return Err(invalid(
                    format!("grasp force direction of finger `{}`", finger.name),
                    "its fingertip is at the centroid of the fingertips",
                )
                .into());
            }
            directions.push(d);
        }
        Self::new(model, &directions, shares)
    }

    /// The thumb towards the centroid with share 1, every other finger
    /// along its greatest-leverage direction (signed along its curl) with
    /// share 1/(n − 1) (see the type's documentation). Errors as
    /// [`GraspDirections::towards_centroid`].
    pub fn thumb_opposed(model: &Model, q_grasp: &[f64]) -> Result<Self> {
        let n = model.fingers().len();
        let thumb = thumb_index(model);
        let other = if n > 1 { 1.0 / (n - 1) as f64 } else { 1.0 };
        let shares: Vec<f64> = (0..n)
            .map(|f| if f == thumb { 1.0 } else { other })
            .collect();
        let centroid_directions = Self::towards_centroid(model, q_grasp, &shares)?;
        let mut data = Data::new(model);
        forward_kinematics(model, &mut data, q_grasp)?;
        let mut map = TipForceMap::new(model);
        let mut directions = centroid_directions.directions.clone();
        for (f, d) in directions.iter_mut().enumerate() {
            if f == thumb {
                continue;
            }
            let j = map
                .jacobian(model, &data, f)?
                .fixed_rows::<3>(0)
                .into_owned();
            let eigen = SymmetricEigen::new(&j * j.transpose());
            let k = eigen.eigenvalues.imax();
            let mut leverage: Vector3<f64> = eigen.eigenvectors.column(k).into_owned();
            // Sign: along the curl, the tip motion for a unit rate of every
            // coordinate of the finger (towards the centroid if the curl is
            // orthogonal to it).
            let curl: Vector3<f64> = model.fingers()[f]
                .coordinates
                .iter()
                .map(|&i| Vector3::new(j[(0, i)], j[(1, i)], j[(2, i)]))
                .sum();
            let along = leverage.dot(&curl);
            let sign_ref = if along.abs() > 1e-9 {
                along
            } else {
                leverage.dot(d)
            };
            if sign_ref < 0.0 {
                leverage = -leverage;
            }
            *d = leverage;
        }
        Self::new(model, &directions, &shares)
    }

    /// F_d,f = s_f · F · n_f for finger `f` and grip force `force` (N).
    #[inline]
    pub fn force(&self, f: usize, force: f64) -> Vector3<f64> {
        self.shares[f] * force * self.directions[f]
    }

    /// The unit directions n_f.
    pub fn directions(&self) -> &[Vector3<f64>] {
        &self.directions
    }

    /// The shares s_f.
    pub fn shares(&self) -> &[f64] {
        &self.shares
    }

    /// Index of the thumb.
    pub fn thumb(&self) -> usize {
        self.thumb
    }

    /// Number of fingers.
    pub fn len(&self) -> usize {
        self.directions.len()
    }

    /// Whether there are no fingers.
    pub fn is_empty(&self) -> bool {
        self.directions.is_empty()
    }
}

/// The finger whose name contains `thumb` (any case), else 0.
fn thumb_index(model: &Model) -> usize {
    model
        .fingers()
        .iter()
        .position(|f| f.name.to_lowercase().contains("thumb"))
        .unwrap_or(0)
}

/// World positions of the fingertips at `q`.
pub(crate) fn fingertips(model: &Model, q: &[f64]) -> Result<Vec<Vector3<f64>>> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q)?;
    Ok(model
        .fingers()
        .iter()
        .map(|f| data.frame_poses[f.tip_frame].translation.vector)
        .collect())
}
