#!/usr/bin/env bash
# Runs the FMU examples: builds the seed_finger FMUs with `dexhand fmu build`,
# then step_q_ref.py (fmpy, a set-point step, FMI 2.0 and 3.0) and
# two_fmus.py (two FMUs co-simulated by a master loop in Python). Outputs
# (PNG, CSV) land in target/fmu-examples/. The virtualenv is target/fmu-venv
# (shared with scripts/fmu/check_fmus.sh; rebuilt when its python is broken,
# e.g. copied from another checkout); fmpy and matplotlib are installed into
# it when missing. Installs nothing system-wide.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}
py=$("$repo/scripts/fmu/venv.sh" "fmpy=fmpy==0.3.32" "matplotlib=matplotlib==3.11.2")

"$repo/scripts/release_binaries.sh"
out=$target/fmu-examples
mkdir -p "$out/fmi2" "$out/fmi3"
for fmi in 2 3; do
    # kp = 1, kd = 0.01 on every joint: stiff enough that the PD without
    # gravity compensation sags 0.01 rad (the model-derived defaults,
    # k_p = M_ii (20 rad/s)^2, sag about g / (l 400) = 0.5 rad on this finger).
    "$target/release/dexhand" fmu build seed_finger --fmi "$fmi" --controller pd \
        --kp 1 --kd 0.01 -o "$out/fmi$fmi/seed_finger_pd.fmu" >/dev/null
done
"$target/release/dexhand" fmu build seed_finger --fmi 2 --controller none \
    -o "$out/fmi2/seed_finger_none.fmu" >/dev/null

status=0
for fmi in 2 3; do
    echo "== step_q_ref.py, FMI $fmi"
    "$py" "$repo/examples/fmu/step_q_ref.py" "$out/fmi$fmi/seed_finger_pd.fmu" "$out/fmi$fmi" \
        || status=1
done
echo "== two_fmus.py, FMI 2"
"$py" "$repo/examples/fmu/two_fmus.py" "$out/fmi2/seed_finger_pd.fmu" \
    "$out/fmi2/seed_finger_none.fmu" "$out/fmi2" || status=1
exit $status
