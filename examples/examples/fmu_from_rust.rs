//! An FMI co-simulation FMU of the seed hand built from Rust with hand-fmu:
//! the plant under joint PD at the model's default gains, integrated
//! implicitly at 1 ms, packaged for FMI 2.0 and 3.0 into
//! `dexhand-fmu-example/` of the temporary directory with the FMU runtime
//! library (`libhand_fmu.so`, which cargo builds beside any binary that
//! depends on hand-fmu; `DEXHAND_FMU_LIBRARY` names another). The check:
//! each archive holds `modelDescription.xml` naming the model and the
//! library, byte for byte.
//!
//! `cargo run --release -p dexhand-examples --example fmu_from_rust`

use std::error::Error;
use std::io::Read;

use hand_dynamics::IntegratorKind;
use hand_fmu::model_description::MODEL_IDENTIFIER;
use hand_fmu::package::{fmu_bytes, locate_library};
use hand_fmu::{Controller, FmiVersion, Package, Settings, VariableTable};

fn main() -> Result<(), Box<dyn Error>> {
    let model = hand_kinematics::builtin::seed_hand()?;
    let (settings, _gains) = Settings::for_model(
        &model,
        Controller::Pd,
        IntegratorKind::ImplicitVelocity,
        Default::default(),
    )?;
    let package = Package::new(model, settings)?;
    // The runtime library cargo built beside this binary (or $DEXHAND_FMU_LIBRARY).
    let library_path = locate_library()?;
    let library = std::fs::read(&library_path)?;
    println!(
        "{}: {} coordinates, {} variables, library {} ({} kB)",
        package.model.name,
        package.model.nq(),
        VariableTable::new(&package.model, &package.settings).len(),
        library_path.display(),
        library.len() / 1024
    );

    let dir = std::env::temp_dir().join("dexhand-fmu-example");
    std::fs::create_dir_all(&dir)?;
    for (version, file) in [
        (FmiVersion::Fmi2, "seed_hand_fmi2.fmu"),
        (FmiVersion::Fmi3, "seed_hand_fmi3.fmu"),
    ] {
        let path = dir.join(file);
        std::fs::write(&path, fmu_bytes(&package, &library, version)?)?;

        let mut archive = zip::ZipArchive::new(std::fs::File::open(&path)?)?;
        let mut description = String::new();
        archive
            .by_name("modelDescription.xml")?
            .read_to_string(&mut description)?;
        let binary_name = format!("{}/{MODEL_IDENTIFIER}.so", version.binary_dir());
        let mut binary = Vec::new();
        archive.by_name(&binary_name)?.read_to_end(&mut binary)?;
        println!(
            "wrote {} ({} kB): {} entries, modelDescription.xml {} B, {binary_name} {} kB",
            path.display(),
            std::fs::metadata(&path)?.len() / 1024,
            archive.len(),
            description.len(),
            binary.len() / 1024
        );
        if !description.contains(&package.model.name) || binary != library {
            return Err(format!("{}: wrong model description or library", path.display()).into());
        }
    }
    Ok(())
}
