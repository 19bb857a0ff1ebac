#!/usr/bin/env bash
# One torque evaluation of each hand-control law on the 20-joint seed hand
# as a ratio to one RNEA measured in the same criterion run
# (hand-control/benches/controllers.rs; RNEA is measured first and last and
# the ratios use the mean of the two). Extra arguments go to criterion
# (default: 1 s warm-up, 3 s measurement per row). Prints the load average
# before and after, since the machine is shared.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}
args=("$@")
[ ${#args[@]} -eq 0 ] && args=(--warm-up-time 1 --measurement-time 3)
rm -rf "$target"/criterion/control_seed_hand_*
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
(cd "$repo" && cargo bench --quiet -p hand-control --bench controllers -- "${args[@]}" >/dev/null 2>&1)
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$target/criterion" <<'PY'
import json, pathlib, sys
root = pathlib.Path(sys.argv[1])
rows = {}
for estimates in root.glob("control_seed_hand_*/new/estimates.json"):
    data = json.loads(estimates.read_text())
    name = estimates.parent.parent.name.removeprefix("control_seed_hand_")
    rows[name] = data["median"]["point_estimate"]
first, last = rows.pop("rnea"), rows.pop("rnea_last")
rnea = 0.5 * (first + last)
print(f"| law (seed hand, 20 joints) | median ns | / RNEA |")
print(f"| --- | ---: | ---: |")
print(f"| rnea (first row {first:.0f}, last row {last:.0f}) | {rnea:.0f} | 1.00 |")
for name, ns in sorted(rows.items(), key=lambda kv: kv[1]):
    print(f"| {name} | {ns:.0f} | {ns / rnea:.2f} |")
    if name.startswith("rbf_adaptive"):
        print(f"| rbf_adaptive per finger | {ns / 5:.0f} | {ns / 5 / rnea:.2f} |")
PY
