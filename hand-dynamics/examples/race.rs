//! dexhand side of the race against Pinocchio (`bench/race.sh` runs it).
//!
//! ```text
//! cargo run --release -p hand-dynamics --example race -- \
//!     --pinocchio target/race/pinocchio_bench --dir target/race --runs 3 --repeats 200 \
//!     seed_finger=hand-kinematics/models/seed_finger.urdf seed_hand=hand-kinematics/models/seed_hand.urdf allegro=<allegro.urdf>
//! ```
//!
//! For each `label=urdf`: loads the URDF, draws 256 seeded random states
//! (q uniform within the limits, q̇ and q̈ uniform in [−2, 2], τ uniform in
//! [−0.5, 0.5]), writes them to `<dir>/states_<label>.txt` with the
//! coordinate and fingertip names. Then `runs` times, model after model,
//! it runs the Pinocchio binary on the URDF and its file and times the same
//! rows here (runs outermost, so that a passing disturbance of the shared
//! machine touches one run of each model rather than all runs of one). Both sides time a row as the best of `repeats` loops over
//! the 256 states, divided by 256 (std::chrono::steady_clock there,
//! std::time::Instant here), and report the sum of |entries| of the results
//! over all states; the checksums must agree to 1e-9 relative, so both
//! sides provably computed the same quantity. Prints a markdown table of
//! the medians over the runs: Pinocchio ns/call, dexhand ns/call, ratio.
//!
//! `--only <row>` times that row alone (on both sides); `--no-pinocchio`
//! times dexhand alone and prints its ns/call. `bench/count.sh` uses both to
//! count instructions per call under callgrind.

use std::collections::BTreeMap;
use std::hint::black_box;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use hand_dynamics::{
    aba, coriolis_matrix, crba, forward_dynamics_derivatives, gravity, rnea, rnea_derivatives,
    DynamicsData,
};
use hand_kinematics::{compute_frame_jacobian, forward_kinematics, frame_jacobian, Model};
use nalgebra::Matrix6xX;
use rand::{Rng, SeedableRng};

const STATES: usize = 256;

/// The rows, in table order, with what they measure.
const ROWS: &[(&str, &str)] = &[
    ("fk", "FK"),
    ("jacobian", "one fingertip Jacobian"),
    ("jacobians", "all fingertip Jacobians"),
    ("rnea", "RNEA"),
    ("crba", "CRBA"),
    ("aba", "ABA"),
    ("coriolis", "Coriolis matrix"),
    ("gravity", "gravity"),
    ("rnea_derivatives", "RNEA derivatives"),
    ("aba_derivatives", "ABA derivatives"),
];

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

struct States {
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    a: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
}

fn draw_states(model: &Model, seed: u64) -> States {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut s = States {
        q: Vec::new(),
        v: Vec::new(),
        a: Vec::new(),
        tau: Vec::new(),
    };
    let nq = model.nq();
    for _ in 0..STATES {
        s.q.push(model.random_configuration(&mut rng).as_slice().to_vec());
        s.v.push((0..nq).map(|_| rng.random_range(-2.0..=2.0)).collect());
        s.a.push((0..nq).map(|_| rng.random_range(-2.0..=2.0)).collect());
        s.tau
            .push((0..nq).map(|_| rng.random_range(-0.5..=0.5)).collect());
    }
    s
}

/// The state file both sides read (numbers in Rust's shortest round-trip form).
fn write_states(model: &Model, tips: &[usize], s: &States, path: &Path) -> Result<()> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "dexhand-race-states-v1")?;
    write!(out, "coordinates {}", model.nq())?;
    for c in model.coordinates() {
        write!(out, " {}", c.name)?;
    }
    write!(out, "\ntips {}", tips.len())?;
    for &t in tips {
        write!(out, " {}", model.frames()[t].name)?;
    }
    writeln!(out, "\nstates {STATES}")?;
    for k in 0..STATES {
        for x in s.q[k].iter().chain(&s.v[k]).chain(&s.a[k]).chain(&s.tau[k]) {
            write!(out, "{x:e} ")?;
        }
        writeln!(out)?;
    }
    Ok(())
}

