//! `dexhand.grasp`, `dexhand.grasp_plan` and the sweep's `_grasp_trials`:
//! hand-sim's grasp protocols (palm-up and pick) and its planner, as
//! `dexhand grasp` and `dexhand grasp-plan` run them.

use hand_kinematics::Model;
use hand_sim::grasp::{
    run_grasp_trial, GraspConfig, GraspController, GraspOutcome, GraspPlacement,
};
use hand_sim::grasp_bench::{grasp_bench, pick_bench, randomised_pick, randomised_trial_from};
use hand_sim::mesh_object::MeshOptions;
use hand_sim::pick::{plan_pick, run_pick, PickPlan, PickProtocol};
use hand_sim::plan::{plan_grasps, planned_placement, GraspPlan, PlanOptions};
use hand_sim::{ContactStatus, SimError, SimObject};
use numpy::{PyArray1, PyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{shaped, vector};
use crate::errors::{error, from_kinematics, input_kind, warn_user, Kind};
use crate::model::PyModel;

/// A hand-sim error as a `dexhand.Error` subclass.
pub fn from_sim(e: SimError) -> PyErr {
    let kind = match &e {
        SimError::ObjectSpec { .. } | SimError::InvalidObject { .. } => Kind::Input,
        SimError::InvalidGrasp { .. } | SimError::Control { .. } => Kind::Input,
        SimError::InvalidHand { .. } | SimError::Kinematics { .. } => Kind::Model,
        SimError::NoGrasp { .. } => Kind::NoGrasp,
        SimError::BlewUp { .. } => Kind::BlewUp,
        SimError::Input(input) => input_kind(input),
        SimError::Dynamics { .. } => Kind::Model,
        _ => Kind::Base,
    };
    error(kind, e.to_string())
}

/// The hand of a `model` argument: a `dexhand.Model`, or a built-in name
/// or a hand file or URDF path (hand-kinematics' `builtin::load_with`, as
/// the CLI reads MODEL; its warnings as Python `UserWarning`s).
fn hand(model: &Bound<'_, PyAny>) -> PyResult<Model> {
    if let Ok(model) = model.cast::<PyModel>() {
        return Ok(model.get().model.clone());
    }
    let Ok(path) = model.extract::<std::path::PathBuf>() else {
        return Err(error(
            Kind::Dtype,
            format!(
                "model must be a dexhand.Model, a built-in name or a path, got {}",
                model.get_type().name()?
            ),
        ));
    };
    let load = hand_kinematics::builtin::load_with(&path.to_string_lossy(), &Default::default())
        .map_err(from_kinematics)?;
    warn_user(model.py(), &load.warnings)?;
    Ok(load.model)
}

/// The object of `spec` (hand-sim's spec, built-in name or `mesh:` file),
/// its loading warnings as Python `UserWarning`s.
fn object(py: Python<'_>, spec: &str, strict_meshes: bool) -> PyResult<SimObject> {
    let options = MeshOptions::with_strict_meshes(strict_meshes);
    let object = py
        .detach(|| SimObject::from_spec_with(spec, &options))
        .map_err(from_sim)?;
    warn_user(py, object.warnings())?;
    Ok(object)
}

/// The protocols of `dexhand grasp --protocol`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Protocol {
    PalmUp,
    Pick,
}

impl Protocol {
    fn parse(name: &str) -> PyResult<Self> {
        match name {
            "palm-up" => Ok(Self::PalmUp),
            "pick" => Ok(Self::Pick),
            other => Err(error(
                Kind::Input,
                format!("protocol must be palm-up or pick, got {other:?}"),
            )),
        }
    }
}

/// The settings of a trial, as `dexhand grasp` makes them from its options.
struct Settings {
    config: GraspConfig,
    protocol: Protocol,
    plan: bool,
}

