//! Where a grasp starts: the object's pose in the palm frame, the open and
//! closed postures, and a start clear of the hand.

use hand_kinematics::{forward_kinematics, Data, Model};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::{kinematics, Result, SimError};
use crate::grasp_config::GraspConfig;
use crate::object::SimObject;
use crate::world::SimWorld;

/// Where the object starts: its pose in the palm frame, above the palm
/// surface, proximal to the finger bases, its longest extent across the
/// palm, its shortest along the palm normal.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspPlacement {
    /// The palm normal n (palm frame): the way the fingertips close.
    pub normal: Vector3<f64>,
    /// The distal direction d (palm frame, ⟂ n): from the palm origin to
    /// the bases of the fingers at the distal edge, or the way those
    /// fingers point (open) when the origin lies at their bases.
    pub distal: Vector3<f64>,
    /// The open posture (the model's neutral configuration).
    pub open: Vec<f64>,
    /// The closed posture the controller drives towards.
    pub closed: Vec<f64>,
    /// Per coordinate: true for a flexion coordinate, closed at a limit,
    /// false for one closed at 0 (abduction). At the open posture a
    /// flexion coordinate moves the fingertips along their closing
    /// directions: Σ_f (∂p_f/∂q_c) · c_f ≠ 0, with c_f = n for the fingers
    /// at the distal edge and c_f = n + d for an opposing finger (a thumb
    /// near the wrist closes towards the palm and towards the fingers it
    /// opposes); it closes at the limit on the side of that motion.
    pub flexion: Vec<bool>,
    /// The object's frame in the palm frame.
    pub object_pose: Isometry3<f64>,
    /// The unit lateral direction away from the opposing fingers (zero
    /// without any), along which [`crate::grasp::run_grasp_trial`] shifts an object that
    /// would start inside the open hand.
    pub clear_side: Vector3<f64>,
}

