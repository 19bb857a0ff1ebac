//! `dexhand fmu build`: the archive it writes holds the layout of its FMI
//! version, the library it names, and the packaged model and settings;
//! bad arguments and a missing library fail with errors naming them; a
//! copy of the binary alone packages the FMU runtime built into it.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::common::scratch;
use hand_fmu::model_description::{fmi2_guid, fmi3_token};
use hand_fmu::{Controller, Gains, Package, Settings, VariableTable};

/// The `libhand_fmu.so` cargo built together with this `dexhand`
/// (`deps/` beside it), else built here by `cargo build -p hand-fmu`.
fn library() -> PathBuf {
    let exe = Path::new(env!("CARGO_BIN_EXE_dexhand"));
    let profile = exe.parent().expect("profile dir");
    let fresh = profile.join("deps").join("libhand_fmu.so");
    if fresh.is_file() {
        return fresh;
    }
    let mut cmd = Command::new(env!("CARGO"));
    cmd.args(["build", "-p", "hand-fmu", "--lib"]);
    if profile.ends_with("release") {
        cmd.arg("--release");
    }
    assert!(
        cmd.status().expect("cargo runs").success(),
        "cargo build -p hand-fmu failed"
    );
    let lib = profile.join("libhand_fmu.so");
    assert!(lib.is_file(), "{} missing", lib.display());
    lib
}

fn dexhand(args: &[&str], library: Option<&Path>) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_dexhand"));
    cmd.args(args);
    match library {
        Some(lib) => cmd.env("DEXHAND_FMU_LIBRARY", lib),
        None => cmd.env_remove("DEXHAND_FMU_LIBRARY"),
    };
    cmd.output().expect("the dexhand binary runs")
}

fn entry(zip: &mut zip::ZipArchive<std::fs::File>, name: &str) -> Vec<u8> {
    let mut bytes = Vec::new();
    zip.by_name(name)
        .unwrap_or_else(|_| panic!("{name} missing from the FMU"))
        .read_to_end(&mut bytes)
        .expect("entry reads");
    bytes
}

/// Fails cleanly: non-zero exit, no panic, stderr names every one of `names`.
fn fails(output: &Output, names: &[&str]) {
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "succeeded: {err}");
    assert!(!err.contains("panicked"), "panicked: {err}");
    assert!(err.starts_with("error"), "no error line: {err}");
    for name in names {
        assert!(err.contains(name), "error does not name `{name}`: {err}");
    }
}

#[test]
fn builds_seed_finger_fmus_of_both_versions() {
    let lib = library();
    let binary = std::fs::read(&lib).expect("library reads");
    let dir = scratch("both");
    for (fmi, controller, binaries, version_attr) in [
        (
            "2",
            Controller::None,
            "binaries/linux64/hand_fmu.so",
            r#"fmiVersion="2.0""#,
        ),
        (
            "3",
            Controller::Pd,
            "binaries/x86_64-linux/hand_fmu.so",
            r#"fmiVersion="3.0""#,
        ),
    ] {
        let out = dir.join(format!("seed_finger_{fmi}.fmu"));
        let controller_arg = match controller {
            Controller::None => "none",
            Controller::Pd => "pd",
            Controller::ComputedTorque => "computed-torque",
        };
        let output = dexhand(
            &[
                "fmu",
                "build",
                "seed_finger",
                "--fmi",
                fmi,
                "--controller",
                controller_arg,
                "--step",
                "2e-4",
                "--kp",
                "2.5",
                "--kd",
                "1e-3",
                "--stop-time",
                "0.25",
                "-o",
                out.to_str().unwrap(),
            ],
            Some(&lib),
        );
        let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );

        // What the archive must hold: this model and these settings.
        let mut settings = Settings::default();
        settings.controller = controller;
        settings.step = 2e-4;
        settings.kp = Gains::Uniform(2.5);
        settings.kd = Gains::Uniform(1e-3);
        settings.stop_time = 0.25;
        let expected =
            Package::new(hand_kinematics::builtin::seed_finger().unwrap(), settings).unwrap();
        let guid = if fmi == "2" {
            fmi2_guid(&expected)
        } else {
            fmi3_token(&expected)
        };
        let variables = VariableTable::new(&expected.model, &expected.settings).len();
        assert!(
            stdout.contains(&format!("wrote {}", out.display())),
            "{stdout}"
        );
        assert!(
            stdout.contains(&format!("{variables} variables, guid {guid}")),
            "{stdout}"
        );

        let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).unwrap()).unwrap();
        let xml = String::from_utf8(entry(&mut zip, "modelDescription.xml")).unwrap();
        assert!(xml.contains(version_attr), "{xml}");
        assert!(xml.contains(r#"stopTime="0.25""#), "{xml}");
        assert!(xml.contains(&guid), "the printed GUID is not the archive's");
        assert_eq!(
            entry(&mut zip, binaries),
            binary,
            "{binaries} is not the library"
        );
        let json = String::from_utf8(entry(&mut zip, "resources/model.json")).unwrap();
        assert_eq!(Package::from_json(&json, "model.json").unwrap(), expected);
    }
}

