//! Builds the FMU runtime (hand-fmu's `cdylib`, the `hand_fmu.so` every FMU
//! carries) and puts it in `OUT_DIR/hand_fmu.so`, which `dexhand` embeds
//! with `include_bytes!`: an installed `dexhand` writes working FMUs with
//! nothing beside it.
//!
//! A nested `cargo build --release --lib -p hand-fmu` of this workspace (the
//! same sources and Cargo.lock) into its own target directory,
//! `<target>/fmu-runtime/` (the outer build holds the lock of `<target>`),
//! shared by every profile of the outer build (clippy, check, doc, debug and
//! release builds all embed the one release library, built once and then
//! fresh). The build script reruns when a workspace source file of the
//! library changes (the nested build's dep-info lists them).
//!
//! It also puts the three.js files the offline 3D page inlines (`dexhand
//! view --inline-js`) in `OUT_DIR/three/`, for `dexhand` to embed: from
//! `hand-view/web/node_modules/three` when `npm ci` installed it there, else
//! from the pinned package that `npm pack three@<version>` fetches (npm's
//! own client and cache). Without either the files are left empty, with a
//! cargo warning, and `--inline-js` then needs `--three-dir`. `dexhand`
//! checks their SHA-384 against hand-view's pinned hashes before use.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The three.js release hand-view pins (`hand_view::THREE_VERSION`, the
/// version of `hand-view/web/package.json`).
const THREE_VERSION: &str = "0.170.0";

/// The package files the page inlines (`hand_view::THREE_FILES`).
const THREE_FILES: [&str; 3] = [
    "build/three.module.min.js",
    "examples/jsm/controls/OrbitControls.js",
    "examples/jsm/renderers/CSS2DRenderer.js",
];

fn main() {
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    fmu_runtime(&out_dir);
    three_js(&out_dir);
}

/// `OUT_DIR/three/<file>` for each of [`THREE_FILES`] (empty when no
/// source has them).
fn three_js(out: &Path) {
    let manifest_dir =
        PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let web = manifest_dir.join("../hand-view/web");
    println!(
        "cargo:rerun-if-changed={}",
        web.join("package.json").display()
    );
    let dest = out.join("three");
    let installed = web.join("node_modules/three");
    let from = if THREE_FILES.iter().all(|f| installed.join(f).is_file()) {
        Some(installed)
    } else if THREE_FILES
        .iter()
        .all(|f| dest.join(f).metadata().is_ok_and(|m| m.len() > 0))
    {
        return;
    } else {
        packed_three(out)
    };
    for file in THREE_FILES {
        let to = dest.join(file);
        std::fs::create_dir_all(to.parent().expect("a folder")).expect("OUT_DIR is writable");
        match &from {
            Some(dir) => {
                std::fs::copy(dir.join(file), &to).expect("copying a three.js file");
            }
            None => std::fs::write(&to, b"").expect("OUT_DIR is writable"),
        }
    }
}

/// The `package/` folder of the three tarball `npm pack` fetched into
/// `OUT_DIR/npm`, or None (with a cargo warning) when npm or tar fails.
fn packed_three(out: &Path) -> Option<PathBuf> {
    let npm_dir = out.join("npm");
    std::fs::create_dir_all(&npm_dir).ok()?;
    let spec = format!("three@{THREE_VERSION}");
    let packed = Command::new("npm")
        .args(["pack", "--silent", &spec])
        .current_dir(&npm_dir)
        .output();
    let tarball = match packed {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_string(),
        other => {
            println!(
                "cargo:warning=no three.js {THREE_VERSION} for `dexhand view --inline-js` (npm pack {spec}: {}); \
                 that option will need --three-dir",
                match other {
                    Ok(o) => String::from_utf8_lossy(&o.stderr).trim().to_string(),
                    Err(e) => e.to_string(),
                }
            );
            return None;
        }
    };
    let members: Vec<String> = THREE_FILES.iter().map(|f| format!("package/{f}")).collect();
    let unpacked = Command::new("tar")
        .arg("-xzf")
        .arg(&tarball)
        .args(&members)
        .current_dir(&npm_dir)
        .status();
    if !unpacked.is_ok_and(|s| s.success()) {
        println!("cargo:warning=unpacking {tarball} failed; `dexhand view --inline-js` will need --three-dir");
        return None;
    }
    Some(npm_dir.join("package"))
}