impl GraspPlacement {
    /// The placement of `object` in the hand `model` (see the type).
    pub fn new(model: &Model, object: &SimObject) -> Result<Self> {
        if model.fingers().is_empty() {
            return Err(SimError::InvalidGrasp {
                what: format!("hand `{}`", model.name),
                reason: "has no fingers".into(),
            });
        }
        let open: Vec<f64> = model.neutral().iter().copied().collect();
        let mut data = Data::new(model);
        let tips = |data: &mut Data, q: &[f64]| -> Result<Vec<Vector3<f64>>> {
            forward_kinematics(model, data, q).map_err(|e| kinematics(model, e))?;
            Ok(model
                .fingers()
                .iter()
                .map(|f| data.frame_poses[f.tip_frame].translation.vector)
                .collect())
        };
        let open_tips = tips(&mut data, &open)?;
        let finger_bases = finger_bases(model, &data);
        let mean = |v: &[Vector3<f64>]| v.iter().sum::<Vector3<f64>>() / v.len() as f64;
        // The palm normal: the palm's thinnest axis, towards the side the
        // fingers are mounted on.
        let mut thinnest = (f64::INFINITY, 0, 0.0);
        for k in 0..3 {
            let axis = Vector3::ith(k, 1.0);
            let (hi, lo) = (palm_height(model, &axis)?, -palm_height(model, &-axis)?);
            if hi - lo < thinnest.0 {
                thinnest = (hi - lo, k, 0.5 * (hi + lo));
            }
        }
        let (_, k, centre) = thinnest;
        let side = mean(&finger_bases)[k] - centre;
        let normal = Vector3::ith(k, if side < 0.0 { -1.0 } else { 1.0 });
        let rough_distal = mean(&open_tips) - normal * mean(&open_tips).dot(&normal);
        let rough_distal =
            rough_distal
                .try_normalize(1e-9)
                .ok_or_else(|| SimError::InvalidGrasp {
                    what: format!("hand `{}`", model.name),
                    reason: "its open fingertips lie on the palm normal".into(),
                })?;
        // The fingers whose bases lie at the median distal position or
        // beyond (not an opposing thumb near the wrist) set the object's
        // place. d: from the palm origin to their bases, across n; where
        // the palm origin lies at the bases (closer than a quarter of the
        // fingers' length, as Allegro's does), the way they point, and the
        // fingers at the distal edge found again along it.
        let across_normal = |v: Vector3<f64>| v - normal * v.dot(&normal);
        let first = distal_fingers(&finger_bases, &rough_distal);
        let to_bases = across_normal(
            first.iter().map(|&f| finger_bases[f]).sum::<Vector3<f64>>() / first.len() as f64,
        );
        let length = first
            .iter()
            .map(|&f| (open_tips[f] - finger_bases[f]).norm())
            .sum::<f64>()
            / first.len() as f64;
        let (distal, distal_fingers) = if to_bases.norm() >= 0.25 * length {
            (to_bases.normalize(), first)
        } else {
            let pointing: Vector3<f64> = first
                .iter()
                .map(|&f| across_normal(open_tips[f] - finger_bases[f]))
                .sum();
            let distal = pointing.try_normalize(1e-9).unwrap_or(rough_distal);
            (distal, distal_fingers(&finger_bases, &distal))
        };
        let pick = |v: &[Vector3<f64>]| -> Vec<Vector3<f64>> {
            distal_fingers.iter().map(|&f| v[f]).collect()
        };
        // Each coordinate closes towards the limit that moves the
        // fingertips along their closing directions: n for every finger,
        // n + d for an opposing finger (a thumb near the wrist closes
        // towards the palm and the fingers it opposes); one that moves
        // them along neither (abduction) goes to 0.
        let closing_directions: Vec<Vector3<f64>> = (0..model.fingers().len())
            .map(|f| {
                if distal_fingers.contains(&f) {
                    normal
                } else {
                    normal + distal
                }
            })
            .collect();
        let mut closed = open.clone();
        let mut flexion = vec![false; open.len()];
        for (i, c) in model.coordinates().iter().enumerate() {
            let step = 1e-3
                * if open[i] + 1e-3 <= c.limits.upper {
                    1.0
                } else {
                    -1.0
                };
            let mut probe = open.clone();
            probe[i] += step;
            let moved = tips(&mut data, &probe)?;
            let along: f64 = moved
                .iter()
                .zip(&open_tips)
                .zip(&closing_directions)
                .map(|((m, o), direction)| (m - o).dot(direction))
                .sum::<f64>()
                / step;
            let bound = |v: f64| {
                if v.is_finite() {
                    v
                } else {
                    v.signum() * std::f64::consts::FRAC_PI_2
                }
            };
            flexion[i] = along.abs() >= MIN_CLOSING_SPEED;
            closed[i] = if !flexion[i] {
                0.0_f64.clamp(c.limits.lower, c.limits.upper)
            } else if along > 0.0 {
                bound(c.limits.upper)
            } else {
                bound(c.limits.lower)
            };
        }
        let lateral = normal.cross(&distal);
        // Object axes sorted by extent: longest across, middle distal,
        // shortest along the normal.
        let extent = object.local_extent();
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| extent[b].total_cmp(&extent[a]));
        let mut axes = nalgebra::Matrix3::zeros();
        axes.set_column(order[0], &lateral);
        axes.set_column(order[1], &distal);
        axes.set_column(order[2], &normal);
        if axes.determinant() < 0.0 {
            axes.set_column(order[0], &-lateral);
        }
        let rotation = UnitQuaternion::from_matrix(&axes);
        let (half_distal, half_normal) = (0.5 * extent[order[1]], 0.5 * extent[order[2]]);
        let palm_top = palm_height(model, &normal)?;
        let base_along = mean(&pick(&finger_bases)).dot(&distal);
        let across = mean(&pick(&finger_bases)).dot(&lateral);
        let centre = distal * (base_along - half_distal - 0.002)
            + lateral * across
            + normal * (palm_top + half_normal + 0.001);
        let object_pose = Isometry3::from_parts(
            Translation3::from(centre - rotation * object.local_centre()),
            rotation,
        );
        // The side away from the other (opposing) fingers, where a wide
        // object has room.
        let others: Vec<Vector3<f64>> = (0..finger_bases.len())
            .filter(|f| !distal_fingers.contains(f))
            .map(|f| finger_bases[f])
            .collect();
        let clear_side = if others.is_empty() {
            Vector3::zeros()
        } else {
            -lateral * (mean(&others).dot(&lateral) - across).signum()
        };
        Ok(Self {
            normal,
            distal,
            clear_side,
            open,
            closed,
            flexion,
            object_pose,
        })
    }

    /// The palm's world pose that turns the palm normal against `gravity`
    /// with the palm origin at the world origin.
    pub fn palm_pose(&self, gravity: &Vector3<f64>) -> Isometry3<f64> {
        let up = -gravity.try_normalize(1e-12).unwrap_or_else(Vector3::z);
        let rotation = UnitQuaternion::rotation_between(&self.normal, &up).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        });
        Isometry3::from_parts(Translation3::identity(), rotation)
    }
}

