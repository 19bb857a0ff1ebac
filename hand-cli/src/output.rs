//! The JSON documents `dexhand` reads and writes that no library report
//! is (the libraries' reports, such as hand-kinematics' `CollisionSummary`
//! or hand-sim's `PlanReport`, are printed as they are), and the pose
//! conversions they use.
//!
//! Conventions: a pose matrix is the 4×4 homogeneous transform ⁰T_f =
//! [R p; 0 1] written row-major as four rows of four numbers, p in metres;
//! a Jacobian is 6 × nq row-major (rows [vx vy vz ωx ωy ωz], world-aligned at
//! the frame origin, SI units); roll-pitch-yaw angles are (r, p, y) with
//! R = Rz(y)·Ry(p)·Rx(r) (the URDF convention).

use std::collections::BTreeMap;
use std::io::Write;

use nalgebra::{Matrix3, Matrix4, Matrix6xX, Rotation3};
use serde::{Deserialize, Serialize};

use crate::error::CliResult;

/// Prints `value` as indented JSON and a line break: every command's
/// `--json` report goes through here.
pub fn print_json(out: &mut dyn Write, value: &impl Serialize) -> CliResult<()> {
    let text = serde_json::to_string_pretty(value).map_err(std::io::Error::other)?;
    writeln!(out, "{text}")?;
    Ok(())
}

/// The 4×4 homogeneous matrix `h` (`pose.to_homogeneous()`) as rows:
/// `m[i][j]` = T(i, j).
pub fn pose_matrix(h: &Matrix4<f64>) -> [[f64; 4]; 4] {
    std::array::from_fn(|i| std::array::from_fn(|j| h[(i, j)]))
}

/// Roll, pitch, yaw (rad) of the rotation block R of the homogeneous
/// matrix `h`, R = Rz(y)·Ry(p)·Rx(r).
pub fn rpy(h: &Matrix4<f64>) -> [f64; 3] {
    let r: Matrix3<f64> = h.fixed_view::<3, 3>(0, 0).into_owned();
    let (roll, pitch, yaw) = Rotation3::from_matrix_unchecked(r).euler_angles();
    [roll, pitch, yaw]
}

/// A 6 × n matrix as six rows of n numbers.
pub fn matrix_rows(m: &Matrix6xX<f64>) -> Vec<Vec<f64>> {
    m.row_iter()
        .map(|row| row.iter().copied().collect())
        .collect()
}

/// World pose of one frame, as printed by `dexhand fk --json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PoseRecord {
    /// Finger whose tip this frame is (fingertips only).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub finger: Option<String>,
    /// Frame name.
    pub frame: String,
    /// Frame origin in the world (palm) frame, millimetres.
    pub position_mm: [f64; 3],
    /// Roll, pitch, yaw in radians.
    pub rpy_rad: [f64; 3],
    /// Roll, pitch, yaw in degrees.
    pub rpy_deg: [f64; 3],
}

impl PoseRecord {
    /// The record of frame `frame` at the world pose whose homogeneous
    /// matrix is `h`.
    pub fn new(finger: Option<&str>, frame: &str, h: &Matrix4<f64>) -> Self {
        let angles = rpy(h);
        Self {
            finger: finger.map(str::to_string),
            frame: frame.to_string(),
            position_mm: [1e3 * h[(0, 3)], 1e3 * h[(1, 3)], 1e3 * h[(2, 3)]],
            rpy_rad: angles,
            rpy_deg: angles.map(f64::to_degrees),
        }
    }
}

/// The output of `dexhand fk --json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FkReport {
    /// Model name.
    pub model: String,
    /// The posture q (rad or m, independent coordinates).
    pub q: Vec<f64>,
    /// One record per finger, in finger order.
    pub fingertips: Vec<PoseRecord>,
    /// Every named frame, in model order (with `--all-frames` only).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub frames: Option<Vec<PoseRecord>>,
}

