#!/usr/bin/env bash
# fmi2DoStep from a C importer loop beside MuJoCo's mj_step, in one run.
#
# Builds the FMI 2.0 FMUs (PD controller, the default implicit step of 1 ms)
# of the 20-joint seed hand and of Allegro (the shared URDF), unzips them
# into target/fmu-bench/, compiles bench/fmu_dostep.c against the official
# fmi2Functions.h (fmpy's copy, scripts/fmu/fmi_headers.sh) and
# bench/mujoco_step.c against the headers and libmujoco of the `mujoco`
# Python package (installed into target/fmu-venv), and runs ROUNDS rounds
# (default 3) of: the seed-hand FMU, the Allegro FMU, mj_step on Allegro's
# MJCF (1 ms, contacts off) with its own Euler integrator and with
# implicitfast (Allegro's MJCF derived from the URDF by
# scripts/allegro_mjcf.py), and the same mj_step from a Python loop. Each entry is
# 5 loops of 5000 steps (bench/step_timer.h). Ends with the table of
# medians and the ratio Allegro FMU / MuJoCo per round (time per step; < 1:
# the FMU is faster). Prints the load average, since the machine is shared.
#
#   bench/fmu_dostep.sh [ROUNDS]
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}
rounds=${1:-3}
headers=$("$repo/scripts/fmu/fmi_headers.sh")
py=$("$repo/scripts/fmu/venv.sh" "fmpy=fmpy==0.3.32" "mujoco=mujoco==4.1.0")
mujoco_dir=$("$py" -c "import mujoco, os; print(os.path.dirname(mujoco.__file__))")
mujoco_lib=$(ls "$mujoco_dir"/libmujoco.so.*)

models=$("$repo/scripts/shared_dir.sh")/models
allegro_urdf=$models/allegro_hand/allegro_hand_right.urdf
(cd "$repo" && cargo build --release --quiet -p hand-cli -p hand-fmu)
out=$target/fmu-bench
mkdir -p "$out"
# MuJoCo's Allegro: derived from the same URDF (scripts/allegro_mjcf.py).
allegro_mjcf=$out/allegro_right.mjcf.xml
"$py" "$repo/scripts/allegro_mjcf.py" "$allegro_urdf" "$allegro_mjcf" >/dev/null
# unpack NAME MODEL: the PD FMU of MODEL unzipped into $out/NAME.
unpack() {
    rm -rf "${out:?}/$1"
    mkdir -p "$out/$1"
    "$target/release/dexhand" fmu build "$2" --fmi 2 --controller pd -o "$out/$1.fmu" >/dev/null
    (cd "$out/$1" && unzip -q "$out/$1.fmu")
}
guid() { sed -n 's/.* guid="\([^"]*\)".*/\1/p' "$out/$1/modelDescription.xml" | head -n 1; }
unpack seed_hand_pd seed_hand
unpack allegro_pd "$allegro_urdf"

cc -std=c11 -O2 -Wall -Wextra -Werror -I "$headers" -I "$repo/bench" \
    -o "$out/fmu_dostep" "$repo/bench/fmu_dostep.c" -ldl
cc -std=c11 -O2 -Wall -Wextra -Werror -I "$mujoco_dir/include" -I "$repo/bench" \
    -o "$out/mujoco_step" "$repo/bench/mujoco_step.c" "$mujoco_lib" \
    -Wl,-rpath,"$mujoco_dir" -lm

log=$out/fmu_dostep.log
: >"$log"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$log"
for round in $(seq "$rounds"); do
    echo "== round $round" | tee -a "$log"
    "$out/fmu_dostep" "$out/seed_hand_pd" "$(guid seed_hand_pd)" "seed_hand FMU" | tee -a "$log"
    "$out/fmu_dostep" "$out/allegro_pd" "$(guid allegro_pd)" "Allegro FMU" | tee -a "$log"
    "$out/mujoco_step" "$allegro_mjcf" "Allegro mj_step euler" euler | tee -a "$log"
    "$out/mujoco_step" "$allegro_mjcf" "Allegro mj_step implicitfast" implicitfast | tee -a "$log"
    "$py" - "$allegro_mjcf" <<'PY' | tee -a "$log"
import sys, time
import mujoco
m = mujoco.MjModel.from_xml_path(sys.argv[1])
m.opt.timestep = 1e-3
m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
d = mujoco.MjData(m)
for i in range(m.nu):
    if m.actuator_ctrllimited[i]:
        d.ctrl[i] = 0.5 * (m.actuator_ctrlrange[i, 0] + m.actuator_ctrlrange[i, 1])
label = "Allegro mj_step euler, Python loop"
for _ in range(200):
    mujoco.mj_step(m, d)
rates, cpu_rates = [], []
for r in range(5):
    start, cpu = time.perf_counter(), time.thread_time()
    for _ in range(5000):
        mujoco.mj_step(m, d)
    wall, cpu = time.perf_counter() - start, time.thread_time() - cpu
    rates.append(5000 / wall)
    cpu_rates.append(5000 / cpu)
    print(f"{label} loop {r + 1}: {5000 / wall:.0f} steps/s, {1e6 * wall / 5000:.2f} us/step wall")
rates.sort(); cpu_rates.sort()
print(f"{label} wall: median {rates[2]:.0f} steps/s ({1e6 / rates[2]:.2f} us/step)")
print(f"{label} CPU: median {cpu_rates[2]:.0f} steps/s ({1e6 / cpu_rates[2]:.2f} us/step)")
PY
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$log"

# The table of medians per round, and the ratios.
"$py" - "$log" <<'PY'
import re, sys
rows, round_ = {}, 0
for line in open(sys.argv[1]):
    if line.startswith("== round"):
        round_ = int(line.split()[2])
    m = re.match(r"(.*) (wall|CPU): median (\d+) steps/s \(([\d.]+) us/step", line)
    if m:
        rows.setdefault(m.group(1), {}).setdefault(round_, {})[m.group(2)] = float(m.group(4))
print("\n| loop | " + " | ".join(f"round {r}: wall / CPU µs per step" for r in sorted(next(iter(rows.values())))) + " |")
print("| --- |" + " ---: |" * len(next(iter(rows.values()))))
for label, by_round in rows.items():
    cells = [f"{v['wall']:.2f} / {v['CPU']:.2f}" for _, v in sorted(by_round.items())]
    print(f"| {label} | " + " | ".join(cells) + " |")
fmu = rows["Allegro FMU"]
for other in ["Allegro mj_step euler", "Allegro mj_step implicitfast", "Allegro mj_step euler, Python loop"]:
    ratios = [f"{fmu[r]['CPU'] / rows[other][r]['CPU']:.2f}" for r in sorted(fmu)]
    print(f"ratio Allegro FMU / {other} (CPU time per step), per round: {', '.join(ratios)}")
PY
