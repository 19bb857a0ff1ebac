"""One 1 ms mj_step of MuJoCo's Allegro (the MJCF scripts/allegro_mjcf.py derives from the URDF)
holding a 50 g cylinder (Ø 40 × 60 mm, μ = 0.4, the plastic cylinder of
paper 003's Table 3), the scene hand-sim's `grasp_step` bench times.

The cylinder is added as a free body above the palm on its palmar side
(the side the fingertips close towards), gravity points into the palm, and
the position actuators close the index, middle and ring flexion joints to the upper end of their
control range over the first 0.5 s. After 1 s the hand holds the cylinder
(the script checks it touches three or more of the hand's bodies), and
ROUNDS loops of STEPS steps are timed. Prints µs per step (wall and CPU).

usage: python3 mujoco_grasp.py ALLEGRO_MJCF [rounds] [steps]
"""

import sys
import time

import mujoco
import numpy as np


def build(path):
    spec = mujoco.MjSpec.from_file(path)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    palm = model.body("palm").id
    tips = [model.body(n).id for n in ("ff_tip", "mf_tip", "rf_tip")]
    open_tips = np.array([data.xpos[t] for t in tips])
    # Close the flexion actuators (not the first joint of each finger, its
    # abduction) and see where the tips go.
    closed = np.array(data.ctrl)
    for i in range(model.nu):
        name = model.actuator(i).name
        lo, hi = model.actuator_ctrlrange[i]
        closed[i] = hi if not name.endswith("a0") and "th" not in name else 0.5 * (lo + hi)
    data.ctrl[:] = closed
    for _ in range(2000):
        mujoco.mj_step(model, data)
    origin = data.xpos[palm].copy()
    distal = open_tips.mean(0) - origin
    distal /= np.linalg.norm(distal)
    closing = np.array([data.xpos[t] for t in tips]).mean(0) - open_tips.mean(0)
    normal = closing - distal * closing.dot(distal)
    normal /= np.linalg.norm(normal)
    lateral = np.cross(normal, distal)
    # The palm box's top along the normal, and the finger bases' place.
    box = next(g for g in range(model.ngeom) if model.geom_bodyid[g] == palm
               and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX and model.geom_contype[g])
    rotation = data.geom_xmat[box].reshape(3, 3)
    half = np.abs(rotation.T @ normal).dot(model.geom_size[box])
    top = (data.geom_xpos[box] - origin).dot(normal) + half
    bases = np.array([data.xpos[model.body(n).id] for n in ("ff_base", "mf_base", "rf_base")])
    radius = 0.02
    centre = (origin + distal * ((bases.mean(0) - origin).dot(distal) - radius - 0.002)
              + lateral * (bases.mean(0) - origin).dot(lateral)
              + normal * (top + radius + 0.001))
    # The cylinder's axis (its local z) across the palm.
    axis_quat = np.zeros(4)
    mujoco.mju_quatZ2Vec(axis_quat, lateral)

    spec = mujoco.MjSpec.from_file(path)
    spec.option.timestep = 1e-3
    spec.option.gravity = -9.81 * normal
    body = spec.worldbody.add_body(name="cylinder", pos=centre, quat=axis_quat)
    body.add_freejoint()
    body.add_geom(
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[0.02, 0.03, 0],
        mass=0.05,
        friction=[0.4, 0.005, 0.0001],
    )
    model = spec.compile()
    data = mujoco.MjData(model)
    return model, data, closed


def main():
    path = sys.argv[1]
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    steps = int(sys.argv[3]) if len(sys.argv) > 3 else 5000
    model, data, closed = build(path)
    cylinder = model.body("cylinder").id
    for k in range(1000):
        data.ctrl[:] = closed * min(1.0, k / 500)
        mujoco.mj_step(model, data)
    touching = {
        model.geom_bodyid[c.geom[0] if model.geom_bodyid[c.geom[1]] == cylinder else c.geom[1]]
        for c in data.contact[: data.ncon]
        if cylinder in (model.geom_bodyid[c.geom[0]], model.geom_bodyid[c.geom[1]])
    }
    if len(touching) < 3:
        sys.exit(f"the cylinder touches {len(touching)} bodies of the hand, not a grasp")
    wall, cpu = [], []
    for r in range(rounds):
        start, start_cpu = time.perf_counter(), time.thread_time()
        for _ in range(steps):
            mujoco.mj_step(model, data)
        wall.append(1e6 * (time.perf_counter() - start) / steps)
        cpu.append(1e6 * (time.thread_time() - start_cpu) / steps)
    wall.sort()
    cpu.sort()
    print(
        f"MuJoCo Allegro + cylinder mj_step ({data.ncon} contacts, {len(touching)} bodies touching): "
        f"median {wall[rounds // 2]:.2f} us/step wall, {cpu[rounds // 2]:.2f} us/step CPU"
    )


if __name__ == "__main__":
    main()