/// Best of `repeats` loops over all states, in ns per call.
fn best_ns(repeats: usize, mut body: impl FnMut(usize) -> f64) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..repeats {
        let mut acc = 0.0;
        let t0 = Instant::now();
        for k in 0..STATES {
            acc += body(k);
        }
        let elapsed = t0.elapsed().as_secs_f64() * 1e9;
        black_box(acc);
        best = best.min(elapsed);
    }
    best / STATES as f64
}

fn abs_sum<'a>(x: impl IntoIterator<Item = &'a f64>) -> f64 {
    x.into_iter().map(|v| v.abs()).sum()
}

/// (ns per call, checksum) per row for dexhand.
fn time_dexhand(
    model: &Model,
    tips: &[usize],
    s: &States,
    repeats: usize,
    only: Option<&str>,
) -> Result<BTreeMap<String, (f64, f64)>> {
    let timed = |row: usize| only.is_none_or(|o| o == ROWS[row].0);
    let mut d = DynamicsData::new(model);
    let mut jac = Matrix6xX::zeros(model.nq());
    let tip = tips[0];
    let mut sums = [0.0; ROWS.len()];
    for k in 0..STATES {
        let (q, v, a, tau) = (&s.q[k], &s.v[k], &s.a[k], &s.tau[k]);
        forward_kinematics(model, &mut d.kinematics, q)?;
        sums[0] += tips
            .iter()
            .map(|&t| abs_sum(d.kinematics.frame_poses[t].translation.vector.iter()))
            .sum::<f64>();
        frame_jacobian(model, &d.kinematics, tip, &mut jac)?;
        sums[1] += abs_sum(jac.iter());
        for &t in tips {
            frame_jacobian(model, &d.kinematics, t, &mut jac)?;
            sums[2] += abs_sum(jac.iter());
        }
        sums[3] += abs_sum(rnea(model, &mut d, q, v, a)?);
        sums[4] += abs_sum(crba(model, &mut d, q)?.iter());
        sums[5] += abs_sum(aba(model, &mut d, q, v, tau)?);
        sums[6] += abs_sum(coriolis_matrix(model, &mut d, q, v)?.iter());
        sums[7] += abs_sum(gravity(model, &mut d, q)?);
        let (dq, dv) = rnea_derivatives(model, &mut d, q, v, a)?;
        sums[8] += abs_sum(dq.iter()) + abs_sum(dv.iter());
        let (dq, dv, dtau) = forward_dynamics_derivatives(model, &mut d, q, v, tau)?;
        sums[9] += abs_sum(dq.iter()) + abs_sum(dv.iter()) + abs_sum(dtau.iter());
    }
    let mut times = [f64::NAN; ROWS.len()];
    for (i, t) in times.iter_mut().enumerate() {
        if timed(i) {
            *t = time_row(i, model, &mut d, &mut jac, tips, s, repeats);
        }
    }
    Ok(ROWS
        .iter()
        .enumerate()
        .map(|(i, (row, _))| (row.to_string(), (times[i], sums[i])))
        .collect())
}

