//! One file per `dexhand` subcommand, plus the argument parsing they share.

pub mod collide;
pub mod control;
pub mod demo;
pub mod dynamics_output;
pub mod embedded_three;
pub mod emg_force;
pub mod eval;
pub mod fk;
pub mod fmu;
pub mod fmu_choices;
pub mod fmu_library;
pub mod grasp;
pub mod grasp_bench;
pub mod grasp_plan;
pub mod grasp_quality;
pub mod info;
pub mod integrator_choice;
pub mod scene_objects;
pub mod simulate;
pub mod view;
pub mod view_grasp;
pub mod workspace;

use std::path::Path;

use clap::Args;
use hand_kinematics::{builtin, JointKind, Model, UrdfOptions};
use nalgebra::Vector3;

use crate::error::{CliError, CliResult};

/// Loads MODEL: a built-in name, a D-H hand file (`.toml`/`.json`) or a
/// `.urdf`. The URDF loader's warnings (meshes left out, inertias no rigid
/// body has) are reported on standard error, one `warning:` line each.
pub fn load_model(name: &str) -> CliResult<Model> {
    load_model_with(name, &ModelOptions::default())
}

/// How the commands that take a MODEL load it: fingertip overrides,
/// strict meshes and strict inertias (flattened into their arguments).
#[derive(Debug, Clone, Default, Args)]
pub struct ModelOptions {
    /// Put the tip of finger FINGER (its name or its tip frame's name) at
    /// frame or link FRAME (repeatable), overriding the URDF rule.
    #[arg(long = "tip", value_name = "FINGER=FRAME")]
    pub tips: Vec<String>,
    /// Fail on a collision mesh that cannot be used, and (grasp,
    /// grasp-bench) on a `mesh:` object that is not a closed, consistently
    /// wound surface, instead of warning.
    #[arg(long)]
    pub strict_meshes: bool,
    /// Fail on a URDF link inertia that breaks the triangle inequality of
    /// its principal moments (no rigid body has it), instead of warning.
    #[arg(long)]
    pub strict_inertias: bool,
}

/// Loads MODEL as [`load_model`] does, then applies `--tip FINGER=FRAME`
/// with [`Model::set_fingertip`] (zero offset: the tip is FRAME itself).
pub fn load_model_with(name: &str, options: &ModelOptions) -> CliResult<Model> {
    let tips = options
        .tips
        .iter()
        .map(|tip| {
            tip.split_once('=')
                .map(|(f, t)| (f.trim(), t.trim()))
                .filter(|(f, t)| !f.is_empty() && !t.is_empty())
                .ok_or_else(|| CliError::argument("--tip", format!("`{tip}` is not FINGER=FRAME")))
        })
        .collect::<CliResult<Vec<_>>>()?;
    let mut urdf = UrdfOptions::default();
    urdf.strict_meshes = options.strict_meshes;
    urdf.strict_inertias = options.strict_inertias;
    let load = builtin::load_with(name, &urdf)?;
    for warning in &load.warnings {
        eprintln!("warning: {warning}");
    }
    let mut model = load.model;
    for (finger, frame) in tips {
        model
            .set_fingertip(finger, frame, Vector3::zeros())
            .map_err(|e| CliError::argument("--tip", e.to_string()))?;
    }
    Ok(model)
}

/// The posture a command works at: `--q` (neutral when absent) and `--deg`.
#[derive(Debug, Clone, Default, Args)]
pub struct PostureArgs {
    /// Posture: nq comma-separated values (rad / m), neutral posture if absent.
    #[arg(long, allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Read revolute coordinates of --q in degrees.
    #[arg(long)]
    pub deg: bool,
}

impl PostureArgs {
    /// The posture of `model` these arguments give ([`parse_configuration`]).
    pub fn posture(&self, model: &Model) -> CliResult<Vec<f64>> {
        parse_configuration(model, self.q.as_deref(), self.deg)
    }
}

/// Parses a comma-separated list of numbers given to `argument`
/// (`"0.1, -0.2,0"` → `[0.1, −0.2, 0]`); `nan`/`inf` parse and are rejected
/// later by the model's finiteness check.
pub fn parse_list(argument: &str, text: &str) -> CliResult<Vec<f64>> {
    let text = text.trim();
    if text.is_empty() {
        return Ok(Vec::new());
    }
    text.split(',')
        .enumerate()
        .map(|(i, entry)| {
            entry.trim().parse::<f64>().map_err(|_| {
                CliError::argument(
                    argument,
                    format!("entry {i} `{}` is not a number", entry.trim()),
                )
            })
        })
        .collect()
}