/// The trial's settings from `grasp`'s options, as `dexhand grasp` makes
/// them (the close duration the law's default when None; the pick
/// protocol always planned).
#[allow(clippy::too_many_arguments)]
fn settings(
    controller: &str,
    protocol: &str,
    plan: bool,
    kp: f64,
    kd: f64,
    dt: f64,
    target_force: f64,
    close_duration: Option<f64>,
    push_duration: f64,
    record_every: i64,
) -> PyResult<Settings> {
    let controller: GraspController = controller.parse().map_err(from_sim)?;
    let protocol = Protocol::parse(protocol)?;
    let record_every = usize::try_from(record_every)
        .ok()
        .filter(|&n| n >= 1)
        .ok_or_else(|| {
            error(
                Kind::Input,
                format!("record_every must be ≥ 1, got {record_every}"),
            )
        })?;
    Ok(Settings {
        config: {
            let mut c = GraspConfig::default();
            c.controller = controller;
            c.stiffness = kp;
            c.damping = kd;
            c.dt = dt;
            c.target_force = target_force;
            c.close_duration = close_duration.unwrap_or_else(|| controller.close_duration());
            c.push_duration = push_duration;
            c.record_every = record_every;
            c
        },
        protocol,
        plan: plan || protocol == Protocol::Pick,
    })
}

/// Where the trials of one object start: the palm-up placement (default
/// or planned) or the planned pick, with the plan if there is one.
// One per call, made once and borrowed: its size does not matter.
#[allow(clippy::large_enum_variant)]
enum Start {
    PalmUp(GraspPlacement, Option<GraspPlan>),
    Pick(PickPlan, PickProtocol),
}

impl Start {
    /// Plans as `dexhand grasp` does for these settings.
    fn new(model: &Model, object: &SimObject, settings: &Settings) -> Result<Self, SimError> {
        let options = PlanOptions::default();
        match (settings.protocol, settings.plan) {
            (Protocol::Pick, _) => {
                let protocol = PickProtocol::default();
                let pick = plan_pick(model, object, &options, &protocol, &settings.config)?;
                Ok(Self::Pick(pick, protocol))
            }
            (Protocol::PalmUp, true) => {
                let (placement, plan) = planned_placement(model, object, &options)?;
                Ok(Self::PalmUp(placement, Some(plan)))
            }
            (Protocol::PalmUp, false) => {
                Ok(Self::PalmUp(GraspPlacement::new(model, object)?, None))
            }
        }
    }

    /// The nominal trial (`trial` None) or randomised trial `trial` of a
    /// bench seeded by `seed`.
    fn run(
        &self,
        model: &Model,
        object: &SimObject,
        config: &GraspConfig,
        seed: u64,
        trial: Option<usize>,
    ) -> Result<GraspOutcome, SimError> {
        match (self, trial) {
            (Self::PalmUp(placement, _), None) => run_grasp_trial(model, object, placement, config),
            (Self::PalmUp(placement, _), Some(index)) => {
                randomised_trial_from(model, object, placement, config, seed, index)
            }
            (Self::Pick(pick, protocol), None) => run_pick(model, object, pick, config, protocol),
            (Self::Pick(pick, protocol), Some(index)) => {
                randomised_pick(model, object, pick, config, protocol, seed, index)
            }
        }
    }

    fn plan(&self) -> Option<&GraspPlan> {
        match self {
            Self::PalmUp(_, plan) => plan.as_ref(),
            Self::Pick(pick, _) => Some(&pick.plan),
        }
    }
}

/// The Python argument of a setting hand-sim's config check names.
const ARGUMENTS: [(&str, &str); 6] = [
    ("time step", "dt"),
    ("close duration", "close_duration"),
    ("push duration", "push_duration"),
    ("stiffness", "kp"),
    ("damping", "kd"),
    ("target force", "target_force"),
];

/// Checks `settings` as the benches do before their first trial (with no
/// object, they run nothing else); an error names the Python argument.
fn check(model: &Model, settings: &Settings) -> PyResult<()> {
    check_config(model, settings).map_err(|e| {
        let argument = match &e {
            SimError::InvalidGrasp { what, .. } => ARGUMENTS
                .iter()
                .find(|(setting, _)| setting == what)
                .map(|(_, argument)| *argument),
            _ => None,
        };
        match argument {
            Some(argument) => error(Kind::Input, format!("{argument}: {e}")),
            None => from_sim(e),
        }
    })
}

fn check_config(model: &Model, settings: &Settings) -> Result<(), SimError> {
    match settings.protocol {
        Protocol::PalmUp => grasp_bench(model, &[], 0, &settings.config, 0, |_, _| {}),
        Protocol::Pick => pick_bench(
            model,
            &[],
            0,
            &settings.config,
            &PickProtocol::default(),
            &PlanOptions::default(),
            0,
            |_, _| {},
        ),
    }
    .map(|_| ())
}

