#!/bin/sh
# Plan time per Table 3 object by `dexhand grasp-plan`, one core
# (taskset -c 0), release build: the command's wall time and its user CPU
# time. Run from the repository root after `cargo build --release -p hand-cli`;
# Allegro and LEAP are read from ../shared/models.
D=${D:-target/release/dexhand}
A=../shared/models/allegro_hand/allegro_hand_right.urdf
L=../shared/models/leap_hand/leap_hand_right.urdf
for m in modular_hand seed_hand $A $L; do
  for o in plastic-cylinder rubber-ball metal-tool fragile-box irregular-object; do
    /usr/bin/time -f "user %U s" taskset -c 0 $D grasp-plan $m --object $o --n 1 2>&1 | sed -n '1p;$p' | tr '\n' ' '; echo
  done
done
