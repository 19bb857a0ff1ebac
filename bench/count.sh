#!/usr/bin/env bash
# Instructions per call, dexhand against Pinocchio, row by row, under
# callgrind (wall-clock times on a shared VM are noisy; instruction counts
# are not).
#
#   bench/count.sh [row ...]     (default: every row)
#
# Needs bench/race.sh to have run once (venv, states files). Valgrind cannot
# run AVX-512 code, so this builds a second Pinocchio binary for x86-64-v3
# (AVX2, FMA), target/race/pinocchio_bench_v3 (minutes; cached). The Rust
# side is the plain --release build of the race (baseline x86-64). Each
# program runs a row with 1 and with 3 timing loops over the 256 states; the
# difference of the two instruction totals divided by 2 × 256 is the count
# per call, free of start-up, parsing and checksum costs.
set -euo pipefail
CXX=${CXX:-g++}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=$ROOT/target/race
SHARED=$("$ROOT/scripts/shared_dir.sh")
ALLEGRO=$SHARED/models/allegro_hand/allegro_hand_right.urdf
PREFIX=$("$OUT/venv/bin/python" -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")/cmeel.prefix
BIN=$OUT/pinocchio_bench_v3
SRC=$ROOT/bench/pinocchio_bench.cpp
if [ ! -x "$BIN" ] || [ "$SRC" -nt "$BIN" ]; then
    echo "== compiling $SRC for x86-64-v3 (log in $OUT/cxx_v3.log)" >&2
    # The flags of bench/race.sh but -march=x86-64-v3.
    "$CXX" -std=c++17 -O3 -DNDEBUG -march=x86-64-v3 \
        -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1 \
        -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
        -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
        -I"$PREFIX/include" -I"$PREFIX/include/eigen3" \
        -I"$PREFIX/include/urdfdom_headers" -I"$PREFIX/include/urdfdom" \
        "$SRC" -o "$BIN.tmp" -L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" \
        -lpinocchio_parsers -lpinocchio_default -lurdfdom_model \
        -lboost_filesystem -lboost_serialization >"$OUT/cxx_v3.log" 2>&1 \
        || { tail -n 40 "$OUT/cxx_v3.log" >&2; exit 1; }
    mv "$BIN.tmp" "$BIN"
fi
(cd "$ROOT" && cargo build --quiet --release -p hand-dynamics --example race)
RACE=$ROOT/target/release/examples/race
# The dexhand side rewrites its (identical) state files: not over the ones
# the Pinocchio runs read.
mkdir -p "$OUT/count"

# Total instructions of a command under callgrind.
instructions() {
    local file
    file=$(mktemp "$OUT/callgrind.XXXXXX")
    valgrind --tool=callgrind --callgrind-out-file="$file" "$@" >/dev/null 2>&1
    grep '^summary:' "$file" | cut -d' ' -f2
    rm -f "$file"
}

ROWS=${*:-fk jacobian jacobians rnea crba aba coriolis gravity}
echo "| model | row | Pinocchio instr/call | dexhand instr/call | dexhand/Pinocchio |"
echo "| --- | --- | ---: | ---: | ---: |"
for spec in "seed_finger=$ROOT/hand-kinematics/models/seed_finger.urdf" "seed_hand=$ROOT/hand-kinematics/models/seed_hand.urdf" "allegro=$ALLEGRO"; do
    label=${spec%%=*}
    urdf=${spec#*=}
    states=$OUT/states_$label.txt
    [ -f "$states" ] || { echo "count.sh: no $states (run bench/race.sh once)" >&2; exit 1; }
    for row in $ROWS; do
        p1=$(instructions "$BIN" "$urdf" "$states" 1 "$row")
        p3=$(instructions "$BIN" "$urdf" "$states" 3 "$row")
        d1=$(instructions "$RACE" --no-pinocchio --runs 1 --only "$row" --repeats 1 --dir "$OUT/count" "$spec")
        d3=$(instructions "$RACE" --no-pinocchio --runs 1 --only "$row" --repeats 3 --dir "$OUT/count" "$spec")
        awk -v l="$label" -v r="$row" -v p=$((p3 - p1)) -v d=$((d3 - d1)) \
            'BEGIN { printf "| %s | %s | %.0f | %.0f | %.2f |\n", l, r, p / 512, d / 512, d / p }'
    done
done