/// A seed argument (≥ 0).
fn seed_value(seed: i64) -> PyResult<u64> {
    u64::try_from(seed).map_err(|_| error(Kind::Input, format!("seed must be ≥ 0, got {seed}")))
}

/// A trial index argument (≥ 0).
fn trial_index(trial: i64) -> PyResult<usize> {
    usize::try_from(trial)
        .map_err(|_| error(Kind::Input, format!("trial must be ≥ 0, got {trial}")))
}

/// The status's name in `dexhand grasp --json`.
fn status_name(status: ContactStatus) -> &'static str {
    match status {
        ContactStatus::None => "none",
        ContactStatus::OneFinger => "one-finger",
        ContactStatus::SeveralFingers => "several-fingers",
    }
}

/// The outcome's summary: the keys of `dexhand grasp --json` without the
/// samples.
fn summary<'py>(py: Python<'py>, o: &GraspOutcome) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("model", &o.model)?;
    out.set_item("object", &o.object)?;
    out.set_item("controller", &o.controller)?;
    out.set_item("stiffness", o.stiffness)?;
    out.set_item("damping", o.damping)?;
    out.set_item("held", o.held)?;
    out.set_item("displacement", o.displacement)?;
    out.set_item("rotation_deg", o.rotation_deg)?;
    out.set_item("max_penetration", o.max_penetration)?;
    out.set_item("failed_push", o.failed_push.as_deref())?;
    Ok(out)
}

/// Rows of `n` values per sample as a (T, n) array.
fn per_sample<'py>(
    py: Python<'py>,
    o: &GraspOutcome,
    n: usize,
    row: impl Fn(&hand_sim::grasp::TrialSample) -> &[f64],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let mut values = Vec::with_capacity(o.samples.len() * n);
    for sample in &o.samples {
        values.extend_from_slice(row(sample));
    }
    shaped(py, values, &[o.samples.len(), n])
}

/// One link's contact in a sample as a dict.
fn contact<'py>(
    py: Python<'py>,
    c: &hand_sim::grasp::ContactSample,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("link", &c.link)?;
    out.set_item("finger", c.finger.as_deref())?;
    out.set_item("point", vector(py, &c.point))?;
    out.set_item("force", vector(py, &c.force))?;
    out.set_item("torque", vector(py, &c.torque))?;
    out.set_item("normal_force", c.normal_force)?;
    out.set_item("friction_force", c.friction_force)?;
    out.set_item("touching", c.touching)?;
    Ok(out)
}

/// The whole outcome: the summary, the hand's placement and the samples
/// as arrays (one row per sample).
fn outcome<'py>(py: Python<'py>, o: &GraspOutcome, nq: usize) -> PyResult<Bound<'py, PyDict>> {
    let out = summary(py, o)?;
    out.set_item("fingers", &o.fingers)?;
    out.set_item("palm_position", vector(py, &o.palm_position))?;
    out.set_item("palm_orientation", vector(py, &o.palm_orientation))?;
    out.set_item("gravity", vector(py, &o.gravity))?;
    let times: Vec<f64> = o.samples.iter().map(|s| s.time).collect();
    out.set_item("time", vector(py, &times))?;
    let phases: Vec<&str> = o.samples.iter().map(|s| s.phase.name()).collect();
    out.set_item("phase", phases)?;
    out.set_item("q", per_sample(py, o, nq, |s| &s.q)?)?;
    out.set_item("qd", per_sample(py, o, nq, |s| &s.qd)?)?;
    out.set_item(
        "object_position",
        per_sample(py, o, 3, |s| &s.object_position)?,
    )?;
    out.set_item(
        "object_orientation",
        per_sample(py, o, 4, |s| &s.object_orientation)?,
    )?;
    out.set_item("palm_offset", per_sample(py, o, 3, |s| &s.palm_offset)?)?;
    let statuses: Vec<&str> = o.samples.iter().map(|s| status_name(s.status)).collect();
    out.set_item("status", statuses)?;
    out.set_item(
        "finger_forces",
        per_sample(py, o, o.fingers.len(), |s| &s.finger_forces)?,
    )?;
    let palm: Vec<f64> = o.samples.iter().map(|s| s.palm_force).collect();
    out.set_item("palm_force", vector(py, &palm))?;
    let contacts = PyList::empty(py);
    for sample in &o.samples {
        let links = PyList::empty(py);
        for c in &sample.contacts {
            links.append(contact(py, c)?)?;
        }
        contacts.append(links)?;
    }
    out.set_item("contacts", contacts)?;
    Ok(out)
}

