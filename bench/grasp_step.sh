#!/usr/bin/env bash
# One 1 ms step of a hand holding an object with contacts, dexhand
# (hand-sim on rapier: criterion bench `grasp_step`) against MuJoCo (the
# `mujoco` Python package, Allegro's MJCF that scripts/allegro_mjcf.py
# derives from the shared Allegro URDF into target/) in one run:
# prints each figure, the ratio dexhand / MuJoCo for Allegro + the plastic
# cylinder, and both real-time factors (1 ms of simulated time per step
# over the time a step takes).
#
# usage: bench/grasp_step.sh   (after the figures: target/grasp_step.log)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"
shared=$(./scripts/shared_dir.sh)
py=$(./scripts/fmu/venv.sh "fmpy=fmpy==0.3.32" "mujoco=mujoco==4.1.0")
log="$repo/target/grasp_step.log"
mkdir -p target
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)" | tee "$log"
cargo bench -p hand-sim --bench grasp_step -- --warm-up-time 2 --measurement-time 5 2>&1 \
    | grep -E "^grasp_step|time:" | tee -a "$log"
mjcf="$repo/target/allegro_right.mjcf.xml"
"$py" scripts/allegro_mjcf.py "$shared/models/allegro_hand/allegro_hand_right.urdf" "$mjcf" | tee -a "$log"
"$py" bench/mujoco_grasp.py "$mjcf" 5 5000 | tee -a "$log"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$log"
"$py" - "$log" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
def criterion(name):
    block = text.split(name, 1)[1]
    value, unit = re.search(r"time:\s+\[\S+ \S+ (\S+) (\S+)", block).groups()
    return float(value) * {"ns": 1e-3, "µs": 1.0, "us": 1.0, "ms": 1e3}[unit]
ours = criterion("grasp_step/allegro+plastic-cylinder")
seed = criterion("grasp_step/seed_hand+rubber-ball")
mujoco = float(re.search(r"median \S+ us/step wall, (\S+) us/step CPU", text).group(1))
print(f"dexhand Allegro + cylinder {ours:.1f} us/step, MuJoCo {mujoco:.1f} us/step CPU: "
      f"ratio dexhand/MuJoCo {ours / mujoco:.2f}")
print(f"real-time factor: dexhand Allegro {1e3 / ours:.1f}x, seed hand + ball {1e3 / seed:.1f}x, "
      f"MuJoCo Allegro {1e3 / mujoco:.1f}x")
PY
