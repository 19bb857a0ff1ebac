#!/usr/bin/env bash
# fmi2DoStep steps per second of the 20-joint seed hand FMU (FMI 2.0, PD
# controller) at h = 1 ms, from a C loop: builds the FMU with
# `dexhand fmu build`, unzips it into target/fmu-bench/, compiles
# bench/fmu_dostep.c with -O2 against the official fmi2Functions.h (fmpy's
# copy, see scripts/fmu/fmi_headers.sh) and runs it. Arguments are passed on
# to fmu_dostep (STEPS H REPEATS; default 5000 0.001 5). Prints the load
# average before and after, since the machine is shared.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}
headers=$("$repo/scripts/fmu/fmi_headers.sh")
(cd "$repo" && cargo build --release --quiet -p hand-cli -p hand-fmu)

out=$target/fmu-bench
rm -rf "$out/seed_hand_pd"
mkdir -p "$out/seed_hand_pd"
"$target/release/dexhand" fmu build seed_hand --fmi 2 --controller pd \
    -o "$out/seed_hand_pd.fmu" >/dev/null
(cd "$out/seed_hand_pd" && unzip -q "$out/seed_hand_pd.fmu")
guid=$(sed -n 's/.* guid="\([^"]*\)".*/\1/p' "$out/seed_hand_pd/modelDescription.xml" | head -n 1)
step=$(sed -n 's/.*name="step".*start="\([^"]*\)".*/\1/p' "$out/seed_hand_pd/modelDescription.xml")

cc -std=c11 -O2 -Wall -Wextra -Werror -I "$headers" -o "$out/fmu_dostep" \
    "$repo/bench/fmu_dostep.c" -ldl
echo "seed_hand PD FMU, internal RK4 step $step s; load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
"$out/fmu_dostep" "$out/seed_hand_pd" "$guid" "$@"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