/// The k vectors of `vectors` as a (k, 3) array.
fn points<'py>(
    py: Python<'py>,
    vectors: impl Iterator<Item = nalgebra::Vector3<f64>>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let values: Vec<f64> = vectors.flat_map(|v| [v.x, v.y, v.z]).collect();
    let k = values.len() / 3;
    shaped(py, values, &[k, 3])
}

/// One plan as `dexhand grasp-plan --json` writes it, with its palm pose
/// also as a 4 × 4 homogeneous matrix, its load resistance, and its
/// contacts as arrays.
fn plan_dict<'py>(
    py: Python<'py>,
    model: &Model,
    plan: &GraspPlan,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let r = plan.palm_pose.rotation;
    out.set_item("kind", plan.kind.name())?;
    out.set_item("fingers", &plan.fingers)?;
    out.set_item("fingers_in_contact", &plan.fingers_in_contact)?;
    out.set_item("force_closure", plan.force_closure)?;
    out.set_item("epsilon", plan.epsilon)?;
    out.set_item("load_resistance", plan.load_resistance)?;
    out.set_item("mu", plan.quality_options.mu)?;
    out.set_item("torque_scale", plan.quality_options.torque_scale)?;
    out.set_item(
        "palm_position",
        vector(py, plan.palm_pose.translation.vector.as_slice()),
    )?;
    out.set_item("palm_quaternion_wxyz", vector(py, &[r.w, r.i, r.j, r.k]))?;
    let homogeneous = plan.palm_pose.to_homogeneous();
    let rows: Vec<f64> = (0..4)
        .flat_map(|i| (0..4).map(move |j| homogeneous[(i, j)]))
        .collect();
    out.set_item("palm_pose", shaped(py, rows, &[4, 4])?)?;
    let coordinates: Vec<String> = model.coordinates().iter().map(|c| c.name.clone()).collect();
    out.set_item("coordinates", coordinates)?;
    out.set_item("open", vector(py, &plan.open))?;
    out.set_item("q", vector(py, &plan.q))?;
    let contacts = PyDict::new(py);
    let links: Vec<&str> = plan.contacts.iter().map(|c| c.link.as_str()).collect();
    let fingers: Vec<Option<&str>> = plan.contacts.iter().map(|c| c.finger.as_deref()).collect();
    let distances: Vec<f64> = plan.contacts.iter().map(|c| c.distance).collect();
    contacts.set_item("link", links)?;
    contacts.set_item("finger", fingers)?;
    contacts.set_item("point", points(py, plan.contacts.iter().map(|c| c.point))?)?;
    contacts.set_item(
        "normal",
        points(py, plan.contacts.iter().map(|c| c.normal))?,
    )?;
    contacts.set_item("distance", PyArray1::from_vec(py, distances))?;
    out.set_item("contacts", contacts)?;
    Ok(out)
}

