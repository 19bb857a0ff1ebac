//! `dexhand demo [--out-dir out]`: a tour of the built-in `seed_hand`:
//! its joints, fingertip poses and dexterity at three postures, a workspace
//! summary and plot, and a collision report at a clear and a colliding posture.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_kinematics::{builtin, forward_kinematics, Data, IkOptions, IkSolver, IkTarget, Model};
use nalgebra::Vector3;

use crate::commands::collide::{check_collisions, write_summary, Scene};
use crate::commands::fk::{fk_report, write_pose_table};
use crate::commands::info::{total_mass, write_joints};
use crate::commands::workspace::{palm_outline, sample_clouds, write_workspace_summary};
use crate::error::{CliError, CliResult};
use crate::plot::plot_workspace;

/// Arguments of `dexhand demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Directory for the figures (created if missing).
    #[arg(long, default_value = "out")]
    pub out_dir: PathBuf,
    /// Workspace samples per finger.
    #[arg(long, default_value_t = 3000)]
    pub samples: usize,
    /// Seed of the workspace samples.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// A posture of a seed-style hand: per finger, its first coordinate
/// (abduction) and the others (flexion) in degrees, clamped into the limits.
fn posture(model: &Model, angles: impl Fn(&str, usize) -> f64) -> Vec<f64> {
    let mut q = model.neutral().as_slice().to_vec();
    for finger in model.fingers() {
        for (k, &c) in finger.coordinates.iter().enumerate() {
            let limits = model.coordinates()[c].limits;
            q[c] = limits.clamp(angles(&finger.name, k).to_radians());
        }
    }
    q
}

/// Rounds of the pinch search.
const PINCH_ROUNDS: usize = 20;

/// The result of [`pinch`].
struct Pinch {
    q: Vec<f64>,
    rounds: usize,
    iterations: usize,
    gap: f64,
}

/// A pinch: starting from the half-closed posture `start`, repeatedly
/// moves the thumb and index fingertips by damped-least-squares IK onto the
/// midpoint m = (p_thumb + p_index)/2 of their current positions, keeping
/// the best posture, until the tip gap ‖p_thumb − p_index‖ stops shrinking
/// (the other fingers keep their posture). On seed_hand the tips cannot
/// meet, so the pinch is the closest the hand gets from there.
fn pinch(model: &Model, start: &[f64]) -> CliResult<Pinch> {
    let tip = |name: &str| {
        model
            .fingers()
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.tip_frame)
            .ok_or_else(|| CliError::argument("demo", format!("model has no `{name}` finger")))
    };
    let (thumb, index) = (tip("thumb")?, tip("index")?);
    let mut solver = IkSolver::new(model, 2);
    let mut data = Data::new(model);
    let gap_at = |data: &mut Data, q: &[f64]| -> CliResult<(f64, Vector3<f64>)> {
        forward_kinematics(model, data, q)?;
        let a = data.frame_poses[thumb].translation.vector;
        let b = data.frame_poses[index].translation.vector;
        Ok(((a - b).norm(), 0.5 * (a + b)))
    };
    let mut best = Pinch {
        q: start.to_vec(),
        rounds: 0,
        iterations: 0,
        gap: gap_at(&mut data, start)?.0,
    };
    let mut q = start.to_vec();
    for round in 1..=PINCH_ROUNDS {
        let (_, middle) = gap_at(&mut data, &q)?;
        let targets = [
            IkTarget::position(thumb, middle),
            IkTarget::position(index, middle),
        ];
        let report = solver.solve(model, &mut data, &targets, &mut q, &IkOptions::default())?;
        best.iterations += report.iterations;
        let (gap, _) = gap_at(&mut data, &q)?;
        if gap >= best.gap - 1e-6 {
            break;
        }
        best = Pinch {
            q: q.clone(),
            rounds: round,
            iterations: best.iterations,
            gap,
        };
    }
    Ok(best)
}

/// The pair of seed_hand in contact at every posture: the thumb's second
/// joint sits exactly one link radius (7 mm) above the palm's face.
const PERMANENT_CONTACT: (&str, &str) = ("palm", "thumb_j2_link");

fn section(out: &mut dyn Write, title: &str) -> CliResult<()> {
    writeln!(out)?;
    writeln!(out, "== {title}")?;
    Ok(())
}

/// Runs the tour and writes `<out-dir>/seed_hand_workspace.png`.
pub fn run(args: &DemoArgs, out: &mut dyn Write) -> CliResult<()> {
    if args.samples == 0 {
        return Err(CliError::argument("--samples", "must be at least 1"));
    }
    let model = builtin::seed_hand()?;
    writeln!(
        out,
        "dexhand demo: {} ({} joints, {} coordinates, {} fingers, {:.3} kg)",
        model.name,
        model.nj(),
        model.nq(),
        model.fingers().len(),
        total_mass(&model)
    )?;
    section(out, "joints")?;
    write_joints(&model, out)?;

    let open = posture(&model, |_, _| 0.0);
    let half = posture(&model, |_, k| if k == 0 { 0.0 } else { 45.0 });
    let pinch = pinch(&model, &half)?;
    let postures = [
        ("open", open),
        ("half-closed", half),
        ("pinch", pinch.q.clone()),
    ];
    for (name, q) in &postures {
        section(out, &format!("fingertip poses, {name} posture"))?;
        if *name == "pinch" {
            writeln!(
                out,
                "  thumb and index tips driven together by IK ({} rounds, {} iterations): tip gap {:.2} mm",
                pinch.rounds,
                pinch.iterations,
                1e3 * pinch.gap
            )?;
        }
        write_pose_table(&fk_report(&model, q, false)?.fingertips, out)?;
    }

    section(out, "workspace")?;
    let clouds = sample_clouds(&model, args.samples, args.seed)?;
    write_workspace_summary(&clouds, out)?;
    std::fs::create_dir_all(&args.out_dir).map_err(|e| CliError::Write {
        what: "output directory".into(),
        path: args.out_dir.display().to_string(),
        message: e.to_string(),
    })?;
    let png = args.out_dir.join("seed_hand_workspace.png");
    plot_workspace(
        &png,
        &format!(
            "{}: fingertip workspaces ({} samples per finger)",
            model.name, args.samples
        ),
        &clouds,
        palm_outline(&model).as_ref(),
    )?;

    section(out, "collisions")?;
    writeln!(
        out,
        "(pair {} – {} is in contact at every posture: the thumb's second joint sits one link radius above the palm face; it is not checked)",
        PERMANENT_CONTACT.0, PERMANENT_CONTACT.1
    )?;
    let scene = Scene {
        tolerance_mm: 0.5,
        objects: Vec::new(),
        ignored: vec![(PERMANENT_CONTACT.0.into(), PERMANENT_CONTACT.1.into())],
    };
    let spread = posture(&model, |finger, k| match (finger, k) {
        ("index", 0) => 15.0,
        ("ring", 0) => -15.0,
        ("little", 0) => -20.0,
        _ => 0.0,
    });
    let crossed = posture(&model, |finger, k| match (finger, k) {
        ("index", 0) => -20.0,
        ("middle", 0) => 20.0,
        _ => 0.0,
    });
    for (name, q) in [
        ("fingers spread", &spread),
        ("index and middle crossed", &crossed),
    ] {
        writeln!(out, "-- {name}:")?;
        write_summary(&check_collisions(&model, q, &scene, 3)?, out)?;
    }
    writeln!(out)?;
    writeln!(out, "wrote {}", png.display())?;
    Ok(())
}
