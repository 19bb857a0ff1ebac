//! `dexhand eval MODEL --states states.json [-o out.json]`: per-state frame
//! poses, fingertip Jacobians and finger dexterity, as JSON, plus the
//! dynamics of each state (see [`crate::output::DynamicsRecord`]).
//!
//! The document is `{"fingers": [{"name", "tip_frame", "tip_estimated"}, …],
//! "states": [state, …]}` with one state object per line; each state keys its
//! `fingertip_jacobians` and `dexterity` by the tip frame's name, the frame
//! the Jacobian is taken at (the `fingers` list maps names to frames once).

use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_kinematics::{
    finger_dexterity, forward_kinematics, frame_jacobian, Data, JacobianPart, KinematicsError,
    Model,
};
use nalgebra::Matrix6xX;

use crate::commands::dynamics_output::evaluate_dynamics;
use crate::commands::{load_model_with, read_text, write_text, ModelOptions};
use crate::error::{CliError, CliResult};
use crate::output::{
    matrix_rows, pose_matrix, DexterityRecord, EvalFinger, StateInput, StateOutput,
};

/// Arguments of `dexhand eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// Fingertip overrides and mesh strictness.
    #[command(flatten)]
    pub model_options: ModelOptions,
    /// JSON file with a list of states `[{"q": [...], "qd": [...], ...}, ...]`.
    #[arg(long)]
    pub states: PathBuf,
    /// Output file (standard output if absent).
    #[arg(short = 'o', long = "out")]
    pub out: Option<PathBuf>,
}

/// Reads the states, evaluates each, writes the JSON list of results.
pub fn run(args: &EvalArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = load_model_with(&args.model, &args.model_options)?;
    let text = read_text("states file", &args.states)?;
    let states: Vec<StateInput> = serde_json::from_str(&text).map_err(|e| CliError::Parse {
        what: "states file".into(),
        path: args.states.display().to_string(),
        source: e.into(),
    })?;
    let results = evaluate_states(&model, &states)?;
    let json = eval_document(&model, &results)?;
    match &args.out {
        Some(path) => write_text("output file", path, &json),
        None => Ok(write!(out, "{json}")?),
    }
}

/// The `eval` document: the finger list (one finger per line), then the
/// states, one compact state object per line.
fn eval_document(model: &Model, results: &[StateOutput]) -> CliResult<String> {
    let fingers = model
        .fingers()
        .iter()
        .map(|f| {
            compact(&EvalFinger {
                name: f.name.clone(),
                tip_frame: model.frames()[f.tip_frame].name.clone(),
                tip_estimated: f.tip_estimated,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let states = results.iter().map(compact).collect::<Result<Vec<_>, _>>()?;
    Ok(format!(
        "{{\"fingers\": [\n{}\n],\n\"states\": [\n{}\n]}}\n",
        fingers.join(",\n"),
        states.join(",\n")
    ))
}

/// Compact one-line JSON of a value.
fn compact<T: serde::Serialize>(value: &T) -> CliResult<String> {
    Ok(serde_json::to_string(value).map_err(std::io::Error::other)?)
}

/// Evaluates every state; an error names the state index (`state 2: …`).
pub fn evaluate_states(model: &Model, states: &[StateInput]) -> CliResult<Vec<StateOutput>> {
    let mut data = Data::new(model);
    let mut jacobian = Matrix6xX::zeros(model.nq());
    let mut dynamics = hand_dynamics::DynamicsData::new(model);
    states
        .iter()
        .enumerate()
        .map(|(i, state)| {
            let item = format!("state {i}");
            for (name, v) in state.optional_vectors() {
                model
                    .check_configuration(name, v)
                    .map_err(|e| CliError::item(&item, e))?;
            }
            let mut output = evaluate_state(model, &mut data, &mut jacobian, &state.q)
                .map_err(|e| CliError::item(&item, e))?;
            output.dynamics = Some(
                evaluate_dynamics(model, &mut dynamics, state)
                    .map_err(|e| CliError::dynamics(&item, e))?,
            );
            Ok(output)
        })
        .collect()
}

/// Frames, fingertip Jacobians and dexterity at posture `q`.
pub fn evaluate_state(
    model: &Model,
    data: &mut Data,
    jacobian: &mut Matrix6xX<f64>,
    q: &[f64],
) -> Result<StateOutput, KinematicsError> {
    forward_kinematics(model, data, q)?;
    let frames = model
        .frames()
        .iter()
        .zip(&data.frame_poses)
        .map(|(f, pose)| (f.name.clone(), pose_matrix(&pose.to_homogeneous())))
        .collect();
    let mut fingertip_jacobians = BTreeMap::new();
    let mut dexterity = BTreeMap::new();
    for (f, finger) in model.fingers().iter().enumerate() {
        let tip = &model.frames()[finger.tip_frame].name;
        frame_jacobian(model, data, finger.tip_frame, jacobian)?;
        fingertip_jacobians.insert(tip.clone(), matrix_rows(jacobian));
        let d = finger_dexterity(model, data, f, JacobianPart::Translational)?;
        dexterity.insert(
            tip.clone(),
            DexterityRecord {
                inverse_condition: d.inverse_condition,
                manipulability: d.manipulability,
            },
        );
    }
    Ok(StateOutput {
        q: q.to_vec(),
        frames,
        fingertip_jacobians,
        dexterity,
        dynamics: None,
    })
}
