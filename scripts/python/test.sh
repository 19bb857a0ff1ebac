#!/usr/bin/env bash
# The checks of the Python package (python/; its crate is a member of the
# Rust workspace, so scripts/test.sh's `cargo fmt --all` and `cargo clippy
# --workspace` lint it): scripts/python/venv.sh
# builds and installs the wheel (`pip install ./python`) into
# target/python-venv with the pinned test requirements (maturin, pytest,
# mypy, numpy, pin; fmpy, pandas, dask, pyarrow for dexhand.sweep), and
# pytest runs python/tests: values against Pinocchio
# and against the CLI's `dexhand eval` (built here, release),
# exceptions for bad input, batched calls bit for bit equal to the
# per-state calls, mypy's stubtest on the shipped .pyi, dexhand.fmu.build
# against `dexhand fmu build` (byte for byte, check_fmu.py, fmpy against
# dexhand.simulate), EmgNetwork.train against `dexhand emg-force
# train-features` (bit for bit), FMU sweeps
# (serial = a 2-process LocalCluster, divergence reported, no orphan
# process after SIGINT), and grasp trials and plans against `dexhand grasp
# --json` and `dexhand grasp-plan --json`, swept on a LocalCluster.
# Installs nothing system-wide.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}
export CARGO_TARGET_DIR=$target

echo "-- pip install ./python (maturin, release, abi3 wheel) into target/python-venv [at ${SECONDS} s]"
py=$("$repo/scripts/python/venv.sh")

echo "-- the dexhand CLI (release) for the tests against \`dexhand eval\` [at ${SECONDS} s]"
"$repo/scripts/release_binaries.sh"
export DEXHAND_CLI=$target/release/dexhand

echo "-- pytest python/tests [at ${SECONDS} s]"
# Run from python/tests so that the source folder python/dexhand (without
# the native module) never shadows the installed package.
cd "$repo/python/tests"
MYPY_CACHE_DIR=$target/python-mypy-cache "$py" -m pytest -q -p no:cacheprovider .
