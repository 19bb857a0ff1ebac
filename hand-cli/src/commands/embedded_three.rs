//! The three.js files built into `dexhand` for the offline page (`view
//! --inline-js`): hand-cli's build script takes them from the pinned npm
//! package (see `build.rs`); empty when the build had no npm package.

use std::path::PathBuf;

use hand_view::three_js::{integrity_of, THREE_FILES, THREE_VERSION};

use crate::error::{CliError, CliResult};

/// `(path inside the package, bytes)` of each file of [`THREE_FILES`], in
/// that order.
const EMBEDDED: [(&str, &[u8]); 3] = [
    (
        "build/three.module.min.js",
        include_bytes!(concat!(env!("OUT_DIR"), "/three/build/three.module.min.js")),
    ),
    (
        "examples/jsm/controls/OrbitControls.js",
        include_bytes!(concat!(
            env!("OUT_DIR"),
            "/three/examples/jsm/controls/OrbitControls.js"
        )),
    ),
    (
        "examples/jsm/renderers/CSS2DRenderer.js",
        include_bytes!(concat!(
            env!("OUT_DIR"),
            "/three/examples/jsm/renderers/CSS2DRenderer.js"
        )),
    ),
];

/// Whether this build carries the three.js files (all of them non-empty).
pub fn available() -> bool {
    EMBEDDED.iter().all(|(_, bytes)| !bytes.is_empty())
}

/// A `three` package folder holding the embedded files, for
/// `ThreeSource::Inline`: `<temp>/dexhand-three-<version>-<uid>/`, written
/// when a file there is missing or not the pinned one (each file's
/// SHA-384 is the pinned hash of hand-view, checked again when read).
pub fn package_dir() -> CliResult<PathBuf> {
    let uid = std::fs::metadata("/proc/self")
        .map(|m| std::os::unix::fs::MetadataExt::uid(&m))
        .unwrap_or(0);
    let dir = std::env::temp_dir().join(format!("dexhand-three-{THREE_VERSION}-{uid}"));
    for (file, (path, bytes)) in THREE_FILES.iter().zip(EMBEDDED) {
        debug_assert_eq!(file.path, path);
        let to = dir.join(path);
        if std::fs::read(&to).is_ok_and(|b| integrity_of(&b) == file.integrity) {
            continue;
        }
        let failed = |e: std::io::Error| CliError::Write {
            what: format!("three.js {THREE_VERSION} file"),
            path: to.display().to_string(),
            source: e.into(),
        };
        std::fs::create_dir_all(to.parent().expect("a file in a folder")).map_err(failed)?;
        let part = to.with_extension(format!("part{}", std::process::id()));
        std::fs::write(&part, bytes).map_err(failed)?;
        std::fs::rename(&part, &to).map_err(failed)?;
    }
    Ok(dir)
}
