//! `dexhand.Model`: a hand model with the working buffers of its
//! single-state calls.

use std::path::Path;
use std::sync::{Mutex, MutexGuard};

use hand_dynamics::DynamicsData;
use hand_kinematics::{CollisionModel, HandFile, JointLimits, Model};
use numpy::PyArray1;
use pyo3::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::arrays::vector;
use crate::errors::{error, from_kinematics, warn_user, Kind};

/// A hand model: joints in topological order, nq independent coordinates
/// q (θ = ratio·q + offset through the couplings), named frames and fingers.
///
/// Load one with `Model.from_urdf(path)`, `Model.from_hand_file(path)` or
/// `dexhand.builtin(name)`. Each Model keeps one working buffer (Rust's
/// `DynamicsData`) that the single-state calls reuse.
#[pyclass(name = "Model", module = "dexhand", frozen)]
pub struct PyModel {
    pub model: Model,
    data: Mutex<DynamicsData>,
    /// The parry shapes and pair list of `collision_distances`, built on
    /// its first call.
    collision: Mutex<Option<CollisionModel>>,
}

impl PyModel {
    pub fn new(model: Model) -> Self {
        let data = Mutex::new(DynamicsData::new(&model));
        Self {
            model,
            data,
            collision: Mutex::new(None),
        }
    }

    /// The working buffer of the single-state calls (a panic inside an
    /// earlier call leaves it usable: every algorithm overwrites it).
    pub fn data(&self) -> MutexGuard<'_, DynamicsData> {
        self.data
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// The collision model of `collision_distances` (None until its first call).
    pub fn collision(&self) -> MutexGuard<'_, Option<CollisionModel>> {
        self.collision
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// One value of each coordinate's limits, shape (nq,).
    fn per_coordinate<'py>(
        &self,
        py: Python<'py>,
        value: impl Fn(&JointLimits) -> f64,
    ) -> Bound<'py, PyArray1<f64>> {
        let values: Vec<f64> = self
            .model
            .coordinates()
            .iter()
            .map(|c| value(&c.limits))
            .collect();
        vector(py, &values)
    }

    /// The index of a frame given by name (str) or index (int).
    pub fn frame(&self, frame: &Bound<'_, PyAny>) -> PyResult<usize> {
        if let Ok(name) = frame.extract::<String>() {
            return self.model.frame_index(&name).map_err(from_kinematics);
        }
        if let Ok(index) = frame.extract::<i64>() {
            let count = self.model.frames().len();
            return usize::try_from(index)
                .ok()
                .filter(|&i| i < count)
                .ok_or_else(|| {
                    error(
                        Kind::UnknownName,
                        format!("frame index {index} out of range (the model has {count} frames)"),
                    )
                });
        }
        Err(error(
            Kind::Dtype,
            "frame must be a frame name (str) or index (int)",
        ))
    }
}

#[pymethods]
impl PyModel {
    /// A model from a URDF file (`<mimic>` joints become couplings, fixed
    /// links are merged into their parent body, meshes are read as convex
    /// hulls).
    /// The loader's warnings (a collision mesh left out, inertias no rigid
    /// body has) are Python `UserWarning`s.
    #[staticmethod]
    fn from_urdf(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let load =
            Model::from_urdf_file_with(&path, &Default::default()).map_err(from_kinematics)?;
        warn_user(py, &load.warnings)?;
        Ok(Self::new(load.model))
    }

    /// A model from a D-H hand file (`.toml` or `.json`, standard or
    /// modified convention, units in the file).
    #[staticmethod]
    fn from_hand_file(path: std::path::PathBuf) -> PyResult<Self> {
        HandFile::from_path(Path::new(&path))
            .and_then(|file| file.to_model())
            .map(Self::new)
            .map_err(from_kinematics)
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.model.name.clone()
    }

    /// Number of independent coordinates nq (the length of q).
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }

    /// Number of physical joints nj (nj ≥ nq; coupled joints follow a coordinate).
    #[getter]
    fn nj(&self) -> usize {
        self.model.nj()
    }

    /// Names of the physical joints, in topological order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// Names of the coordinates of q (each its leader joint's name).
    #[getter]
    fn coordinate_names(&self) -> Vec<String> {
        self.model
            .coordinates()
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }

    /// Lower limits of q, shape (nq,).
    #[getter]
    fn lower_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, self.model.lower_limits().as_slice())
    }

    /// Upper limits of q, shape (nq,).
    #[getter]
    fn upper_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, self.model.upper_limits().as_slice())
    }

    /// Velocity limits of q̇, shape (nq,).
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_coordinate(py, |limits| limits.velocity)
    }

    /// Effort (torque) limits of the coordinates, shape (nq,).
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_coordinate(py, |limits| limits.effort)
    }

    /// Names of the named frames (the order of `forward_kinematics`' poses).
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model.frames().iter().map(|f| f.name.clone()).collect()
    }

    /// Names of the fingers.
    #[getter]
    fn fingers(&self) -> Vec<String> {
        self.model
            .fingers()
            .iter()
            .map(|f| f.name.clone())
            .collect()
    }

    /// Name of each finger's tip frame (same order as `fingers`).
    #[getter]
    fn tip_frames(&self) -> Vec<String> {
        self.model
            .fingers()
            .iter()
            .map(|f| self.model.frames()[f.tip_frame].name.clone())
            .collect()
    }

    /// Gravity in the world frame (m/s²), shape (3,).
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, self.model.gravity().as_slice())
    }

    /// Index of the frame named `name`.
    fn frame_index(&self, name: &str) -> PyResult<usize> {
        self.model.frame_index(name).map_err(from_kinematics)
    }

    /// The neutral posture: q = 0 clamped into the limits, shape (nq,).
    fn neutral<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, self.model.neutral().as_slice())
    }

    /// A posture drawn uniformly within the limits (continuous coordinates
    /// within ±π), shape (nq,). `rng` is an int seed or a
    /// `numpy.random.Generator`, from which one 63-bit seed is drawn; the
    /// draw itself is dexhand's (ChaCha8 from that seed).
    fn random_configuration<'py>(
        &self,
        py: Python<'py>,
        rng: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let seed: u64 = if let Ok(seed) = rng.extract::<u64>() {
            seed
        } else if rng.hasattr("integers")? {
            rng.call_method1("integers", (0u64, 1u64 << 63))?
                .extract()?
        } else {
            return Err(error(
                Kind::Dtype,
                "rng must be a non-negative int seed or a numpy.random.Generator",
            ));
        };
        let mut chacha = ChaCha8Rng::seed_from_u64(seed);
        Ok(vector(
            py,
            self.model.random_configuration(&mut chacha).as_slice(),
        ))
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(name={:?}, nq={}, nj={}, fingers={})",
            self.model.name,
            self.model.nq(),
            self.model.nj(),
            self.model.fingers().len()
        )
    }
}

/// A built-in hand by name: `seed_finger`, `seed_finger_coupled`,
/// `seed_hand`, `biomimetic_hand` or `modular_hand`.
#[pyfunction]
pub fn builtin(name: &str) -> PyResult<PyModel> {
    hand_kinematics::builtin::by_name(name)
        .map(PyModel::new)
        .map_err(from_kinematics)
}
