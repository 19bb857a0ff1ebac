//! Records where cargo puts hand-fmu's shared library in this build: a
//! dependency's `cdylib` is built beside its `rlib` in `deps/` (one rustc
//! run makes both). `dexhand.fmu.build` packages that file into the FMUs it
//! writes when neither `library=` nor `$DEXHAND_FMU_LIBRARY` names another.
//! (A path, not the bytes: `cargo check` and clippy build no `cdylib`.)

use std::path::PathBuf;

fn main() {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    // OUT_DIR is <target>/<profile>/build/<package>-<hash>/out.
    let profile = out
        .ancestors()
        .nth(3)
        .expect("OUT_DIR lies four levels below the target directory");
    let (prefix, suffix) = match std::env::var("CARGO_CFG_TARGET_OS").as_deref() {
        Ok("windows") => ("", ".dll"),
        Ok("macos") => ("lib", ".dylib"),
        _ => ("lib", ".so"),
    };
    let library = profile
        .join("deps")
        .join(format!("{prefix}hand_fmu{suffix}"));
    println!(
        "cargo:rustc-env=DEXHAND_BUILT_FMU_LIBRARY={}",
        library.display()
    );
}
