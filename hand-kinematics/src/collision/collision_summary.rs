//! The collision check of one posture with obstacles, as a report: the
//! signed distance of every checked pair in millimetres, the colliding ones
//! and the closest, with a text form ([`std::fmt::Display`]) and a JSON
//! form (serde).

use std::fmt;

use hand_check::invalid;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::collision_model::CollisionModel;
use super::report::{CollisionOptions, PairDistance};
use super::scene_object::SceneObject;
use crate::error::Result;
use crate::{forward_kinematics, Data, Model};

/// What to check besides the model: tolerance, obstacles, pairs to skip.
#[derive(Debug, Clone, Default)]
pub struct CollisionScene {
    /// Collision tolerance ε (mm).
    pub tolerance_mm: f64,
    /// Obstacles.
    pub objects: Vec<SceneObject>,
    /// Geometry pairs (by name) removed from the default pairs.
    pub ignored: Vec<(String, String)>,
}

/// One checked pair of a [`CollisionSummary`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PairRecord {
    /// First collider (a model geometry).
    pub first: String,
    /// Second collider (a geometry or an object).
    pub second: String,
    /// Finger of the first collider's body, if any.
    pub first_finger: Option<String>,
    /// Finger of the second collider's body, if any.
    pub second_finger: Option<String>,
    /// Signed distance (mm): negative when overlapping.
    pub distance_mm: f64,
    /// Witness point on the first collider, world frame (mm).
    pub witness_first_mm: [f64; 3],
    /// Witness point on the second collider, world frame (mm).
    pub witness_second_mm: [f64; 3],
    /// distance < tolerance.
    pub colliding: bool,
}

impl PairRecord {
    /// `first (finger) – second (finger)`.
    pub fn label(&self) -> String {
        format!(
            "{} – {}",
            side(&self.first, &self.first_finger),
            side(&self.second, &self.second_finger)
        )
    }
}

/// The collision check of one posture ([`check_collisions`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CollisionSummary {
    /// Model name.
    pub model: String,
    /// The posture q.
    pub q: Vec<f64>,
    /// Tolerance ε (mm): a pair collides when d < ε.
    pub tolerance_mm: f64,
    /// Number of geometry–geometry pairs checked.
    pub self_pairs_checked: usize,
    /// Number of geometry–object pairs checked.
    pub object_pairs_checked: usize,
    /// Smallest signed distance over all pairs (mm), `null` if none.
    pub min_distance_mm: Option<f64>,
    /// True when some pair collides.
    pub collision: bool,
    /// Every colliding pair, closest first.
    pub colliding: Vec<PairRecord>,
    /// The N closest pairs (colliding or not), closest first.
    pub closest: Vec<PairRecord>,
}

/// Self-collision (and object) check of `model` at posture `q` with
/// tolerance ε = `scene.tolerance_mm`: the signed distance of every default
/// pair (less the ignored ones, an error when one is not checked) and every
/// geometry–object pair, the colliding ones (d < ε) and the `top` closest,
/// closest first.
pub fn check_collisions(
    model: &Model,
    q: &[f64],
    scene: &CollisionScene,
    top: usize,
) -> Result<CollisionSummary> {
    let tolerance_mm = scene.tolerance_mm;
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q)?;
    let mut collision = CollisionModel::new(model)?;
    for (a, b) in &scene.ignored {
        if !collision.remove_pair(a.as_str(), b.as_str())? {
            return Err(invalid(
                format!("ignored pair `{a},{b}`"),
                "this pair is not among the checked pairs",
            )
            .into());
        }
    }
    for o in &scene.objects {
        collision.add_object(o.name.clone(), o.shape.clone(), o.pose)?;
    }
    let options = CollisionOptions::with_tolerance(tolerance_mm * 1e-3);
    let report = collision.self_collision(model, &data, &options)?.clone();
    let mut sorted: Vec<&PairDistance> = report.pairs().iter().collect();
    sorted.sort_by(|a, b| a.distance().total_cmp(&b.distance()));
    let colliding = sorted
        .iter()
        .filter(|p| p.colliding)
        .map(|p| record(&collision, p))
        .collect::<Result<Vec<_>>>()?;
    let closest = sorted
        .iter()
        .take(top)
        .map(|p| record(&collision, p))
        .collect::<Result<Vec<_>>>()?;
    Ok(CollisionSummary {
        model: model.name.clone(),
        q: q.to_vec(),
        tolerance_mm,
        self_pairs_checked: report.self_pairs().len(),
        object_pairs_checked: report.object_pairs().len(),
        min_distance_mm: report.closest().map(|p| 1e3 * p.distance()),
        collision: report.has_collision(),
        colliding,
        closest,
    })
}

