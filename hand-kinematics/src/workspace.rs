//! Workspace sampling of each fingertip.

mod hull_volume;

use hand_check::InputError;
use nalgebra::Point3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::data::Data;
use crate::dexterity::{finger_dexterity, JacobianPart};
use crate::error::{check_len, KinematicsError, Result};
use crate::forward_kinematics::forward_kinematics;
use crate::model::Model;

/// Settings of [`sample_workspace`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub struct WorkspaceOptions {
    /// Number of postures drawn (≥ 1).
    pub samples: usize,
    /// Seed of the ChaCha8 generator: the same seed gives the same clouds.
    pub seed: u64,
}

impl WorkspaceOptions {
    /// `samples` postures drawn with the generator seeded by `seed`.
    pub fn new(samples: usize, seed: u64) -> Self {
        Self { samples, seed }
    }
}

impl Default for WorkspaceOptions {
    fn default() -> Self {
        Self {
            samples: 2000,
            seed: 0,
        }
    }
}

/// The sampled reachable set of one fingertip.
#[derive(Debug, Clone, PartialEq)]
pub struct FingerWorkspace {
    /// Finger name.
    pub name: String,
    /// Fingertip positions in the base (palm) frame, one per sample (m).
    pub points: Vec<Point3<f64>>,
    /// Lower corner of the axis-aligned box of the points (m).
    pub min: Point3<f64>,
    /// Upper corner of the axis-aligned box of the points (m).
    pub max: Point3<f64>,
    /// Volume of the convex hull of the points (m³), 0 for a flat cloud.
    /// Chosen over a voxel count because it needs no resolution parameter;
    /// it grows towards the hull volume of the true workspace as samples are
    /// added. A finger's workspace is not convex (papers/001 approximates it
    /// by a spherical shell), so that limit is the volume the tip sweeps
    /// around, an upper bound of the reachable volume itself.
    pub hull_volume: f64,
    /// Mean over the samples of the translational η = σ_min/σ_max.
    pub mean_inverse_condition: f64,
    /// Smallest η met (near 0 when the samples come close to a singularity).
    pub min_inverse_condition: f64,
    /// Mean translational manipulability w = Π σᵢ (m³ per rad³ for a
    /// finger of 3 or more coordinates).
    pub mean_manipulability: f64,
}

/// Samples the fingertip workspace of every finger of `model` (in finger
/// order), using `data` as scratch (it holds the last sample's FK on return).
///
/// Cost: `samples` FK passes and one small SVD per finger and sample; the
/// clouds take 24 bytes per finger and sample. Errors: `samples == 0`, or
/// `data` sized for another model.
///
/// ```
/// use hand_kinematics::{builtin, sample_workspace, Data, WorkspaceOptions};
/// let model = builtin::seed_finger().unwrap();
/// let mut data = Data::new(&model);
/// let options = WorkspaceOptions::new(200, 7);
/// let ws = sample_workspace(&model, &mut data, &options).unwrap();
/// assert_eq!(ws[0].points.len(), 200);
/// assert!(ws[0].hull_volume > 0.0);
/// ```
///
/// Monte Carlo: postures q drawn uniformly in the joint limits (continuous
/// coordinates within ±π, [`Model::random_configuration`]) from a seeded
/// ChaCha8 generator, one forward kinematics pass per posture, and for every
/// finger its tip position and its translational dexterity η.
pub fn sample_workspace(
    model: &Model,
    data: &mut Data,
    options: &WorkspaceOptions,
) -> Result<Vec<FingerWorkspace>> {
    if options.samples == 0 {
        return Err(KinematicsError::Input(InputError::InvalidParameter {
            what: "workspace samples".into(),
            reason: "at least one sample is needed".into(),
        }));
    }
    check_len("data bodies", model.nj(), data.body_poses.len())?;
    check_len("data frames", model.frames().len(), data.frame_poses.len())?;
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let fingers = model.fingers();
    let mut points: Vec<Vec<Point3<f64>>> = (0..fingers.len())
        .map(|_| Vec::with_capacity(options.samples))
        .collect();
    let mut eta_sum = vec![0.0; fingers.len()];
    let mut eta_min = vec![f64::INFINITY; fingers.len()];
    let mut w_sum = vec![0.0; fingers.len()];
    for _ in 0..options.samples {
        let q = model.random_configuration(&mut rng);
        forward_kinematics(model, data, q.as_slice())?;
        for (i, finger) in fingers.iter().enumerate() {
            points[i].push(Point3::from(
                data.frame_poses[finger.tip_frame].translation.vector,
            ));
            let d = finger_dexterity(model, data, i, JacobianPart::Translational)?;
            eta_sum[i] += d.inverse_condition;
            eta_min[i] = eta_min[i].min(d.inverse_condition);
            w_sum[i] += d.manipulability;
        }
    }
    let n = options.samples as f64;
    Ok(fingers
        .iter()
        .zip(points)
        .enumerate()
        .map(|(i, (finger, points))| {
            let (min, max) = extent(&points);
            FingerWorkspace {
                name: finger.name.clone(),
                hull_volume: hull_volume::convex_hull_volume(&points),
                min,
                max,
                points,
                mean_inverse_condition: eta_sum[i] / n,
                min_inverse_condition: eta_min[i],
                mean_manipulability: w_sum[i] / n,
            }
        })
        .collect())
}

/// Componentwise minimum and maximum of a non-empty cloud.
fn extent(points: &[Point3<f64>]) -> (Point3<f64>, Point3<f64>) {
    let mut min = points[0];
    let mut max = points[0];
    for p in points {
        min = min.inf(p);
        max = max.sup(p);
    }
    (min, max)
}
