//! The candidate grasps: pre-shapes (power: every finger, the object on
//! the palm; precision: the thumb and its one or two nearest fingers, the
//! object a gap above the palm), approach directions (the object's box and
//! principal axes, both ways, and a seeded Fibonacci sphere), palm rolls
//! about each approach, and where along the palm the object sits
//! (proximal to the finger bases, over them, or over the fingers).
//!
//! A candidate's palm frame P in the object frame O: the palm normal n
//! along the approach a (the palm moves along a towards the object), the
//! distal direction d along u ⟂ a, so R = [a u a×u] [n d l]ᵀ; the object's
//! box centre c sits at p = t d + s l + h n in the palm frame (t along the
//! palm, s the pre-shape's lateral centre, h = palm top + the object's
//! support along −a from c + the gap), and the palm origin at c − R p.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::object::SimObject;
use crate::plan::hand_frame::HandFrame;
use crate::plan::scene::PlanScene;

/// Power or precision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GraspKind {
    /// Every finger wraps the object, which rests on the palm.
    Power,
    /// The thumb and one or two fingers pinch the object clear of the palm.
    Precision,
}

impl GraspKind {
    /// The kind's name (`power`, `precision`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Power => "power",
            Self::Precision => "precision",
        }
    }
}

/// A pre-shape: which fingers close, and how far from the palm the object
/// starts.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Preshape {
    pub kind: GraspKind,
    /// The closing fingers (indices into the model's fingers).
    pub fingers: Vec<usize>,
    /// Gap (m) between the palm's top and the object along n.
    pub gap: f64,
    /// Lateral position s of the object's centre (palm frame, along l).
    pub across: f64,
    /// Distal position of the closing fingers' bases (along d).
    pub base_along: f64,
}

/// Gaps of the precision pre-shapes as fractions of the fingers' reach.
const PRECISION_GAPS: [f64; 2] = [0.25, 0.5];
/// Where the object's centre sits along the palm beyond the finger bases,
/// as fractions of the fingers' reach (besides proximal to the bases).
const DISTAL_PLACES: [f64; 2] = [0.0, 0.35];
/// Clearance (m) between the object and the finger bases when it sits
/// proximal to them.
const BASE_CLEARANCE: f64 = 0.002;
/// Two approach directions closer than this (cosine) count as one.
const SAME_DIRECTION: f64 = 0.996;

/// The pre-shapes of a hand (see the module).
pub(crate) fn preshapes(hand: &HandFrame, touch: f64) -> Vec<Preshape> {
    let along = |fingers: &[usize]| hand.base_centre(fingers).dot(&hand.distal);
    let across = |fingers: &[usize]| hand.base_centre(fingers).dot(&hand.lateral);
    let all: Vec<usize> = (0..hand.bases.len()).collect();
    let mut shapes = vec![Preshape {
        kind: GraspKind::Power,
        fingers: all,
        gap: 0.5 * touch,
        across: across(&hand.distal_fingers),
        base_along: along(&hand.distal_fingers),
    }];
    let thumb = hand.thumb;
    let mut others: Vec<usize> = (0..hand.bases.len()).filter(|&f| f != thumb).collect();
    others.sort_by(|&a, &b| {
        let d = |f: usize| (hand.bases[f] - hand.bases[thumb]).norm();
        d(a).total_cmp(&d(b))
    });
    for n in 1..=others.len().min(2) {
        let mut fingers = vec![thumb];
        fingers.extend_from_slice(&others[..n]);
        let partners = &others[..n];
        for gap in PRECISION_GAPS {
            shapes.push(Preshape {
                kind: GraspKind::Precision,
                fingers: fingers.clone(),
                gap: gap * hand.reach,
                across: across(&fingers),
                base_along: along(partners),
            });
        }
    }
    shapes
}

