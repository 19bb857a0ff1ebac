#!/usr/bin/env python3
"""Independent URDF references for hand-kinematics, computed by Pinocchio.

Run from the repository root (the shared models sit in ../shared/models):

    python3 -m venv .venv && .venv/bin/pip install pin==4.1.0
    .venv/bin/python scripts/reference/urdf_references.py

It writes hand-kinematics/tests/fixtures/{allegro,leap,seed_hand,seed_finger_coupled}_reference.json:
joint names and limits as Pinocchio reads them, the world pose of every link
frame at seeded random postures (uniform within the limits, numpy
default_rng), and for the real hands the inertia of every joint's body after
Pinocchio merged the fixed links into it (mass, centre of mass and rotational
inertia about the centre of mass, in the body frame). The seed files are the
URDFs our own writer produced (hand-kinematics/models/seed_*.urdf); seed_finger_coupled is
loaded with mimic=True so Pinocchio applies the <mimic> coupling itself.
"""

import json
import os
import sys

import numpy as np
import pinocchio as pin

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SHARED = os.path.join(os.environ.get("DEXHAND_SHARED") or os.path.abspath(os.path.join(ROOT, "..", "shared")), "models")
OUT = os.path.join(ROOT, "hand-kinematics", "tests", "fixtures")

CASES = [
    # (fixture name, URDF path, number of postures, seed, mimic)
    ("allegro", os.path.join(SHARED, "allegro_hand", "allegro_hand_right.urdf"), 8, 2026, False),
    ("leap", os.path.join(SHARED, "leap_hand", "leap_hand_right.urdf"), 8, 2027, False),
    ("seed_hand", os.path.join(ROOT, "hand-kinematics", "models", "seed_hand.urdf"), 6, 2028, False),
    ("seed_finger_coupled", os.path.join(ROOT, "hand-kinematics", "models", "seed_finger_coupled.urdf"), 6, 2029, True),
]


def flat(matrix):
    return [float(x) for x in np.asarray(matrix).reshape(-1)]


def reference(path, postures, seed, mimic):
    model = pin.buildModelFromUrdf(path, mimic=mimic)
    data = model.createData()
    # Every joint here has one position coordinate (revolute or prismatic
    # with limits, or a mimic joint that adds none).
    joints = []
    for jid in range(1, model.njoints):
        joint = model.joints[jid]
        entry = {"name": model.names[jid], "parent": model.names[model.parents[jid]]}
        if joint.nq == 1:
            i = joint.idx_q
            entry.update(
                lower=float(model.lowerPositionLimit[i]),
                upper=float(model.upperPositionLimit[i]),
                velocity=float(model.velocityLimit[joint.idx_v]),
                effort=float(model.effortLimit[joint.idx_v]),
            )
        else:
            entry["nq"] = int(joint.nq)
        joints.append(entry)
    coordinates = [
        model.names[jid] for jid in range(1, model.njoints) if model.joints[jid].nq == 1
    ]
    rng = np.random.default_rng(seed)
    samples = []
    for _ in range(postures):
        q = rng.uniform(model.lowerPositionLimit, model.upperPositionLimit)
        pin.framesForwardKinematics(model, data, q)
        frames = {}
        for fid, frame in enumerate(model.frames):
            if frame.type == pin.FrameType.BODY:
                pose = data.oMf[fid]
                frames[frame.name] = {"p": flat(pose.translation), "R": flat(pose.rotation)}
        q_by_name = {
            model.names[jid]: float(q[model.joints[jid].idx_q])
            for jid in range(1, model.njoints)
            if model.joints[jid].nq == 1
        }
        samples.append({"q": q_by_name, "frames": frames})
    bodies = []
    for jid in range(1, model.njoints):
        inertia = model.inertias[jid]
        bodies.append(
            {
                "joint": model.names[jid],
                "mass": float(inertia.mass),
                "com": flat(inertia.lever),
                "inertia": flat(inertia.inertia),
            }
        )
    return {
        "generator": "scripts/reference/urdf_references.py",
        "reference": f"pinocchio {pin.__version__}",
        "urdf": os.path.relpath(path, os.path.join(ROOT, "..")),
        "mimic": mimic,
        "seed": seed,
        "joints": joints,
        "coordinates": coordinates,
        "postures": samples,
        "bodies": bodies,
    }


def main():
    os.makedirs(OUT, exist_ok=True)
    for name, path, postures, seed, mimic in CASES:
        if not os.path.isfile(path):
            sys.exit(f"missing {path}")
        result = reference(path, postures, seed, mimic)
        target = os.path.join(OUT, f"{name}_reference.json")
        with open(target, "w") as f:
            json.dump(result, f, indent=1, sort_keys=True)
            f.write("\n")
        print(f"{target}: {len(result['joints'])} joints, {len(result['postures'])} postures")


if __name__ == "__main__":
    main()
