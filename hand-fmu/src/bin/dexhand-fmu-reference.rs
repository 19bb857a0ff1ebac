//! `dexhand-fmu-reference MODEL none|pd|computed-torque DURATION OUT.csv
//! OUT_INPUTS.json [implicit|rk4|euler [STEP]]`: the Rust [`Simulator`]
//! run, with the same `hand-control` law and integrator (default the
//! FMU's: implicit in the velocity at 1 ms, the PD gains as its linear
//! feedback), that an FMU of the same model and settings must
//! reproduce (plumbing: it checks the FMU's sub-stepping, variables and
//! ABI, not the law). Constant inputs: with a controller, q_ref,ᵢ =
//! lowerᵢ + (0.3 + 0.1·(i mod 4))·(upperᵢ − lowerᵢ) and per finger k the
//! force set-point F_d = (0, 0.02, −0.01) N; with `none`, τᵢ = 0.002·(1 + i
//! mod 3) N·m; always the external fingertip force F_ext = (0.03, −0.02,
//! 0.01)·(1 + k mod 2) N. The fingertip forces enter as Jᵀ F computed here
//! independently of the FMU's Jacobian path, by RNEA with external wrenches:
//! Jᵀ F = G(q) − RNEA(q, 0, 0; F). Writes the trajectory CSV
//! ([`hand_dynamics::Trajectory::to_csv`], one row per internal step) and
//! the inputs as `{"<fmu variable>": value}`. The run starts where the
//! FMU does: q₀ = `hand_fmu::engine::start_posture`, at rest.

use std::process::ExitCode;

use hand_control::{ComputedTorque, ControlError, HybridPostureForce, Reference, State};
use hand_dynamics::{
    gravity, rnea_with_wrenches, DynamicsData, ExternalWrench, IntegratorKind, Simulator,
};
use hand_fmu::{Controller, Package, Settings};
use nalgebra::Vector3;

/// External force on the fingertip of finger `k` (N).
fn external_force(k: usize) -> [f64; 3] {
    let scale = (1 + k % 2) as f64;
    [0.03 * scale, -0.02 * scale, 0.01 * scale]
}

/// Force set-point of every fingertip (N).
const FORCE_SETPOINT: [f64; 3] = [0.0, 0.02, -0.01];

