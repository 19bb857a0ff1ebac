//! Query options and the preallocated report of a collision query.

use hand_check::InputError;
use parry3d_f64::math::Pose;

use super::distance::{EpaWorkspace, Separation};
use crate::error::{KinematicsError, Result};

/// Options of the collision queries.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct CollisionOptions {
    /// Collision tolerance ε (m): a pair collides when its signed distance
    /// d < ε (papers/001: ε = 0.5 mm). Must be finite and ≥ 0.
    pub tolerance: f64,
    /// Resolution δ of [`super::CollisionModel::check_trajectory`] (m): between
    /// the postures it evaluates, every pair is certified to stay at distance
    /// ≥ ε − δ. Smaller is more exact and takes more steps. Must be in (0, ∞).
    pub trajectory_resolution: f64,
}

impl Default for CollisionOptions {
    /// ε = 0.5 mm, δ = 0.1 mm.
    fn default() -> Self {
        Self {
            tolerance: 5e-4,
            trajectory_resolution: 1e-4,
        }
    }
}

impl CollisionOptions {
    /// The default options with tolerance ε.
    pub fn with_tolerance(tolerance: f64) -> Self {
        Self {
            tolerance,
            ..Self::default()
        }
    }

    pub(crate) fn validate(&self) -> Result<()> {
        if !(self.tolerance.is_finite() && self.tolerance >= 0.0) {
            return Err(KinematicsError::Input(InputError::InvalidParameter {
                what: "collision tolerance".into(),
                reason: format!("must be finite and ≥ 0 (got {})", self.tolerance),
            }));
        }
        if !(self.trajectory_resolution.is_finite() && self.trajectory_resolution > 0.0) {
            return Err(KinematicsError::Input(InputError::InvalidParameter {
                what: "trajectory resolution".into(),
                reason: format!(
                    "must be finite and > 0 (got {})",
                    self.trajectory_resolution
                ),
            }));
        }
        Ok(())
    }
}

/// One side of a checked pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColliderId {
    /// Index into `Model::geometries()`.
    Geometry(usize),
    /// Index of an object added with [`super::CollisionModel::add_object`].
    Object(usize),
}

/// The result for one pair: signed distance, witness points, and whether it
/// collides (d < ε).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairDistance {
    /// First collider (always a model geometry).
    pub first: ColliderId,
    /// Second collider (a geometry for self pairs, an object otherwise).
    pub second: ColliderId,
    /// Signed distance and world witness points.
    pub separation: Separation,
    /// `separation.distance < tolerance`.
    pub colliding: bool,
}

impl PairDistance {
    pub(crate) fn placeholder() -> Self {
        Self {
            first: ColliderId::Geometry(0),
            second: ColliderId::Geometry(0),
            separation: Separation::far(),
            colliding: false,
        }
    }

    /// The signed distance d (m).
    pub fn distance(&self) -> f64 {
        self.separation.distance
    }
}

/// Scratch space of a query: world poses of the geometries and EPA buffers.
#[derive(Debug, Clone, Default)]
pub(crate) struct QueryWorkspace {
    pub(crate) poses: Vec<Pose>,
    pub(crate) epa: Option<EpaWorkspace>,
}

/// Everything one collision query found, in preallocated buffers: the self
/// pairs first (in [`super::CollisionModel::pairs`] order), then every
/// geometry–object pair (object-major: object o, geometry g at
/// `self_pairs().len() + o · n_geometries + g`).
#[derive(Debug, Clone, Default)]
pub struct CollisionReport {
    pub(crate) entries: Vec<PairDistance>,
    pub(crate) self_count: usize,
    pub(crate) closest: Option<usize>,
    pub(crate) tolerance: f64,
    pub(crate) workspace: QueryWorkspace,
}

impl CollisionReport {
    /// All checked pairs.
    pub fn pairs(&self) -> &[PairDistance] {
        &self.entries
    }

    /// The geometry–geometry pairs.
    pub fn self_pairs(&self) -> &[PairDistance] {
        &self.entries[..self.self_count]
    }

    /// The geometry–object pairs.
    pub fn object_pairs(&self) -> &[PairDistance] {
        &self.entries[self.self_count..]
    }

    /// The pairs with d < ε.
    pub fn colliding(&self) -> impl Iterator<Item = &PairDistance> + '_ {
        self.entries.iter().filter(|p| p.colliding)
    }

    /// True when some pair has d < ε.
    pub fn has_collision(&self) -> bool {
        self.entries.iter().any(|p| p.colliding)
    }

    /// The pair with the smallest signed distance, if any pair is checked.
    pub fn closest(&self) -> Option<&PairDistance> {
        self.closest.map(|k| &self.entries[k])
    }

    /// The overall minimum signed distance, min over pairs of d (+∞ when no
    /// pair is checked).
    pub fn min_distance(&self) -> f64 {
        self.closest()
            .map_or(f64::INFINITY, |p| p.separation.distance)
    }

    /// The tolerance ε the report was computed with.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }
}
