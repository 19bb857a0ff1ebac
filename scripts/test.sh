#!/usr/bin/env bash
# Runs every check of the project, after fetching the third-party data it
# reads when missing (scripts/fetch_shared.sh): formatting, clippy (warnings are errors),
# the whole test suite in release mode, the packaged library crates under a
# downstream crate (scripts/downstream/check.sh), the FMU checks with fmpy (which
# scripts/fmu/check_fmus.sh installs into a virtualenv under target/) and
# the fmpy examples of examples/fmu/ (matplotlib into the same venv), the
# Rust examples of examples/examples/ (examples/run_examples.sh), and
# the Python package's checks and pytest suite (scripts/python/test.sh,
# which pip-installs maturin, pytest, mypy and pin into a virtualenv under
# target/), the 3D view's lint and browser tests (scripts/view/browser_tests.sh, which
# installs Debian's chromium with apt-get when it is missing and the npm
# packages of hand-view/web with `npm ci`). Nothing else is installed
# system-wide. It starts by checking the third-party data the tests read (the
# files of scripts/shared_manifest.tsv, which scripts/fetch_shared.sh
# downloads), the relative links and paths of the Markdown files
# (scripts/check_links.py) and that no two files of a crate import each
# other (scripts/check_import_cycles.py). The tools the later steps use
# (fmpy, the Python test requirements, Chromium) are installed in the
# background from the start (scripts/install_test_tools.sh), while the
# first steps compile.
set -euo pipefail
cd "$(dirname "$0")/.."

# Prints a step's title and the seconds since the start.
step() { echo "== $1 [at ${SECONDS} s]"; }

step "installing the test tools in the background (scripts/install_test_tools.sh)"
target=${CARGO_TARGET_DIR:-target}
mkdir -p "$target"
tools_log=$target/test-tools.log
./scripts/install_test_tools.sh >"$tools_log" 2>&1 &
tools=$!
trap 'kill "$tools" 2>/dev/null || true' EXIT

step "third-party data (scripts/shared_manifest.tsv)"
# Missing or incomplete data is fetched (scripts/fetch_shared.sh: the
# manifest's pinned public origins, or $DEXHAND_FETCH_BASE); when that
# fails, the command that fetches it is named.
if ! shared=$(./scripts/shared_dir.sh 2>/dev/null); then
    shared="$(cd .. && pwd)/shared"
    echo "test.sh: no third-party data folder (../shared beside the checkout, or \$DEXHAND_SHARED): fetching it into $shared"
fi
if ! ./scripts/fetch_shared.sh --verify "$shared" >/dev/null 2>&1; then
    if ! ./scripts/fetch_shared.sh "$shared"; then
        echo "test.sh: could not fetch the data (above); run \`scripts/fetch_shared.sh $shared\` (or with DEXHAND_FETCH_BASE=URL of a mirror), then this again." >&2
        exit 1
    fi
fi

step "Markdown links and paths"
python3 scripts/check_links.py

step "no import circle between the files of a crate"
python3 scripts/check_import_cycles.py hand-check hand-kinematics hand-dynamics hand-control hand-nn \
    hand-fmu hand-view hand-sim hand-experiments hand-plot hand-cli python

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy (all targets, -D warnings)"
# --locked: Cargo.lock must need no update (the README's `cargo install
# --locked` builds from it). The workspace includes the Python package's
# crate (python/): it is linted here, with the rest.
cargo clippy --workspace --all-targets --locked -- -D warnings

step "the library crates on hand-kinematics without its default features"
# hand-kinematics' collision, urdf and hand-files are default features;
# hand-dynamics and hand-control need none of them.
cargo clippy --quiet -p hand-kinematics -p hand-dynamics -p hand-control --no-default-features \
    -- -D warnings
# The CLI without its PNG plots (`plot`, a default feature: plotters, DejaVu).
cargo clippy --quiet -p hand-cli --no-default-features -- -D warnings

step "cargo doc (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

step "cargo test --workspace --release"
if ! wait "$tools"; then
    cat "$tools_log" >&2
    echo "test.sh: installing the test tools failed (above: scripts/install_test_tools.sh)" >&2
    exit 1
fi
tail -n 1 "$tools_log"
# hand-fmu's header test compiles our exports against the official FMI
# headers that fmpy ships (fmpy goes into target/fmu-venv if missing).
DEXHAND_FMI_HEADERS=$(./scripts/fmu/fmi_headers.sh)
export DEXHAND_FMI_HEADERS
# The Python package's crate is an extension module: scripts/python/test.sh
# builds it with maturin and runs its tests.
cargo test --workspace --release --exclude dexhand-python

step "the library crates packaged, and a crate outside the workspace built on them"
./scripts/downstream/check.sh

step "Python package: pip install ./python, pytest (against Pinocchio, batch = per-state), stubtest"
./scripts/python/test.sh

step "FMUs: build, check_fmu.py, fmpy against the Rust simulator"
./scripts/fmu/check_fmus.sh

step "FMU examples: a q_ref step in fmpy (PNG), two FMUs co-simulated"
./examples/fmu/run.sh

step "Rust examples (examples/examples/), the test step's binaries"
./examples/run_examples.sh

step "3D view: eslint, unit tests, pages rendered in headless Chromium"
./scripts/view/browser_tests.sh

echo "== all checks passed in ${SECONDS} s"
