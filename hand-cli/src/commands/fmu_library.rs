//! The shared library `dexhand fmu build` packages: `--library`, else
//! `$DEXHAND_FMU_LIBRARY`, else the FMU runtime built into `dexhand`.

use std::path::{Path, PathBuf};

use hand_fmu::package::LIBRARY_ENV;

use crate::error::{CliError, CliResult};

/// The FMU runtime built into this binary: hand-fmu's `cdylib`, built
/// from the same sources by hand-cli's build script.
pub const EMBEDDED_LIBRARY: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/hand_fmu.so"));

/// The shared library an FMU packages and where it came from.
pub struct Library {
    /// The library's bytes.
    pub bytes: std::borrow::Cow<'static, [u8]>,
    /// `built into dexhand`, or the file read.
    pub origin: String,
}

/// The library to package: the file `given` (`--library`), else the file
/// `$DEXHAND_FMU_LIBRARY` names, else [`EMBEDDED_LIBRARY`]; a file that
/// cannot be read is an error naming it and where its name came from.
pub fn library(given: Option<&Path>) -> CliResult<Library> {
    let named = match given {
        Some(path) => Some((path.to_path_buf(), "--library")),
        None => std::env::var_os(LIBRARY_ENV).map(|p| (PathBuf::from(p), LIBRARY_ENV)),
    };
    match named {
        Some((path, from)) => {
            let bytes = std::fs::read(&path).map_err(|e| CliError::Read {
                what: format!("FMU shared library (from {from})"),
                path: path.display().to_string(),
                source: e.into(),
            })?;
            Ok(Library {
                bytes: bytes.into(),
                origin: path.display().to_string(),
            })
        }
        None => Ok(Library {
            bytes: EMBEDDED_LIBRARY.into(),
            origin: "built into dexhand".into(),
        }),
    }
}
