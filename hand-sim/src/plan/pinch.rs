//! Fingertip pinches across the object: for a precision pre-shape (the
//! thumb and its partners), the posture along its closing path at which
//! the thumb's tip and its partners' mean tip stand a pinch width apart,
//! and the palm pose that puts that tip-to-tip axis v across the object
//! along one of its box or principal axes e (v ↦ e), the tips' midpoint on
//! the object's centre, and the palm normal turned as far as it goes
//! against `up` (a pinch from above when there is a table). The fingers
//! then close from there onto the two opposite faces, which the palm-first
//! candidates of `candidates` cannot reach on a flat object lying on a
//! table (their fingers land on its top).

use hand_kinematics::{forward_kinematics, Data, Model};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use crate::error::kinematics;
use crate::error::Result;
use crate::plan::candidates::Preshape;
use crate::plan::hand_frame::HandFrame;

/// Samples of the closing path searched for the pinch width.
const PATH_SAMPLES: usize = 40;
/// Clearances (m) of each tip from the object's faces tried, the tips
/// wider apart than the object by twice this.
pub(crate) const PINCH_CLEARANCES: [f64; 2] = [0.012, 0.02];

/// The palm pose (object frame) and posture of a pinch of `preshape`
/// across `axis` (object frame, unit) of width `width` (m) centred on
/// `centre`, the palm normal turned towards −`up`; `None` when the
/// pre-shape's tips never come that close along its closing path.
#[allow(clippy::too_many_arguments)]
pub(crate) fn pinch(
    model: &Model,
    hand: &HandFrame,
    preshape: &Preshape,
    data: &mut Data,
    axis: &Vector3<f64>,
    width: f64,
    centre: &Vector3<f64>,
    up: &Vector3<f64>,
    q: &mut [f64],
) -> Result<Option<Isometry3<f64>>> {
    let thumb = hand.thumb;
    let partners: Vec<usize> = preshape
        .fingers
        .iter()
        .copied()
        .filter(|&f| f != thumb)
        .collect();
    if partners.is_empty() || !preshape.fingers.contains(&thumb) {
        return Ok(None);
    }
    // Along q(s) = open + s (closed − open) on the pre-shape's closing
    // coordinates, the first s at which the tips are `width` apart.
    let mut found = None;
    for k in 0..=PATH_SAMPLES {
        let s = k as f64 / PATH_SAMPLES as f64;
        posture(model, hand, preshape, s, q);
        forward_kinematics(model, data, q).map_err(|e| kinematics(model, e))?;
        let tip = |f: usize| {
            data.frame_poses[model.fingers()[f].tip_frame]
                .translation
                .vector
        };
        let partner =
            partners.iter().map(|&f| tip(f)).sum::<Vector3<f64>>() / partners.len() as f64;
        let (from, to) = (tip(thumb), partner);
        if (to - from).norm() <= width {
            found = Some((from, to));
            break;
        }
    }
    let Some((from, to)) = found else {
        return Ok(None);
    };
    let Some(v) = (to - from).try_normalize(1e-9) else {
        return Ok(None);
    };
    let middle = 0.5 * (from + to);
    // R v = e, and R n' = w', n' and w' the palm normal and −up made
    // orthogonal to v and e.
    let n = hand.normal - v * hand.normal.dot(&v);
    let w = -up - axis * (-up).dot(axis);
    let (Some(n), Some(w)) = (n.try_normalize(1e-6), w.try_normalize(1e-6)) else {
        return Ok(None);
    };
    let palm_axes = Matrix3::from_columns(&[v, n, v.cross(&n)]);
    let object_axes = Matrix3::from_columns(&[*axis, w, axis.cross(&w)]);
    let rotation = UnitQuaternion::from_matrix(&(object_axes * palm_axes.transpose()));
    Ok(Some(Isometry3::from_parts(
        Translation3::from(centre - rotation * middle),
        rotation,
    )))
}

/// The pre-shape's posture at s of its closing path into `q`: its fingers'
/// closing coordinates s of the way from open to closed, every other
/// coordinate open.
fn posture(model: &Model, hand: &HandFrame, preshape: &Preshape, s: f64, q: &mut [f64]) {
    q.copy_from_slice(&hand.open);
    for &f in &preshape.fingers {
        for &c in &model.fingers()[f].coordinates {
            if hand.closing[c] != 0.0 {
                q[c] = hand.open[c] + s * (hand.closed[c] - hand.open[c]);
            }
        }
    }
}
