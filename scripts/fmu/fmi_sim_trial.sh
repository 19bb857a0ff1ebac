#!/usr/bin/env bash
# The FMUs in a second importer, rust-fmi's fmi-sim (hand-fmu/IMPORTERS.md
# records the findings): builds the seed_finger and seed_hand FMUs (FMI 2.0
# and 3.0, controller none and pd), runs each through fmi-sim's
# co-simulation for 0.2 s at h = 1 ms on constant inputs (every q_ref = 0.3
# rad, or every tau = 0.005 N.m; kd = 0.005 for the PD ones) and compares its
# output CSV with fmpy on the same inputs (scripts/fmu/compare_fmi_sim.py).
# fmi-sim 0.7.0 rejects the `unit` attribute of FMI 3.0 <Float64> variables,
# so each FMI 3.0 FMU is also tried with those attributes stripped
# (`*_nounit.fmu`, a diagnostic copy only).
#
# fmi-sim is taken from $FMI_SIM, else target/fmi-sim/bin/fmi-sim; install it
# with (needs libclang-dev, ~45 min on two busy cores):
#   cargo install fmi-sim --version 0.7.0 --root target/fmi-sim
set -uo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}
sim=${FMI_SIM:-$target/fmi-sim/bin/fmi-sim}
if [ ! -x "$sim" ]; then
    echo "fmi_sim_trial.sh: $sim missing (cargo install fmi-sim --version 0.7.0 --root target/fmi-sim)" >&2
    exit 1
fi
py=$("$repo/scripts/fmu/venv.sh" "fmpy=fmpy==0.3.32")
(cd "$repo" && cargo build --release --quiet -p hand-cli -p hand-fmu)
out=$target/fmu-importers
mkdir -p "$out"
export RUST_BACKTRACE=0

# try NAME FMU: fmi-sim on FMU, then the comparison with fmpy.
try() {
    local name=$1 fmu=$2 init=()
    "$py" - "$fmu" "$out/$name.inputs.csv" <<'PY'
import sys
from fmpy import read_model_description
md = read_model_description(sys.argv[1])
names = [v.name for v in md.modelVariables if v.causality == 'input']
value = lambda n: 0.3 if n.endswith('.q_ref') else 0.005
with open(sys.argv[2], 'w') as f:
    f.write(','.join(['time'] + names) + '\n')
    for t in (0.0, 0.2):
        f.write(','.join([str(t)] + [str(value(n)) for n in names]) + '\n')
PY
    case $name in *_pd_*) init=(--init-values kd=0.005) ;; esac
    if "$sim" --model "$fmu" -i "$out/$name.inputs.csv" -o "$out/$name.fmi-sim.csv" \
        co-simulation -s 0 -f 0.2 --step 0.001 "${init[@]}" >"$out/$name.fmi-sim.log" 2>&1; then
        "$py" "$repo/scripts/fmu/compare_fmi_sim.py" "$fmu" "$out/$name.fmi-sim.csv" \
            "$out/$name.inputs.csv" 0.2 0.001 ${init[@]:+kd=0.005}
    else
        echo "FAIL $name: fmi-sim: $(grep -v 'Recorded outputs' "$out/$name.fmi-sim.log" | head -n 1)"
    fi
}

for fmi in 2 3; do
    for model in seed_finger seed_hand; do
        for controller in none pd; do
            name=${model}_${controller}_fmi$fmi
            "$target/release/dexhand" fmu build "$model" --fmi "$fmi" --controller "$controller" \
                -o "$out/$name.fmu" >/dev/null
            try "$name" "$out/$name.fmu"
            if [ "$fmi" = 3 ]; then
                rm -rf "$out/unpack" && mkdir -p "$out/unpack"
                (cd "$out/unpack" && unzip -q "../$name.fmu" &&
                    sed -i -E '/<Float64 /s/ unit="[^"]*"//' modelDescription.xml &&
                    rm -f "../${name}_nounit.fmu" && zip -q -r "../${name}_nounit.fmu" .)
                try "${name}_nounit" "$out/${name}_nounit.fmu"
            fi
        done
    done
done
rm -rf "$out/unpack"
