#!/usr/bin/env bash
# Runs every check of the project: formatting, clippy (warnings are errors),
# the whole test suite in release mode, and the FMU checks with fmpy (which
# scripts/fmu/check_fmus.sh installs into a virtualenv under target/).
# Installs nothing system-wide.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all -- --check

echo "== cargo clippy (all targets, -D warnings)"
cargo clippy --workspace --all-targets -- -D warnings

echo "== cargo test --workspace --release"
cargo test --workspace --release

echo "== FMUs: build, check_fmu.py, fmpy against the Rust simulator"
./scripts/fmu/check_fmus.sh
