#!/usr/bin/env bash
# Builds the seed_finger and seed_hand FMUs (controller none, pd and
# computed-torque, FMI 2.0 and 3.0, the default implicit integrator; RK4 for
# the seed_hand FMI 2.0 ones too, and semi-implicit Euler with PD), runs the
# project's FMU checker (scripts/fmu/check_fmu.py: archive layout, fmpy's
# schema validation, exported symbols, an fmpy run with every output finite) on each, compares fmpy's trajectory of each FMU
# (external fingertip forces and force set-points included, see
# dexhand-fmu-reference) with the Rust Simulator to 1e-9, and co-simulates two
# FMUs (a Python PD around the torque-input finger vs the finger with PD inside).
# Then the public hands (Allegro and LEAP from the shared data folder, and the stiff
# light hand of hand-kinematics/models/: light distal links with URDF damping): FMI 2.0 and
# 3.0 FMUs with controller none and pd, each simulated 1 s at 1 ms by
# check_fmu.py (every recorded value finite). Last, a copy of the dexhand
# binary alone in an empty directory (as `cargo install` leaves it, no
# $DEXHAND_FMU_LIBRARY) writes an FMU from its built-in runtime, checked too.
# Between them, the default gains on hands of the public kinds (below), and
# model exchange: FMUs offering both interfaces (seed finger, seed hand,
# Allegro; FMI 2.0 and 3.0) checked by check_fmu.py in both interfaces and by
# check_model_exchange.py (ME with CVode and with RK4 against the CS FMU,
# a joint stop as a state event, directional derivatives against central
# differences, bad calls).
# fmpy is installed into a virtualenv under target/ on first use.
# Exit 0 only when every check printed SUMMARY: PASS and every comparison PASS.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}

shared=$("$repo/scripts/shared_dir.sh")
checker=$repo/scripts/fmu/check_fmu.py

py=$("$repo/scripts/fmu/venv.sh" "fmpy=fmpy==0.3.32")

"$repo/scripts/release_binaries.sh"
bin=$target/release
out=$target/fmu
mkdir -p "$out"

failed=0
# check NAME FMU [check_fmu.py options]: the checker, its last line shown.
check() {
    local name=$1 fmu=$2
    shift 2
    "$py" "$checker" "$fmu" "$@" >"$out/$name.check.txt" || failed=1
    echo "$name: $(tail -n 1 "$out/$name.check.txt")"
    grep -q '^SUMMARY: PASS' "$out/$name.check.txt" || failed=1
}

# compare MODEL CONTROLLER FMI INTEGRATOR STEP: build, check, fmpy vs Rust.
compare() {
    local model=$1 controller=$2 fmi=$3 integrator=$4 step=$5
    local name=${model}_${controller}_fmi${fmi}_${integrator}
    local fmu=$out/$name.fmu
    "$bin/dexhand" fmu build "$model" --fmi "$fmi" --controller "$controller" \
        --integrator "$integrator" --step "$step" -o "$fmu" >/dev/null
    check "$name" "$fmu"
    "$bin/dexhand-fmu-reference" "$model" "$controller" 0.2 \
        "$out/$name.reference.csv" "$out/$name.inputs.json" "$integrator" "$step" >/dev/null
    if ! "$py" "$repo/scripts/fmu/compare_trajectory.py" "$fmu" \
        "$out/$name.reference.csv" "$out/$name.inputs.json" 0.2 0.001 1e-9; then
        failed=1
    fi
}

for fmi in 2 3; do
    for model in seed_finger seed_hand; do
        for controller in none pd computed-torque; do
            compare "$model" "$controller" "$fmi" implicit 1e-3
        done
    done
done
for controller in none pd computed-torque; do
    compare seed_hand "$controller" 2 rk4 1e-4
done
compare seed_hand pd 2 euler 1e-4

# The public hands, 1 s at 1 ms with the default (implicit) integrator.
for urdf in "$shared/models/allegro_hand/allegro_hand_right.urdf" \
    "$shared/models/leap_hand/leap_hand_right.urdf" "$repo/hand-kinematics/models/stiff_light_hand.urdf"; do
    hand=$(basename "$urdf" .urdf)
    for fmi in 2 3; do
        for controller in none pd; do
            name=${hand}_${controller}_fmi${fmi}
            "$bin/dexhand" fmu build "$urdf" --fmi "$fmi" --controller "$controller" \
                -o "$out/$name.fmu" >/dev/null
            check "$name" "$out/$name.fmu" --stop-time 1 --step 1e-3
        done
    done
done

