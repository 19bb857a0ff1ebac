//! scripts/fetch_shared.sh --verify against the shared folder the tests
//! read: every file of scripts/shared_manifest.tsv is there with its
//! SHA-256, and a changed or missing file is reported by name (no network).

use std::path::{Path, PathBuf};
use std::process::Command;

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scripts/fetch_shared.sh")
}

fn verify(dir: &Path) -> (bool, String) {
    let out = Command::new("bash")
        .arg(script())
        .arg("--verify")
        .arg(dir)
        .output()
        .expect("bash runs fetch_shared.sh");
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    (out.status.success(), text)
}

/// The shared folder the tests read.
fn shared_root() -> PathBuf {
    dexhand_tests::shared_path("models")
        .unwrap_or_else(|e| panic!("{e}"))
        .parent()
        .expect("models/ has a parent")
        .to_path_buf()
}

/// The manifest's paths (under the shared folder).
fn manifest_paths() -> Vec<String> {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scripts/shared_manifest.tsv");
    std::fs::read_to_string(manifest)
        .expect("the manifest is readable")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
        .map(|l| l.split('\t').nth(1).expect("a path column").to_string())
        .collect()
}

#[test]
fn the_shared_folder_matches_the_manifest() {
    let shared = shared_root();
    let (ok, text) = verify(&shared);
    assert!(ok, "{text}");
    let paths = manifest_paths();
    assert!(
        text.contains(&format!("the {} files", paths.len())),
        "{text}"
    );
    // The files the tests open are all listed.
    for read in [
        "models/allegro_hand/allegro_hand_right.urdf",
        "models/leap_hand/leap_hand_right.urdf",
        "data/emg_grip_force/raw/01.csv",
        "data/emg_grip_force/raw/24.csv",
    ] {
        assert!(
            paths.iter().any(|p| p == read),
            "{read} is not in the manifest"
        );
    }
}

#[test]
fn a_changed_or_missing_file_is_named() {
    let shared = shared_root();
    let copy = std::env::temp_dir().join(format!("dexhand_shared_copy_{}", std::process::id()));
    let paths = manifest_paths();
    for p in &paths {
        let to = copy.join(p);
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(shared.join(p), &to).unwrap();
    }
    assert!(verify(&copy).0, "an exact copy verifies");
    let changed = copy.join("models/leap_hand/leap_hand_right.urdf");
    let mut bytes = std::fs::read(&changed).unwrap();
    bytes[0] ^= 1;
    std::fs::write(&changed, bytes).unwrap();
    std::fs::remove_file(copy.join("data/emg_grip_force/raw/07.csv")).unwrap();
    let (ok, text) = verify(&copy);
    std::fs::remove_dir_all(&copy).unwrap();
    assert!(!ok, "{text}");
    assert!(
        text.contains("leap_hand_right.urdf has SHA-256")
            && text.contains("raw/07.csv is missing")
            && text.contains(&format!("2 of {} files", paths.len())),
        "{text}"
    );
}
