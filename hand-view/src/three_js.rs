//! The pinned three.js files the page imports, where it loads them from,
//! and their subresource-integrity hashes.
//!
//! The version is the one `web/package.json` pins; the hashes are the
//! SHA-384 of the npm package's files (the browser tests compare them with
//! the installed package), so the CDN copy and the inlined copy are the
//! same bytes.

use std::path::PathBuf;

use base64::Engine;
use sha2::{Digest, Sha384};

use hand_kinematics::KinematicsError;

use crate::error::{Result, ViewError};

/// The three.js release the page is written for.
pub const THREE_VERSION: &str = "0.170.0";

/// A file of the `three` package that the page imports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ThreeFile {
    /// The import specifier the page's modules use.
    pub specifier: &'static str,
    /// Path inside the npm package.
    pub path: &'static str,
    /// `sha384-…` of the file.
    pub integrity: &'static str,
}

/// The three files: the library, the orbit controls, the label renderer.
pub const THREE_FILES: [ThreeFile; 3] = [
    ThreeFile {
        specifier: "three",
        path: "build/three.module.min.js",
        integrity: "sha384-IDC7sAMAIMB/TZ6dgKKPPAKZ2bXXXP8+FBMBC8cU319eBhKITx+PaalhfDkDNH28",
    },
    ThreeFile {
        specifier: "three/addons/controls/OrbitControls.js",
        path: "examples/jsm/controls/OrbitControls.js",
        integrity: "sha384-aJoe4qqS/DgF2jh9njAuvA6QIveJYoCuYOfYjdFY8P3eawzmc9bEQ40jq2TvOyuP",
    },
    ThreeFile {
        specifier: "three/addons/renderers/CSS2DRenderer.js",
        path: "examples/jsm/renderers/CSS2DRenderer.js",
        integrity: "sha384-9CXQqRjuKfYvfHem9p/LPU6b7PaeeiDuC/gp1qRz3bEV9txWG5wi9XhrkE/0/Dn9",
    },
];

/// Where the page gets three.js.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ThreeSource {
    /// From the package CDN (jsDelivr's npm mirror), each file with its
    /// integrity hash: the page needs the network.
    Cdn,
    /// Inlined from the installed `three` package at this directory (the
    /// `node_modules/three` of `web/`, see [`ThreeSource::installed`]): the
    /// page works offline.
    Inline(PathBuf),
}

impl ThreeSource {
    /// Inline from `hand-view/web/node_modules/three`, which `npm ci` in
    /// `hand-view/web` installs.
    pub fn installed() -> Self {
        Self::Inline(PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/web/node_modules/three"
        )))
    }
}

/// The CDN address of `file`.
pub fn cdn_url(file: &ThreeFile) -> String {
    format!(
        "https://cdn.jsdelivr.net/npm/three@{THREE_VERSION}/{}",
        file.path
    )
}

/// `sha384-<base64>` of `bytes`, the form of an integrity attribute.
pub fn integrity_of(bytes: &[u8]) -> String {
    let digest = Sha384::digest(bytes);
    format!(
        "sha384-{}",
        base64::engine::general_purpose::STANDARD.encode(digest)
    )
}

/// The text of `file` from the package at `package_dir`; an `Err` naming
/// the file when it is missing (with the `npm ci` to run) or is not the
/// pinned release's (its hash differs).
pub fn read_installed(package_dir: &std::path::Path, file: &ThreeFile) -> Result<String> {
    let path = package_dir.join(file.path);
    let what = format!("three.js {THREE_VERSION} file");
    let bytes = std::fs::read(&path).map_err(|source| {
        ViewError::Kinematics(KinematicsError::Io {
            what: format!(
                "{what} (run `npm ci` in hand-view/web, or give the directory of the three package)"
            ),
            path: path.display().to_string(),
            source,
        })
    })?;
    let unusable = |reason: String| ViewError::Unusable {
        what: format!("{what} `{}`", path.display()),
        reason,
    };
    let found = integrity_of(&bytes);
    if found != file.integrity {
        return Err(unusable(format!(
            "its hash {found} is not {} of three {THREE_VERSION}",
            file.integrity
        )));
    }
    String::from_utf8(bytes).map_err(|e| unusable(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrity_is_the_base64_sha384() {
        // SHA-384("abc"), FIPS 180-2 appendix D.1.
        assert_eq!(
            integrity_of(b"abc"),
            "sha384-ywB1P0WjXou1oD1pmsZQBycsMqsO3tFjGotgWkP/W+2AhgcroefMI1i67KE0yCWn"
        );
    }

    #[test]
    fn a_missing_or_foreign_package_is_named() {
        let dir = std::env::temp_dir().join(format!("hand-view-three-{}", std::process::id()));
        let e = read_installed(&dir, &THREE_FILES[0])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("three.module.min.js") && e.contains("npm ci"),
            "{e}"
        );
        std::fs::create_dir_all(dir.join("build")).unwrap();
        std::fs::write(dir.join(THREE_FILES[0].path), "export {};").unwrap();
        let e = read_installed(&dir, &THREE_FILES[0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("is not sha384-"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
