//! Compliant walls in front of the fingertips: a stand-in contact model
//! for force-control experiments until grasped objects are simulated.

use hand_kinematics::{forward_kinematics, Data, Model};
use nalgebra::{DVector, Vector3};

use hand_check::{check_len, check_non_negative, check_positive, check_slice, invalid};
use hand_control::{add_transpose_force, Result, TipForceMap};

/// One wall: a plate whose face passes through `point` with unit `normal`
/// pointing into the plate (the direction the fingertip pushes), of radius
/// `radius` about `point` and thickness `thickness`, with spring-damper
/// contact. The finite plate keeps a fingertip that passes beside or
/// behind it (an infinite plane would catch a fingertip that starts on its
/// far side) from touching it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipWall {
    /// Plane point x_w (m, world).
    pub point: Vector3<f64>,
    /// Unit normal n into the wall.
    pub normal: Vector3<f64>,
    /// Stiffness k (N/m).
    pub stiffness: f64,
    /// Damping c (N·s/m).
    pub damping: f64,
    /// Plate radius r about `point` in the face plane (m).
    pub radius: f64,
    /// Plate thickness h along the normal (m).
    pub thickness: f64,
}

impl TipWall {
    /// Radius of the plates of [`TipWalls::at_posture`] (m).
    pub const DEFAULT_RADIUS: f64 = 0.015;
    /// Thickness of the plates of [`TipWalls::at_posture`] (m).
    pub const DEFAULT_THICKNESS: f64 = 0.01;
}

/// One [`TipWall`] per finger. With the penetration δ = n · (x − x_w) of
/// fingertip x, its rate δ̇ = n · ẋ (ẋ = J_lin q̇) and its distance
/// ρ = ‖(x − x_w) − δ n‖ from the plate's axis, the wall pushes back with
///
/// F_c = max(0, k δ + c δ̇) for 0 < δ < h and ρ < r, else 0,
///
/// along −n: the joint torques gain τ_ext = J_linᵀ (−F_c n). F_c is the force
/// the fingertip applies to the wall, to compare with |F_d|. The max(0, ·)
/// keeps the wall from pulling while the fingertip leaves it. Calls
/// allocate nothing.
///
/// ```
/// use hand_experiments::hybrid::TipWalls;
/// use nalgebra::Vector3;
/// let model = hand_kinematics::builtin::seed_finger().unwrap();
/// let q = [0.0, 0.5, 0.4, 0.3];
/// let mut walls = TipWalls::at_posture(&model, &q, &[Vector3::x()], 1e4, 10.0).unwrap();
/// let mut tau = [0.0; 4];
/// walls.add_contact_torques(&model, &q, &[0.0; 4], &mut tau).unwrap();
/// assert_eq!(walls.forces()[0], 0.0); // touching, not pressing
/// ```
#[derive(Debug, Clone)]
pub struct TipWalls {
    walls: Vec<TipWall>,
    kinematics: Data,
    map: TipForceMap,
    qd: DVector<f64>,
    forces: Vec<f64>,
}

impl TipWalls {
    /// The walls of `model`'s fingers (one per finger, in order). Errors
    /// name the wall: a non-finite point, a zero normal, k ≤ 0, c < 0.
    pub fn new(model: &Model, walls: &[TipWall]) -> Result<Self> {
        check_len("tip walls", model.fingers().len(), walls.len())?;
        let mut checked = Vec::with_capacity(walls.len());
        for (w, finger) in walls.iter().zip(model.fingers()) {
            let what = |item: &str| format!("tip wall of finger `{}` {item}", finger.name);
            check_slice(&what("point"), 3, w.point.as_slice())?;
            let norm = w.normal.norm();
            if !(norm.is_finite() && norm > 0.0) {
                return Err(invalid(
                    what("normal"),
                    format!("{:?} is not a finite non-zero vector", w.normal),
                )
                .into());
            }
            check_positive(&what("stiffness"), w.stiffness)?;
            check_non_negative(&what("damping"), w.damping)?;
            check_positive(&what("radius"), w.radius)?;
            check_positive(&what("thickness"), w.thickness)?;
            checked.push(TipWall {
                normal: w.normal / norm,
                ..*w
            });
        }
        Ok(Self {
            walls: checked,
            kinematics: Data::new(model),
            map: TipForceMap::new(model),
            qd: DVector::zeros(model.nq()),
            forces: vec![0.0; model.fingers().len()],
        })
    }

    /// Walls touching the fingertips at the posture `q_contact`, with the
    /// given `normals` (one per finger), one stiffness and damping, and
    /// plates of [`TipWall::DEFAULT_RADIUS`] and
    /// [`TipWall::DEFAULT_THICKNESS`].
    pub fn at_posture(
        model: &Model,
        q_contact: &[f64],
        normals: &[Vector3<f64>],
        stiffness: f64,
        damping: f64,
    ) -> Result<Self> {
        check_slice("wall contact posture", model.nq(), q_contact)?;
        check_len("tip wall normals", model.fingers().len(), normals.len())?;
        let mut kinematics = Data::new(model);
        forward_kinematics(model, &mut kinematics, q_contact)?;
        let walls: Vec<TipWall> = model
            .fingers()
            .iter()
            .zip(normals)
            .map(|(finger, n)| TipWall {
                point: kinematics.frame_poses[finger.tip_frame].translation.vector,
                normal: *n,
                stiffness,
                damping,
                radius: TipWall::DEFAULT_RADIUS,
                thickness: TipWall::DEFAULT_THICKNESS,
            })
            .collect();
        Self::new(model, &walls)
    }

    /// Computes the contact forces at (q, q̇) and adds their joint torques
    /// J_linᵀ (−F_c n) to `tau`. Errors name a wrong length or NaN.
    pub fn add_contact_torques(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        tau: &mut [f64],
    ) -> Result<()> {
        let n = self.qd.len();
        check_slice("wall state qd", n, qd)?;
        check_len("wall torque buffer tau", n, tau.len())?;
        forward_kinematics(model, &mut self.kinematics, q)?;
        self.qd.copy_from_slice(qd);
        for (f, wall) in self.walls.iter().enumerate() {
            let tip = model.fingers()[f].tip_frame;
            let x = self.kinematics.frame_poses[tip].translation.vector;
            let offset = x - wall.point;
            let depth = wall.normal.dot(&offset);
            let lateral = (offset - depth * wall.normal).norm();
            if depth <= 0.0 || depth >= wall.thickness || lateral >= wall.radius {
                self.forces[f] = 0.0;
                continue;
            }
            let jacobian = self.map.jacobian(model, &self.kinematics, f)?;
            let mut rate = 0.0;
            for (column, v) in jacobian.column_iter().zip(self.qd.iter()) {
                rate += wall.normal.x * column[0] * v
                    + wall.normal.y * column[1] * v
                    + wall.normal.z * column[2] * v;
            }
            let force = (wall.stiffness * depth + wall.damping * rate).max(0.0);
            self.forces[f] = force;
            add_transpose_force(jacobian, &(-force * wall.normal), tau)?;
        }
        Ok(())
    }

    /// The contact force F_c of each wall at the last call (N).
    pub fn forces(&self) -> &[f64] {
        &self.forces
    }

    /// The walls (normals unit length).
    pub fn walls(&self) -> &[TipWall] {
        &self.walls
    }
}