/// Least speed (m/rad, or m/m) of the fingertips along their closing
/// directions that makes a coordinate a flexion coordinate.
pub(crate) const MIN_CLOSING_SPEED: f64 = 1e-4;

/// Largest sideways shift (m) that [`clear_start`] tries.
const MAX_CLEARING_SHIFT: f64 = 0.03;

/// Largest proximal shift (m) that [`clear_start`] tries.
const MAX_PROXIMAL_SHIFT: f64 = 0.012;

/// Step of the clearing shifts (m).
const CLEARING_STEP: f64 = 0.002;

/// The world with the hand open and the object at its placement, shifted
/// proximally (up to [`MAX_PROXIMAL_SHIFT`]) and towards
/// `placement.clear_side` (up to [`MAX_CLEARING_SHIFT`]) in 2 mm steps,
/// least shift first, until no link penetrates it; the overlap of the
/// unshifted placement is the error otherwise.
pub(crate) fn clear_start(
    model: &Model,
    object: &SimObject,
    placement: &GraspPlacement,
    config: &GraspConfig,
    palm: &Isometry3<f64>,
) -> Result<(
    SimWorld,
    crate::world::ObjectHandle,
    crate::world::HandHandle,
)> {
    let sideways = (MAX_CLEARING_SHIFT / CLEARING_STEP).round() as usize;
    let proximal = (MAX_PROXIMAL_SHIFT / CLEARING_STEP).round() as usize;
    // Candidates are checked against the open hand alone; the trial's world
    // then adds the object before the hand, as rapier's solver order has it.
    let mut probe = SimWorld::new(config.gravity, config.dt)?;
    probe.add_hand(model, palm, &placement.open)?;
    let mut first_error = None;
    for k in 0..=sideways {
        for m in 0..=proximal {
            if k > 0 && placement.clear_side.norm() == 0.0 {
                break;
            }
            let shift = Translation3::from(
                (placement.clear_side * k as f64 - placement.distal * m as f64) * CLEARING_STEP,
            );
            let pose = palm * shift * placement.object_pose;
            match probe.check_overlap_at(object, &pose) {
                Ok(()) => {
                    let mut world = SimWorld::new(config.gravity, config.dt)?;
                    let object_handle = world.add_object(object, &pose)?;
                    let hand = world.add_hand(model, palm, &placement.open)?;
                    return Ok((world, object_handle, hand));
                }
                Err(e) => {
                    first_error.get_or_insert(e);
                }
            }
        }
    }
    Err(first_error.expect("at least one try"))
}

/// The origin of each finger's first joint (palm frame) at the posture of
/// `data`, in the model's finger order.
pub(crate) fn finger_bases(model: &Model, data: &Data) -> Vec<Vector3<f64>> {
    model
        .fingers()
        .iter()
        .map(|f| {
            let first = &model.joints()[f.joints[0]];
            (data.body_pose(first.parent) * first.placement)
                .translation
                .vector
        })
        .collect()
}

/// The fingers whose bases lie at the median position along `distal` or
/// beyond (within 1 cm): all but an opposing thumb near the wrist.
pub(crate) fn distal_fingers(bases: &[Vector3<f64>], distal: &Vector3<f64>) -> Vec<usize> {
    let mut along: Vec<f64> = bases.iter().map(|b| b.dot(distal)).collect();
    along.sort_by(f64::total_cmp);
    let median = along[along.len() / 2];
    (0..bases.len())
        .filter(|&f| bases[f].dot(distal) >= median - 0.01)
        .collect()
}

/// Height of the palm's collision geometry along `normal` (palm frame):
/// max over the base shapes of their support along n; 0 without any.
pub(crate) fn palm_height(model: &Model, normal: &Vector3<f64>) -> Result<f64> {
    let mut top = f64::NEG_INFINITY;
    for geometry in model.geometries().iter().filter(|g| g.parent.is_none()) {
        top = top.max(crate::hand_body::support_along(model, geometry, normal)?);
    }
    Ok(if top.is_finite() { top } else { 0.0 })
}
