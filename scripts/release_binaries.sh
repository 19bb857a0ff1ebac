#!/usr/bin/env bash
# Usage: scripts/release_binaries.sh
# Builds the release binaries the checks after the test step run
# (target/release/dexhand and dexhand-fmu-reference) with the same command
# as the test step, `cargo test --workspace --release --exclude
# dexhand-python --no-run`: the one set
# of crate features the workspace's tests resolve. After `cargo test
# --workspace --release` it builds nothing. `cargo build -p hand-cli`
# resolves a smaller feature set (no dev-dependencies), so every dependency
# whose features change (serde, nalgebra, parry, rapier, clarabel, ...)
# would be compiled a second time.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cargo test --workspace --release --exclude dexhand-python --no-run --quiet 2>&1 | { grep -v '^  Executable ' || true; } >&2