fn record(collision: &CollisionModel, pair: &PairDistance) -> Result<PairRecord> {
    let a = collision.label(pair.first)?;
    let b = collision.label(pair.second)?;
    let s = &pair.separation;
    let mm = |p: &Point3<f64>| [1e3 * p.x, 1e3 * p.y, 1e3 * p.z];
    Ok(PairRecord {
        first: a.name.to_string(),
        second: b.name.to_string(),
        first_finger: a.finger.map(str::to_string),
        second_finger: b.finger.map(str::to_string),
        distance_mm: 1e3 * s.distance,
        witness_first_mm: mm(&s.point_first),
        witness_second_mm: mm(&s.point_second),
        colliding: pair.colliding,
    })
}

fn side(name: &str, finger: &Option<String>) -> String {
    match finger {
        Some(f) => format!("{name} ({f})"),
        None => name.to_string(),
    }
}

fn point(p: &[f64; 3]) -> String {
    format!("({:.2}, {:.2}, {:.2})", p[0], p[1], p[2])
}

impl fmt::Display for CollisionSummary {
    /// Pair counts, closest pairs, colliding pairs with witness points, and
    /// a verdict line.
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            out,
            "{}: {} self pairs and {} object pairs checked, tolerance {:.2} mm",
            self.model, self.self_pairs_checked, self.object_pairs_checked, self.tolerance_mm
        )?;
        writeln!(out, "closest pairs:")?;
        for p in &self.closest {
            writeln!(
                out,
                "  {:>9.3} mm  {}{}",
                p.distance_mm,
                p.label(),
                if p.colliding { "  COLLIDING" } else { "" }
            )?;
        }
        if self.collision {
            writeln!(out, "colliding pairs ({}):", self.colliding.len())?;
            for p in &self.colliding {
                writeln!(
                    out,
                    "  {}: d = {:.3} mm, witness points {} and {} mm",
                    p.label(),
                    p.distance_mm,
                    point(&p.witness_first_mm),
                    point(&p.witness_second_mm)
                )?;
            }
            writeln!(
                out,
                "result: COLLISION ({} pairs closer than {:.2} mm)",
                self.colliding.len(),
                self.tolerance_mm
            )
        } else {
            match self.min_distance_mm {
                Some(d) => writeln!(out, "result: no collision (minimum distance {d:.3} mm)"),
                None => writeln!(out, "result: no collision (no pair to check)"),
            }
        }
    }
}

#[cfg(all(test, feature = "hand-files"))]
mod tests {
    use super::*;
    use crate::geometry::Shape;
    use crate::Pose;

    /// The closest pair's distance is the minimum, the colliding pairs are
    /// exactly those below ε, an object over the palm collides with it, and
    /// an ignored pair is one pair fewer.
    #[test]
    fn the_summary_lists_the_closest_and_exactly_the_colliding_pairs() {
        let model = crate::builtin::by_name("seed_hand").unwrap();
        let q = vec![0.0; model.nq()];
        let far = check_collisions(&model, &q, &CollisionScene::default(), 5).unwrap();
        assert_eq!(far.object_pairs_checked, 0);
        // A big sphere at the palm's origin overlaps the palm.
        let scene = CollisionScene {
            tolerance_mm: 0.5,
            objects: vec![SceneObject {
                name: "ball".into(),
                shape: Shape::Sphere { radius: 0.02 },
                pose: Pose::identity(),
            }],
            ignored: Vec::new(),
        };
        let s = check_collisions(&model, &q, &scene, 3).unwrap();
        assert!(s.object_pairs_checked > 0);
        assert!(s.collision);
        assert_eq!(s.closest.len(), 3);
        assert!(s
            .closest
            .windows(2)
            .all(|w| w[0].distance_mm <= w[1].distance_mm));
        assert_eq!(s.min_distance_mm, Some(s.closest[0].distance_mm));
        let below = s
            .colliding
            .iter()
            .all(|p| p.distance_mm < s.tolerance_mm && p.colliding);
        assert!(below && s.colliding.iter().any(|p| p.second == "ball"));
        let text = s.to_string();
        assert!(text.contains("result: COLLISION"), "{text}");
        assert!(text.contains(&s.colliding[0].label()), "{text}");
        // An ignored pair is removed, one that is not checked is an error.
        let pair = (far.closest[0].first.clone(), far.closest[0].second.clone());
        let ignoring = CollisionScene {
            ignored: vec![pair.clone()],
            ..CollisionScene::default()
        };
        let fewer = check_collisions(&model, &q, &ignoring, 5).unwrap();
        assert_eq!(fewer.self_pairs_checked + 1, far.self_pairs_checked);
        let twice = CollisionScene {
            ignored: vec![pair.clone(), pair],
            ..CollisionScene::default()
        };
        let err = check_collisions(&model, &q, &twice, 5).unwrap_err();
        assert!(
            err.to_string().contains("not among the checked pairs"),
            "{err}"
        );
    }
}
