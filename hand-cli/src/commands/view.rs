//! `dexhand view MODEL [--run run.json|run.csv | --grasp grasp.json]
//! [--object …] -o view.html`: a 3D view of the model in one HTML page
//! (`hand_view`): a URDF's visuals (or the collision geometry), a slider per
//! coordinate, the run of `dexhand simulate` played back with fingertip
//! trails, plots and the objects coloured by contact, or a grasp of
//! `dexhand grasp --out` with its object, contact points and forces.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use hand_dynamics::Trajectory;
use hand_kinematics::urdf::visual::read_visuals;
use hand_kinematics::Model;
use hand_view::{page_html, Motion, MotionOptions, Scene, ThreeSource};

use crate::commands::embedded_three;
use crate::commands::scene_objects::parse_objects;
use crate::commands::view_grasp::{add_grasp, read_grasp};
use crate::commands::{load_model_with, read_text, write_text, ModelOptions, PostureArgs};
use crate::error::{CliError, CliResult};

/// Where the page gets three.js (shared by `view` and `collide --view`).
#[derive(Debug, Clone, Default, Args)]
pub struct PageArgs {
    /// Inline three.js into the page (works offline), from the pinned
    /// files built into dexhand, instead of loading it from its CDN with
    /// integrity hashes.
    #[arg(long)]
    pub inline_js: bool,
    /// The `three` npm package directory to inline from instead (default:
    /// the files built into dexhand, else hand-view/web/node_modules/three
    /// of this build's sources).
    #[arg(long, requires = "inline_js")]
    pub three_dir: Option<PathBuf>,
}

impl PageArgs {
    /// The three.js source these arguments choose: the CDN, `--three-dir`,
    /// the files built into dexhand ([`embedded_three`]), else the `npm ci`
    /// install of hand-view/web (whose absence the page's error names).
    pub fn three_source(&self) -> CliResult<ThreeSource> {
        Ok(match (&self.three_dir, self.inline_js) {
            (Some(dir), _) => ThreeSource::Inline(dir.clone()),
            (None, true) if embedded_three::available() => {
                ThreeSource::Inline(embedded_three::package_dir()?)
            }
            (None, true) => ThreeSource::installed(),
            (None, false) => ThreeSource::Cdn,
        })
    }
}

/// Arguments of `dexhand view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// Fingertip overrides and mesh strictness.
    #[command(flatten)]
    pub model_options: ModelOptions,
    /// The posture (--q, --deg).
    #[command(flatten)]
    pub posture: PostureArgs,
    /// A run of `dexhand simulate` to play: its --json or --csv file.
    #[arg(long, conflicts_with = "q")]
    pub run: Option<PathBuf>,
    /// A grasp of `dexhand grasp --out` to play: the hand at the palm's
    /// pose, the object coloured by the recorded contact status, with its
    /// contact points and force arrows.
    #[arg(long, conflicts_with_all = ["q", "run"])]
    pub grasp: Option<PathBuf>,
    /// Coordinates plotted under the view, by name, comma-separated
    /// (default: the four that move the most).
    #[arg(long)]
    pub plot: Option<String>,
    /// Most run samples embedded (evenly spaced, first and last kept).
    #[arg(long, default_value_t = 600)]
    pub max_samples: usize,
    /// An object as `grasp --object` takes it, with its centre `px`, `py`,
    /// `pz` (e.g. `sphere:r=5mm,px=10mm,py=0,pz=80mm`; the older
    /// `sphere:x,y,z,r` / `box:x,y,z,hx,hy,hz` in mm is deprecated); coloured
    /// by the fingers within --tolerance-mm of it at each run sample (without
    /// --run: at the starting posture); repeatable.
    #[arg(long = "object", allow_hyphen_values = true)]
    pub objects: Vec<String>,
    /// Contact tolerance (mm): a finger touches an object closer than this.
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    pub tolerance_mm: f64,
    /// Where three.js comes from.
    #[command(flatten)]
    pub page: PageArgs,
    /// The HTML file to write.
    #[arg(short, long)]
    pub out: PathBuf,
}

/// Reads a run of `dexhand simulate` (JSON, or CSV for a `.csv` path) and
/// checks that its coordinates are the model's.
pub fn read_run(model: &Model, path: &Path) -> CliResult<Trajectory> {
    let text = read_text("run", path)?;
    let name = path.display().to_string();
    let parsed = if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
    {
        Trajectory::from_csv(&text, &name)
    } else {
        Trajectory::from_json(&text)
    };
    let run = parsed.map_err(|e| CliError::Parse {
        what: "run".into(),
        path: name.clone(),
        source: e.into(),
    })?;
    let expected: Vec<&str> = model
        .coordinates()
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    if run.coordinates != expected {
        return Err(CliError::Parse {
            what: "run".into(),
            path: name,
            source: format!(
                "its coordinates [{}] are not those of model {} [{}]",
                run.coordinates.join(", "),
                model.name,
                expected.join(", ")
            )
            .into(),
        });
    }
    Ok(run)
}

/// Indices of the coordinates named in `--plot`.
fn plotted(model: &Model, text: &str) -> CliResult<Vec<usize>> {
    text.split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
        .map(|name| {
            model
                .coordinates()
                .iter()
                .position(|c| c.name == name)
                .ok_or_else(|| CliError::argument("--plot", format!("unknown coordinate `{name}`")))
        })
        .collect()
}

/// Draws the URDF's visuals when every one of them can be used; otherwise
/// the page draws the collision geometry, and a warning on standard error
/// says how many visuals were left out and why the first was.
fn add_visuals(model: &Model, urdf: &Path, scene: &mut Scene) -> CliResult<()> {
    let load = read_visuals(urdf)?;
    match load.warnings.first() {
        None => scene.set_visuals(model, &load.visuals)?,
        Some(first) => eprintln!(
            "warning: {} of the {} visuals of {} cannot be used, the view draws the collision geometry ({first})",
            load.warnings.len(),
            load.warnings.len() + load.visuals.len(),
            urdf.display()
        ),
    }
    Ok(())
}

/// Writes the page of `scene` to `path`.
pub fn write_page(scene: &Scene, page: &PageArgs, path: &Path) -> CliResult<()> {
    write_text("view page", path, &page_html(scene, &page.three_source()?)?)
}

/// Builds the scene and writes the page.
pub fn run(args: &ViewArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = load_model_with(&args.model, &args.model_options)?;
    if !(args.tolerance_mm.is_finite() && args.tolerance_mm >= 0.0) {
        return Err(CliError::argument(
            "--tolerance-mm",
            format!("must be finite and ≥ 0, got {}", args.tolerance_mm),
        ));
    }
    let mut scene = Scene::new(&model)?;
    scene.set_posture(&model, &args.posture.posture(&model)?)?;
    let path = Path::new(&args.model);
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
    {
        add_visuals(&model, path, &mut scene)?;
    }
    let mut options = MotionOptions::default();
    options.max_samples = args.max_samples;
    options.plotted = args
        .plot
        .as_deref()
        .map(|p| plotted(&model, p))
        .transpose()?;
    if let Some(path) = &args.run {
        let run = read_run(&model, path)?;
        scene.set_motion(Motion::new(&model, &run.time, &run.q, &options)?);
    }
    if let Some(path) = &args.grasp {
        add_grasp(&model, &read_grasp(&model, path)?, options, &mut scene)?;
    }
    scene.add_objects(
        &model,
        &parse_objects(&args.objects)?,
        1e-3 * args.tolerance_mm,
    )?;
    write_page(&scene, &args.page, &args.out)?;
    writeln!(out, "wrote {}", args.out.display())?;
    Ok(())
}