/// Parses `name=value,…` of argument `argument` into a value per
/// coordinate of `model` (zero elsewhere), naming an unknown coordinate, a
/// repeated one or a bad value.
pub fn parse_coordinate_values(model: &Model, argument: &str, text: &str) -> CliResult<Vec<f64>> {
    let mut tau = vec![0.0; model.nq()];
    let mut seen = vec![false; model.nq()];
    for entry in text.split(',').map(str::trim).filter(|e| !e.is_empty()) {
        let Some((name, value)) = entry.split_once('=') else {
            return Err(CliError::argument(
                argument,
                format!("entry `{entry}` is not `coordinate=value`"),
            ));
        };
        let name = name.trim();
        let Some(index) = model.coordinates().iter().position(|c| c.name == name) else {
            let names: Vec<&str> = model
                .coordinates()
                .iter()
                .map(|c| c.name.as_str())
                .collect();
            return Err(CliError::argument(
                argument,
                format!("unknown coordinate `{name}` (known: {})", names.join(", ")),
            ));
        };
        let value: f64 = value.trim().parse().map_err(|_| {
            CliError::argument(
                argument,
                format!("value `{}` of `{name}` is not a number", value.trim()),
            )
        })?;
        if !value.is_finite() {
            return Err(CliError::argument(
                argument,
                format!("value of `{name}` is {value}, not finite"),
            ));
        }
        if seen[index] {
            return Err(CliError::argument(
                argument,
                format!("coordinate `{name}` given twice"),
            ));
        }
        seen[index] = true;
        tau[index] = value;
    }
    Ok(tau)
}

/// The posture q from `--q` (neutral posture when absent). With `degrees`,
/// revolute coordinates are given in degrees, q = π/180 · value; prismatic
/// ones stay in metres. The result has length nq and is finite.
pub fn parse_configuration(model: &Model, q: Option<&str>, degrees: bool) -> CliResult<Vec<f64>> {
    let Some(text) = q else {
        return Ok(model.neutral().as_slice().to_vec());
    };
    let mut q = parse_list("--q", text)?;
    model.check_configuration("--q", &q)?;
    if degrees {
        for (value, coordinate) in q.iter_mut().zip(model.coordinates()) {
            if model.joints()[coordinate.joint].kind == JointKind::Revolute {
                *value = value.to_radians();
            }
        }
    }
    Ok(q)
}

/// Reads a whole text file, naming it in the error.
pub fn read_text(what: &str, path: &Path) -> CliResult<String> {
    std::fs::read_to_string(path).map_err(|e| CliError::Read {
        what: what.to_string(),
        path: path.display().to_string(),
        source: e.into(),
    })
}

/// Writes a whole text file, naming it in the error.
pub fn write_text(what: &str, path: &Path, text: &str) -> CliResult<()> {
    std::fs::write(path, text).map_err(|e| CliError::Write {
        what: what.to_string(),
        path: path.display().to_string(),
        source: e.into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_parse_with_spaces_and_name_the_bad_entry() {
        assert_eq!(
            parse_list("--q", " 1, -2.5,3e-1 ").unwrap(),
            vec![1.0, -2.5, 0.3]
        );
        assert!(parse_list("--q", "").unwrap().is_empty());
        let e = parse_list("--q", "1,,2").unwrap_err().to_string();
        assert!(e.contains("--q") && e.contains("entry 1"), "{e}");
    }

    #[test]
    fn degrees_convert_revolute_coordinates_only_after_the_checks() {
        let model = builtin::seed_finger().unwrap();
        let q = parse_configuration(&model, Some("0,90,45,180"), true).unwrap();
        let expected = [
            0.0,
            90f64.to_radians(),
            45f64.to_radians(),
            180f64.to_radians(),
        ];
        for (a, b) in q.iter().zip(expected) {
            assert!((a - b).abs() < 1e-15);
        }
        assert_eq!(
            parse_configuration(&model, None, false).unwrap(),
            model.neutral().as_slice()
        );
        assert!(parse_configuration(&model, Some("0,0,0"), true).is_err());
    }
}
