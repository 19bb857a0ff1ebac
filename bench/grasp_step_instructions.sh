#!/usr/bin/env bash
# Instructions of one held 1 ms grasp step, Allegro + the plastic cylinder
# (the scene bench/grasp_step.sh times), counted by valgrind's callgrind:
# the bench `held_steps` after the same close and hold, with N and with 0
# timed steps; the difference over N, in total and for the main parts
# (inclusive). Unlike a wall time it does not move with the machine's
# load, so two builds compare on a busy machine.
#
# usage: bench/grasp_step_instructions.sh [N]   (N = 500 held steps)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"
steps=${1:-500}
target=${CARGO_TARGET_DIR:-$repo/target}
out="$target/grasp_step_instructions"
mkdir -p "$out"
bin=$(cargo bench -p hand-sim --bench held_steps --no-run --message-format=json 2>/dev/null \
    | sed -n 's/.*"executable":"\([^"]*held_steps[^"]*\)".*/\1/p' | tail -1)
for n in 0 "$steps"; do
    valgrind --tool=callgrind --callgrind-out-file="$out/held_$n.out" "$bin" "$n" >/dev/null 2>&1
    callgrind_annotate --inclusive=yes "$out/held_$n.out" > "$out/held_$n.txt"
done
python3 - "$out/held_0.txt" "$out/held_$steps.txt" "$steps" <<'PY'
import re, sys
def inclusive(path):
    totals = {}
    for line in open(path):
        m = re.match(r"\s*([\d,]+) \([ \d.]+%\)\s+\S*?:(\S.*?)(?: \[.*)?$", line)
        if m:
            name = m.group(2)
            totals[name] = totals.get(name, 0) + int(m.group(1).replace(",", ""))
    return totals
before, after, steps = inclusive(sys.argv[1]), inclusive(sys.argv[2]), int(sys.argv[3])
per = lambda name: (after.get(name, 0) - before.get(name, 0)) / steps
step = per("hand_sim::grasp_trial::GraspTrial::step")
print(f"one held step: {step / 1e3:.0f} k instructions")
for label, name in [
    ("rapier's step", "rapier3d_f64::pipeline::physics_world::PhysicsWorld::step"),
    ("  multibody mass matrix", "rapier3d_f64::dynamics::joint::multibody_joint::multibody::Multibody::update_mass_matrix"),
    ("  multibody forward kinematics", "rapier3d_f64::dynamics::joint::multibody_joint::multibody::Multibody::forward_kinematics"),
    ("  multibody Jacobians", "rapier3d_f64::dynamics::joint::multibody_joint::multibody::Multibody::fill_jacobians"),
    ("  contact constraints: solve", "rapier3d_f64::dynamics::solver::contact_constraint::generic_contact_constraint::GenericContactConstraint::solve"),
    ("  contact constraints: generate", "rapier3d_f64::dynamics::solver::contact_constraint::generic_contact_constraint::GenericContactConstraintBuilder::generate"),
    ("hand-sim's contact report", "hand_sim::world::SimWorld::object_contacts"),
    ("  of which EPA", "parry3d_f64::query::epa::epa3::EPA::closest_points"),
]:
    print(f"{label:34} {per(name) / 1e3:7.0f} k  {100 * per(name) / step:5.1f} %")
PY
