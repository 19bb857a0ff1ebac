//! scripts/check_links.py (run by scripts/test.sh): the repository's
//! Markdown files pass it, and it names each relative link or path that
//! does not resolve inside the repository or to a file of the shared-data
//! manifest, while accepting those that do.

use std::path::Path;
use std::process::Command;

fn check(files: &[&Path]) -> (bool, String) {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let out = Command::new("python3")
        .arg(repo.join("scripts/check_links.py"))
        .args(files)
        .output()
        .expect("python3 runs scripts/check_links.py");
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    (out.status.success(), text)
}

#[test]
fn the_repository_s_markdown_resolves() {
    let (ok, text) = check(&[]);
    assert!(ok, "{text}");
}

#[test]
fn broken_links_and_paths_are_named_and_good_ones_pass() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("markdown_links");
    std::fs::create_dir_all(&dir).unwrap();
    let md = dir.join("probe.md");
    std::fs::write(
        &md,
        "Good: `scripts/test.sh`, `hand-cli/src/main.rs`, [readme](../../../README.md),\n\
         `../shared/models/allegro_hand/allegro_hand_right.urdf`, `../shared/data/`,\n\
         `target/release/dexhand` (built), [web](https://example.org/x.md).\n\
         Bad: [gone](no/such/file.md)\n\
         `scripts/no_such_script.sh`\n\
         `../shared/tools/check_fmu.py`\n\
         ```sh\n`scripts/inside_a_fence.sh`\n```\n",
    )
    .unwrap();
    let (ok, text) = check(&[&md]);
    assert!(!ok, "{text}");
    for (line, bad) in [
        (4, "no/such/file.md"),
        (5, "scripts/no_such_script.sh"),
        (6, "../shared/tools/check_fmu.py"),
    ] {
        assert!(text.contains(&format!("probe.md:{line}: {bad}")), "{text}");
    }
    assert!(text.contains("3 links or paths do not resolve"), "{text}");
}
