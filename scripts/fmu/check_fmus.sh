#!/usr/bin/env bash
# Builds the seed_finger and seed_hand FMUs (controller none, pd and
# computed-torque, FMI 2.0 and 3.0), runs the shared FMU checker
# (../shared/tools/check_fmu.py: layout, fmpy validate, exported symbols,
# isolated fmpy simulation) on each, compares fmpy's trajectory of each FMU
# (external fingertip forces and force set-points included, see
# dexhand-fmu-reference) with the Rust Simulator to 1e-9, and co-simulates two
# FMUs (a Python PD around the torque-input finger vs the finger with PD inside).
# fmpy is installed into a virtualenv under target/ on first use.
# Exit 0 only when every check printed SUMMARY: PASS and every comparison PASS.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}

# shared/ lives beside (or above) the repository: walk up from the repo root.
dir=$repo
checker=
while [ "$dir" != "/" ]; do
    if [ -f "$dir/shared/tools/check_fmu.py" ]; then
        checker=$dir/shared/tools/check_fmu.py
        break
    fi
    dir=$(dirname "$dir")
done
if [ -z "$checker" ]; then
    echo "check_fmus.sh: shared/tools/check_fmu.py not found above $repo" >&2
    exit 1
fi

py=$("$repo/scripts/fmu/venv.sh" "fmpy=fmpy==0.3.32")

(cd "$repo" && cargo build -p hand-fmu -p hand-cli --release --quiet)
bin=$target/release
out=$target/fmu
mkdir -p "$out"

failed=0
for fmi in 2 3; do
for model in seed_finger seed_hand; do
    for controller in none pd computed-torque; do
        name=${model}_${controller}_fmi${fmi}
        fmu=$out/$name.fmu
        "$bin/dexhand" fmu build "$model" --fmi "$fmi" --controller "$controller" -o "$fmu" >/dev/null
        "$py" "$checker" "$fmu" >"$out/$name.check.txt" || failed=1
        tail -n 1 "$out/$name.check.txt"
        grep -q '^SUMMARY: PASS' "$out/$name.check.txt" || failed=1
        "$bin/dexhand-fmu-reference" "$model" "$controller" 0.2 \
            "$out/$name.reference.csv" "$out/$name.inputs.json" >/dev/null
        if ! "$py" "$repo/scripts/fmu/compare_trajectory.py" "$fmu" \
            "$out/$name.reference.csv" "$out/$name.inputs.json" 0.2 0.001 1e-9; then
            failed=1
        fi
    done
done
done

# Co-simulation across two FMUs: a Python PD around the torque-input finger
# equals the finger FMU with the PD inside.
for fmi in 2; do
    "$py" "$repo/scripts/fmu/cosim_two_fmus.py" "$out/seed_finger_none_fmi$fmi.fmu" \
        "$out/seed_finger_pd_fmi$fmi.fmu" 1e-12 || failed=1
done

if [ "$failed" -ne 0 ]; then
    echo "check_fmus.sh: FAIL" >&2
    exit 1
fi
echo "check_fmus.sh: all FMUs PASS"
