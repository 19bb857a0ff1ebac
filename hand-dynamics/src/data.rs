//! Buffers of the dynamics algorithms, sized once from a model.

use hand_check::InputError;
use hand_kinematics::{Model, Pose};
use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};

use crate::error::{DynamicsError, Result};
use crate::local_transform::{LocalSubspace, LocalTransform};
use crate::spatial::{Force, Motion, SpatialInertia};

/// Working memory of the dynamics algorithms for one [`Model`], the
/// kinematic [`hand_kinematics::Data`] included. Algorithms take
/// `(&Model, &mut DynamicsData, …)`, allocate nothing, and leave their
/// results here (`tau`, `mass_matrix`, `coriolis_matrix`, `gravity`, `qdd`,
/// and the derivatives `dtau_dq`, `dtau_dqd`, `dqdd_dq`, `dqdd_dqd`, `dqdd_dtau`).
#[derive(Debug, Clone)]
pub struct DynamicsData {
    /// Body poses, axes and Jacobian buffer of the kinematics. The dynamics
    /// algorithms update the bodies only, not the named frames (call
    /// `hand_kinematics::forward_kinematics` on it for frame poses), and
    /// [`crate::crba()`], which works in body frames, not even the bodies.
    pub kinematics: hand_kinematics::Data,
    /// θ̇ = S q̇ per joint.
    pub joint_velocities: Vec<f64>,
    /// θ̈ = S q̈ per joint.
    pub joint_accelerations: Vec<f64>,
    /// World motion subspace of every joint, at the world origin.
    pub(crate) subspaces: Vec<Motion>,
    /// World spatial inertia of every body.
    pub(crate) inertias: Vec<SpatialInertia>,
    /// Composite (subtree) inertias of the CRBA, each in its body frame.
    pub(crate) composites: Vec<SpatialInertia>,
    /// Body frame in the parent body frame, ^λT_j = placement · motion(θ_j) (CRBA).
    pub(crate) local_transforms: Vec<LocalTransform>,
    /// Mass and world first moment (m, Σ m c) of every subtree (gravity).
    pub(crate) mass_moments: Vec<(f64, Vector3<f64>)>,
    /// Motion subspace of every joint in its body frame (CRBA).
    pub(crate) local_subspaces: Vec<LocalSubspace>,
    /// Spatial velocity of every body.
    pub(crate) velocities: Vec<Motion>,
    /// Spatial acceleration of every body.
    pub(crate) accelerations: Vec<Motion>,
    /// Spatial force transmitted by every joint.
    pub(crate) forces: Vec<Force>,
    /// Joint torques τ_θ before the reduction to coordinates.
    pub(crate) joint_torques: Vec<f64>,
    /// Articulated inertias of the ABA ([angular; linear]).
    pub(crate) articulated: Vec<Matrix6<f64>>,
    /// Articulated bias forces of the ABA.
    pub(crate) bias: Vec<Vector6<f64>>,
    /// U = I^A S of the ABA.
    pub(crate) aba_u: Vec<Vector6<f64>>,
    /// D = Sᵀ I^A S (+ armature) and u = τ − Sᵀ p^A of the ABA.
    pub(crate) aba_d: Vec<f64>,
    pub(crate) aba_small_u: Vec<f64>,
    /// Velocity-product accelerations c = v × S θ̇ of the ABA.
    pub(crate) aba_c: Vec<Motion>,
    /// World composite inertias I^c_j = Σ_{i ⪰ j} I_i of the derivatives.
    pub(crate) world_composites: Vec<SpatialInertia>,
    /// Their rates İ^c_j = Σ_{i ⪰ j} (v_i ×* I_i − I_i v_i×) (mass 0).
    pub(crate) composite_rates: Vec<SpatialInertia>,
    /// Subtree momenta H^c_j = Σ_{i ⪰ j} I_i v_i.
    pub(crate) composite_momenta: Vec<Force>,
    /// Per joint k, w_k = S_k × v_λ(k) and α_k = S_k × a_λ(k) − w_k × v_λ(k).
    pub(crate) derivative_w: Vec<Motion>,
    pub(crate) derivative_alpha: Vec<Motion>,
    /// Per column j of the Cholesky factor L one past its last non-zero row,
    /// then the first non-zero row of column j of M⁻¹; and one past the last
    /// non-zero row of column j of L⁻¹ and of M⁻¹ (the derivatives of the
    /// forward dynamics).
    pub(crate) factor_extents: Vec<usize>,
    pub(crate) inverse_extents: Vec<usize>,
    /// Per coordinate the first and last coordinate related to it through
    /// the tree (the non-zero rows of its columns of ∂τ/∂q, ∂τ/∂q̇).
    pub(crate) related_first: Vec<usize>,
    pub(crate) related_last: Vec<usize>,
    /// ∂τ/∂q of [`crate::rnea_derivatives`] (nq × nq).
    pub dtau_dq: DMatrix<f64>,
    /// ∂τ/∂q̇ of [`crate::rnea_derivatives`] (nq × nq).
    pub dtau_dqd: DMatrix<f64>,
    /// ∂q̈/∂q of [`crate::forward_dynamics_derivatives`] (nq × nq).
    pub dqdd_dq: DMatrix<f64>,
    /// ∂q̈/∂q̇ of [`crate::forward_dynamics_derivatives`] (nq × nq).
    pub dqdd_dqd: DMatrix<f64>,
    /// ∂q̈/∂τ = M⁻¹ of [`crate::forward_dynamics_derivatives`] (nq × nq, both triangles).
    pub dqdd_dtau: DMatrix<f64>,
    /// Joint torques τ = RNEA(q, q̇, q̈) (length nq).
    pub tau: DVector<f64>,
    /// Joint-space mass matrix M(q) (nq × nq, both triangles).
    pub mass_matrix: DMatrix<f64>,
    /// Cholesky factor L of M = L Lᵀ (lower triangle), after [`crate::cholesky_factor`].
    pub mass_matrix_factor: DMatrix<f64>,
    /// Coriolis matrix C(q, q̇) (nq × nq).
    pub coriolis_matrix: DMatrix<f64>,
    /// Coriolis matrix per physical joint before the coupling reduction.
    pub(crate) joint_coriolis: DMatrix<f64>,
    /// Generalised gravity G(q) (length nq).
    pub gravity: DVector<f64>,
    /// Accelerations q̈ of the forward dynamics (length nq).
    pub qdd: DVector<f64>,
    /// τ + passive torques inside [`crate::forward_dynamics()`].
    pub(crate) torque_buffer: DVector<f64>,
}

