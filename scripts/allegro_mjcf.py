#!/usr/bin/env python3
"""The benches' MuJoCo model of Allegro, derived from the public URDF.

usage: allegro_mjcf.py ALLEGRO_URDF OUT.mjcf.xml

Input: dexsuite/dex-urdf's allegro_hand_right.urdf (scripts/shared_manifest.tsv,
with its meshes/collision/link_tip.obj beside it). MuJoCo compiles the URDF
itself (its links, joints, limits, inertias and collision geometry: boxes
and the fingertip meshes; visual geometry discarded, fixed links kept as
bodies), after this script renames links and joints to MuJoCo Menagerie's
`wonik_allegro` names, which the benches use: bodies `palm`, `ff_base` …
`ff_tip` (first finger), `mf_…`, `rf_…`, `th_…` (thumb), joints `ffj0` …
`thj3`. Then it adds what a URDF cannot say, as Menagerie's right_hand.xml
does: joint damping 0.1 N·m·s/rad, a position actuator per joint (`ffa0` …,
kp = 1 N·m/rad, control range = the joint's limits), no contact between the
palm and the finger bases, elliptic friction cones with impratio 10. Writes
the MJCF (mesh paths absolute) and prints its counts. Needs the `mujoco`
Python package (bench/*.sh install it into target/fmu-venv).
"""

import os
import sys
import xml.etree.ElementTree as ET

import mujoco

FINGERS = ("ff", "mf", "rf", "th")
SEGMENTS = ("base", "proximal", "medial", "distal")
DAMPING = 0.1
KP = 1.0


def renamed_urdf(path):
    """The URDF text with Menagerie's names and a MuJoCo compiler element."""
    robot = ET.parse(path).getroot()
    names = {"base_link": "palm", "palm": "palm_frame"}
    joints = {}
    for f, finger in enumerate(FINGERS):
        for s, segment in enumerate(SEGMENTS):
            n = 4 * f + s
            names[f"link_{n}.0"] = f"{finger}_{segment}"
            joints[f"joint_{n}.0"] = f"{finger}j{s}"
        names[f"link_{4 * f + 3}.0_tip"] = f"{finger}_tip"
    for link in robot.findall("link"):
        link.set("name", names.get(link.get("name"), link.get("name")))
        for visual in link.findall("visual"):
            link.remove(visual)
    for joint in robot.findall("joint"):
        joint.set("name", joints.get(joint.get("name"), joint.get("name")))
        for end in ("parent", "child"):
            element = joint.find(end)
            element.set("link", names.get(element.get("link"), element.get("link")))
    extension = ET.SubElement(robot, "mujoco")
    ET.SubElement(extension, "compiler", meshdir=os.path.dirname(os.path.abspath(path)),
                  discardvisual="true", fusestatic="false", balanceinertia="true")
    missing = [n for n in list(names.values()) + list(joints.values())
               if robot.find(f".//*[@name='{n}']") is None]
    if missing:
        sys.exit(f"allegro_mjcf.py: {path} has no links or joints for {missing}")
    return ET.tostring(robot, encoding="unicode")


def derive(urdf):
    spec = mujoco.MjSpec.from_string(renamed_urdf(urdf))
    spec.option.impratio = 10
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    for joint in spec.joints:
        if joint.type != mujoco.mjtJoint.mjJNT_HINGE:
            continue
        joint.damping = [DAMPING, 0.0, 0.0]  # linear damping first
        actuator = spec.add_actuator(name=joint.name.replace("j", "a", 1), target=joint.name,
                                     trntype=mujoco.mjtTrn.mjTRN_JOINT)
        actuator.set_to_position(kp=KP)
        actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        actuator.ctrlrange = joint.range
    for body in ["ff_base", "mf_base", "rf_base", "th_base", "th_proximal"]:
        spec.add_exclude(bodyname1="palm", bodyname2=body)
    return spec


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__.strip().splitlines()[2])
    urdf, out = argv
    spec = derive(urdf)
    model = spec.compile()
    with open(out, "w", encoding="utf-8") as f:
        f.write(spec.to_xml())
    for name in ("palm", "ff_tip", "mf_tip", "rf_tip", "th_tip", "ff_base"):
        model.body(name)  # raises KeyError naming a missing body
    print(f"allegro_mjcf.py: {out}: {model.nbody - 1} bodies, {model.njnt} joints, "
          f"{model.nu} position actuators, {model.ngeom} collision geoms, mass {sum(model.body_mass):.4f} kg")


if __name__ == "__main__":
    main(sys.argv[1:])
