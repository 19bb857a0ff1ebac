//! Which geometry pairs a [`CollisionModel`] checks, and how to change them.

use super::collision_model::CollisionModel;
use super::report::ColliderId;
use crate::error::{KinematicsError, Result};
use hand_check::InputError;

/// A way to name a geometry: its index in `Model::geometries()` or its name.
pub trait GeometryKey {
    /// The geometry index, or an `Err` naming the unknown geometry.
    fn resolve(&self, collision: &CollisionModel) -> Result<usize>;
}

impl GeometryKey for usize {
    fn resolve(&self, collision: &CollisionModel) -> Result<usize> {
        if *self < collision.geometry_count() {
            Ok(*self)
        } else {
            Err(KinematicsError::Input(InputError::InvalidParameter {
                what: format!("geometry index {self}"),
                reason: format!("the model has {} geometries", collision.geometry_count()),
            }))
        }
    }
}

impl GeometryKey for &str {
    fn resolve(&self, collision: &CollisionModel) -> Result<usize> {
        collision.geometry_index(self)
    }
}

impl GeometryKey for String {
    fn resolve(&self, collision: &CollisionModel) -> Result<usize> {
        collision.geometry_index(self)
    }
}

impl GeometryKey for &String {
    fn resolve(&self, collision: &CollisionModel) -> Result<usize> {
        collision.geometry_index(self)
    }
}

impl CollisionModel {
    /// The checked geometry pairs (a, b), a < b.
    pub fn pairs(&self) -> &[(usize, usize)] {
        &self.pairs
    }

    /// True when the pair {a, b} is checked.
    pub fn has_pair(&self, a: impl GeometryKey, b: impl GeometryKey) -> Result<bool> {
        let key = self.pair_key(a, b)?;
        Ok(self.pairs.contains(&key))
    }

    /// Adds the pair {a, b} (by index or name). Returns `false` if it was
    /// already checked. A geometry paired with itself is an `Err`. O(P).
    pub fn add_pair(&mut self, a: impl GeometryKey, b: impl GeometryKey) -> Result<bool> {
        let key = self.pair_key(a, b)?;
        if self.pairs.contains(&key) {
            return Ok(false);
        }
        self.pairs.push(key);
        self.resize_report();
        Ok(true)
    }

    /// Stops checking the pair {a, b}. Returns `false` if it was not checked. O(P).
    pub fn remove_pair(&mut self, a: impl GeometryKey, b: impl GeometryKey) -> Result<bool> {
        let key = self.pair_key(a, b)?;
        match self.pairs.iter().position(|p| *p == key) {
            Some(k) => {
                self.pairs.remove(k);
                self.resize_report();
                Ok(true)
            }
            None => Ok(false),
        }
    }

    /// Replaces the pair set by `pairs` (by index or name; duplicates are
    /// kept once).
    pub fn with_pairs<A: GeometryKey, B: GeometryKey>(
        mut self,
        pairs: impl IntoIterator<Item = (A, B)>,
    ) -> Result<Self> {
        let mut keys = Vec::new();
        for (a, b) in pairs {
            let key = self.pair_key(a, b)?;
            if !keys.contains(&key) {
                keys.push(key);
            }
        }
        self.pairs = keys;
        self.resize_report();
        Ok(self)
    }

    fn pair_key(&self, a: impl GeometryKey, b: impl GeometryKey) -> Result<(usize, usize)> {
        let (a, b) = (a.resolve(self)?, b.resolve(self)?);
        if a == b {
            return Err(KinematicsError::Input(InputError::InvalidParameter {
                what: format!("pair of geometry `{}` with itself", self.geometries[a].name),
                reason: "a geometry cannot collide with itself".into(),
            }));
        }
        Ok((a.min(b), a.max(b)))
    }

    /// The geometry index and the other collider of report entry `k` (self pairs first, then
    /// geometry–object pairs, object-major).
    pub(crate) fn entry_colliders(&self, k: usize) -> (usize, ColliderId) {
        match self.pairs.get(k) {
            Some(&(a, b)) => (a, ColliderId::Geometry(b)),
            None => {
                let r = k - self.pairs.len();
                let g = self.geometries.len();
                (r % g, ColliderId::Object(r / g))
            }
        }
    }

    /// Number of report entries: P self pairs + G · O object pairs.
    pub(crate) fn entry_count(&self) -> usize {
        self.pairs.len() + self.geometries.len() * self.objects.len()
    }

    /// Resizes the internal report after the pairs or objects changed.
    pub(crate) fn resize_report(&mut self) {
        let mut report = std::mem::take(&mut self.report);
        self.prepare_report(&mut report);
        self.report = report;
    }
}