#[test]
fn builds_computed_torque_fmus_with_their_default_or_given_gains() {
    let lib = library();
    let dir = scratch("computed torque");
    for (fmi, gains, (kp, kd)) in [
        ("2", None, (400.0, 40.0)),
        ("3", Some(("900", "60")), (900.0, 60.0)),
    ] {
        let out = dir.join(format!("ct_{fmi}.fmu"));
        let mut args = vec![
            "fmu",
            "build",
            "seed_hand",
            "--fmi",
            fmi,
            "--controller",
            "computed-torque",
            "-o",
            out.to_str().unwrap(),
        ];
        if let Some((p, d)) = gains {
            args.extend(["--kp", p, "--kd", d]);
        }
        let output = dexhand(&args, Some(&lib));
        let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert!(stdout.contains("controller ComputedTorque"), "{stdout}");
        let model = hand_kinematics::builtin::seed_hand().unwrap();
        let (mut settings, _) = Settings::for_model(
            &model,
            Controller::ComputedTorque,
            hand_dynamics::IntegratorKind::ImplicitVelocity,
            Default::default(),
        )
        .unwrap();
        if gains.is_some() {
            settings.gains_origin = None;
        }
        settings.kp = Gains::Uniform(kp);
        settings.kd = Gains::Uniform(kd);
        let expected = Package::new(model, settings).unwrap();
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).unwrap()).unwrap();
        let json = String::from_utf8(entry(&mut zip, "resources/model.json")).unwrap();
        assert_eq!(Package::from_json(&json, "model.json").unwrap(), expected);
        let xml = String::from_utf8(entry(&mut zip, "modelDescription.xml")).unwrap();
        // Per coordinate q_ref, qd_ref, qdd_ref; per finger f_ext and f_ref.
        for name in [
            "thumb_j1.qd_ref",
            "index_j4.qdd_ref",
            "thumb.f_ref_x",
            "little.f_ext_z",
        ] {
            assert!(xml.contains(&format!(r#"name="{name}""#)), "{name} missing");
        }
        assert!(xml.contains(&format!(r#"start="{kp:?}""#)), "kp {kp}");
    }
}

/// The packaged settings of an FMU file.
fn packaged(fmu: &Path) -> Package {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let json = String::from_utf8(entry(&mut zip, "resources/model.json")).unwrap();
    Package::from_json(&json, "model.json").unwrap()
}

#[test]
fn the_implicit_step_is_the_default_and_an_explicit_one_is_kept_below_its_stable_step() {
    let lib = library();
    let dir = scratch("integrators");
    let stiff = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../hand-kinematics/models/stiff_light_hand.urdf"
    );
    let implicit = dir.join("implicit.fmu");
    let output = dexhand(
        &["fmu", "build", stiff, "-o", implicit.to_str().unwrap()],
        Some(&lib),
    );
    assert!(output.status.success(), "{output:?}");
    let settings = packaged(&implicit).settings;
    assert_eq!(
        settings.integrator,
        hand_dynamics::IntegratorKind::ImplicitVelocity
    );
    assert_eq!(settings.step, 1e-3);
    assert!(!String::from_utf8_lossy(&output.stdout).contains("note:"));

    // RK4 on the light damped links: the 0.1 ms default is divided down
    // below the stable step of hand_dynamics::stable_step, and it says so.
    let rk4 = dir.join("rk4.fmu");
    let output = dexhand(
        &[
            "fmu",
            "build",
            stiff,
            "--integrator",
            "rk4",
            "--controller",
            "pd",
            "-o",
            rk4.to_str().unwrap(),
        ],
        Some(&lib),
    );
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(output.status.success(), "{output:?}");
    assert!(stdout.contains("above the stable step"), "{stdout}");
    let package = packaged(&rk4);
    assert_eq!(
        package.settings.integrator,
        hand_dynamics::IntegratorKind::Rk4
    );
    let model = &package.model;
    let mut data = hand_dynamics::DynamicsData::new(model);
    let q0 = hand_fmu::engine::start_posture(model);
    let n = model.nq();
    let (kp, kd) = (
        package.settings.kp.per_coordinate(n),
        package.settings.kd.per_coordinate(n),
    );
    let bound = hand_dynamics::PdStepStability::for_law(
        model,
        &mut data,
        &q0,
        hand_dynamics::HeldLaw::Pd { kp: &kp, kd: &kd },
        hand_dynamics::IntegratorKind::Rk4,
    )
    .and_then(|map| map.stable_step())
    .unwrap();
    assert!(bound < 1e-5, "{bound:e}");
    assert!(
        package.settings.step <= bound && package.settings.step > 0.9 * bound,
        "step {:e}, bound {bound:e}",
        package.settings.step
    );
    // 1e-4 s is an integer number of packaged steps.
    let per = 1e-4 / package.settings.step;
    assert!((per - per.round()).abs() < 1e-9, "{per}");
}

/// The FMU runtime hand-cli's build script built and embedded:
/// `<target>/fmu-runtime/<triple>/release/libhand_fmu.so`.
fn embedded_runtime() -> PathBuf {
    let exe = Path::new(env!("CARGO_BIN_EXE_dexhand"));
    let target = exe.ancestors().nth(2).expect("<target>/<profile>/dexhand");
    let found = std::fs::read_dir(target.join("fmu-runtime"))
        .expect("the nested build's target directory")
        .filter_map(|e| e.ok())
        .map(|e| e.path().join("release").join("libhand_fmu.so"))
        .find(|p| p.is_file());
    found.expect("libhand_fmu.so under <target>/fmu-runtime/<triple>/release")
}

#[test]
fn a_copy_of_the_binary_alone_writes_fmus_with_its_embedded_runtime() {
    // dexhand copied into an empty directory, no $DEXHAND_FMU_LIBRARY: as
    // after `cargo install --path hand-cli`.
    let dir = scratch("alone");
    let alone = dir.join("bin").join("dexhand");
    std::fs::create_dir_all(alone.parent().unwrap()).unwrap();
    std::fs::copy(env!("CARGO_BIN_EXE_dexhand"), &alone).unwrap();
    let runtime = std::fs::read(embedded_runtime()).unwrap();
    for (fmi, binaries, entry_point) in [
        ("2", "binaries/linux64/hand_fmu.so", &b"fmi2DoStep\0"[..]),
        (
            "3",
            "binaries/x86_64-linux/hand_fmu.so",
            &b"fmi3DoStep\0"[..],
        ),
    ] {
        let out = dir.join(format!("f{fmi}.fmu"));
        let output = Command::new(&alone)
            .args(["fmu", "build", "seed_finger", "--fmi", fmi])
            .arg("-o")
            .arg(&out)
            .current_dir(&dir)
            .env_remove("DEXHAND_FMU_LIBRARY")
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert!(stdout.contains("library built into dexhand"), "{stdout}");
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).unwrap()).unwrap();
        let packaged = entry(&mut zip, binaries);
        assert_eq!(packaged[..4], b"\x7fELF"[..]);
        assert!(
            packaged == runtime,
            "{binaries} is not the embedded runtime"
        );
        assert!(
            packaged
                .windows(entry_point.len())
                .any(|w| w == entry_point),
            "{binaries} does not name its entry point"
        );
    }
    // --library and $DEXHAND_FMU_LIBRARY still choose another file (here
    // the runtime with one byte more, packaged as it is).
    let lib = dir.join("other_runtime.so");
    let chosen = [&runtime[..], b"\0"].concat();
    std::fs::write(&lib, &chosen).unwrap();
    for via_flag in [true, false] {
        let out = dir.join(format!("chosen_{via_flag}.fmu"));
        let mut cmd = Command::new(&alone);
        cmd.args(["fmu", "build", "seed_finger", "-o"]).arg(&out);
        if via_flag {
            cmd.arg("--library")
                .arg(&lib)
                .env("DEXHAND_FMU_LIBRARY", dir.join("not_this.so"));
        } else {
            cmd.env("DEXHAND_FMU_LIBRARY", &lib);
        }
        let output = cmd.output().unwrap();
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).unwrap()).unwrap();
        assert!(entry(&mut zip, "binaries/linux64/hand_fmu.so") == chosen);
    }
}

