//! A recorded run as the page plays it: sample times, postures, the world
//! pose of every body and the fingertip positions, all from
//! [`hand_kinematics::forward_kinematics()`] composed with the pose of the
//! hand's base in the world (the identity unless a grasp placed the palm).

use hand_check::invalid;
use hand_kinematics::{forward_kinematics, Data, Model, Pose};
use serde::Serialize;

use crate::error::{Result, ViewError};
use crate::kinematic_tree::pose_rows;

/// How a run is turned into a [`Motion`]: start from `Default` and set the
/// fields.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct MotionOptions {
    /// Most samples kept: evenly spaced over the run, the first and the last
    /// always among them (at least 2).
    pub max_samples: usize,
    /// Coordinates (indices into q) plotted under the 3D view; `None`: the
    /// (up to) four that move the most over the run.
    pub plotted: Option<Vec<usize>>,
    /// World pose of the hand's base: every body pose is `base_pose · ⁰T_b(q)`.
    pub base_pose: Pose,
}

impl Default for MotionOptions {
    /// 600 samples, the four coordinates that move the most, the base at
    /// the world origin.
    fn default() -> Self {
        Self {
            max_samples: 600,
            plotted: None,
            base_pose: Pose::identity(),
        }
    }
}

/// The run of the page.
#[derive(Debug, Clone, Serialize)]
pub struct Motion {
    /// Sample times (s), non-decreasing.
    pub time: Vec<f64>,
    /// Posture q per sample.
    pub q: Vec<Vec<f64>>,
    /// Per sample, the world pose of every body (base first), [R p] rows.
    pub body_poses: Vec<Vec<[f64; 12]>>,
    /// Per sample, the world position of every fingertip (finger order).
    pub tips: Vec<Vec<[f64; 3]>>,
    /// Coordinates plotted under the view.
    pub plotted: Vec<usize>,
    /// The index in the run of each kept sample.
    #[serde(skip)]
    pub run_samples: Vec<usize>,
    /// The number of samples of the run before thinning.
    #[serde(skip)]
    pub run_length: usize,
}

/// The indices of at most `max` samples of `n`, evenly spaced, 0 and n − 1
/// included.
pub(crate) fn sample_indices(n: usize, max: usize) -> Vec<usize> {
    if n <= max {
        return (0..n).collect();
    }
    (0..max)
        .map(|k| ((k * (n - 1)) as f64 / (max - 1) as f64).round() as usize)
        .collect()
}

impl Motion {
    /// The motion of `model` through the samples (`time[k]`, `q[k]`),
    /// thinned to `options.max_samples`. Errors name the sample: a length
    /// other than nq, a non-finite value, a time before its predecessor; an
    /// empty run and a plotted index past nq are errors too.
    pub fn new(
        model: &Model,
        time: &[f64],
        q: &[Vec<f64>],
        options: &MotionOptions,
    ) -> Result<Self> {
        if time.is_empty() || time.len() != q.len() {
            return Err(ViewError::from(invalid(
                "run",
                format!(
                    "{} times and {} postures (need as many, at least one)",
                    time.len(),
                    q.len()
                ),
            )));
        }
        if options.max_samples < 2 {
            return Err(ViewError::from(invalid(
                "most samples",
                "must be at least 2",
            )));
        }
        let base = &options.base_pose;
        if !base.to_homogeneous().iter().all(|v| v.is_finite()) {
            return Err(ViewError::from(invalid("base pose", "not finite")));
        }
        for (k, (t, row)) in time.iter().zip(q).enumerate() {
            let what = format!("run sample {k}");
            model.check_configuration(&what, row)?;
            if !t.is_finite() || (k > 0 && *t < time[k - 1]) {
                return Err(ViewError::from(invalid(
                    what,
                    format!("time {t} is not finite or comes before the previous sample"),
                )));
            }
        }
        let plotted = match &options.plotted {
            Some(list) => {
                if let Some(&bad) = list.iter().find(|&&i| i >= model.nq()) {
                    return Err(ViewError::from(invalid(
                        "plotted coordinates",
                        format!("index {bad} is past the model's {} coordinates", model.nq()),
                    )));
                }
                list.clone()
            }
            None => most_moving(q, 4),
        };
        let mut data = Data::new(model);
        let mut motion = Motion {
            time: Vec::new(),
            q: Vec::new(),
            body_poses: Vec::new(),
            tips: Vec::new(),
            plotted,
            run_samples: sample_indices(time.len(), options.max_samples),
            run_length: time.len(),
        };
        for &k in &motion.run_samples {
            forward_kinematics(model, &mut data, &q[k])?;
            motion.time.push(time[k]);
            motion.q.push(q[k].clone());
            motion.body_poses.push(
                std::iter::once(pose_rows(base))
                    .chain(data.body_poses.iter().map(|b| pose_rows(&(base * b))))
                    .collect(),
            );
            motion.tips.push(
                model
                    .fingers()
                    .iter()
                    .map(|f| {
                        (base * data.frame_poses[f.tip_frame])
                            .translation
                            .vector
                            .into()
                    })
                    .collect(),
            );
        }
        Ok(motion)
    }
}