/// The approach directions a (object frame, unit): ± the object's box axes
/// and principal axes of inertia, then `sphere` directions of a Fibonacci
/// sphere turned by a rotation drawn from `seed`; near-duplicates dropped.
pub(crate) fn approach_directions(
    object: &SimObject,
    sphere: usize,
    seed: u64,
) -> Vec<Vector3<f64>> {
    let mut directions: Vec<Vector3<f64>> = Vec::new();
    let mut push = |v: Vector3<f64>| {
        if let Some(v) = v.try_normalize(1e-12) {
            if directions.iter().all(|d| d.dot(&v) < SAME_DIRECTION) {
                directions.push(v);
            }
        }
    };
    let inertia = object.mass_properties().inertia;
    let principal = nalgebra::SymmetricEigen::new(inertia).eigenvectors;
    for axis in (0..3)
        .map(|k| Vector3::ith(k, 1.0))
        .chain(principal.column_iter().map(|c| c.into_owned()))
    {
        push(axis);
        push(-axis);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let turn = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    ));
    let golden = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
    for k in 0..sphere {
        let z = 1.0 - 2.0 * (k as f64 + 0.5) / sphere as f64;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let phi = golden * k as f64;
        push(turn * Vector3::new(r * phi.cos(), r * phi.sin(), z));
    }
    directions
}

/// `rolls` distal directions u ⟂ `approach`, evenly spaced about it from
/// the object's longest box axis not along the approach (projected).
pub(crate) fn distal_directions(
    object: &SimObject,
    approach: &Vector3<f64>,
    rolls: usize,
) -> Vec<Vector3<f64>> {
    let extent = object.local_extent();
    let mut axes = [0usize, 1, 2];
    axes.sort_by(|&a, &b| extent[b].total_cmp(&extent[a]));
    let first = axes
        .iter()
        .map(|&k| Vector3::ith(k, 1.0))
        .map(|axis: Vector3<f64>| axis - approach * axis.dot(approach))
        .find_map(|v| v.try_normalize(0.5))
        .unwrap_or_else(|| {
            approach
                .cross(&Vector3::x())
                .try_normalize(1e-6)
                .unwrap_or_else(|| approach.cross(&Vector3::y()).normalize())
        });
    (0..rolls.max(1))
        .map(|k| {
            let angle = 2.0 * std::f64::consts::PI * k as f64 / rolls.max(1) as f64;
            Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(*approach), angle) * first
        })
        .collect()
}

/// The distal positions t of the object's centre for `preshape` with the
/// distal direction `u` (object frame): proximal to the finger bases, over
/// them, and over the fingers; for a power pre-shape also half and a
/// whole of the object's own depth further towards the wrist (hands whose
/// finger bases stand out beyond the palm).
pub(crate) fn distal_places(
    scene: &PlanScene,
    hand: &HandFrame,
    preshape: &Preshape,
    u: &Vector3<f64>,
    centre: &Vector3<f64>,
) -> Vec<f64> {
    let half = scene.object_support(u, centre);
    let proximal = preshape.base_along - half - BASE_CLEARANCE;
    let mut places = vec![proximal];
    places.extend(
        DISTAL_PLACES
            .iter()
            .map(|f| preshape.base_along + f * hand.reach),
    );
    if preshape.kind == GraspKind::Power {
        places.extend([proximal - 0.5 * half, proximal - half]);
    }
    places
}

/// The palm frame in the object frame for the approach `a`, distal
/// direction `u` and the object's centre `centre` (object frame) at
/// `p` in the palm frame (see the module).
pub(crate) fn palm_pose(
    hand: &HandFrame,
    a: &Vector3<f64>,
    u: &Vector3<f64>,
    centre: &Vector3<f64>,
    p: &Vector3<f64>,
) -> Isometry3<f64> {
    let object_axes = Matrix3::from_columns(&[*a, *u, a.cross(u)]);
    let palm_axes = Matrix3::from_columns(&[hand.normal, hand.distal, hand.lateral]);
    let rotation = UnitQuaternion::from_matrix(&(object_axes * palm_axes.transpose()));
    Isometry3::from_parts(Translation3::from(centre - rotation * p), rotation)
}
