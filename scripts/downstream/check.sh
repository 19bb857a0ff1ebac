#!/usr/bin/env bash
# The library crates as a downstream project sees them: `cargo package` of
# hand-check, hand-kinematics, hand-dynamics, hand-nn, hand-control, hand-fmu,
# hand-view, hand-sim, hand-experiments and hand-plot (their .crate files hold everything they build from, the built-in
# hand files and the view's page and scripts included), unpacked into target/downstream/crates/, then a scratch crate
# outside the workspace (scripts/downstream/) that depends on them by
# version, patched to the unpacked packages, built with the workspace's
# Cargo.lock (the same dependency versions, offline) and run: FK, RNEA = G,
# a PD torque, an FMU build, an MLP prediction, a 3D view page, a box
# on a simulated table carrying m g, one short-q mistake found as the same
# InputError from three crates, an experiment refusing a field and a PNG
# plot, each checked. The app is a debug build
# (Cargo.toml.in: no debug info), which compiles in a third of the CPU time
# of a release build.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
target=${CARGO_TARGET_DIR:-$repo/target}
out=$target/downstream
crates=(hand-check hand-kinematics hand-dynamics hand-nn hand-control hand-fmu hand-view hand-sim hand-experiments hand-plot)

packages=()
for crate in "${crates[@]}"; do packages+=(-p "$crate"); done
(cd "$repo" && cargo package --quiet --no-verify --allow-dirty --offline "${packages[@]}")

rm -rf "$out/crates" "$out/app"
mkdir -p "$out/crates" "$out/app/src" "$out/fmu"
version=$(sed -n 's/^version = "\(.*\)"/\1/p' "$repo/Cargo.toml" | head -n 1)
patch="[patch.crates-io]"
for crate in "${crates[@]}"; do
    tar -xzf "$target/package/$crate-$version.crate" -C "$out/crates"
    patch+=$'\n'"$crate = { path = \"$out/crates/$crate-$version\" }"
done
{ cat "$repo/scripts/downstream/Cargo.toml.in"; echo; echo "$patch"; } >"$out/app/Cargo.toml"
cp "$repo/scripts/downstream/src/main.rs" "$out/app/src/main.rs"
cp "$repo/Cargo.lock" "$out/app/Cargo.lock"
(cd "$out/app" && CARGO_TARGET_DIR="$out/target" cargo run --quiet --offline -- "$out/fmu")