#[test]
fn bad_arguments_and_missing_library_fail_naming_them() {
    let lib = library();
    let dir = scratch("bad");
    let out = dir.join("x.fmu");
    let out = out.to_str().unwrap();
    let run = |args: &[&str]| dexhand(args, Some(&lib));
    fails(
        &run(&["fmu", "build", "seed_finger", "--fmi", "4", "-o", out]),
        &["--fmi", "4"],
    );
    fails(
        &run(&[
            "fmu",
            "build",
            "seed_finger",
            "--controller",
            "lqr",
            "-o",
            out,
        ]),
        &["lqr", "--controller"],
    );
    fails(
        &run(&["fmu", "build", "seed_finger", "--step", "-1", "-o", out]),
        &["step", "-1"],
    );
    fails(
        &run(&["fmu", "build", "seed_finger", "--kd", "nan", "-o", out]),
        &["kd", "NaN"],
    );
    fails(
        &run(&["fmu", "build", "no_such_hand", "-o", out]),
        &["no_such_hand"],
    );
    let missing = dir.join("nowhere/x.fmu");
    fails(
        &run(&[
            "fmu",
            "build",
            "seed_finger",
            "-o",
            missing.to_str().unwrap(),
        ]),
        &["nowhere/x.fmu"],
    );
    assert!(!Path::new(out).exists(), "a failed build left a file");

    // A named library that does not exist.
    let bogus = dir.join("no_lib.so");
    fails(
        &dexhand(&["fmu", "build", "seed_finger", "-o", out], Some(&bogus)),
        &["no_lib.so", "DEXHAND_FMU_LIBRARY"],
    );
    fails(
        &dexhand(
            &[
                "fmu",
                "build",
                "seed_finger",
                "--library",
                "no_lib.so",
                "-o",
                out,
            ],
            None,
        ),
        &["no_lib.so", "--library"],
    );
}

