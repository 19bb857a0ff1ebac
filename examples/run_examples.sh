#!/usr/bin/env bash
# Usage: examples/run_examples.sh
# Runs every Rust example of examples/examples/ from the test step's own
# build: `cargo test --workspace --release` builds the examples into
# target/release/examples/ (scripts/release_binaries.sh checks that build is
# complete and builds nothing after it). One summary line per example (its
# last line of output and its run time); the full output of a failing one.
# Fails when an example fails or its binary is missing.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}
"$repo/scripts/release_binaries.sh"

status=0
for source in "$repo"/examples/examples/*.rs; do
    name=$(basename "$source" .rs)
    binary=$target/release/examples/$name
    if [[ ! -x $binary ]]; then
        echo "FAIL $name: $binary was not built by cargo test --workspace --release"
        status=1
        continue
    fi
    start=$EPOCHREALTIME
    if output=$("$binary" 2>&1); then
        seconds=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { print b - a }')
        printf 'ok   %-16s %5.2f s  %s\n' "$name" "$seconds" "$(tail -n 1 <<<"$output")"
    else
        echo "FAIL $name:"
        sed 's/^/    /' <<<"$output"
        status=1
    fi
done
exit $status
