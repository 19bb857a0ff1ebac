//! scripts/fetch_shared.sh against the shared folder the tests read: every
//! file of scripts/shared_manifest.tsv is there with its SHA-256, a changed
//! or missing file is reported by name, and the download half fetches every
//! file from a mirror (`DEXHAND_FETCH_BASE`, here a `file://` copy of the
//! folder) and refuses a download whose SHA-256 differs (no network).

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

#[test]
fn every_file_is_fetched_from_a_mirror_and_a_wrong_one_is_refused() {
    let shared = shared_root();
    let scratch = std::env::temp_dir().join(format!("dexhand_fetch_{}", std::process::id()));
    let mirror = scratch.join("mirror");
    let paths = manifest_paths();
    for p in &paths {
        let to = mirror.join(p);
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(shared.join(p), &to).unwrap();
    }
    let fetch = |into: &Path| {
        let out = Command::new("bash")
            .arg(script())
            .arg(into)
            .env("DEXHAND_FETCH_BASE", format!("file://{}", mirror.display()))
            .output()
            .expect("bash runs fetch_shared.sh");
        let text = String::from_utf8_lossy(&out.stdout).into_owned()
            + &String::from_utf8_lossy(&out.stderr);
        (out.status.success(), text)
    };
    let (ok, text) = fetch(&scratch.join("good"));
    assert!(ok, "{text}");
    assert!(
        text.contains(&format!("{} files downloaded", paths.len())),
        "{text}"
    );
    assert!(verify(&scratch.join("good")).0);
    // A mirror serving one changed file: that download is refused and not
    // kept, the rest arrive, and the run fails naming it.
    let changed = mirror.join("data/emg_grip_force/raw/03.csv");
    let mut bytes = std::fs::read(&changed).unwrap();
    bytes[0] ^= 1;
    std::fs::write(&changed, bytes).unwrap();
    let into = scratch.join("bad");
    let (ok, text) = fetch(&into);
    let kept = into.join("data/emg_grip_force/raw/03.csv").exists();
    let others = into.join("data/emg_grip_force/raw/04.csv").exists();
    std::fs::remove_dir_all(&scratch).unwrap();
    assert!(!ok, "{text}");
    assert!(
        text.contains("raw/03.csv has SHA-256") && text.contains("not kept"),
        "{text}"
    );
    assert!(!kept && others, "{text}");
}
