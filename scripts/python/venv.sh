#!/usr/bin/env bash
# Usage: scripts/python/venv.sh [--requirements-only]
# Makes sure the virtualenv target/python-venv exists with
# python/requirements-test.txt installed (maturin, pytest, mypy, numpy, pin,
# fmpy, pandas, dask, pyarrow; pinned), builds and installs the dexhand wheel from python/ into it with
# `pip install ./python` (the venv's maturin, release profile, abi3), and
# prints the venv's python. A venv whose python fails (e.g. copied from
# another checkout) is rebuilt. Installs nothing system-wide. Shared by
# scripts/python/test.sh and bench/python.sh. With --requirements-only it
# stops after the requirements (scripts/install_test_tools.sh installs them
# ahead of the build).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}
# The python crate builds in its own target directory, target/python-build.
# Sharing the workspace's would break it: hand-fmu is a cdylib too, so its
# outputs carry no hash (deps/libhand_fmu.rlib, deps/libhand_fmu.so) and
# maturin's build of this one crate, with its own feature set, would
# overwrite the workspace's copies under cargo's feet (hand-cli then fails
# to build, "multiple different versions of crate hand_dynamics").
export CARGO_TARGET_DIR=$target/python-build
venv=$target/python-venv
requirements=$repo/python/requirements-test.txt

if ! "$venv/bin/python" -c "" 2>/dev/null; then
    rm -rf "$venv"
    python3 -m venv "$venv" >&2
fi
# Installed again when the requirements file is newer than the stamp.
if [ ! -f "$venv/.requirements-stamp" ] || [ "$requirements" -nt "$venv/.requirements-stamp" ]; then
    "$venv/bin/pip" install --quiet -r "$requirements" >&2
    touch "$venv/.requirements-stamp"
fi
if [ "${1:-}" = --requirements-only ]; then
    echo "$venv/bin/python"
    exit 0
fi
# The venv's own (pinned) maturin builds it: no build isolation.
(cd "$repo" && PATH="$venv/bin:$PATH" "$venv/bin/pip" install --quiet --no-build-isolation \
    --force-reinstall --no-deps ./python >&2)
echo "$venv/bin/python"