/// `OUT_DIR/hand_fmu.so`: the FMU runtime of the nested build.
fn fmu_runtime(out: &Path) {
    let manifest_dir =
        PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let workspace = manifest_dir
        .parent()
        .expect("hand-cli sits in the workspace");
    let fmu_manifest = workspace.join("hand-fmu").join("Cargo.toml");
    if !fmu_manifest.is_file() {
        panic!(
            "hand-cli builds the FMU runtime from the workspace's hand-fmu, but {} is missing",
            fmu_manifest.display()
        );
    }
    // OUT_DIR is <target>/[<triple>/]<profile>/build/<package>-<hash>/out.
    let nested = target_of(out).join("fmu-runtime");
    let triple = std::env::var("TARGET").expect("cargo sets TARGET");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());

    let status = Command::new(cargo)
        .args(["build", "--release", "--lib", "--quiet", "-p", "hand-fmu"])
        .arg("--manifest-path")
        .arg(&fmu_manifest)
        .arg("--target")
        .arg(&triple)
        .arg("--target-dir")
        .arg(&nested)
        // Not the outer build's wrappers (clippy-driver under `cargo clippy`).
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CLIPPY_ARGS")
        .env_remove("CARGO_TARGET_DIR")
        .status()
        .expect("the nested cargo for the FMU runtime starts");
    assert!(
        status.success(),
        "building the FMU runtime (cargo build --release -p hand-fmu --target-dir {}) failed",
        nested.display()
    );

    let release = nested.join(&triple).join("release");
    let (prefix, suffix) = match std::env::var("CARGO_CFG_TARGET_OS").as_deref() {
        Ok("windows") => ("", ".dll"),
        Ok("macos") => ("lib", ".dylib"),
        _ => ("lib", ".so"),
    };
    let library = release.join(format!("{prefix}hand_fmu{suffix}"));
    std::fs::copy(&library, out.join("hand_fmu.so"))
        .unwrap_or_else(|e| panic!("copying the FMU runtime {}: {e}", library.display()));

    println!(
        "cargo:rerun-if-changed={}",
        workspace.join("Cargo.lock").display()
    );
    println!(
        "cargo:rerun-if-changed={}",
        workspace.join("Cargo.toml").display()
    );
    let dep_info = release.join(format!("{prefix}hand_fmu.d"));
    let text = std::fs::read_to_string(&dep_info)
        .unwrap_or_else(|e| panic!("reading {}: {e}", dep_info.display()));
    for source in dependencies(&text)
        .into_iter()
        .filter(|p| p.starts_with(workspace))
    {
        println!("cargo:rerun-if-changed={}", source.display());
        // The manifest of the crate the source belongs to.
        if let Some(krate) = source.ancestors().find(|a| a.parent() == Some(workspace)) {
            println!(
                "cargo:rerun-if-changed={}",
                krate.join("Cargo.toml").display()
            );
        }
    }
}

/// The target directory above `OUT_DIR`: the ancestor whose child holds
/// `build/` (the profile directory), one level up.
fn target_of(out: &Path) -> PathBuf {
    out.ancestors()
        .find(|a| a.file_name().is_some_and(|n| n == "build"))
        .and_then(Path::parent)
        .and_then(Path::parent)
        .map(|t| {
            // <target>/<triple>/<profile> when cargo was given --target.
            let triple = std::env::var("TARGET").unwrap_or_default();
            if t.file_name().is_some_and(|n| n == triple.as_str()) {
                t.parent().unwrap_or(t).to_path_buf()
            } else {
                t.to_path_buf()
            }
        })
        .expect("OUT_DIR lies under <target>/<profile>/build/")
}

/// The files of a Makefile-style dep-info text (`out: dep dep …`, spaces
/// in names escaped as `\ `).
fn dependencies(text: &str) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for line in text.lines() {
        let Some((_, deps)) = line.split_once(": ") else {
            continue;
        };
        let mut current = String::new();
        let mut chars = deps.chars().peekable();
        while let Some(c) = chars.next() {
            match c {
                '\\' if chars.peek() == Some(&' ') => {
                    current.push(' ');
                    chars.next();
                }
                ' ' => {
                    if !current.is_empty() {
                        files.push(PathBuf::from(std::mem::take(&mut current)));
                    }
                }
                _ => current.push(c),
            }
        }
        if !current.is_empty() {
            files.push(PathBuf::from(current));
        }
    }
    files.sort();
    files.dedup();
    files
}
