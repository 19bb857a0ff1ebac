#!/usr/bin/env bash
# Usage: bench/python.sh [python_bench.py options]
# Builds and installs the dexhand wheel into target/python-venv (with numpy
# and pin; scripts/python/venv.sh), then runs bench/python_bench.py twice:
# on 1 rayon thread and on 2. The figures of BENCHMARKS.md's Python section.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
py=$("$repo/scripts/python/venv.sh")
for threads in 1 2; do
    RAYON_NUM_THREADS=$threads "$py" "$repo/bench/python_bench.py" "$@"
    echo
done
