#!/usr/bin/env bash
# Runs every check of the project: formatting, clippy (warnings are errors)
# and the whole test suite in release mode. Installs nothing system-wide.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all -- --check

echo "== cargo clippy (all targets, -D warnings)"
cargo clippy --workspace --all-targets -- -D warnings

echo "== cargo test --workspace --release"
cargo test --workspace --release
