//! `dexhand grasp-quality --contacts c.json --mu 0.5 --edges 8`: force
//! closure, Ferrari–Canny ε and wrench-space volume of a contact set.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_control::grasp::{grasp_quality, Contact, GraspQualityOptions, GraspQualityReport};
use nalgebra::Vector3;
use serde::Deserialize;

use crate::commands::read_text;
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand grasp-quality`.
#[derive(Debug, Args)]
#[command(after_long_help = CONVENTIONS)]
pub struct GraspQualityArgs {
    /// JSON list of contacts `{"position": [x, y, z], "normal": [nx, ny, nz]}`
    /// (metres, inward normals, object frame at the origin).
    #[arg(long)]
    pub contacts: PathBuf,
    /// Friction coefficient μ ≥ 0.
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    pub mu: f64,
    /// Number m ≥ 3 of friction-cone edges per contact.
    #[arg(long, default_value_t = 8)]
    pub edges: usize,
    /// Torque scale λ (1/m) of the wrench [f; λ (p × f)]; default 1 / max‖p_i‖.
    #[arg(long, allow_hyphen_values = true)]
    pub torque_scale: Option<f64>,
    /// Treat every contact as a soft finger with torsional friction γ (m):
    /// |m_n| ≤ γ f_n about the normal.
    #[arg(long, value_name = "GAMMA", allow_hyphen_values = true)]
    pub soft_finger: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The conventions printed by `--help`.
const CONVENTIONS: &str = "\
Conventions:
  Contact frame: n is the unit inward normal; t1 = normalise(n × e) with e the
  world axis least aligned with n (smallest |n_k|, first on ties); t2 = n × t1.
  Friction-cone edge j of contact i (unit normal force):
    e_ij = n_i + μ (cos θ_j t1_i + sin θ_j t2_i),  θ_j = 2πj/m,  j = 0…m−1.
  Primitive wrench of edge force f at contact point p: [f; λ (p × f)]; a soft
  finger gives the two wrenches [f; λ (p × f ± γ n)]. λ defaults to 1 / max‖p_i‖
  (1 when every contact is at the origin).
  Grasp wrench space (L1, as in GraspIt): the convex hull of the union of all
  contacts' primitive wrenches. ε (Ferrari–Canny) is the distance from the
  origin to the nearest hull facet; force closure means the origin is strictly
  inside (rank 6 and ε > 0), otherwise ε = 0. volume is the hull's 6-D volume.
  Fewer than 7 wrenches or a set that spans less than 6-D give
  force_closure = false, ε = 0, volume = 0.";

/// One entry of the contacts file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactInput {
    position: [f64; 3],
    normal: [f64; 3],
}

/// Reads the contacts file: a JSON list of position/normal pairs.
fn read_contacts(args: &GraspQualityArgs) -> CliResult<Vec<Contact>> {
    let text = read_text("contacts file", &args.contacts)?;
    let inputs: Vec<ContactInput> = serde_json::from_str(&text).map_err(|e| CliError::Parse {
        what: "contacts file".into(),
        path: args.contacts.display().to_string(),
        source: e.into(),
    })?;
    Ok(inputs
        .iter()
        .map(|c| {
            let position = Vector3::from(c.position);
            let normal = Vector3::from(c.normal);
            match args.soft_finger {
                Some(gamma) => Contact::soft_finger(position, normal, gamma),
                None => Contact::point(position, normal),
            }
        })
        .collect())
}

/// Computes the quality and prints it.
pub fn run(args: &GraspQualityArgs, out: &mut dyn Write) -> CliResult<()> {
    check_arguments(args)?;
    let contacts = read_contacts(args)?;
    let mut options = GraspQualityOptions::default();
    options.mu = args.mu;
    options.edges = args.edges;
    options.torque_scale = args.torque_scale;
    // The numbers are checked above, so what is left names a contact.
    let quality = grasp_quality(&contacts, &options).map_err(|e| CliError::Parse {
        what: "contacts file".into(),
        path: args.contacts.display().to_string(),
        source: e.into(),
    })?;
    let report = GraspQualityReport::new(contacts.len(), &options, args.soft_finger, &quality);
    if args.json {
        crate::output::print_json(out, &report)?;
    } else {
        write!(out, "{report}")?;
    }
    Ok(())
}

/// --mu finite ≥ 0, --edges ≥ 3, --torque-scale finite > 0, --soft-finger
/// finite ≥ 0.
fn check_arguments(args: &GraspQualityArgs) -> CliResult<()> {
    if !(args.mu.is_finite() && args.mu >= 0.0) {
        return Err(CliError::argument(
            "--mu",
            format!("μ must be finite and ≥ 0, got {}", args.mu),
        ));
    }
    if args.edges < 3 {
        return Err(CliError::argument(
            "--edges",
            format!("a friction cone needs at least 3 edges, got {}", args.edges),
        ));
    }
    if let Some(scale) = args.torque_scale {
        if !(scale.is_finite() && scale > 0.0) {
            return Err(CliError::argument(
                "--torque-scale",
                format!("λ must be finite and > 0, got {scale}"),
            ));
        }
    }
    if let Some(gamma) = args.soft_finger {
        if !(gamma.is_finite() && gamma >= 0.0) {
            return Err(CliError::argument(
                "--soft-finger",
                format!("γ must be finite and ≥ 0, got {gamma}"),
            ));
        }
    }
    Ok(())
}