/// ns per call of row `row` (an index into [`ROWS`]) for dexhand. The inputs
/// were validated by the checksum pass, so `expect` cannot fire.
fn time_row(
    row: usize,
    model: &Model,
    d: &mut DynamicsData,
    jac: &mut Matrix6xX<f64>,
    tips: &[usize],
    s: &States,
    repeats: usize,
) -> f64 {
    const OK: &str = "validated state";
    let tip = tips[0];
    match row {
        0 => best_ns(repeats, |k| {
            forward_kinematics(model, &mut d.kinematics, &s.q[k]).expect(OK);
            d.kinematics.frame_poses[tip].translation.x
        }),
        // Jacobians straight from q, as Pinocchio's computeFrameJacobian: each
        // call computes the poses of its own chain only (for a hand's disjoint
        // fingers, all tips together touch every joint once).
        1 => best_ns(repeats, |k| {
            compute_frame_jacobian(model, &mut d.kinematics, &s.q[k], tip, jac).expect(OK);
            jac[(0, 0)]
        }),
        2 => best_ns(repeats, |k| {
            let mut x = 0.0;
            for &t in tips {
                compute_frame_jacobian(model, &mut d.kinematics, &s.q[k], t, jac).expect(OK);
                x += jac[(0, 0)];
            }
            x
        }),
        3 => best_ns(repeats, |k| {
            rnea(model, d, &s.q[k], &s.v[k], &s.a[k]).expect(OK)[0]
        }),
        4 => best_ns(repeats, |k| crba(model, d, &s.q[k]).expect(OK)[(0, 0)]),
        5 => best_ns(repeats, |k| {
            aba(model, d, &s.q[k], &s.v[k], &s.tau[k]).expect(OK)[0]
        }),
        6 => best_ns(repeats, |k| {
            coriolis_matrix(model, d, &s.q[k], &s.v[k]).expect(OK)[(0, 0)]
        }),
        7 => best_ns(repeats, |k| gravity(model, d, &s.q[k]).expect(OK)[0]),
        8 => best_ns(repeats, |k| {
            let (dq, dv) = rnea_derivatives(model, d, &s.q[k], &s.v[k], &s.a[k]).expect(OK);
            dq[(0, 0)] + dv[(0, 0)]
        }),
        // forward_dynamics is ABA on these models (no couplings, no passive torques).
        _ => best_ns(repeats, |k| {
            let (dq, dv, dtau) =
                forward_dynamics_derivatives(model, d, &s.q[k], &s.v[k], &s.tau[k]).expect(OK);
            dq[(0, 0)] + dv[(0, 0)] + dtau[(0, 0)]
        }),
    }
}

/// (ns per call, checksum) per row from the Pinocchio binary.
fn time_pinocchio(
    binary: &Path,
    urdf: &Path,
    states: &Path,
    repeats: usize,
    only: Option<&str>,
) -> Result<BTreeMap<String, (f64, f64)>> {
    let output = Command::new(binary)
        .arg(urdf)
        .arg(states)
        .arg(repeats.to_string())
        .args(only)
        .output()?;
    if !output.status.success() {
        return Err(format!(
            "{} failed: {}",
            binary.display(),
            String::from_utf8_lossy(&output.stderr)
        )
        .into());
    }
    let mut rows = BTreeMap::new();
    for line in String::from_utf8(output.stdout)?.lines() {
        let parts: Vec<&str> = line.split_whitespace().collect();
        if let [row, ns, sum] = parts[..] {
            rows.insert(row.to_string(), (ns.parse()?, sum.parse()?));
        }
    }
    Ok(rows)
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    let n = x.len();
    if n % 2 == 1 {
        x[n / 2]
    } else {
        0.5 * (x[n / 2 - 1] + x[n / 2])
    }
}

struct Options {
    pinocchio: PathBuf,
    dir: PathBuf,
    runs: usize,
    repeats: usize,
    only: Option<String>,
    pinocchio_too: bool,
    models: Vec<(String, PathBuf)>,
}

fn parse_args() -> Result<Options> {
    let mut o = Options {
        pinocchio: PathBuf::from("target/race/pinocchio_bench"),
        dir: PathBuf::from("target/race"),
        runs: 3,
        repeats: 200,
        only: None,
        pinocchio_too: true,
        models: Vec::new(),
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = || args.next().ok_or(format!("{arg} needs a value"));
        match arg.as_str() {
            "--pinocchio" => o.pinocchio = value()?.into(),
            "--dir" => o.dir = value()?.into(),
            "--runs" => o.runs = value()?.parse()?,
            "--repeats" => o.repeats = value()?.parse()?,
            "--only" => {
                let row = value()?;
                if !ROWS.iter().any(|(r, _)| *r == row) {
                    return Err(format!("--only: no row `{row}`").into());
                }
                o.only = Some(row);
            }
            "--no-pinocchio" => o.pinocchio_too = false,
            _ => match arg.split_once('=') {
                Some((label, path)) => o.models.push((label.to_string(), path.into())),
                None => return Err(format!("unknown argument `{arg}` (want label=urdf)").into()),
            },
        }
    }
    if o.models.is_empty() || o.runs == 0 || o.repeats == 0 {
        return Err("need at least one label=urdf, runs ≥ 1, repeats ≥ 1".into());
    }
    Ok(o)
}

