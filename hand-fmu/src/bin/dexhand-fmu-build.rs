//! `dexhand-fmu-build MODEL none|pd OUT.fmu [2|3] [STOP_TIME]`: writes the
//! FMI 2.0 (default) or 3.0 co-simulation FMU of a built-in model name, hand
//! file or URDF, packaging the `libhand_fmu.so` next to this executable (or
//! `$DEXHAND_FMU_LIBRARY`).

use std::path::Path;
use std::process::ExitCode;

use hand_fmu::model_description::FmiVersion;
use hand_fmu::package::{build_fmu_with, locate_library};
use hand_fmu::{Controller, Settings};

fn run(args: &[String]) -> Result<String, String> {
    let [model, controller, out, rest @ ..] = args else {
        return Err("usage: dexhand-fmu-build MODEL none|pd OUT.fmu [2|3] [STOP_TIME]".into());
    };
    let controller = match controller.as_str() {
        "none" => Controller::None,
        "pd" => Controller::Pd,
        other => return Err(format!("controller `{other}`: expected none or pd")),
    };
    let mut settings = Settings {
        controller,
        ..Settings::default()
    };
    let version = match rest.first().map(String::as_str) {
        None | Some("2") => FmiVersion::Fmi2,
        Some("3") => FmiVersion::Fmi3,
        Some(other) => return Err(format!("FMI version `{other}`: expected 2 or 3")),
    };
    if let Some(stop) = rest.get(1) {
        settings.stop_time = stop
            .parse()
            .map_err(|e| format!("stop time `{stop}`: {e}"))?;
    }
    let model = hand_kinematics::builtin::load(model).map_err(|e| e.to_string())?;
    let library = locate_library().map_err(|e| e.to_string())?;
    build_fmu_with(&model, settings, version, &library, Path::new(out))
        .map_err(|e| e.to_string())?;
    Ok(format!(
        "wrote {out} ({}, {} coordinates)",
        model.name,
        model.nq()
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
            eprintln!("dexhand-fmu-build: {message}");
            ExitCode::FAILURE
        }
    }
}