/// `fmu build` derives the PD gains from the model (one `c.kp`, `c.kd` per
/// coordinate, printed and in the model description), warns naming a joint
/// with `effort="0"`, and `--kp` gives one `kp` for every coordinate.
#[test]
fn pd_gains_are_derived_from_the_model_and_said() {
    let lib = library();
    let dir = scratch("model gains");
    let ability = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/hands/ability_like.urdf"
    );
    let out = dir.join("pd.fmu");
    let output = dexhand(
        &[
            "fmu",
            "build",
            ability,
            "--controller",
            "pd",
            "-o",
            out.to_str().unwrap(),
        ],
        Some(&lib),
    );
    assert!(output.status.success(), "{output:?}");
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        stdout.contains("warning: joint `f1_q1` has effort=\"0\""),
        "{stdout}"
    );
    let package = packaged(&out);
    let derived =
        hand_control::model_pd_gains(&package.model, hand_control::GainDesign::default()).unwrap();
    assert_eq!(
        package.settings.kp,
        Gains::PerCoordinate(derived.kp.clone())
    );
    assert_eq!(
        package.settings.kd,
        Gains::PerCoordinate(derived.kd.clone())
    );
    assert!(
        stdout.contains(&format!("f1_q1: kp {:.4e}", derived.kp[0])),
        "{stdout}"
    );
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).unwrap()).unwrap();
    let xml = String::from_utf8(entry(&mut zip, "modelDescription.xml")).unwrap();
    assert!(xml.contains(r#"name="f1_q1.kp""#), "per-coordinate kp");
    assert!(
        xml.contains("k_p = M_ii ω_n²"),
        "the formula in the description"
    );

    let given = dir.join("given.fmu");
    let output = dexhand(
        &[
            "fmu",
            "build",
            ability,
            "--controller",
            "pd",
            "--kp",
            "3",
            "-o",
            given.to_str().unwrap(),
        ],
        Some(&lib),
    );
    assert!(output.status.success(), "{output:?}");
    let settings = packaged(&given).settings;
    assert_eq!(settings.kp, Gains::Uniform(3.0));
    assert_eq!(settings.kd, Gains::PerCoordinate(derived.kd));
}

/// An explicit FMU whose loop no step keeps stable (computed torque on 3 g
/// links with URDF damping: its held cancellation of the damping) is an
/// error naming the reason; `--allow-unstable-step` writes it with a
/// warning.
#[test]
fn an_unrunnable_explicit_fmu_is_refused_unless_allowed() {
    let lib = library();
    let dir = scratch("unstable step");
    let shadow = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/hands/shadow_like.urdf"
    );
    let out = dir.join("ct_rk4.fmu");
    let args = [
        "fmu",
        "build",
        shadow,
        "--controller",
        "computed-torque",
        "--integrator",
        "rk4",
        "-o",
        out.to_str().unwrap(),
    ];
    let refused = dexhand(&args, Some(&lib));
    assert!(!refused.status.success());
    let stderr = String::from_utf8_lossy(&refused.stderr).into_owned();
    for part in [
        "no stable step for RK4",
        "computed torque with k_p = 400",
        "cancellation of the joint damping",
        "--allow-unstable-step",
    ] {
        assert!(stderr.contains(part), "{part}: {stderr}");
    }
    assert!(!out.exists());
    let mut allowed = args.to_vec();
    allowed.push("--allow-unstable-step");
    let output = dexhand(&allowed, Some(&lib));
    assert!(output.status.success(), "{output:?}");
    assert!(String::from_utf8_lossy(&output.stdout).contains("warning: no stable step"));
    assert_eq!(packaged(&out).settings.step, 1e-4);
}

