//! URDF loading (filled in by the URDF work).

use std::path::Path;

use crate::error::{KinematicsError, Result};
use crate::model::Model;

impl Model {
    /// Loads a model from a URDF file.
    pub fn from_urdf_file(path: &Path) -> Result<Model> {
        Err(KinematicsError::Unsupported(format!(
            "URDF loading of {} is not available yet",
            path.display()
        )))
    }
}
