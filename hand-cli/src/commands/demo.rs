//! `dexhand demo [--out-dir out]`: a tour of the built-in `seed_hand`:
//! its joints; fingertip poses and dexterity at three postures (open,
//! half-closed, and an IK pinch of thumb and index); a sampled workspace
//! summary and `<out-dir>/seed_hand_workspace.png`; a collision report at
//! those postures (clear ones and one with the tips in contact) and at a
//! colliding one (index and middle crossed); then the two FMUs of the seed
//! finger and the seed hand with their PD controller
//! (`<out-dir>/seed_finger_pd.fmu`, `<out-dir>/seed_hand_pd.fmu`, FMI 2.0),
//! as `dexhand fmu build MODEL --controller pd` writes them; and
//! `<out-dir>/seed_hand_view.html`, the 3D view of the hand at the
//! half-closed posture (three.js from its CDN); last, a simulated grasp
//! (paper 003's modular hand holding its plastic cylinder through the
//! pushes, `dexhand grasp`) and its 3D view,
//! `<out-dir>/modular_hand_grasp.json` and
//! `<out-dir>/modular_hand_grasp_view.html`.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_kinematics::{
    builtin, finger_dexterity, forward_kinematics, pinch_posture, total_mass, Data, JacobianPart,
    JointTable, Model,
};

use crate::commands::fk::{fk_report, write_pose_table};
use crate::commands::fmu::{run_build, FmuBuildArgs};
use crate::commands::grasp::GraspArgs;
use crate::commands::view::{write_page, PageArgs, ViewArgs};
use crate::commands::workspace::{sample_clouds, write_workspace_summary};
use crate::commands::{grasp, view};
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Directory for the figures (created if missing).
    #[arg(long, default_value = "out")]
    pub out_dir: PathBuf,
    /// Workspace samples per finger.
    #[arg(long, default_value_t = 5000)]
    pub samples: usize,
    /// Seed of the workspace samples.
    #[arg(long, default_value_t = 0)]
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

/// Clearance between the thumb and index tip surfaces in the pinch (m).
const PINCH_CLEARANCE: f64 = 1e-3;

/// Abduction (deg) of each finger in the demo postures: the fingers fan out
/// so that neighbouring distal links, offset 5 mm sideways by the D-H d4,
/// stay apart.
fn spread(finger: &str) -> f64 {
    match finger {
        "index" => 15.0,
        "ring" => -15.0,
        "little" => -20.0,
        _ => 0.0,
    }
}

/// Per finger and posture: η = σ_min/σ_max and w = Π σᵢ (in mm³/rad³ so
/// that the numbers read well) of the finger's translational Jacobian.
fn write_dexterity_table(
    model: &Model,
    postures: &[(&str, Vec<f64>)],
    out: &mut dyn Write,
) -> CliResult<()> {
    let mut data = Data::new(model);
    write!(out, "  {:<10}", "finger")?;
    for (name, _) in postures {
        write!(out, " {:>26}", format!("{name}: η / w mm³"))?;
    }
    writeln!(out)?;
    let mut table = vec![Vec::new(); model.fingers().len()];
    for (_, q) in postures {
        forward_kinematics(model, &mut data, q)?;
        for (f, row) in table.iter_mut().enumerate() {
            row.push(finger_dexterity(
                model,
                &data,
                f,
                JacobianPart::Translational,
            )?);
        }
    }
    for (finger, row) in model.fingers().iter().zip(&table) {
        write!(out, "  {:<10}", finger.name)?;
        for d in row {
            let w_mm = d.manipulability * 1e3f64.powi(d.singular_values.len() as i32);
            write!(
                out,
                " {:>26}",
                format!("{:.3} / {:.0}", d.inverse_condition, w_mm)
            )?;
        }
        writeln!(out)?;
    }
    Ok(())
}

fn section(out: &mut dyn Write, title: &str) -> CliResult<()> {
    writeln!(out)?;
    writeln!(out, "== {title}")?;
    Ok(())
}

