//! `dexhand fk MODEL --q …`: world pose of every fingertip.

use std::io::Write;

use clap::Args;
use hand_kinematics::{forward_kinematics, Data, Model};

use crate::commands::{load_model_with, ModelOptions, PostureArgs};
use crate::error::CliResult;
use crate::output::{FkReport, PoseRecord};

/// Arguments of `dexhand fk`.
#[derive(Debug, Args)]
pub struct FkArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// Fingertip overrides and mesh strictness.
    #[command(flatten)]
    pub model_options: ModelOptions,
    /// The posture (--q, --deg).
    #[command(flatten)]
    pub posture: PostureArgs,
    /// Also print every named frame, not only the fingertips.
    #[arg(long)]
    pub all_frames: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs forward kinematics and prints the fingertip (and frame) poses.
pub fn run(args: &FkArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = load_model_with(&args.model, &args.model_options)?;
    let q = args.posture.posture(&model)?;
    let report = fk_report(&model, &q, args.all_frames)?;
    if args.json {
        crate::output::print_json(out, &report)?;
    } else {
        write_pose_table(&report.fingertips, out)?;
        if let Some(frames) = &report.frames {
            writeln!(out, "all frames:")?;
            write_pose_table(frames, out)?;
        }
    }
    Ok(())
}

/// Poses of the fingertips (and of all frames) at posture `q`.
pub fn fk_report(model: &Model, q: &[f64], all_frames: bool) -> CliResult<FkReport> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q)?;
    let fingertips = model
        .fingers()
        .iter()
        .map(|f| {
            PoseRecord::new(
                Some(&f.name),
                &model.frames()[f.tip_frame].name,
                &data.frame_poses[f.tip_frame].to_homogeneous(),
            )
        })
        .collect();
    let frames = all_frames.then(|| {
        model
            .frames()
            .iter()
            .zip(&data.frame_poses)
            .map(|(f, pose)| PoseRecord::new(None, &f.name, &pose.to_homogeneous()))
            .collect()
    });
    Ok(FkReport {
        model: model.name.clone(),
        q: q.to_vec(),
        fingertips,
        frames,
    })
}

/// A table of poses: position in mm, roll-pitch-yaw in degrees.
pub fn write_pose_table(records: &[PoseRecord], out: &mut dyn Write) -> CliResult<()> {
    writeln!(
        out,
        "  {:<10} {:<22} {:>8} {:>8} {:>8}   {:>7} {:>7} {:>7}",
        "finger", "frame", "x mm", "y mm", "z mm", "roll°", "pitch°", "yaw°"
    )?;
    for r in records {
        let p = r.position_mm;
        let a = r.rpy_deg;
        writeln!(
            out,
            "  {:<10} {:<22} {:8.2} {:8.2} {:8.2}   {:7.1} {:7.1} {:7.1}",
            r.finger.as_deref().unwrap_or("-"),
            r.frame,
            p[0],
            p[1],
            p[2],
            a[0],
            a[1],
            a[2]
        )?;
    }
    Ok(())
}