/// One trial of hand-sim's grasp protocol (`dexhand grasp MODEL --object
/// OBJECT …` with the same options), the GIL released while it runs.
/// `protocol` "palm-up" (the object dropped into the upturned palm; from
/// the planner's best grasp with `plan`) or "pick" (from the table, always
/// planned: approach, close, 10 cm lift, hold); then six pushes of
/// 10 N/kg · m along ±x, ±y, ±z, `push_duration` s each. `controller`
/// "pd" (joint PD + gravity compensation, K_p = `kp`, K_d = `kd`, halved
/// together until stable at `dt`), "current-feedback" (paper 003's DC
/// motors, squeeze to `target_force` N) or "hybrid" (paper 000:
/// τ += J_fᵀ F_d, |F_d| = `target_force` towards the object).
/// `close_duration` defaults to 0.5 s (1.5 s for current-feedback). With
/// `trial` an index, the randomised trial of the benches (seeded by `seed`
/// and the index: the start shifted by up to ±3 mm, turned by up to ±10°,
/// mass and friction scaled by factors in [0.8, 1.2]) instead of the
/// nominal one. Held: the object stays within 5 cm and 15° through the
/// pushes and no link penetrates it by 1 cm. Returns a dict: the
/// summary (model, object, controller, stiffness, damping, held,
/// displacement m, rotation_deg, max_penetration m, failed_push), fingers,
/// palm_position, palm_orientation (w, x, y, z), gravity, and per sample
/// (every `record_every` steps, and the last): time (T,), phase and status
/// (lists of T names), q and qd (T, nq), object_position (T, 3),
/// object_orientation (T, 4), palm_offset (T, 3), finger_forces (T, nf),
/// palm_force (T,), contacts (T lists of dicts: link, finger, point,
/// force, torque, normal_force, friction_force, touching); and plan (as
/// `grasp_plan` gives one) when the trial was planned, else None.
#[pyfunction]
#[pyo3(signature = (model, object, *, controller="pd", protocol="palm-up", plan=false, kp=1.0, kd=0.01, dt=1e-3, target_force=1.0, close_duration=None, push_duration=2.0, record_every=10, trial=None, seed=0, strict_meshes=false))]
#[allow(clippy::too_many_arguments)]
pub fn grasp<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    object: &str,
    controller: &str,
    protocol: &str,
    plan: bool,
    kp: f64,
    kd: f64,
    dt: f64,
    target_force: f64,
    close_duration: Option<f64>,
    push_duration: f64,
    record_every: i64,
    trial: Option<i64>,
    seed: i64,
    strict_meshes: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let settings = settings(
        controller,
        protocol,
        plan,
        kp,
        kd,
        dt,
        target_force,
        close_duration,
        push_duration,
        record_every,
    )?;
    let trial = trial.map(trial_index).transpose()?;
    let seed = seed_value(seed)?;
    let model = hand(model)?;
    let object = self::object(py, object, strict_meshes)?;
    check(&model, &settings)?;
    let (start, result) = py
        .detach(|| -> Result<_, SimError> {
            let start = Start::new(&model, &object, &settings)?;
            let result = start.run(&model, &object, &settings.config, seed, trial)?;
            Ok((start, result))
        })
        .map_err(from_sim)?;
    let out = outcome(py, &result, model.nq())?;
    let plan = start.plan().map(|p| plan_dict(py, &model, p)).transpose()?;
    out.set_item("plan", plan)?;
    Ok(out)
}

/// The randomised trials `trials` (indices) of one object, planned once,
/// as [`grasp`] with `trial` runs each: one summary dict per trial (the
/// keys of `grasp`'s summary and error, "" unless the trial could not run:
/// a start overlapping the hand, a simulation that blew up, or no plan,
/// which the benches count as failed trials). Bad settings raise before
/// any trial; with no trials, only the settings, model and object are
/// checked (nothing is planned).
#[pyfunction]
#[pyo3(signature = (model, object, trials, *, controller="pd", protocol="palm-up", plan=false, kp=1.0, kd=0.01, dt=1e-3, target_force=1.0, close_duration=None, push_duration=2.0, seed=0, strict_meshes=false))]
#[allow(clippy::too_many_arguments)]
pub fn _grasp_trials<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    object: &str,
    trials: Vec<i64>,
    controller: &str,
    protocol: &str,
    plan: bool,
    kp: f64,
    kd: f64,
    dt: f64,
    target_force: f64,
    close_duration: Option<f64>,
    push_duration: f64,
    seed: i64,
    strict_meshes: bool,
) -> PyResult<Bound<'py, PyList>> {
    let mut settings = settings(
        controller,
        protocol,
        plan,
        kp,
        kd,
        dt,
        target_force,
        close_duration,
        push_duration,
        1,
    )?;
    // Only the outcome's summary is kept: no sample but the last.
    settings.config.record_every = usize::MAX;
    let seed = seed_value(seed)?;
    let trials: Vec<usize> = trials
        .into_iter()
        .map(trial_index)
        .collect::<PyResult<_>>()?;
    let model = hand(model)?;
    let object = self::object(py, object, strict_meshes)?;
    check(&model, &settings)?;
    if trials.is_empty() {
        return Ok(PyList::empty(py));
    }
    let results = py.detach(|| {
        Start::new(&model, &object, &settings).map(|start| {
            trials
                .iter()
                .map(|&index| start.run(&model, &object, &settings.config, seed, Some(index)))
                .collect::<Vec<_>>()
        })
    });
    // A start that fails fails every trial the same way.
    let results: Vec<Result<GraspOutcome, String>> = match results {
        Ok(results) => results
            .into_iter()
            .map(|r| match r {
                Ok(outcome) => Ok(Ok(outcome)),
                Err(e) => trial_error(e).map(Err),
            })
            .collect::<PyResult<_>>()?,
        Err(e) => {
            let text = trial_error(e)?;
            trials.iter().map(|_| Err(text.clone())).collect()
        }
    };
    let rows = PyList::empty(py);
    for (index, result) in trials.iter().zip(results) {
        let row = match result {
            Ok(o) => {
                let row = summary(py, &o)?;
                row.set_item("error", "")?;
                row
            }
            Err(e) => {
                let row = PyDict::new(py);
                row.set_item("model", &model.name)?;
                row.set_item("object", object.name())?;
                row.set_item("controller", settings.config.controller.name())?;
                row.set_item("held", false)?;
                for key in ["displacement", "rotation_deg", "max_penetration"] {
                    row.set_item(key, f64::NAN)?;
                }
                row.set_item("failed_push", "error")?;
                row.set_item("error", e)?;
                row
            }
        };
        row.set_item("trial", index)?;
        rows.append(row)?;
    }
    Ok(rows)
}