/// Runs the tour and writes `<out-dir>/seed_hand_workspace.png`.
pub fn run(args: &DemoArgs, out: &mut dyn Write) -> CliResult<()> {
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
    write!(out, "{}", JointTable(&model))?;

    let open = posture(
        &model,
        |finger, k| if k == 0 { spread(finger) } else { 0.0 },
    );
    let half = posture(
        &model,
        |finger, k| if k == 0 { spread(finger) } else { 45.0 },
    );
    let pinch = pinch_posture(&model, &half, ("thumb", "index"), PINCH_CLEARANCE)?;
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
                "  thumb and index tips driven by IK to {:.1} mm apart ({} rounds, {} iterations): tip gap {:.2} mm",
                1e3 * pinch.wanted,
                pinch.rounds,
                pinch.iterations,
                1e3 * pinch.gap
            )?;
            for finger in model
                .fingers()
                .iter()
                .filter(|f| f.name == "thumb" || f.name == "index")
            {
                let angles: Vec<String> = finger
                    .coordinates
                    .iter()
                    .map(|&c| format!("{:.1}", q[c].to_degrees()))
                    .collect();
                writeln!(
                    out,
                    "  {} coordinates: [{}] deg",
                    finger.name,
                    angles.join(", ")
                )?;
            }
        }
        write_pose_table(&fk_report(&model, q, false)?.fingertips, out)?;
    }

    section(
        out,
        "dexterity (translational fingertip Jacobian on the finger's coordinates)",
    )?;
    write_dexterity_table(&model, &postures, out)?;
    writeln!(
        out,
        "  (η = σ_min/σ_max, w = Π σᵢ; η = 0 where a finger's j3 = 0: its proximal and middle links are in line and the tip cannot move along them)"
    )?;

    section(out, "workspace")?;
    let clouds = sample_clouds(&model, args.samples, args.seed)?;
    write_workspace_summary(&clouds, out)?;
    std::fs::create_dir_all(&args.out_dir).map_err(|e| CliError::Write {
        what: "output directory".into(),
        path: args.out_dir.display().to_string(),
        source: e.into(),
    })?;
    let png = args.out_dir.join("seed_hand_workspace.png");
    // Without the `plot` feature the tour goes on without its picture.
    let drawn = draw_png!(
        &png,
        hand_plot::plot_workspace,
        &format!("{}: fingertip workspaces in the palm frame", model.name),
        &clouds,
        hand_plot::Outline::palm(&model).as_ref()
    );

    section(out, "collisions")?;
    let scene = hand_kinematics::CollisionScene {
        tolerance_mm: 0.5,
        objects: Vec::new(),
        ignored: Vec::new(),
    };
    let crossed = posture(&model, |finger, k| match (finger, k) {
        ("index", 0) => -20.0,
        ("middle", 0) => 20.0,
        _ => 0.0,
    });
    let checks = [
        ("open", &postures[0].1),
        ("half-closed", &postures[1].1),
        ("pinch", &postures[2].1),
        ("index and middle crossed", &crossed),
    ];
    for (name, q) in checks {
        writeln!(out, "-- {name}:")?;
        write!(
            out,
            "{}",
            hand_kinematics::check_collisions(&model, q, &scene, 3)?
        )?;
    }

    section(
        out,
        "FMUs (FMI 2.0 co-simulation, PD on q_ref; see examples/fmu/)",
    )?;
    for name in ["seed_finger", "seed_hand"] {
        let fmu = args.out_dir.join(format!("{name}_pd.fmu"));
        let argv = ["build", name, "--controller", "pd", "-o", path_text(&fmu)?];
        run_build(&parse_args::<FmuBuildArgs>(&argv)?, out)?;
    }

    section(out, "3D view")?;
    let view = args.out_dir.join("seed_hand_view.html");
    let mut scene = hand_view::Scene::new(&model)?;
    scene.set_posture(&model, &postures[1].1)?;
    write_page(&scene, &PageArgs::default(), &view)?;
    writeln!(
        out,
        "wrote {} (half-closed posture; three.js from its CDN, `dexhand view --inline-js` for an offline page)",
        view.display()
    )?;

    section(
        out,
        "grasp (paper 003's modular hand and its cylinder in rapier; 0.5 s pushes)",
    )?;
    let recording = args.out_dir.join("modular_hand_grasp.json");
    let page = args.out_dir.join("modular_hand_grasp_view.html");
    let (recording, page) = (path_text(&recording)?, path_text(&page)?);
    let grasp_argv = [
        "grasp",
        "modular_hand",
        "--object",
        "plastic-cylinder",
        "--duration",
        "0.5",
        "--out",
        recording,
        "--record-every",
        "10",
    ];
    writeln!(out, "$ dexhand {}", grasp_argv.join(" "))?;
    grasp::run(&parse_args::<GraspArgs>(&grasp_argv)?, out)?;
    let view_argv = ["view", "modular_hand", "--grasp", recording, "-o", page];
    writeln!(out, "$ dexhand {}", view_argv.join(" "))?;
    view::run(&parse_args::<ViewArgs>(&view_argv)?, out)?;

    writeln!(out)?;
    match drawn {
        Ok(()) => writeln!(out, "wrote {}", png.display())?,
        Err(e) => writeln!(out, "no workspace picture: {e}")?,
    }
    Ok(())
}

/// The arguments `A` of a subcommand from its command line (`argv[0]` is
/// the subcommand's name), with the same defaults as typed by a user.
fn parse_args<A: clap::Args + clap::FromArgMatches>(argv: &[&str]) -> CliResult<A> {
    let bad = |e: clap::Error| CliError::argument(argv[0], e.to_string());
    let matches = A::augment_args(clap::Command::new("dexhand"))
        .try_get_matches_from(argv)
        .map_err(bad)?;
    A::from_arg_matches(&matches).map_err(bad)
}

/// `path` as UTF-8 text for a command line.
fn path_text(path: &std::path::Path) -> CliResult<&str> {
    path.to_str()
        .ok_or_else(|| CliError::argument("--out-dir", format!("{} is not UTF-8", path.display())))
}
