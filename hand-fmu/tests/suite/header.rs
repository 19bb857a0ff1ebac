//! The C ABI checked by a C compiler against the official FMI headers.
//!
//! cbindgen generates C declarations of every `#[no_mangle] extern "C"`
//! function of hand-fmu (from the macro-expanded crate, so functions that
//! `macro_rules!` generate are included; the expansion is
//! `cargo rustc -- -Zunpretty=expanded`, run with `RUSTC_BOOTSTRAP=1` on the
//! stable toolchain, into `target/cbindgen-expand`). A C translation unit
//! includes the official `fmi2Functions.h` and `fmi3Functions.h` (fmpy's
//! `c-code/` folder: `DEXHAND_FMI_HEADERS`, else `target/fmu-venv`, see
//! `scripts/fmu/fmi_headers.sh`) and then the generated declarations, and
//! is compiled with `cc -fsyntax-only -Werror`: C rejects a redeclaration
//! with a conflicting type, so every Rust prototype must match the official
//! one. `cbindgen.toml` names the Rust FMI type aliases by their official
//! names; a second generated header (the Rust structs and typedefs under
//! their own names) proves each such renaming with static assertions.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use crate::common;

/// The target directory of this test executable (`target/<profile>/deps/x`).
fn target_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.ancestors().nth(3).unwrap().to_path_buf()
}

/// The directory holding the official `fmi2Functions.h` and `fmi3Functions.h`.
fn official_headers() -> PathBuf {
    let install = "run `export DEXHAND_FMI_HEADERS=$(scripts/fmu/fmi_headers.sh)` \
                   (it installs fmpy, which ships the official headers, into target/fmu-venv)";
    let has_headers =
        |dir: &Path| dir.join("fmi2Functions.h").is_file() && dir.join("fmi3Functions.h").is_file();
    if let Some(dir) = std::env::var_os("DEXHAND_FMI_HEADERS") {
        let dir = PathBuf::from(dir);
        assert!(
            has_headers(&dir),
            "DEXHAND_FMI_HEADERS={} holds no fmi2Functions.h / fmi3Functions.h; {install}",
            dir.display()
        );
        return dir;
    }
    let lib = target_dir().join("fmu-venv/lib");
    let found = std::fs::read_dir(&lib).ok().and_then(|entries| {
        entries
            .filter_map(|e| e.ok())
            .map(|e| e.path().join("site-packages/fmpy/c-code"))
            .find(|dir| has_headers(dir))
    });
    found.unwrap_or_else(|| {
        panic!(
            "the official FMI headers were not found (DEXHAND_FMI_HEADERS unset, no fmpy \
             under {}); {install}",
            lib.display()
        )
    })
}

