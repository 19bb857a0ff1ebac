//! Writing a `.fmu` archive: `modelDescription.xml` at the root, the shared
//! library as `binaries/linux64/hand_fmu.so` (FMI 2.0) or
//! `binaries/x86_64-linux/hand_fmu.so` (FMI 3.0), `resources/model.json`,
//! `documentation/index.html`; reproducible (fixed 1980-01-01 timestamps,
//! fixed order and permissions).

use std::io::Write;
use std::path::{Path, PathBuf};

use hand_kinematics::Model;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::engine::{Causality, VariableTable};
use crate::error::{FmuError, Result};
use crate::model_description::{FmiVersion, MODEL_IDENTIFIER};
use crate::resources::MODEL_FILE;
use crate::settings::{Package, Settings};
use quick_xml::escape::escape;

/// File name of the built cdylib (`cargo build -p hand-fmu`).
pub const LIBRARY_FILE: &str = "libhand_fmu.so";

/// Environment variable naming the shared library to package (overrides
/// the search of [`locate_library`]).
pub const LIBRARY_ENV: &str = "DEXHAND_FMU_LIBRARY";

/// Writes the FMI 2.0 co-simulation FMU of `model` under `settings` to
/// `out`, packaging the shared library found by [`locate_library`].
pub fn build_fmu(model: &Model, settings: Settings, out: &Path) -> Result<()> {
    build_fmu_with(model, settings, FmiVersion::Fmi2, &locate_library()?, out)
}

/// As [`build_fmu`] for FMI `version` with an explicit shared library
/// (`libhand_fmu.so`).
pub fn build_fmu_with(
    model: &Model,
    settings: Settings,
    version: FmiVersion,
    library: &Path,
    out: &Path,
) -> Result<()> {
    let package = Package::new(model.clone(), settings)?;
    let binary = std::fs::read(library).map_err(|e| io(library, e))?;
    let bytes = fmu_bytes(&package, &binary, version)?;
    std::fs::write(out, bytes).map_err(|e| io(out, e))
}

/// The `.fmu` archive of `package` for FMI `version` with `binary` as the
/// shared library.
pub fn fmu_bytes(package: &Package, binary: &[u8], version: FmiVersion) -> Result<Vec<u8>> {
    let entries: [(String, Vec<u8>, u32); 4] = [
        (
            "modelDescription.xml".into(),
            version.model_description(package).into_bytes(),
            0o644,
        ),
        (
            format!("{}/{MODEL_IDENTIFIER}.so", version.binary_dir()),
            binary.to_vec(),
            0o755,
        ),
        (
            format!("resources/{MODEL_FILE}"),
            package.to_json()?.into_bytes(),
            0o644,
        ),
        (
            "documentation/index.html".into(),
            documentation(package).into_bytes(),
            0o644,
        ),
    ];
    let mut zip = ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let failed = |e: zip::result::ZipError| FmuError::ResourceAccess {
        path: "fmu archive".into(),
        source: Box::new(e),
    };
    for (name, data, mode) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(mode);
        zip.start_file(name, options).map_err(failed)?;
        zip.write_all(&data)
            .map_err(|e| failed(zip::result::ZipError::Io(e)))?;
    }
    let cursor = zip.finish().map_err(failed)?;
    Ok(cursor.into_inner())
}

/// `documentation/index.html`: the model, the controller law and the
/// variable table.
pub fn documentation(package: &Package) -> String {
    let table = VariableTable::new(&package.model, &package.settings);
    let s = &package.settings;
    let mut rows = String::new();
    for v in table.variables() {
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Independent => "independent",
            Causality::Local => "local",
        };
        let start = v.start.map(|x| format!("{x:?}")).unwrap_or_default();
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{causality}</td><td>{:?}</td><td>{}</td><td>{start}</td><td>{}</td></tr>\n",
            v.value_reference,
            escape(&v.name),
            v.variability,
            v.unit,
            escape(&v.description)
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{name}</title></head><body>\n\
<h1>{name}: dexhand FMU</h1>\n\
<p>FMI co-simulation of the rigid-body dynamics M(q) q&#776; + C(q, q&#775;) q&#775; + G(q) = &tau; + &tau;<sub>passive</sub> \
of {nq} coordinates, integrated by {integrator} with joint stops at an internal step of {step:?} s \
(a communication step h runs &lceil;h / step&rceil; sub-steps). Controller: {controller:?} \
(pd: &tau; = kp (q_ref &minus; q) &minus; kd q&#775;, evaluated each sub-step).</p>\n{model_exchange}\
<table border=\"1\"><tr><th>vr</th><th>name</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table>\n\
</body></html>\n",
        name = escape(&package.model.name),
        nq = package.model.nq(),
        step = s.step,
        integrator = s.integrator.label(),
        controller = s.controller,
        model_exchange = if s.interface.model_exchange() {
            "<p>Model exchange: continuous states x = (q, q&#775;) (c.q, c.qd), derivatives \
der(c.q) = q&#775; and der(c.qd) = q&#776; (the same dynamics and controller, evaluated at the \
state, coordinates pushed against a stop held); one event indicator per finite joint stop \
side (c.to_lower = q &minus; lower, c.to_upper = upper &minus; q), the event update clamps q \
and removes the velocity into the stop; directional derivatives of the state derivatives \
with respect to states and inputs.</p>\n"
        } else {
            ""
        },
    )
}

