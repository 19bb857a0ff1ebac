//! Objects in the scene (a held ball, a table, a plate): static shapes with a
//! world pose, checked against every model geometry.

use super::collision_model::CollisionModel;
use super::collision_object::CollisionObject;
use super::convex_shape::PreparedShape;
use super::distance::check_pose;
use crate::error::{KinematicsError, Result};
use crate::geometry::Shape;
use crate::Pose;
use hand_check::InputError;

impl CollisionModel {
    /// Adds an object (box = `Shape::Cuboid`, sphere, cylinder, capsule or
    /// convex mesh = `Shape::ConvexHull`, whose hull is computed here) at world
    /// pose `pose`. Every geometry of the model is then checked against it.
    /// Returns its index, used in [`super::ColliderId::Object`]. Duplicate
    /// names, degenerate shapes and non-finite poses are an `Err`.
    pub fn add_object(
        &mut self,
        name: impl Into<String>,
        shape: Shape,
        pose: Pose,
    ) -> Result<usize> {
        let name = name.into();
        if self.objects.iter().any(|o| o.name == name) {
            return Err(KinematicsError::DuplicateName {
                kind: "collision object",
                name,
            });
        }
        check_pose(|| format!("pose of object `{name}`"), &pose)?;
        let shape = PreparedShape::new(&name, &shape)?;
        self.objects.push(CollisionObject { name, pose, shape });
        self.resize_report();
        Ok(self.objects.len() - 1)
    }

    /// Moves object `name` to world pose `pose`. O(1), no allocation.
    pub fn set_object_pose(&mut self, name: &str, pose: Pose) -> Result<()> {
        let k = self.object_index(name)?;
        check_pose(|| format!("pose of object `{name}`"), &pose)?;
        self.objects[k].pose = pose;
        Ok(())
    }

    /// Removes object `name`; the objects after it move down one index.
    pub fn remove_object(&mut self, name: &str) -> Result<()> {
        let k = self.object_index(name)?;
        self.objects.remove(k);
        self.resize_report();
        Ok(())
    }

    /// Index of object `name`.
    pub fn object_index(&self, name: &str) -> Result<usize> {
        self.objects
            .iter()
            .position(|o| o.name == name)
            .ok_or_else(|| {
                KinematicsError::Input(InputError::InvalidParameter {
                    what: format!("collision object `{name}`"),
                    reason: "no object of that name was added".into(),
                })
            })
    }

    /// Number of objects.
    pub fn object_count(&self) -> usize {
        self.objects.len()
    }

    /// World pose of object `name`.
    pub fn object_pose(&self, name: &str) -> Result<Pose> {
        Ok(self.objects[self.object_index(name)?].pose)
    }
}
