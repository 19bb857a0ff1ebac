//! `dexhand-fmu-reference MODEL none|pd DURATION OUT.csv OUT_INPUTS.json`:
//! the Rust [`Simulator`] run an FMU of the same model and settings must
//! reproduce. Constant inputs: with `pd`, q_ref,ᵢ = lowerᵢ + (0.3 + 0.1·(i
//! mod 4))·(upperᵢ − lowerᵢ); with `none`, τᵢ = 0.002·(1 + i mod 3) N·m.
//! Writes the trajectory CSV ([`hand_dynamics::Trajectory::to_csv`], one
//! row per internal step) and the inputs as `{"<fmu variable>": value}`.

use std::process::ExitCode;

use hand_dynamics::{IntegratorKind, Simulator};
use hand_fmu::{Controller, Package, Settings};

fn run(args: &[String]) -> Result<String, String> {
    let [model, controller, duration, csv, inputs] = args else {
        return Err(
            "usage: dexhand-fmu-reference MODEL none|pd DURATION OUT.csv OUT_INPUTS.json".into(),
        );
    };
    let controller = match controller.as_str() {
        "none" => Controller::None,
        "pd" => Controller::Pd,
        other => return Err(format!("controller `{other}`: expected none or pd")),
    };
    let duration: f64 = duration
        .parse()
        .map_err(|e| format!("duration `{duration}`: {e}"))?;
    let model = hand_kinematics::builtin::load(model).map_err(|e| e.to_string())?;
    let settings = Settings {
        controller,
        ..Settings::default()
    };
    // The model exactly as the FMU reads it from model.json.
    let package = Package::new(model, settings).map_err(|e| e.to_string())?;
    let coordinates = package.model.coordinates();
    let (name, values): (&str, Vec<f64>) = match controller {
        Controller::Pd => (
            "q_ref",
            coordinates
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    let l = c.limits;
                    l.lower + (0.3 + 0.1 * (i % 4) as f64) * (l.upper - l.lower)
                })
                .collect(),
        ),
        Controller::None => (
            "tau",
            (0..coordinates.len())
                .map(|i| 0.002 * (1 + i % 3) as f64)
                .collect(),
        ),
    };
    let map: serde_json::Map<String, serde_json::Value> = coordinates
        .iter()
        .zip(&values)
        .map(|(c, v)| (format!("{}.{name}", c.name), (*v).into()))
        .collect();
    let s = &package.settings;
    let (kp, kd) = (s.kp, s.kd);
    let mut sim = Simulator::new(package.model.clone(), IntegratorKind::Rk4, s.step)
        .map_err(|e| e.to_string())?;
    let trajectory = sim
        .run(duration, |_t, q, qd, tau| match controller {
            Controller::Pd => {
                for i in 0..q.len() {
                    tau[i] = kp * (values[i] - q[i]) - kd * qd[i];
                }
            }
            Controller::None => tau.copy_from_slice(&values),
        })
        .map_err(|e| e.to_string())?;
    let file = std::fs::File::create(csv).map_err(|e| format!("{csv}: {e}"))?;
    trajectory
        .to_csv(std::io::BufWriter::new(file))
        .map_err(|e| e.to_string())?;
    let json = serde_json::to_string_pretty(&map).map_err(|e| e.to_string())?;
    std::fs::write(inputs, json).map_err(|e| format!("{inputs}: {e}"))?;
    Ok(format!(
        "wrote {csv} ({} samples) and {inputs}",
        trajectory.len()
    ))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(message) => {
            println!("{message}");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("dexhand-fmu-reference: {message}");
            ExitCode::FAILURE
        }
    }
}
