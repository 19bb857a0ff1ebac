#!/usr/bin/env bash
# The race: Pinocchio 4.1 (the PyPI wheel, from C++) against dexhand on the
# same URDFs and the same 256 random states, in the same run.
#
#   bench/race.sh [runs]        (default 3 runs; the table is the median)
#
# 1. creates target/race/venv and pip-installs the pinned wheels;
# 2. compiles bench/pinocchio_bench.cpp once against the wheel's headers and
#    shared libraries (-O3 -DNDEBUG -march=native; minutes and ~5 GB of RAM;
#    cached as target/race/pinocchio_bench, rebuilt when the source changes);
# 3. builds the dexhand side (hand-dynamics/examples/race.rs, --release);
# 4. runs both, alternating, and prints a markdown table (see BENCHMARKS.md).
set -euo pipefail

PIN_VERSION=4.1.0
CMEEL_EIGEN_VERSION=3.4.1
CMEEL_URDFDOM_HEADERS_VERSION=3.0.0
RUNS=${1:-3}
CXX=${CXX:-g++}

ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=$ROOT/target/race
mkdir -p "$OUT"

# The third-party data folder (scripts/shared_dir.sh: $DEXHAND_SHARED or ../shared).
SHARED=$("$ROOT/scripts/shared_dir.sh")
ALLEGRO=$SHARED/models/allegro_hand/allegro_hand_right.urdf
[ -f "$ALLEGRO" ] || { echo "race.sh: no shared/models/allegro_hand above $ROOT" >&2; exit 1; }

VENV=$OUT/venv
if ! "$VENV/bin/python" -c "import pinocchio, sys; sys.exit(pinocchio.__version__ != '$PIN_VERSION')" 2>/dev/null; then
    echo "== venv: pin==$PIN_VERSION cmeel-eigen==$CMEEL_EIGEN_VERSION cmeel-urdfdom-headers==$CMEEL_URDFDOM_HEADERS_VERSION" >&2
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install --quiet "pin==$PIN_VERSION" "cmeel-eigen==$CMEEL_EIGEN_VERSION" \
        "cmeel-urdfdom-headers==$CMEEL_URDFDOM_HEADERS_VERSION"
fi
PREFIX=$("$VENV/bin/python" -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")/cmeel.prefix

BIN=$OUT/pinocchio_bench
SRC=$ROOT/bench/pinocchio_bench.cpp
if [ ! -x "$BIN" ] || [ "$SRC" -nt "$BIN" ]; then
    echo "== compiling $SRC (one translation unit: minutes, ~5 GB RAM; log in $OUT/cxx.log)" >&2
    start=$(date +%s)
    # The definitions are those of the wheel's pinocchio CMake target; the
    # algorithms are instantiated here from the headers (no
    # PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION), so they get -march=native too.
    # Eigen's memory ABI must be that of the wheel's libraries (built for
    # baseline x86-64): the URDF parser in libpinocchio_parsers.so fills our
    # Model with std::malloc'ed buffers. With -march=native (AVX-512) Eigen
    # would align to 64 bytes and use its hand-made aligned allocator, whose
    # free() of the parser's buffers crashes in ~Model. EIGEN_MAX_ALIGN_BYTES=16
    # and EIGEN_MALLOC_ALREADY_ALIGNED=1 restore the wheel's ABI; the vector
    # instructions stay AVX-512.
    if ! "$CXX" -std=c++17 -O3 -DNDEBUG -march=native \
        -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1 \
        -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
        -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
        -I"$PREFIX/include" -I"$PREFIX/include/eigen3" \
        -I"$PREFIX/include/urdfdom_headers" -I"$PREFIX/include/urdfdom" \
        "$SRC" -o "$BIN.tmp" -L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" \
        -lpinocchio_parsers -lpinocchio_default -lurdfdom_model \
        -lboost_filesystem -lboost_serialization >"$OUT/cxx.log" 2>&1; then
        grep -m 20 error "$OUT/cxx.log" >&2 || tail -n 40 "$OUT/cxx.log" >&2
        exit 1
    fi
    mv "$BIN.tmp" "$BIN"
    echo "== compiled in $(( $(date +%s) - start )) s" >&2
fi

echo "== building the dexhand side" >&2
(cd "$ROOT" && cargo build --quiet --release -p hand-dynamics --example race)

echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores, $(uname -sr)"
echo "compilers: $("$CXX" --version | head -n1); $(rustc --version)"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
"$ROOT/target/release/examples/race" --pinocchio "$BIN" --dir "$OUT" --runs "$RUNS" \
    "seed_finger=$ROOT/hand-kinematics/models/seed_finger.urdf" \
    "seed_hand=$ROOT/hand-kinematics/models/seed_hand.urdf" \
    "allegro=$ALLEGRO"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
