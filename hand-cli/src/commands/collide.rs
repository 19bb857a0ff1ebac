//! `dexhand collide MODEL --q …`: self-collision and object report.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use hand_kinematics::{forward_kinematics, Data, Model};
use hand_kinematics::{CollisionModel, CollisionOptions, CollisionReport, PairDistance};
use nalgebra::Point3;

use crate::commands::scene_objects::parse_objects;
use crate::commands::view::{write_page, PageArgs};
use crate::commands::{load_model_with, PostureArgs};
use crate::error::{CliError, CliResult};
use crate::output::{CollisionSummary, PairRecord};
use hand_view::SceneObject;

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

/// What to check besides the model: tolerance, obstacles, pairs to skip.
#[derive(Debug, Clone, Default)]
pub struct Scene {
    /// Collision tolerance ε (mm).
    pub tolerance_mm: f64,
    /// Obstacles.
    pub objects: Vec<SceneObject>,
    /// Geometry pairs (by name) removed from the default pairs.
    pub ignored: Vec<(String, String)>,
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
    let scene = Scene {
        tolerance_mm: args.tolerance_mm,
        objects,
        ignored,
    };
    let summary = check_collisions(&model, &q, &scene, args.top)?;
    if let Some(path) = &args.view {
        write_view(&model, &scene, &summary, &args.page, path)?;
    }
    if args.json {
        crate::output::print_json(out, &summary)?;
    } else {
        write_summary(&summary, out)?;
    }
    Ok(())
}

/// The 3D view of a collision report: the posture, the objects coloured by
/// contact and the closest pairs' witness points.
fn write_view(
    model: &Model,
    scene: &Scene,
    summary: &CollisionSummary,
    page: &PageArgs,
    path: &Path,
) -> CliResult<()> {
    let mut view = hand_view::Scene::new(model)?;
    view.set_posture(model, &summary.q)?;
    view.add_objects(model, &scene.objects, 1e-3 * scene.tolerance_mm)?;
    let metres = |p: &[f64; 3]| p.map(|v| 1e-3 * v);
    view.add_witness_pairs(
        summary
            .closest
            .iter()
            .map(|p| hand_view::WitnessPair {
                label: format!(
                    "{} – {}",
                    side(&p.first, &p.first_finger),
                    side(&p.second, &p.second_finger)
                ),
                distance_mm: p.distance_mm,
                first: metres(&p.witness_first_mm),
                second: metres(&p.witness_second_mm),
                colliding: p.colliding,
            })
            .collect(),
    )?;
    write_page(&view, page, path)
}

fn record(collision: &CollisionModel, pair: &PairDistance) -> CliResult<PairRecord> {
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

/// Self-collision (and object) check of `model` at posture `q` with
/// tolerance ε = `scene.tolerance_mm`: the signed distance of every default
/// pair (less the ignored ones) and every geometry–object pair, the
/// colliding ones (d < ε) and the `top` closest, closest first.
pub fn check_collisions(
    model: &Model,
    q: &[f64],
    scene: &Scene,
    top: usize,
) -> CliResult<CollisionSummary> {
    let tolerance_mm = scene.tolerance_mm;
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q)?;
    let mut collision = CollisionModel::new(model)?;
    for (a, b) in &scene.ignored {
        if !collision.remove_pair(a, b)? {
            return Err(CliError::argument(
                &format!("--ignore-pair `{a},{b}`"),
                "this pair is not among the checked pairs",
            ));
        }
    }
    for o in &scene.objects {
        collision.add_object(o.name.clone(), o.shape.clone(), o.pose)?;
    }
    let options = CollisionOptions::with_tolerance(tolerance_mm * 1e-3);
    let report: CollisionReport = collision.self_collision(model, &data, &options)?.clone();
    let mut sorted: Vec<&PairDistance> = report.pairs().iter().collect();
    sorted.sort_by(|a, b| a.distance().total_cmp(&b.distance()));
    let colliding = sorted
        .iter()
        .filter(|p| p.colliding)
        .map(|p| record(&collision, p))
        .collect::<CliResult<Vec<_>>>()?;
    let closest = sorted
        .iter()
        .take(top)
        .map(|p| record(&collision, p))
        .collect::<CliResult<Vec<_>>>()?;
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

fn side(name: &str, finger: &Option<String>) -> String {
    match finger {
        Some(f) => format!("{name} ({f})"),
        None => name.to_string(),
    }
}

fn point(p: &[f64; 3]) -> String {
    format!("({:.2}, {:.2}, {:.2})", p[0], p[1], p[2])
}

/// The text report: pair counts, closest pairs, colliding pairs with witness
/// points, and a verdict line.
pub fn write_summary(s: &CollisionSummary, out: &mut dyn Write) -> CliResult<()> {
    writeln!(
        out,
        "{}: {} self pairs and {} object pairs checked, tolerance {:.2} mm",
        s.model, s.self_pairs_checked, s.object_pairs_checked, s.tolerance_mm
    )?;
    writeln!(out, "closest pairs:")?;
    for p in &s.closest {
        writeln!(
            out,
            "  {:>9.3} mm  {} – {}{}",
            p.distance_mm,
            side(&p.first, &p.first_finger),
            side(&p.second, &p.second_finger),
            if p.colliding { "  COLLIDING" } else { "" }
        )?;
    }
    if s.collision {
        writeln!(out, "colliding pairs ({}):", s.colliding.len())?;
        for p in &s.colliding {
            writeln!(
                out,
                "  {} – {}: d = {:.3} mm, witness points {} and {} mm",
                side(&p.first, &p.first_finger),
                side(&p.second, &p.second_finger),
                p.distance_mm,
                point(&p.witness_first_mm),
                point(&p.witness_second_mm)
            )?;
        }
        writeln!(
            out,
            "result: COLLISION ({} pairs closer than {:.2} mm)",
            s.colliding.len(),
            s.tolerance_mm
        )?;
    } else {
        match s.min_distance_mm {
            Some(d) => writeln!(out, "result: no collision (minimum distance {d:.3} mm)")?,
            None => writeln!(out, "result: no collision (no pair to check)")?,
        }
    }
    Ok(())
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