/// The message of an error that fails one trial (a grasp that cannot run,
/// a controller that refuses, a blow-up, no grasp found), recorded in its
/// row; any other error is raised.
fn trial_error(e: SimError) -> PyResult<String> {
    match e {
        SimError::InvalidGrasp { .. }
        | SimError::Control { .. }
        | SimError::BlewUp { .. }
        | SimError::NoGrasp { .. } => Ok(e.to_string()),
        e => Err(from_sim(e)),
    }
}

/// The planner's `n` best grasps of `object` by `model` (`dexhand
/// grasp-plan MODEL --object OBJECT --n N --seed SEED --json`), the GIL
/// released while it plans. Returns a dict of model, object, candidates,
/// closed, scored, unscorable and plans, best first; each plan a dict of
/// kind ("power" or "precision"), fingers, fingers_in_contact,
/// force_closure, epsilon (Ferrari–Canny), load_resistance (None without a
/// load), mu, torque_scale, the palm pose in the object frame
/// (palm_position (3,) m, palm_quaternion_wxyz (4,), palm_pose (4, 4)),
/// coordinates, open and q (nq,) postures, and contacts: link and finger
/// (lists), point and normal (k, 3, object frame: the object's inward
/// normal), distance (k,). No force-closure grasp raises NoGraspError.
#[pyfunction]
#[pyo3(signature = (model, object, n=5, *, seed=0, strict_meshes=false))]
pub fn grasp_plan<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    object: &str,
    n: i64,
    seed: i64,
    strict_meshes: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let count = usize::try_from(n)
        .ok()
        .filter(|&n| n >= 1)
        .ok_or_else(|| error(Kind::Input, format!("n must be ≥ 1, got {n}")))?;
    let seed = seed_value(seed)?;
    let model = hand(model)?;
    let object = self::object(py, object, strict_meshes)?;
    let options = {
        let mut c = PlanOptions::default();
        c.count = count;
        c.seed = seed;
        c
    };
    let plans = py
        .detach(|| plan_grasps(&model, &object, &options))
        .map_err(from_sim)?;
    let out = PyDict::new(py);
    out.set_item("model", &model.name)?;
    out.set_item("object", object.name())?;
    out.set_item("candidates", plans.candidates)?;
    out.set_item("closed", plans.closed)?;
    out.set_item("scored", plans.scored)?;
    out.set_item("unscorable", plans.unscorable)?;
    let list = PyList::empty(py);
    for plan in &plans.plans {
        list.append(plan_dict(py, &model, plan)?)?;
    }
    out.set_item("plans", list)?;
    Ok(out)
}
