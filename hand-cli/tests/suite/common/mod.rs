//! Running the built `dexhand` binary from the end-to-end tests.

#![allow(dead_code)] // each test binary uses its own subset

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs `dexhand ARGS` and returns its output.
pub fn dexhand(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dexhand"))
        .args(args)
        .output()
        .expect("the dexhand binary runs")
}

/// Standard output as text.
pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Runs a command that must succeed and returns its standard output.
pub fn ok(args: &[&str]) -> String {
    let output = dexhand(args);
    assert!(
        output.status.success(),
        "dexhand {args:?} failed: {}",
        stderr(&output)
    );
    stdout(&output)
}

/// Runs a command that must fail cleanly: non-zero exit, no panic, and an
/// `error:` line on stderr that mentions every one of `names`.
pub fn fails(args: &[&str], names: &[&str]) {
    let output = dexhand(args);
    let err = stderr(&output);
    assert!(!output.status.success(), "dexhand {args:?} succeeded");
    assert!(
        !err.contains("panicked"),
        "dexhand {args:?} panicked: {err}"
    );
    assert!(err.starts_with("error:"), "no error line: {err}");
    for name in names {
        assert!(
            err.contains(name),
            "error of {args:?} does not name `{name}`: {err}"
        );
    }
}

/// A fresh scratch directory under `target/tmp/<test binary>/<calling
/// test file>/<name>` (the modules of the binary run at once).
#[track_caller]
pub fn scratch(name: &str) -> PathBuf {
    let caller = std::panic::Location::caller().file();
    let module = std::path::Path::new(caller)
        .file_stem()
        .expect("a source file name");
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(env!("CARGO_CRATE_NAME"))
        .join(module)
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}
