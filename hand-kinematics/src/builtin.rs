//! The built-in hands, written from the source papers (`hand-kinematics/models/*.toml`).

use std::path::Path;

use crate::error::{KinematicsError, Result};
use crate::hand_file::HandFile;
use crate::model::Model;
#[cfg(feature = "urdf")]
use crate::urdf::{UrdfLoad, UrdfOptions};

/// Built-in model names and their hand files (embedded at compile time).
pub const BUILTIN_MODELS: &[(&str, &str)] = &[
    ("seed_finger", include_str!("../models/seed_finger.toml")),
    (
        "seed_finger_coupled",
        include_str!("../models/seed_finger_coupled.toml"),
    ),
    ("seed_hand", include_str!("../models/seed_hand.toml")),
    (
        "biomimetic_hand",
        include_str!("../models/biomimetic_hand.toml"),
    ),
    ("modular_hand", include_str!("../models/modular_hand.toml")),
];

/// The hand file of a built-in model.
pub fn hand_file(name: &str) -> Result<HandFile> {
    let (_, text) = BUILTIN_MODELS
        .iter()
        .find(|(n, _)| *n == name)
        .ok_or_else(|| unknown(name))?;
    HandFile::from_toml_str(text, &format!("built-in model `{name}`"))
}

/// A built-in model by name.
pub fn by_name(name: &str) -> Result<Model> {
    hand_file(name)?.to_model()
}

/// The D-H finger of papers/001: 4 revolute joints, 10/30/25/5 mm.
pub fn seed_finger() -> Result<Model> {
    by_name("seed_finger")
}

/// The seed finger with the coupling θ4 = (2/3)·θ3 (3 coordinates, 4 joints).
pub fn seed_finger_coupled() -> Result<Model> {
    by_name("seed_finger_coupled")
}

/// Five seed fingers on a palm: 20 joints.
pub fn seed_hand() -> Result<Model> {
    by_name("seed_hand")
}

/// The bionic hand of papers/002: 16 joints, 6 coordinates.
pub fn biomimetic_hand() -> Result<Model> {
    by_name("biomimetic_hand")
}

/// The modular 11-DOF hand of papers/003.
pub fn modular_hand() -> Result<Model> {
    by_name("modular_hand")
}

/// Loads a model from a built-in name or from a `.toml` / `.json` D-H hand
/// file or a `.urdf` file.
pub fn load(name_or_path: &str) -> Result<Model> {
    if BUILTIN_MODELS.iter().any(|(n, _)| *n == name_or_path) {
        return by_name(name_or_path);
    }
    let path = Path::new(name_or_path);
    match path.extension().and_then(|e| e.to_str()) {
        Some("toml") | Some("json") => HandFile::from_path(path)?.to_model(),
        #[cfg(feature = "urdf")]
        Some("urdf") => Model::from_urdf_file(path),
        _ => Err(unknown(name_or_path)),
    }
}

/// [`load`] with URDF options, returning the loader's warnings (meshes left
/// out; always empty for built-in names and hand files).
#[cfg(feature = "urdf")]
pub fn load_with(name_or_path: &str, options: &UrdfOptions) -> Result<UrdfLoad> {
    let path = Path::new(name_or_path);
    if !BUILTIN_MODELS.iter().any(|(n, _)| *n == name_or_path)
        && path.extension().and_then(|e| e.to_str()) == Some("urdf")
    {
        return Model::from_urdf_file_with(path, options);
    }
    Ok(UrdfLoad {
        model: load(name_or_path)?,
        warnings: Vec::new(),
    })
}

fn unknown(name: &str) -> KinematicsError {
    KinematicsError::UnknownModel {
        name: name.to_string(),
        builtins: BUILTIN_MODELS
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", "),
    }
}
