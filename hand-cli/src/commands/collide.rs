//! `dexhand collide MODEL --q …`: self-collision and object report.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use hand_kinematics::{check_collisions, CollisionScene, CollisionSummary, InputError};
use hand_kinematics::{KinematicsError, Model};

use crate::commands::scene_objects::parse_objects;
use crate::commands::view::{write_page, PageArgs};
use crate::commands::{load_model_with, PostureArgs};
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand collide`.
#[derive(Debug, Args)]
pub struct CollideArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// Fingertip overrides and mesh strictness.
    #[command(flatten)]
    pub model_options: crate::commands::ModelOptions,
    /// The posture (--q, --deg).
    #[command(flatten)]
    pub posture: PostureArgs,
    /// Collision tolerance ε in mm: a pair collides when its distance d < ε.
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    pub tolerance_mm: f64,
    /// An obstacle: an object as `grasp --object` takes it, with its centre
    /// `px`, `py`, `pz` (e.g. `sphere:r=5mm,px=10mm,py=0,pz=80mm`); the
    /// older `sphere:x,y,z,r` / `box:x,y,z,hx,hy,hz` in mm is deprecated;
    /// may be repeated.
    #[arg(long = "object", allow_hyphen_values = true)]
    pub objects: Vec<String>,
    /// A geometry pair not to check, `NAME_A,NAME_B` (e.g. two shapes in
    /// permanent contact at a joint); may be repeated.
    #[arg(long = "ignore-pair")]
    pub ignore_pairs: Vec<String>,
    /// How many of the closest pairs to list.
    #[arg(long, default_value_t = 10)]
    pub top: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also write a 3D view of the posture, the objects and the --top
    /// closest pairs with their witness points to this HTML file.
    #[arg(long)]
    pub view: Option<PathBuf>,
    /// Where the view's three.js comes from.
    #[command(flatten)]
    pub page: PageArgs,
}

/// Parses `--ignore-pair NAME_A,NAME_B`.
pub fn parse_pair(spec: &str) -> CliResult<(String, String)> {
    match spec.split_once(',') {
        Some((a, b)) if !a.trim().is_empty() && !b.trim().is_empty() => {
            Ok((a.trim().to_string(), b.trim().to_string()))
        }
        _ => Err(CliError::argument(
            &format!("--ignore-pair `{spec}`"),
            "expected two geometry names separated by a comma",
        )),
    }
}

/// Runs the check and prints the report.
pub fn run(args: &CollideArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = load_model_with(&args.model, &args.model_options)?;
    let q = args.posture.posture(&model)?;
    if !(args.tolerance_mm.is_finite() && args.tolerance_mm >= 0.0) {
        return Err(CliError::argument(
            "--tolerance-mm",
            format!("must be finite and ≥ 0, got {}", args.tolerance_mm),
        ));
    }
    let objects = parse_objects(&args.objects)?;
    let ignored = args
        .ignore_pairs
        .iter()
        .map(|s| parse_pair(s))
        .collect::<CliResult<Vec<_>>>()?;
    let scene = CollisionScene {
        tolerance_mm: args.tolerance_mm,
        objects,
        ignored,
    };
    let summary = check_collisions(&model, &q, &scene, args.top).map_err(ignored_pair_argument)?;
    if let Some(path) = &args.view {
        write_view(&model, &scene, &summary, &args.page, path)?;
    }
    if args.json {
        crate::output::print_json(out, &summary)?;
    } else {
        write!(out, "{summary}")?;
    }
    Ok(())
}

/// An ignored pair that is not checked as the `--ignore-pair` argument's
/// error; any other error as it is.
fn ignored_pair_argument(e: KinematicsError) -> CliError {
    match e {
        KinematicsError::Input(InputError::InvalidParameter { what, reason })
            if what.starts_with("ignored pair") =>
        {
            CliError::argument(&what.replacen("ignored pair", "--ignore-pair", 1), reason)
        }
        other => other.into(),
    }
}

/// The 3D view of a collision report: the posture, the objects coloured by
/// contact and the closest pairs' witness points.
fn write_view(
    model: &Model,
    scene: &CollisionScene,
    summary: &CollisionSummary,
    page: &PageArgs,
    path: &Path,
) -> CliResult<()> {
    let mut view = hand_view::Scene::new(model)?;
    view.set_posture(model, &summary.q)?;
    view.add_objects(model, &scene.objects, 1e-3 * scene.tolerance_mm)?;
    view.add_witness_pairs(summary.closest.iter().map(Into::into).collect())?;
    write_page(&view, page, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ignored_pairs_need_two_names() {
        assert_eq!(
            parse_pair("palm, thumb_j2_link").unwrap(),
            ("palm".to_string(), "thumb_j2_link".to_string())
        );
        assert!(parse_pair("palm").is_err());
        assert!(parse_pair("palm,").is_err());
    }
}