/// `--interface model-exchange` and `both`: the interface elements of the
/// description, the packaged setting, the summary's states and event
/// indicators; the default stays co-simulation with the package of before
/// (no interface field, so its GUID is unchanged).
#[test]
fn the_interface_option_writes_model_exchange_fmus() {
    let lib = library();
    let dir = scratch("interface");
    for (fmi, interface, me, cs) in [
        ("2", "model-exchange", true, false),
        ("3", "model-exchange", true, false),
        ("2", "both", true, true),
        ("3", "co-simulation", false, true),
    ] {
        let fmu = dir.join(format!("{interface}_{fmi}.fmu"));
        let output = dexhand(
            &[
                "fmu",
                "build",
                "seed_finger",
                "--fmi",
                fmi,
                "--controller",
                "pd",
                "--interface",
                interface,
                "-o",
                fmu.to_str().unwrap(),
            ],
            Some(&lib),
        );
        let text = String::from_utf8_lossy(&output.stdout);
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert_eq!(text.contains("model exchange"), me, "{text}");
        assert_eq!(
            text.contains("8 continuous states, 8 event indicators"),
            me,
            "{text}"
        );
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
        let xml = String::from_utf8(entry(&mut zip, "modelDescription.xml")).unwrap();
        assert_eq!(xml.contains("<ModelExchange "), me, "{interface}");
        assert_eq!(xml.contains("<CoSimulation "), cs, "{interface}");
        let package = packaged(&fmu);
        assert_eq!(package.settings.interface.model_exchange(), me);
        assert_eq!(package.settings.interface.co_simulation(), cs);
        let json = String::from_utf8(entry(&mut zip, "resources/model.json")).unwrap();
        assert_eq!(json.contains("\"interface\""), me, "{interface}");
    }
    fails(
        &dexhand(
            &[
                "fmu",
                "build",
                "seed_finger",
                "--interface",
                "scheduled",
                "-o",
                "x.fmu",
            ],
            Some(&lib),
        ),
        &["--interface"],
    );
}