/// The shared library to package: `$DEXHAND_FMU_LIBRARY` if set, else
/// `libhand_fmu.so` in `deps/` beside the running executable or beside its
/// directory (cargo builds it there with any binary that depends on
/// hand-fmu, so it matches that binary: `target/<profile>/deps/` for a
/// binary, a test or an example in `…/examples/`;
/// `target/<profile>/libhand_fmu.so` is only refreshed by `cargo build -p
/// hand-fmu`), else in the executable's directory or one of its two parents.
/// Errors list the places searched.
pub fn locate_library() -> Result<PathBuf> {
    if let Some(path) = std::env::var_os(LIBRARY_ENV) {
        let path = PathBuf::from(path);
        return if path.is_file() {
            Ok(path)
        } else {
            Err(FmuError::Resource {
                path: path.display().to_string(),
                message: format!("{LIBRARY_ENV} does not name a file"),
            })
        };
    }
    let exe = std::env::current_exe().map_err(|e| io(Path::new("current executable"), e))?;
    let mut searched = Vec::new();
    // deps/ beside the executable, then beside its directory (an example in
    // target/<profile>/examples/ links against target/<profile>/deps/).
    let deps: Vec<PathBuf> = exe
        .ancestors()
        .skip(1)
        .take(2)
        .map(|dir| dir.join("deps"))
        .collect();
    for dir in deps
        .iter()
        .map(PathBuf::as_path)
        .chain(exe.ancestors().skip(1).take(3))
    {
        let candidate = dir.join(LIBRARY_FILE);
        if candidate.is_file() {
            return Ok(candidate);
        }
        searched.push(candidate.display().to_string());
    }
    Err(FmuError::Resource {
        path: LIBRARY_FILE.into(),
        message: format!(
            "not found (run `cargo build -p hand-fmu --release` or set {LIBRARY_ENV}); searched {}",
            searched.join(", ")
        ),
    })
}

fn io(path: &Path, e: std::io::Error) -> FmuError {
    FmuError::ResourceAccess {
        path: path.display().to_string(),
        source: Box::new(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    #[test]
    fn archive_holds_the_four_entries_and_is_reproducible() {
        let package = Package::new(
            hand_kinematics::builtin::seed_finger().unwrap(),
            Settings::default(),
        )
        .unwrap();
        let a = fmu_bytes(&package, b"not really a library", FmiVersion::Fmi2).unwrap();
        assert_eq!(
            a,
            fmu_bytes(&package, b"not really a library", FmiVersion::Fmi2).unwrap()
        );
        let b = fmu_bytes(&package, b"lib", FmiVersion::Fmi3).unwrap();
        let b = zip::ZipArchive::new(std::io::Cursor::new(b)).unwrap();
        assert!(b
            .file_names()
            .any(|n| n == "binaries/x86_64-linux/hand_fmu.so"));
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(a)).unwrap();
        let names: Vec<String> = zip.file_names().map(String::from).collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/hand_fmu.so",
                "resources/model.json",
                "documentation/index.html"
            ]
        );
        let mut json = String::new();
        zip.by_name("resources/model.json")
            .unwrap()
            .read_to_string(&mut json)
            .unwrap();
        assert_eq!(Package::from_json(&json, "zip").unwrap(), package);
        let mut lib = Vec::new();
        zip.by_name("binaries/linux64/hand_fmu.so")
            .unwrap()
            .read_to_end(&mut lib)
            .unwrap();
        assert_eq!(lib, b"not really a library");
        let doc = zip.by_name("documentation/index.html").unwrap().size();
        assert!(doc > 500);
    }
}
