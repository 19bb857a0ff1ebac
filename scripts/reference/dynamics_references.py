#!/usr/bin/env python3
"""Independent dynamics references for hand-dynamics, computed by Pinocchio.

Run from the repository root (the shared models sit in ../shared/models):

    python3 -m venv .venv && .venv/bin/pip install pin==4.1.0
    .venv/bin/python scripts/reference/dynamics_references.py

It writes hand-dynamics/tests/fixtures/{allegro,leap,seed_hand,
seed_hand_armature}_dynamics.json. For each URDF, Pinocchio's own parser
builds the model (fixed links merged, gravity (0, 0, -9.81), armature 0).
URDF has no rotor armature, so for `seed_hand_armature` the armature of
every joint is then set in Pinocchio's model.armature from the `armature`
entries of hand-kinematics/models/seed_hand.toml (the D-H file the URDF was written from;
kg m^2, 0 where absent). At 8 seeded states (numpy
default_rng; q uniform within the limits, v and a uniform in [-2, 2],
tau uniform in [-0.5, 0.5]) it records

- M = crba(q) with the lower triangle filled from the upper one,
- rnea(q, v, a), nonLinearEffects(q, v), computeGeneralizedGravity(q),
- computeCoriolisMatrix(q, v), aba(q, v, tau),
- computeKineticEnergy(q, v) = 1/2 v^T M v (armature included) and
  computePotentialEnergy(q) = -sum_i m_i g^T c_i (world origin as zero,
  the same convention as hand_dynamics::potential_energy).

Vectors and matrices are in Pinocchio's coordinate order, listed by joint
name in "coordinates" (every joint here has nq = nv = 1); matrices are
row-major lists of rows. The Rust test maps them to dexhand's order by name.
"""

import json
import os
import sys
import tomllib

import numpy as np
import pinocchio as pin

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SHARED = os.path.join(os.environ.get("DEXHAND_SHARED") or os.path.abspath(os.path.join(ROOT, "..", "shared")), "models")
OUT = os.path.join(ROOT, "hand-dynamics", "tests", "fixtures")
STATES = 8

SEED_HAND = os.path.join(ROOT, "hand-kinematics", "models", "seed_hand.urdf")
SEED_HAND_TOML = os.path.join(ROOT, "hand-kinematics", "models", "seed_hand.toml")

CASES = [
    # (fixture name, URDF path, seed, D-H file giving the armature or None)
    ("allegro", os.path.join(SHARED, "allegro_hand", "allegro_hand_right.urdf"), 3026, None),
    ("leap", os.path.join(SHARED, "leap_hand", "leap_hand_right.urdf"), 3027, None),
    ("seed_hand", SEED_HAND, 3028, None),
    ("seed_hand_armature", SEED_HAND, 3029, SEED_HAND_TOML),
]


def source_name(path):
    """A repository file relative to the repository root, a shared one as shared/..."""
    if os.path.commonpath([path, ROOT]) == ROOT:
        return os.path.relpath(path, ROOT)
    return os.path.relpath(path, os.path.join(ROOT, ".."))


def armature_by_joint(hand_file):
    """Joint name -> armature (SI) of a D-H hand file."""
    with open(hand_file, "rb") as f:
        hand = tomllib.load(f)
    return {
        joint["name"]: float(joint.get("armature", 0.0))
        for finger in hand["fingers"]
        for joint in finger["joints"]
    }


def vector(x):
    return [float(v) for v in np.asarray(x).reshape(-1)]


def matrix(m):
    return [vector(row) for row in np.asarray(m)]


def reference(path, seed, hand_file):
    model = pin.buildModelFromUrdf(path)
    for jid in range(1, model.njoints):
        joint = model.joints[jid]
        if joint.nq != 1 or joint.nv != 1:
            sys.exit(f"{path}: joint {model.names[jid]} has nq={joint.nq}, nv={joint.nv}")
    if hand_file is not None:
        armature = armature_by_joint(hand_file)
        for jid in range(1, model.njoints):
            name = model.names[jid]
            if name not in armature:
                sys.exit(f"{hand_file}: no joint {name}")
            model.armature[model.joints[jid].idx_v] = armature[name]
    data = model.createData()
    coordinates = [None] * model.nq
    for jid in range(1, model.njoints):
        coordinates[model.joints[jid].idx_q] = model.names[jid]
    rng = np.random.default_rng(seed)
    samples = []
    for _ in range(STATES):
        q = rng.uniform(model.lowerPositionLimit, model.upperPositionLimit)
        v = rng.uniform(-2.0, 2.0, model.nv)
        a = rng.uniform(-2.0, 2.0, model.nv)
        tau = rng.uniform(-0.5, 0.5, model.nv)
        m = pin.crba(model, data, q).copy()
        m = np.triu(m) + np.triu(m, 1).T
        samples.append(
            {
                "q": vector(q),
                "v": vector(v),
                "a": vector(a),
                "tau": vector(tau),
                "mass_matrix": matrix(m),
                "rnea": vector(pin.rnea(model, data, q, v, a)),
                "nonlinear_effects": vector(pin.nonLinearEffects(model, data, q, v)),
                "gravity": vector(pin.computeGeneralizedGravity(model, data, q)),
                "coriolis_matrix": matrix(pin.computeCoriolisMatrix(model, data, q, v)),
                "aba": vector(pin.aba(model, data, q, v, tau)),
                "kinetic_energy": float(pin.computeKineticEnergy(model, data, q, v)),
                "potential_energy": float(pin.computePotentialEnergy(model, data, q)),
            }
        )
    return {
        "generator": "scripts/reference/dynamics_references.py",
        "reference": f"pinocchio {pin.__version__}",
        "urdf": source_name(path),
        "seed": seed,
        "gravity": vector(model.gravity.linear),
        "armature": vector(model.armature),
        "coordinates": coordinates,
        "states": samples,
    }


def main():
    os.makedirs(OUT, exist_ok=True)
    for name, path, seed, hand_file in CASES:
        if not os.path.isfile(path):
            sys.exit(f"missing {path}")
        result = reference(path, seed, hand_file)
        target = os.path.join(OUT, f"{name}_dynamics.json")
        with open(target, "w") as f:
            json.dump(result, f, indent=1)
            f.write("\n")
        print(f"{target}: {len(result['coordinates'])} coordinates, {len(result['states'])} states")


if __name__ == "__main__":
    main()