fn run(args: &[String]) -> Result<String, String> {
    let (model, controller, duration, csv, inputs, integrator, step) = match args {
        [model, controller, duration, csv, inputs, rest @ ..] if rest.len() <= 2 => (
            model,
            controller,
            duration,
            csv,
            inputs,
            rest.first(),
            rest.get(1),
        ),
        _ => {
            return Err(
                "usage: dexhand-fmu-reference MODEL none|pd|computed-torque DURATION \
                 OUT.csv OUT_INPUTS.json [implicit|rk4|euler [STEP]]"
                    .into(),
            )
        }
    };
    let controller = match controller.as_str() {
        "none" => Controller::None,
        "pd" => Controller::Pd,
        "computed-torque" => Controller::ComputedTorque,
        other => {
            return Err(format!(
                "controller `{other}`: expected none, pd or computed-torque"
            ))
        }
    };
    let duration: f64 = duration
        .parse()
        .map_err(|e| format!("duration `{duration}`: {e}"))?;
    let mut kind = IntegratorKind::ImplicitVelocity;
    if let Some(name) = integrator {
        kind = match name.as_str() {
            "implicit" => IntegratorKind::ImplicitVelocity,
            "rk4" => IntegratorKind::Rk4,
            "euler" => IntegratorKind::SemiImplicitEuler,
            other => {
                return Err(format!(
                    "integrator `{other}`: expected implicit, rk4 or euler"
                ))
            }
        };
    }
    let model = hand_kinematics::builtin::load(model).map_err(|e| e.to_string())?;
    // The default gains of `dexhand fmu build`, derived from the model.
    let (mut settings, _) = Settings::for_model(&model, controller, kind, Default::default())
        .map_err(|e| e.to_string())?;
    if let Some(step) = step {
        settings.step = step.parse().map_err(|e| format!("step `{step}`: {e}"))?;
    }
    // The model exactly as the FMU reads it from model.json.
    let package = Package::new(model, settings).map_err(|e| e.to_string())?;
    let model = &package.model;
    let coordinates = model.coordinates();
    let (name, values): (&str, Vec<f64>) = match controller {
        Controller::Pd | Controller::ComputedTorque => (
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
    let mut map: serde_json::Map<String, serde_json::Value> = coordinates
        .iter()
        .zip(&values)
        .map(|(c, v)| (format!("{}.{name}", c.name), (*v).into()))
        .collect();
    let mut wrenches = Vec::new();
    for (k, finger) in model.fingers().iter().enumerate() {
        let mut force = external_force(k);
        let mut groups = vec![("f_ext", external_force(k))];
        if controller != Controller::None {
            groups.push(("f_ref", FORCE_SETPOINT));
            for (f, d) in force.iter_mut().zip(FORCE_SETPOINT) {
                *f += d;
            }
        }
        for (group, value) in groups {
            for (axis, v) in ["x", "y", "z"].iter().zip(value) {
                map.insert(format!("{}.{group}_{axis}", finger.name), v.into());
            }
        }
        wrenches.push(ExternalWrench {
            frame: finger.tip_frame,
            force: Vector3::from(force),
            torque: Vector3::zeros(),
        });
    }
    let s = &package.settings;
    let n = model.nq();
    let (kp, kd) = (s.kp.per_coordinate(n), s.kd.per_coordinate(n));
    // The laws of hand-control with no fingertip set-points: every
    // fingertip force enters below through RNEA with external wrenches.
    let mut law: Option<Box<dyn hand_control::Controller>> = match controller {
        Controller::Pd => Some(Box::new(
            HybridPostureForce::new(model, &kp, &kd, false).map_err(|e| e.to_string())?,
        )),
        Controller::ComputedTorque => {
            let mut law = ComputedTorque::new(model, &kp, &kd).map_err(|e| e.to_string())?;
            // The FMU's implicit step takes the damping implicitly.
            if s.integrator == IntegratorKind::ImplicitVelocity {
                law.set_implicit_damping_step(s.step)
                    .map_err(|e| e.to_string())?;
            }
            Some(Box::new(law))
        }
        Controller::None => None,
    };
    let mut reference = Reference::new(model);
    reference.q.copy_from_slice(&values);
    let mut data = DynamicsData::new(model);
    let (zero, mut forces) = (vec![0.0; n], vec![0.0; n]);
    let mut sim = Simulator::new(model.clone(), s.integrator, s.step).map_err(|e| e.to_string())?;
    // The FMU hands the PD gains to the implicit step as its linear feedback.
    if controller == Controller::Pd && s.integrator == IntegratorKind::ImplicitVelocity {
        sim.set_linear_feedback(&kp, &kd)
            .map_err(|e| e.to_string())?;
    }
    // The FMU's default start: q₀ away from the stops, at rest.
    sim.set_state(&hand_fmu::engine::start_posture(model), &zero)
        .map_err(|e| e.to_string())?;
    let trajectory = sim
        .try_run(duration, |t, q, qd, tau| -> Result<(), ControlError> {
            match &mut law {
                Some(law) => {
                    law.torque(model, &mut data, &State::new(t, q, qd), &reference, tau)?
                }
                None => tau.copy_from_slice(&values),
            }
            // Jᵀ F = G − RNEA(q, 0, 0; F).
            forces.copy_from_slice(gravity(model, &mut data, q)?);
            let with = rnea_with_wrenches(model, &mut data, q, &zero, &zero, &wrenches)?;
            for i in 0..n {
                tau[i] += forces[i] - with[i];
            }
            Ok(())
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