impl DynamicsData {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Self {
        let (nj, nq) = (model.nj(), model.nq());
        Self {
            kinematics: hand_kinematics::Data::new(model),
            joint_velocities: vec![0.0; nj],
            joint_accelerations: vec![0.0; nj],
            subspaces: vec![Motion::zero(); nj],
            inertias: vec![SpatialInertia::default(); nj],
            composites: vec![SpatialInertia::default(); nj],
            local_transforms: vec![LocalTransform::General(Pose::identity()); nj],
            mass_moments: vec![(0.0, Vector3::zeros()); nj],
            local_subspaces: vec![LocalSubspace::General(Motion::zero()); nj],
            velocities: vec![Motion::zero(); nj],
            accelerations: vec![Motion::zero(); nj],
            forces: vec![Force::zero(); nj],
            joint_torques: vec![0.0; nj],
            articulated: vec![Matrix6::zeros(); nj],
            bias: vec![Vector6::zeros(); nj],
            aba_u: vec![Vector6::zeros(); nj],
            aba_d: vec![0.0; nj],
            aba_small_u: vec![0.0; nj],
            aba_c: vec![Motion::zero(); nj],
            world_composites: vec![SpatialInertia::default(); nj],
            composite_rates: vec![SpatialInertia::default(); nj],
            composite_momenta: vec![Force::zero(); nj],
            derivative_w: vec![Motion::zero(); nj],
            derivative_alpha: vec![Motion::zero(); nj],
            factor_extents: vec![0; nq],
            inverse_extents: vec![0; nq],
            related_first: vec![0; nq],
            related_last: vec![0; nq],
            dtau_dq: DMatrix::zeros(nq, nq),
            dtau_dqd: DMatrix::zeros(nq, nq),
            dqdd_dq: DMatrix::zeros(nq, nq),
            dqdd_dqd: DMatrix::zeros(nq, nq),
            dqdd_dtau: DMatrix::zeros(nq, nq),
            tau: DVector::zeros(nq),
            mass_matrix: DMatrix::zeros(nq, nq),
            mass_matrix_factor: DMatrix::zeros(nq, nq),
            coriolis_matrix: DMatrix::zeros(nq, nq),
            joint_coriolis: DMatrix::zeros(nj, nj),
            gravity: DVector::zeros(nq),
            qdd: DVector::zeros(nq),
            torque_buffer: DVector::zeros(nq),
        }
    }

    /// Checks that these buffers were sized for `model` (nj bodies, nq
    /// coordinates, and the kinematic `Data` too), so that the algorithms
    /// never index out of bounds. The passing test is inlined; the error is
    /// built out of line.
    #[inline]
    pub(crate) fn check_model(&self, model: &Model) -> Result<()> {
        self.kinematics.check_model(model)?;
        if self.local_transforms.len() == model.nj()
            && self.composites.len() == model.nj()
            && self.mass_moments.len() == model.nj()
            && self.mass_matrix.nrows() == model.nq()
        {
            Ok(())
        } else {
            Err(self.mismatch(model))
        }
    }

    #[cold]
    #[inline(never)]
    fn mismatch(&self, model: &Model) -> DynamicsError {
        InputError::InvalidParameter {
            what: "dynamics data".into(),
            reason: format!(
                "sized for another model ({} joints, {} coordinates; model `{}` has {}, {})",
                self.local_transforms.len(),
                self.mass_matrix.nrows(),
                model.name,
                model.nj(),
                model.nq()
            ),
        }
        .into()
    }
}
