//! `dexhand-fmu-build MODEL none|pd OUT.fmu [STOP_TIME]`: writes the FMI 2.0
//! co-simulation FMU of a built-in model name, hand file or URDF, packaging
//! the `libhand_fmu.so` next to this executable (or `$DEXHAND_FMU_LIBRARY`).

use std::path::Path;
use std::process::ExitCode;

use hand_fmu::{package::build_fmu, Controller, Settings};

fn run(args: &[String]) -> Result<String, String> {
    let [model, controller, out, rest @ ..] = args else {
        return Err("usage: dexhand-fmu-build MODEL none|pd OUT.fmu [STOP_TIME]".into());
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
    if let Some(stop) = rest.first() {
        settings.stop_time = stop
            .parse()
            .map_err(|e| format!("stop time `{stop}`: {e}"))?;
    }
    let model = hand_kinematics::builtin::load(model).map_err(|e| e.to_string())?;
    build_fmu(&model, settings, Path::new(out)).map_err(|e| e.to_string())?;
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