# Default gains on hands of the public kinds (tests/fixtures/hands: joint
# damping, mimic joints, effort="0", 3 g distal links, a Barrett-like
# three-finger gripper with a shared spread; Allegro and LEAP; the seed finger
# with rotor armature): a set-point at 40 % of every range, after 1 s in
# fmpy, within 1e-3 rad for PD with gravity off and 1e-4 rad for computed
# torque with gravity on (scripts/fmu/setpoint_hands.py).
pd_fmus=() ct_fmus=()
for urdf in "$repo"/tests/fixtures/hands/*.urdf "$shared/models/allegro_hand/allegro_hand_right.urdf" \
    "$shared/models/leap_hand/leap_hand_right.urdf" seed_finger; do
    hand=$(basename "$urdf" .urdf)
    "$bin/dexhand" fmu build "$urdf" --controller pd -o "$out/gains_${hand}_pd.fmu" >/dev/null
    "$bin/dexhand" fmu build "$urdf" --controller computed-torque -o "$out/gains_${hand}_ct.fmu" >/dev/null
    pd_fmus+=("$out/gains_${hand}_pd.fmu")
    ct_fmus+=("$out/gains_${hand}_ct.fmu")
done
"$py" "$repo/scripts/fmu/setpoint_hands.py" 1e-3 --gravity-off "${pd_fmus[@]}" || failed=1
"$py" "$repo/scripts/fmu/setpoint_hands.py" 1e-4 "${ct_fmus[@]}" || failed=1

# Model exchange: a 1 s PD move in fmpy's ModelExchange (CVode) and an
# explicit RK4 on the ME calls, each within 1e-4 rad of the same FMU's
# co-simulation (RK4 at 10 µs: at 0.1 ms the co-simulation's own zero-order
# hold of the torque is 2e-4 rad off), a move into a joint stop that triggers
# a state event, directional derivatives and bad calls
# (scripts/fmu/check_model_exchange.py); an ME-only FMU through our checker.
me_fmus=()
for fmi in 2 3; do
    for model in seed_finger seed_hand "$shared/models/allegro_hand/allegro_hand_right.urdf"; do
        name=me_$(basename "$model" .urdf)_fmi${fmi}
        "$bin/dexhand" fmu build "$model" --fmi "$fmi" --controller pd --interface both \
            --integrator rk4 --step 1e-5 -o "$out/$name.fmu" >/dev/null 2>&1
        me_fmus+=("$out/$name.fmu")
    done
done
check me_seed_hand_fmi2 "$out/me_seed_hand_fmi2.fmu"
"$bin/dexhand" fmu build seed_finger --fmi 3 --controller computed-torque \
    --interface model-exchange -o "$out/me_only_seed_finger_ct_fmi3.fmu" >/dev/null
check me_only_seed_finger_ct_fmi3 "$out/me_only_seed_finger_ct_fmi3.fmu"
"$py" "$repo/scripts/fmu/check_model_exchange.py" 1e-4 "${me_fmus[@]}" || failed=1

# Co-simulation across two FMUs: a Python PD around the torque-input finger
# equals the finger FMU with the PD inside, both RK4 (the implicit step
# treats an inner PD implicitly, which a PD outside the FMU cannot be).
# The PD at kp = 1, kd = 0.01 (lightly damped: j2 overshoots 0.8 rad within
# the 0.1 s run, which the check asks for).
for controller in none pd; do
    "$bin/dexhand" fmu build seed_finger --fmi 2 --controller "$controller" \
        --integrator rk4 --step 1e-4 --kp 1 --kd 0.01 -o "$out/cosim_seed_finger_$controller.fmu" >/dev/null
done
"$py" "$repo/scripts/fmu/cosim_two_fmus.py" "$out/cosim_seed_finger_none.fmu" \
    "$out/cosim_seed_finger_pd.fmu" 1e-12 || failed=1

# The binary alone: its built-in FMU runtime, nothing beside it.
alone=$(mktemp -d)
cp "$bin/dexhand" "$alone/dexhand"
(cd "$alone" && env -u DEXHAND_FMU_LIBRARY ./dexhand fmu build seed_finger --fmi 2 \
    --controller pd -o alone.fmu >alone.txt) || failed=1
grep -q "library built into dexhand" "$alone/alone.txt" || failed=1
check dexhand_alone_seed_finger_pd "$alone/alone.fmu"
rm -rf "$alone"

if [ "$failed" -ne 0 ]; then
    echo "check_fmus.sh: FAIL" >&2
    exit 1
fi
echo "check_fmus.sh: all FMUs PASS"