/// The (up to) `count` coordinates with the largest range max − min over
/// `q`, in ascending index order; ties keep the lower index.
fn most_moving(q: &[Vec<f64>], count: usize) -> Vec<usize> {
    let n = q[0].len();
    let range = |i: usize| {
        let (lo, hi) = q
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), row| {
                (lo.min(row[i]), hi.max(row[i]))
            });
        hi - lo
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| range(b).total_cmp(&range(a)).then(a.cmp(&b)));
    order.truncate(count);
    order.sort_unstable();
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use hand_kinematics::builtin;

    #[test]
    fn thinning_keeps_the_ends_and_spaces_evenly() {
        assert_eq!(sample_indices(3, 5), vec![0, 1, 2]);
        assert_eq!(sample_indices(11, 3), vec![0, 5, 10]);
        let k = sample_indices(1001, 600);
        assert_eq!((k.len(), k[0], k[599]), (600, 0, 1000));
        assert!(k.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn the_last_sample_holds_the_forward_kinematics_of_the_last_posture() {
        let model = builtin::seed_hand().unwrap();
        let n = model.nq();
        let time: Vec<f64> = (0..50).map(|k| k as f64 * 0.01).collect();
        let q: Vec<Vec<f64>> = (0..50).map(|k| vec![0.01 * k as f64; n]).collect();
        let options = MotionOptions {
            max_samples: 7,
            ..MotionOptions::default()
        };
        let motion = Motion::new(&model, &time, &q, &options).unwrap();
        assert_eq!(motion.time.len(), 7);
        assert_eq!(motion.time[6], 0.49);
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q[49]).unwrap();
        let index = &model.fingers()[1];
        let tip = data.frame_poses[index.tip_frame].translation.vector;
        assert_eq!(motion.tips[6][1], [tip.x, tip.y, tip.z]);
        assert_eq!(motion.body_poses[6][n], pose_rows(&data.body_poses[n - 1]));
        assert_eq!(motion.run_samples.len(), 7);
        assert_eq!((motion.run_samples[6], motion.run_length), (49, 50));
    }

    #[test]
    fn a_base_pose_moves_every_body_and_tip_rigidly() {
        let model = builtin::seed_hand().unwrap();
        let q = vec![vec![0.2; model.nq()]];
        let base = Pose::from_parts(
            nalgebra::Translation3::new(0.1, -0.2, 0.3),
            nalgebra::Rotation3::from_euler_angles(0.3, -1.1, 2.0),
        );
        let placed = MotionOptions {
            base_pose: base,
            ..MotionOptions::default()
        };
        let at_origin = Motion::new(&model, &[0.0], &q, &MotionOptions::default()).unwrap();
        let moved = Motion::new(&model, &[0.0], &q, &placed).unwrap();
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q[0]).unwrap();
        assert_eq!(moved.body_poses[0][0], pose_rows(&base));
        for (b, body) in data.body_poses.iter().enumerate() {
            let expected = base.to_homogeneous() * body.to_homogeneous();
            let shown = moved.body_poses[0][b + 1];
            for k in 0..12 {
                assert!((shown[k] - expected[(k / 4, k % 4)]).abs() < 1e-15);
            }
        }
        for (tip, origin) in moved.tips[0].iter().zip(&at_origin.tips[0]) {
            let expected = base * nalgebra::Point3::from(*origin);
            assert!((nalgebra::Point3::from(*tip) - expected).norm() < 1e-15);
        }
    }

    #[test]
    fn bad_samples_are_named() {
        let model = builtin::seed_finger().unwrap();
        let options = MotionOptions::default();
        let e =
            Motion::new(&model, &[0.0, 0.1], &[vec![0.0; 4], vec![0.0; 3]], &options).unwrap_err();
        assert!(e.to_string().contains("run sample 1"), "{e}");
        let e =
            Motion::new(&model, &[0.1, 0.0], &[vec![0.0; 4], vec![0.0; 4]], &options).unwrap_err();
        assert!(e.to_string().contains("run sample 1"), "{e}");
        let plotted = MotionOptions {
            plotted: Some(vec![4]),
            ..MotionOptions::default()
        };
        assert!(Motion::new(&model, &[0.0], &[vec![0.0; 4]], &plotted).is_err());
    }
}