/// One input state of `dexhand eval`: q is required; q̇, q̈ and τ are
/// optional (checked for length nq and finiteness when given).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StateInput {
    /// Posture q (length nq).
    pub q: Vec<f64>,
    /// Velocity q̇ (length nq).
    #[serde(default)]
    pub qd: Option<Vec<f64>>,
    /// Acceleration q̈ (length nq).
    #[serde(default)]
    pub qdd: Option<Vec<f64>>,
    /// Generalised force τ (length nq).
    #[serde(default)]
    pub tau: Option<Vec<f64>>,
}

impl StateInput {
    /// The optional vectors that are present, with their names.
    pub fn optional_vectors(&self) -> impl Iterator<Item = (&'static str, &[f64])> {
        [("qd", &self.qd), ("qdd", &self.qdd), ("tau", &self.tau)]
            .into_iter()
            .filter_map(|(name, v)| v.as_deref().map(|v| (name, v)))
    }
}

/// Dexterity of one finger: η = 1/κ(J) = σ_min/σ_max and Yoshikawa's
/// manipulability w = Π σᵢ (= √det(J Jᵀ) when J has no more rows than
/// columns) of the translational rows of its fingertip Jacobian restricted
/// to the finger's own coordinates (`hand_kinematics::finger_dexterity` with
/// `JacobianPart::Translational`, units m/rad).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct DexterityRecord {
    /// η = σ_min / σ_max ∈ [0, 1].
    pub inverse_condition: f64,
    /// w = Π σᵢ (m³/rad³ for three or more coordinates).
    pub manipulability: f64,
}

/// One finger of a `dexhand eval` document: its name and the frame its
/// fingertip results are keyed by.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EvalFinger {
    /// Finger name.
    pub name: String,
    /// Name of its tip frame (the key of `fingertip_jacobians` and
    /// `dexterity` in every state).
    pub tip_frame: String,
    /// True when the tip was estimated from the distal geometry.
    pub tip_estimated: bool,
}

/// One output state of `dexhand eval`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StateOutput {
    /// The posture q the state was evaluated at.
    pub q: Vec<f64>,
    /// Frame name → 4×4 row-major world pose matrix (metres).
    pub frames: BTreeMap<String, [[f64; 4]; 4]>,
    /// Tip frame name → 6 × nq row-major Jacobian of that frame.
    pub fingertip_jacobians: BTreeMap<String, Vec<Vec<f64>>>,
    /// Tip frame name → dexterity of its finger.
    pub dexterity: BTreeMap<String, DexterityRecord>,
    /// Rigid-body dynamics at the state (fields inline in the state object).
    #[serde(flatten, default)]
    pub dynamics: Option<DynamicsRecord>,
}

/// The dynamics of one `dexhand eval` state, from `hand-dynamics`, SI units
/// (N·m or N for τ, kg·m² or kg for M, J for energies); matrices nq × nq as
/// rows (`m[i][j]` = M(i, j)); q̇ and q̈ are zero when the state omits them.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DynamicsRecord {
    /// Joint-space mass matrix M(q) (CRBA, couplings reduced: Sᵀ M S).
    pub mass_matrix: Vec<Vec<f64>>,
    /// Coriolis matrix C(q, q̇) with Ṁ − 2C skew-symmetric.
    pub coriolis_matrix: Vec<Vec<f64>>,
    /// Generalised gravity G(q) = RNEA(q, 0, 0).
    pub gravity: Vec<f64>,
    /// Nonlinear effects C(q, q̇) q̇ + G(q) = RNEA(q, q̇, 0).
    pub nonlinear_effects: Vec<f64>,
    /// Inverse dynamics τ = RNEA(q, q̇, q̈) = M q̈ + C q̇ + G.
    pub tau_rnea: Vec<f64>,
    /// Forward dynamics q̈ = M⁻¹ (τ + τ_passive − C q̇ − G) of the state's τ
    /// (`hand_dynamics::forward_dynamics`); absent without `tau`.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub qdd_forward_dynamics: Option<Vec<f64>>,
    /// Kinetic energy T = ½ q̇ᵀ M q̇.
    pub kinetic_energy: f64,
    /// Potential energy of gravity V = −Σ m_k gᵀ c_k.
    pub potential_energy: f64,
}
