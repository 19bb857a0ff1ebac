//! Dexterity measures of a finger: η = 1/κ(J) and Yoshikawa manipulability.

use hand_check::InputError;
use nalgebra::{DMatrix, Matrix6xX};

use crate::data::Data;
use crate::error::{check_finite, KinematicsError, Result};
use crate::frame_jacobian::frame_jacobian;
use crate::model::Model;

/// Which rows of the fingertip Jacobian a dexterity measure uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JacobianPart {
    /// The 3 linear-velocity rows (m/rad): how well the fingertip can be
    /// moved in space. The usual choice for fingertip (point-contact) work.
    Translational,
    /// All 6 rows [linear; angular]. The linear rows are in m/rad and the
    /// angular ones in rad/rad, so η and w then depend on the length unit:
    /// compare only values computed with the same unit (SI here).
    Full,
}

/// Dexterity of a finger at one posture.
///
/// Both come from the singular values σ₁ ≥ … ≥ σ_r (r = min(m, n)) of the
/// finger's m × n Jacobian, J restricted to the rows of a [`JacobianPart`]
/// and to the finger's own coordinates (papers/001: "the dexterity measure η
/// can be defined based on the condition number of the Jacobian").
///
/// The singular value decomposition is nalgebra's and allocates: these are
/// analysis functions (workspace maps, design studies), not hot-path calls.
#[derive(Debug, Clone, PartialEq)]
pub struct Dexterity {
    /// σ₁ ≥ … ≥ σ_r, the r = min(m, n) singular values of the m × n Jacobian.
    pub singular_values: Vec<f64>,
    /// η = 1/κ(J) = σ_r / σ₁ ∈ [0, 1]: 1 is isotropic, 0 singular
    /// (0 also when J = 0).
    pub inverse_condition: f64,
    /// Yoshikawa's w = √det(J Jᵀ) = Π σᵢ when m ≤ n; for a finger with fewer
    /// coordinates than rows (m > n), det(J Jᵀ) = 0 always, and w = Π σᵢ =
    /// √det(Jᵀ J) is reported instead: the volume of the manipulability
    /// ellipsoid within the directions the finger can move in.
    pub manipulability: f64,
}

impl Dexterity {
    /// The measures of any Jacobian `jacobian` (m × n, finite).
    pub fn from_jacobian(jacobian: &DMatrix<f64>) -> Result<Self> {
        check_finite("jacobian", jacobian.as_slice())?;
        if jacobian.is_empty() {
            return Ok(Self {
                singular_values: Vec::new(),
                inverse_condition: 0.0,
                manipulability: 0.0,
            });
        }
        let mut singular_values: Vec<f64> = jacobian.singular_values().iter().copied().collect();
        singular_values.sort_by(|a, b| b.total_cmp(a));
        let largest = singular_values[0];
        let smallest = singular_values[singular_values.len() - 1];
        let inverse_condition = if largest > 0.0 {
            smallest / largest
        } else {
            0.0
        };
        let manipulability = singular_values.iter().product();
        Ok(Self {
            singular_values,
            inverse_condition,
            manipulability,
        })
    }
}

/// The Jacobian of finger `finger`'s tip frame (world-aligned at the tip,
/// couplings included) restricted to `part`'s rows and to the finger's
/// coordinates ([`crate::Finger::coordinates`], in that order), at the
/// posture of the last [`crate::forward_kinematics()`] call on `data`.
pub fn finger_jacobian(
    model: &Model,
    data: &Data,
    finger: usize,
    part: JacobianPart,
) -> Result<DMatrix<f64>> {
    let f = model.fingers().get(finger).ok_or_else(|| {
        KinematicsError::Input(InputError::InvalidParameter {
            what: "finger index".into(),
            reason: format!(
                "{finger} is out of range (the model has {} fingers)",
                model.fingers().len()
            ),
        })
    })?;
    let mut full = Matrix6xX::zeros(model.nq());
    frame_jacobian(model, data, f.tip_frame, &mut full)?;
    let rows = match part {
        JacobianPart::Translational => 3,
        JacobianPart::Full => 6,
    };
    Ok(DMatrix::from_fn(rows, f.coordinates.len(), |r, c| {
        full[(r, f.coordinates[c])]
    }))
}

/// η, w and the singular values of finger `finger` at the posture of the
/// last [`crate::forward_kinematics()`] call, from [`finger_jacobian`].
///
/// ```
/// use hand_kinematics::{builtin, finger_dexterity, forward_kinematics, Data, JacobianPart};
/// let model = builtin::seed_finger().unwrap();
/// let mut data = Data::new(&model);
/// forward_kinematics(&model, &mut data, &[0.0, 0.3, 0.6, 0.4]).unwrap();
/// let d = finger_dexterity(&model, &data, 0, JacobianPart::Translational).unwrap();
/// assert!(d.inverse_condition > 0.0 && d.inverse_condition <= 1.0);
/// ```
pub fn finger_dexterity(
    model: &Model,
    data: &Data,
    finger: usize,
    part: JacobianPart,
) -> Result<Dexterity> {
    Dexterity::from_jacobian(&finger_jacobian(model, data, finger, part)?)
}