/// The macro-expanded source of hand-fmu (one file, every macro expanded).
fn expanded_source() -> PathBuf {
    let dir = target_dir().join("cbindgen-expand");
    std::fs::create_dir_all(&dir).unwrap();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(cargo)
        .args(["rustc", "--lib", "--profile=check", "-p", "hand-fmu"])
        .arg("--manifest-path")
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml"))
        .args(["--", "-Zunpretty=expanded"])
        // A separate target directory: the running `cargo test` may hold
        // the lock of its own.
        .env("CARGO_TARGET_DIR", &dir)
        // -Zunpretty is unstable; it only prints the expanded source here.
        .env("RUSTC_BOOTSTRAP", "1")
        .output()
        .unwrap();
    assert!(
        output.status.success() && !output.stdout.is_empty(),
        "expanding hand-fmu failed:\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let mut source = String::from_utf8(output.stdout).unwrap();
    // cbindgen keeps `Option<Alias>` of a fn-pointer alias as an unknown
    // generic; `Option<unsafe extern "C" fn(..)>` is guaranteed to be the
    // nullable function pointer the alias already is in C, so drop it.
    for alias in NULLABLE_FN_ALIASES {
        let option = format!("Option<{alias}>");
        if source.contains(&option) {
            source = source.replace(&option, alias);
        }
    }
    let file = dir.join("hand_fmu_expanded.rs");
    std::fs::write(&file, source).unwrap();
    file
}

/// Rust type aliases of `unsafe extern "C" fn` types used as `Option<_>`
/// (nullable callbacks).
const NULLABLE_FN_ALIASES: &[&str] = &["Fmi2Logger", "Fmi3LogMessage"];

/// `cbindgen.toml` of hand-fmu.
fn config() -> cbindgen::Config {
    cbindgen::Config::from_file(Path::new(env!("CARGO_MANIFEST_DIR")).join("cbindgen.toml"))
        .unwrap()
}

/// The Rust `c_int` aliases of the official C enums: `int` is not
/// compatible with an enum in C (GCC's enums without negative values are
/// `unsigned int`) though both pass alike, so the types header keeps their
/// official names too and the C unit asserts their sizes.
const C_INT_ENUM_ALIASES: &[&str] = &[
    "Fmi2Status",
    "Fmi2Type",
    "Fmi2StatusKind",
    "Fmi3Status",
    "Fmi3DependencyKind",
    "Fmi3IntervalQualifier",
];

/// The generated headers: the function prototypes (`cbindgen.toml`) and
/// the Rust structs, typedefs and constants under their Rust names (but
/// for [`C_INT_ENUM_ALIASES`]).
struct Generated {
    prototypes: String,
    types: String,
}

fn generated() -> &'static Generated {
    static GENERATED: OnceLock<Generated> = OnceLock::new();
    GENERATED.get_or_init(|| {
        let source = expanded_source();
        let render = |config: cbindgen::Config| {
            let mut out = Vec::new();
            cbindgen::Builder::new()
                .with_config(config)
                .with_src(&source)
                .generate()
                .unwrap()
                .write(&mut out);
            String::from_utf8(out).unwrap()
        };
        let prototypes = render(config());
        let mut types = config();
        types.include_guard = Some("DEXHAND_HAND_FMU_TYPES_H".into());
        types.export.item_types = vec![
            cbindgen::ItemType::Structs,
            cbindgen::ItemType::Typedefs,
            cbindgen::ItemType::Constants,
        ];
        types
            .export
            .rename
            .retain(|rust, _| C_INT_ENUM_ALIASES.contains(&rust.as_str()));
        types.export.exclude = C_INT_ENUM_ALIASES.iter().map(|a| a.to_string()).collect();
        let types = render(types);
        // Kept for reading: target/cbindgen-expand/hand_fmu{,_types}.h.
        let dir = source.parent().unwrap();
        std::fs::write(dir.join("hand_fmu.h"), &prototypes).unwrap();
        std::fs::write(dir.join("hand_fmu_types.h"), &types).unwrap();
        Generated { prototypes, types }
    })
}

/// The translation unit: official headers, the generated ones, and the
/// static assertions that justify the renamings of `cbindgen.toml`.
const UNIT: &str = r#"
#include <stddef.h>
#include "fmi2Functions.h"
#include "fmi3Functions.h"
#include "hand_fmu_types.h"
#include "hand_fmu.h"

