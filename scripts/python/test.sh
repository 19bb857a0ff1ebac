#!/usr/bin/env bash
# The checks of the Python package (python/): rustfmt and clippy -D warnings
# on its crate (outside the Rust workspace, so `cargo fmt --all` and
# `cargo clippy --workspace` do not see it), then in the virtualenv
# target/python-venv (created on first use; python/requirements-test.txt
# pip-installed into it: maturin, pytest, mypy, numpy, pin) it builds and
# installs the wheel with `pip install ./python` and runs the pytest suite of
# python/tests (values against Pinocchio, errors, batched calls
# bit for bit, and mypy's stubtest on the shipped .pyi). The crate shares the
# workspace's target directory, so the hand-* crates are compiled once.
# Installs nothing system-wide.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}
export CARGO_TARGET_DIR=$target
venv=$target/python-venv
requirements=$repo/python/requirements-test.txt

echo "-- python crate: rustfmt, clippy -D warnings"
(cd "$repo/python" && cargo fmt --check && cargo clippy --release --quiet --all-targets -- -D warnings)

# A venv whose python fails (e.g. copied from another checkout) is rebuilt;
# the requirements are installed again when the file is newer than the venv's stamp.
if ! "$venv/bin/python" -c "" 2>/dev/null; then
    rm -rf "$venv"
    python3 -m venv "$venv"
fi
if [ ! -f "$venv/.requirements-stamp" ] || [ "$requirements" -nt "$venv/.requirements-stamp" ]; then
    "$venv/bin/pip" install --quiet -r "$requirements"
    touch "$venv/.requirements-stamp"
fi

echo "-- pip install ./python (maturin, release, abi3 wheel)"
# The venv's own maturin (pinned) builds it: no build isolation.
(cd "$repo" && PATH="$venv/bin:$PATH" "$venv/bin/pip" install --quiet --no-build-isolation \
    --force-reinstall --no-deps ./python)

echo "-- pytest python/tests"
# Run from python/tests so that the source folder python/dexhand (without
# the native module) never shadows the installed package.
cd "$repo/python/tests"
MYPY_CACHE_DIR=$target/python-mypy-cache "$venv/bin/python" -m pytest -q -p no:cacheprovider .