/// One model of the race, its states and the times collected so far.
struct Entry {
    label: String,
    urdf: PathBuf,
    model: Model,
    tips: Vec<usize>,
    states: States,
    file: PathBuf,
    pin_ns: BTreeMap<String, Vec<f64>>,
    our_ns: BTreeMap<String, Vec<f64>>,
}

fn main() -> Result<()> {
    let o = parse_args()?;
    std::fs::create_dir_all(&o.dir)?;
    let mut notes = String::new();
    let mut entries = Vec::new();
    for (label, urdf) in &o.models {
        let model = Model::from_urdf_file(urdf)?;
        let tips: Vec<usize> = model.fingertip_frames().collect();
        if tips.is_empty() {
            return Err(format!("{label}: no fingertip frames").into());
        }
        notes.push_str(&format!(
            "{label}: dexhand FK updates {} body poses and {} frames; {} fingertips\n",
            model.nj(),
            model.frames().len(),
            tips.len()
        ));
        let states = draw_states(&model, 2026);
        let file = o.dir.join(format!("states_{label}.txt"));
        write_states(&model, &tips, &states, &file)?;
        entries.push(Entry {
            label: label.clone(),
            urdf: urdf.clone(),
            model,
            tips,
            states,
            file,
            pin_ns: BTreeMap::new(),
            our_ns: BTreeMap::new(),
        });
    }
    let rows: Vec<&(&str, &str)> = ROWS
        .iter()
        .filter(|(r, _)| o.only.as_deref().is_none_or(|only| only == *r))
        .collect();
    // Runs outermost: a disturbance of a few seconds on the shared machine
    // then touches one run of every model, not every run of one model.
    for run in 0..o.runs {
        for e in &mut entries {
            let theirs = if o.pinocchio_too {
                time_pinocchio(&o.pinocchio, &e.urdf, &e.file, o.repeats, o.only.as_deref())?
            } else {
                BTreeMap::new()
            };
            let ours = time_dexhand(&e.model, &e.tips, &e.states, o.repeats, o.only.as_deref())?;
            for (row, _) in &rows {
                let &(ot, os) = ours.get(*row).ok_or(format!("no `{row}`"))?;
                e.our_ns.entry(row.to_string()).or_default().push(ot);
                if !o.pinocchio_too {
                    continue;
                }
                let &(pt, ps) = theirs
                    .get(*row)
                    .ok_or(format!("pinocchio printed no `{row}`"))?;
                let mismatch = (ps - os).abs() / ps.abs().max(1e-300);
                if mismatch > 1e-9 {
                    return Err(format!(
                        "{}/{row}: checksums differ (pinocchio {ps:e}, dexhand {os:e})",
                        e.label
                    )
                    .into());
                }
                e.pin_ns.entry(row.to_string()).or_default().push(pt);
            }
            eprintln!("{}: run {} of {} done", e.label, run + 1, o.runs);
        }
    }
    let mut table = String::from(
        "| model | row | Pinocchio ns/call | dexhand ns/call | dexhand/Pinocchio |\n\
         | --- | --- | ---: | ---: | ---: |\n",
    );
    for e in &entries {
        for (row, name) in &rows {
            let d = median(e.our_ns[*row].clone());
            let (p, ratio) = match e.pin_ns.get(*row) {
                Some(p) => {
                    let p = median(p.clone());
                    (format!("{p:.0}"), format!("{:.2}", d / p))
                }
                None => ("–".into(), "–".into()),
            };
            table.push_str(&format!(
                "| {} (nq {}) | {name} | {p} | {d:.0} | {ratio} |\n",
                e.label,
                e.model.nq()
            ));
        }
    }
    print!("{table}\n{notes}");
    Ok(())
}
