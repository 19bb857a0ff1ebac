#!/usr/bin/env bash
# Usage: scripts/fmu/venv.sh [MODULE=REQUIREMENT ...]
# Makes sure the virtualenv target/fmu-venv (shared by the FMU checks, the
# header test and the fmpy examples) exists and can import each MODULE,
# pip-installing REQUIREMENT (a pinned version) for any that is missing, and
# prints the venv's python. A venv whose python fails (e.g. one copied from
# another checkout) is rebuilt. Installs nothing system-wide.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}
venv=$target/fmu-venv
py=$venv/bin/python

if ! "$py" -c "" 2>/dev/null; then
    rm -rf "$venv"
    python3 -m venv "$venv" >&2
fi
for pair in "$@"; do
    module=${pair%%=*}
    requirement=${pair#*=}
    if ! "$py" -c "import $module" 2>/dev/null; then
        "$py" -m pip install --quiet "$requirement" >&2
    fi
done
echo "$py"
