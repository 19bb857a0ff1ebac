//! Helpers shared by the ABI tests: the cdylib under test and an unpacked
//! FMU directory.
#![allow(dead_code)]

use std::ffi::CString;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use hand_fmu::{Controller, Package, Settings};

/// The cdylib this `cargo test` built: `deps/libhand_fmu.so` beside the
/// test executable (`target/<profile>/libhand_fmu.so` is only refreshed by
/// `cargo build`), else built here with `cargo build -p hand-fmu --lib`.
pub fn library_path() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap().to_path_buf();
    let fresh = deps.join("libhand_fmu.so");
    if fresh.is_file() {
        return fresh;
    }
    let profile_dir = deps.parent().unwrap().to_path_buf();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = std::process::Command::new(cargo);
    cmd.args(["build", "-p", "hand-fmu", "--lib"]);
    if profile_dir.ends_with("release") {
        cmd.arg("--release");
    }
    assert!(
        cmd.status().unwrap().success(),
        "building the cdylib failed"
    );
    let lib = profile_dir.join("libhand_fmu.so");
    assert!(lib.is_file(), "{} missing", lib.display());
    lib
}

/// An unpacked FMU directory (a space in its name, so the URI is
/// percent-encoded) with `resources/model.json`.
pub struct Unpacked {
    pub dir: PathBuf,
    pub package: Package,
}

impl Unpacked {
    pub fn new(tag: &str, model: &str, controller: Controller) -> Self {
        Self::with_settings(tag, model, Settings::for_controller(controller))
    }

    pub fn with_settings(tag: &str, model: &str, settings: Settings) -> Self {
        let package =
            Package::new(hand_kinematics::builtin::by_name(model).unwrap(), settings).unwrap();
        static INSTANCE: AtomicUsize = AtomicUsize::new(0);
        let instance = INSTANCE.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "dexhand fmu {tag} {} {instance}",
            std::process::id()
        ));
        std::fs::create_dir_all(dir.join("resources")).unwrap();
        std::fs::write(dir.join("resources/model.json"), package.to_json().unwrap()).unwrap();
        Self { dir, package }
    }

    pub fn uri(&self) -> CString {
        let path = self.dir.join("resources");
        CString::new(format!(
            "file://{}",
            path.display().to_string().replace(' ', "%20")
        ))
        .unwrap()
    }

    /// The directory path FMI 3 passes (no URI).
    pub fn path(&self) -> CString {
        CString::new(format!("{}/", self.dir.join("resources").display())).unwrap()
    }

    pub fn vr(&self, name: &str) -> u32 {
        hand_fmu::VariableTable::new(&self.package.model, &self.package.settings)
            .by_name(name)
            .unwrap()
            .value_reference
    }
}

impl Drop for Unpacked {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}