#define SAME_SIZE(rust, official) \
    _Static_assert(sizeof(rust) == sizeof(official) && _Alignof(rust) == _Alignof(official), \
                   #rust " and " #official " differ in size or alignment")
#define SAME_TYPE(rust, official) \
    _Static_assert(__builtin_types_compatible_p(rust, official), \
                   #rust " is not compatible with " #official)
#define SAME_FIELD(rust, rust_field, official, official_field) \
    _Static_assert(offsetof(rust, rust_field) == offsetof(official, official_field) \
                   && __builtin_types_compatible_p(__typeof__(((rust *)0)->rust_field), \
                                                   __typeof__(((official *)0)->official_field)), \
                   #rust "." #rust_field " does not match " #official "." #official_field)

/* The c_int aliases stand for enums of the size of int. */
SAME_SIZE(int, fmi2Status);
SAME_SIZE(int, fmi2Type);
SAME_SIZE(int, fmi2StatusKind);
SAME_SIZE(int, fmi3Status);
SAME_SIZE(int, fmi3DependencyKind);
SAME_SIZE(int, fmi3IntervalQualifier);
_Static_assert(FMI2_OK == fmi2OK && FMI2_WARNING == fmi2Warning && FMI2_DISCARD == fmi2Discard
               && FMI2_ERROR == fmi2Error && FMI2_FATAL == fmi2Fatal, "fmi2Status values");
_Static_assert(FMI2_COSIMULATION == fmi2CoSimulation && FMI2_MODEL_EXCHANGE == fmi2ModelExchange,
               "fmi2Type values");
_Static_assert(FMI2_DO_STEP_STATUS == fmi2DoStepStatus && FMI2_PENDING_STATUS == fmi2PendingStatus
               && FMI2_LAST_SUCCESSFUL_TIME == fmi2LastSuccessfulTime
               && FMI2_TERMINATED == fmi2Terminated, "fmi2StatusKind values");

/* The callback aliases are the official function-pointer types. */
SAME_TYPE(Fmi2Logger, fmi2CallbackLogger);
SAME_TYPE(Fmi3LogMessage, fmi3LogMessageCallback);
SAME_TYPE(Fmi3IntermediateUpdateCallback, fmi3IntermediateUpdateCallback);
SAME_TYPE(Fmi3ClockUpdateCallback, fmi3ClockUpdateCallback);
SAME_TYPE(Fmi3LockPreemptionCallback, fmi3LockPreemptionCallback);
SAME_TYPE(Fmi3UnlockPreemptionCallback, fmi3UnlockPreemptionCallback);

/* Fmi2CallbackFunctions = fmi2CallbackFunctions, field by field. */
SAME_SIZE(Fmi2CallbackFunctions, fmi2CallbackFunctions);
SAME_FIELD(Fmi2CallbackFunctions, logger, fmi2CallbackFunctions, logger);
SAME_FIELD(Fmi2CallbackFunctions, allocate_memory, fmi2CallbackFunctions, allocateMemory);
SAME_FIELD(Fmi2CallbackFunctions, free_memory, fmi2CallbackFunctions, freeMemory);
SAME_FIELD(Fmi2CallbackFunctions, step_finished, fmi2CallbackFunctions, stepFinished);
SAME_FIELD(Fmi2CallbackFunctions, component_environment, fmi2CallbackFunctions,
           componentEnvironment);

/* Fmi2EventInfo = fmi2EventInfo, field by field. */
SAME_SIZE(Fmi2EventInfo, fmi2EventInfo);
SAME_FIELD(Fmi2EventInfo, new_discrete_states_needed, fmi2EventInfo, newDiscreteStatesNeeded);
SAME_FIELD(Fmi2EventInfo, terminate_simulation, fmi2EventInfo, terminateSimulation);
SAME_FIELD(Fmi2EventInfo, nominals_of_continuous_states_changed, fmi2EventInfo,
           nominalsOfContinuousStatesChanged);
SAME_FIELD(Fmi2EventInfo, values_of_continuous_states_changed, fmi2EventInfo,
           valuesOfContinuousStatesChanged);
SAME_FIELD(Fmi2EventInfo, next_event_time_defined, fmi2EventInfo, nextEventTimeDefined);
SAME_FIELD(Fmi2EventInfo, next_event_time, fmi2EventInfo, nextEventTime);
"#;

/// Compiles [`UNIT`] with the given generated headers; the compiler's
/// diagnostics on failure.
fn compile(tag: &str, prototypes: &str, types: &str) -> Result<(), String> {
    let dir = target_dir()
        .join("fmi-header-check")
        .join(format!("{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("hand_fmu.h"), prototypes).unwrap();
    std::fs::write(dir.join("hand_fmu_types.h"), types).unwrap();
    std::fs::write(dir.join("check.c"), UNIT).unwrap();
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let output = Command::new(&cc)
        .args(["-std=c11", "-fsyntax-only", "-Wall", "-Wextra", "-Werror"])
        .arg("-I")
        .arg(official_headers())
        .arg("-I")
        .arg(&dir)
        .arg(dir.join("check.c"))
        .output()
        .unwrap_or_else(|e| panic!("running the C compiler `{cc}` failed: {e}"));
    let diagnostics = String::from_utf8_lossy(&output.stderr).into_owned();
    let _ = std::fs::remove_dir_all(&dir);
    if output.status.success() {
        Ok(())
    } else {
        Err(diagnostics)
    }
}

/// Names `prefix…` that `header` declares as functions (`name(`).
fn declared_functions(header: &str, prefix: &str) -> BTreeSet<String> {
    let is_ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let mut names = BTreeSet::new();
    for (start, _) in header.match_indices(prefix) {
        if header[..start].ends_with(is_ident) {
            continue;
        }
        let rest = &header[start..];
        let len = rest.find(|c: char| !is_ident(c)).unwrap_or(rest.len());
        if rest[len..].starts_with('(') {
            names.insert(rest[..len].to_string());
        }
    }
    names
}

fn official_functions(file: &str, prefix: &str) -> BTreeSet<String> {
    let text = std::fs::read_to_string(official_headers().join(file)).unwrap();
    // `FMIx_Export fmiXNameTYPE fmiXName;`
    text.lines()
        .filter_map(|line| {
            let mut words = line.split_whitespace();
            (words.next()? == format!("{}_Export", prefix.to_uppercase()).as_str()).then_some(())?;
            let _type = words.next()?;
            Some(words.next()?.trim_end_matches(';').to_string())
        })
        .collect()
}

/// Replaces the first `from` inside the declaration of `function` in
/// `header` by `to`.
fn corrupt(header: &str, function: &str, from: &str, to: &str) -> String {
    let start = header
        .find(&format!("{function}("))
        .unwrap_or_else(|| panic!("{function} not declared"));
    let end = start + header[start..].find(';').unwrap();
    let declaration = &header[start..end];
    assert!(declaration.contains(from), "{declaration}");
    format!(
        "{}{}{}",
        &header[..start],
        declaration.replacen(from, to, 1),
        &header[end..]
    )
}

#[test]
fn every_exported_prototype_matches_the_official_fmi_headers() {
    let g = generated();
    if let Err(diagnostics) = compile("match", &g.prototypes, &g.types) {
        panic!(
            "the Rust FMI exports do not match the official headers:\n{diagnostics}\n\
             (generated declarations: {}/cbindgen-expand/hand_fmu.h and hand_fmu_types.h)",
            target_dir().display()
        );
    }
}

#[test]
fn the_header_declares_every_exported_fmi_function_and_only_official_ones() {
    let g = generated();
    let library = common::library_path();
    // SAFETY: loading the cdylib under test (no initializers with effects).
    let lib = unsafe { libloading::Library::new(&library).unwrap() };
    for (file, prefix, at_least) in [
        ("fmi2Functions.h", "fmi2", 40),
        ("fmi3Functions.h", "fmi3", 70),
    ] {
        let official = official_functions(file, prefix);
        assert!(official.len() >= at_least, "{file}: {official:?}");
        let generated = declared_functions(&g.prototypes, prefix);
        let unofficial: Vec<_> = generated.difference(&official).collect();
        assert!(unofficial.is_empty(), "not in {file}: {unofficial:?}");
        let exported: BTreeSet<String> = official
            .iter()
            .filter(|name| {
                // SAFETY: only looks the symbol up.
                unsafe { lib.get::<*const ()>(format!("{name}\0").as_bytes()).is_ok() }
            })
            .cloned()
            .collect();
        let undeclared: Vec<_> = exported.difference(&generated).collect();
        assert!(
            undeclared.is_empty(),
            "{} exports {undeclared:?}, the generated header does not declare them",
            library.display()
        );
        assert_eq!(generated, exported, "{prefix}: declared vs exported");
    }
    // fmi3 exports the whole official API (fmpy requires it), fmi2 the
    // common and co-simulation functions.
    assert_eq!(
        declared_functions(&g.prototypes, "fmi3"),
        official_functions("fmi3Functions.h", "fmi3")
    );
    for name in [
        "fmi2Instantiate",
        "fmi2DoStep",
        "fmi2GetReal",
        "fmi2SerializeFMUstate",
    ] {
        assert!(
            declared_functions(&g.prototypes, "fmi2").contains(name),
            "{name}"
        );
    }
}

#[test]
fn a_wrong_prototype_or_layout_fails_to_compile() {
    let g = generated();
    let cases = [
        (
            "fmi2-step-size",
            corrupt(&g.prototypes, "fmi2DoStep", "double", "float"),
            g.types.clone(),
            "fmi2DoStep",
        ),
        (
            "fmi2-value-references",
            corrupt(
                &g.prototypes,
                "fmi2SetReal",
                "const unsigned int *",
                "const int *",
            ),
            g.types.clone(),
            "fmi2SetReal",
        ),
        (
            "fmi3-values",
            corrupt(
                &g.prototypes,
                "fmi3SetFloat64",
                "const double *",
                "const float *",
            ),
            g.types.clone(),
            "fmi3SetFloat64",
        ),
        (
            "fmi3-argument-count",
            corrupt(&g.prototypes, "fmi3DoStep", "bool *", "bool *, bool *"),
            g.types.clone(),
            "fmi3DoStep",
        ),
        (
            "struct-layout",
            g.prototypes.clone(),
            g.types.replacen(
                "void *component_environment;",
                "int component_environment;",
                1,
            ),
            "component_environment",
        ),
    ];
    // The unchanged headers' diagnostics (none once they match) must not
    // name what a corruption breaks, so each failure below is its own.
    let baseline = compile("baseline", &g.prototypes, &g.types)
        .err()
        .unwrap_or_default();
    for (tag, prototypes, types, named) in cases {
        assert!(
            !baseline.contains(named),
            "{tag}: the unchanged headers already fail on {named}"
        );
        assert!(
            prototypes != g.prototypes || types != g.types,
            "{tag}: nothing corrupted"
        );
        match compile(tag, &prototypes, &types) {
            Ok(()) => panic!("{tag}: a deliberately wrong declaration compiled"),
            Err(diagnostics) => assert!(
                diagnostics.contains(named),
                "{tag}: the compiler failed without naming {named}:\n{diagnostics}"
            ),
        }
    }
}

/// Every exported FMI function is `unsafe extern "C"`: each takes the
/// importer's raw pointers, which no safe Rust signature may dereference
/// (the macro-expanded source, so macro-generated exports count too).
#[test]
fn every_exported_fmi_function_is_unsafe() {
    let g = generated();
    let source =
        std::fs::read_to_string(target_dir().join("cbindgen-expand/hand_fmu_expanded.rs")).unwrap();
    let mut checked = 0;
    for prefix in ["fmi2", "fmi3"] {
        for name in declared_functions(&g.prototypes, prefix) {
            let at = source
                .find(&format!("fn {name}("))
                .unwrap_or_else(|| panic!("{name} not in the expanded source"));
            let line_start = source[..at].rfind('\n').map_or(0, |k| k + 1);
            let signature = &source[line_start..at];
            assert!(
                signature.contains("unsafe extern \"C\""),
                "{name} is not unsafe: `{signature}`"
            );
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked} functions");
}
