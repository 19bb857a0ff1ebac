//! `dexhand grasp MODEL --object SPEC`: one trial of the grasp protocol of
//! [`hand_sim::grasp`] (close with a hand-control law, hold under gravity,
//! push the object by 10 m N along ±x, ±y, ±z), with a summary on standard
//! output, or the outcome as JSON (held, displacement, rotation, contact
//! status and per-finger forces over time); `--png` plots contact status
//! and forces over time, `--out` writes the trajectory at every step (joint
//! states, object poses, contacts) for the viewer; `--plan` starts from the
//! best plan of [`hand_sim::plan`] instead of the default placement;
//! `--protocol pick` runs the pick protocol of [`hand_sim::pick`] instead.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_sim::grasp::{
    run_grasp_trial, GraspConfig, GraspController, GraspOutcome, GraspPlacement,
};
use hand_sim::mesh_object::MeshOptions;
use hand_sim::pick::{plan_pick, run_pick, PickProtocol};
use hand_sim::plan::{planned_placement, PlanOptions};
use hand_sim::SimObject;

use crate::commands::{load_model_with, write_text};
use crate::error::{CliError, CliResult};

/// The closing law and the phases of the protocol (shared by `dexhand
/// grasp` and `dexhand grasp-bench`).
#[derive(Debug, Args)]
pub struct ProtocolArgs {
    /// The closing law: pd (joint PD + gravity compensation),
    /// current-feedback (paper 003: a DC motor per finger, contact from the
    /// current jump, squeeze to --target-force) or hybrid (paper 000: the PD
    /// posture plus Jᵀ F_d, each fingertip pushing with --target-force
    /// towards the object).
    #[arg(long, default_value = "pd")]
    pub controller: String,
    /// Squeeze force per finger under `--controller current-feedback`, and
    /// each fingertip's push towards the object under `hybrid` (N).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub target_force: f64,
    /// Close phase (s); default 0.5 for pd, 1.5 for current-feedback (its
    /// motors close at their no-load speed).
    #[arg(long, allow_hyphen_values = true)]
    pub close_duration: Option<f64>,
    /// Duration of each of the six pushes (s).
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    pub duration: f64,
    /// The protocol: palm-up (the object starts in the upturned palm) or
    /// pick (the object on a table, the planned approach, close, a 10 cm
    /// lift in 1 s and a 1 s hold before the pushes; always planned).
    #[arg(long, value_enum, default_value = "palm-up")]
    pub protocol: Protocol,
}

/// The grasp protocols.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Protocol {
    /// The object dropped into the upturned palm ([`hand_sim::grasp`]).
    PalmUp,
    /// The object picked from a table ([`hand_sim::pick`]).
    Pick,
}

impl ProtocolArgs {
    /// The protocol's configuration with these choices, the rest default.
    pub fn config(&self) -> CliResult<GraspConfig> {
        let controller: GraspController = self.controller.parse()?;
        let mut config = GraspConfig::default();
        config.controller = controller;
        config.target_force = self.target_force;
        config.close_duration = self
            .close_duration
            .unwrap_or_else(|| controller.close_duration());
        config.push_duration = self.duration;
        Ok(config)
    }
}

/// Arguments of `dexhand grasp`.
#[derive(Debug, Args)]
pub struct GraspArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// Fingertip overrides and mesh strictness.
    #[command(flatten)]
    pub model_options: crate::commands::ModelOptions,
    /// The object: SHAPE:key=value,… (`cylinder:r=20mm,h=60mm,m=50g`) or a
    /// built-in name (plastic-cylinder, rubber-ball, metal-tool,
    /// fragile-box, irregular-object, card, cup), or an OBJ or STL mesh
    /// (`mesh:cube.obj,m=100g,mu=0.5`, metres; `density=` instead of `m`;
    /// `scale=0.001` for millimetres); a mesh that is not closed is repaired
    /// or replaced by its convex hull with a `warning:` (refused with
    /// --strict-meshes).
    #[arg(long)]
    pub object: String,
    /// The closing law and the protocol's phases.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
    /// Time step (s).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub dt: f64,
    /// PD stiffness K_p (N·m/rad), halved with K_d until stable for the hand.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub kp: f64,
    /// PD damping K_d (N·m·s/rad).
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub kd: f64,
    /// Start from the best grasp of `dexhand grasp-plan` (palm at the
    /// planned pose relative to the object, fingers just open of the planned
    /// posture) instead of the object dropped into the palm's hollow.
    #[arg(long)]
    pub plan: bool,
    /// Print the outcome as JSON (samples every 10 ms) instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// Plot contact status and finger forces over time to this PNG.
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Write the outcome with a sample every --record-every steps (for
    /// `dexhand view --grasp`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Steps between the samples of --out (1: every step).
    #[arg(long, default_value_t = 1, requires = "out")]
    pub record_every: usize,
}

/// Runs `dexhand grasp`.
pub fn run(args: &GraspArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = load_model_with(&args.model, &args.model_options)?;
    let object = load_object(&args.object, &args.model_options)?;
    let mut config = args.protocol.config()?;
    config.stiffness = args.kp;
    config.damping = args.kd;
    config.dt = args.dt;
    if args.out.is_some() {
        config.record_every = args.record_every;
    }
    let outcome = if args.protocol.protocol == Protocol::Pick {
        let protocol = PickProtocol::default();
        let pick = plan_pick(&model, &object, &PlanOptions::default(), &protocol, &config)?;
        if !args.json {
            writeln!(out, "{}", pick.plan)?;
        }
        run_pick(&model, &object, &pick, &config, &protocol)?
    } else {
        let placement = if args.plan {
            let (placement, plan) = planned_placement(&model, &object, &PlanOptions::default())?;
            if !args.json {
                writeln!(out, "{plan}")?;
            }
            placement
        } else {
            GraspPlacement::new(&model, &object)?
        };
        run_grasp_trial(&model, &object, &placement, &config)?
    };
    if let Some(path) = &args.out {
        write_text("grasp trajectory", path, &to_json(&outcome)?)?;
    }
    if let Some(path) = &args.png {
        draw_png!(path, hand_plot::plot_grasp, &outcome)?;
    }
    if args.json {
        // About one sample per default recording interval, and the last one.
        let every = GraspConfig::default().record_every / config.record_every.max(1);
        crate::output::print_json(out, &outcome.thinned(every))?;
    } else {
        write!(out, "{outcome}")?;
    }
    Ok(())
}

/// The object of `spec`, a mesh read strictly under `--strict-meshes`; its
/// loading's warnings on standard error, one `warning:` line each.
pub fn load_object(spec: &str, options: &crate::commands::ModelOptions) -> CliResult<SimObject> {
    let mesh = MeshOptions::with_strict_meshes(options.strict_meshes);
    let object = SimObject::from_spec_with(spec, &mesh)?;
    for warning in object.warnings() {
        eprintln!("warning: {warning}");
    }
    Ok(object)
}

fn to_json(outcome: &GraspOutcome) -> CliResult<String> {
    serde_json::to_string(outcome).map_err(|e| CliError::Write {
        what: "grasp JSON".into(),
        path: "-".into(),
        source: e.into(),
    })
}
