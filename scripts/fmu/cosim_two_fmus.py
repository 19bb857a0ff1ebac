#!/usr/bin/env python3
"""cosim_two_fmus.py PLANT_NONE.fmu PLANT_PD.fmu [TOL]

Co-simulation across FMUs with fmpy's low-level API: the finger plant FMU
built with `--controller none` is wrapped in a PD controller written here in
Python (tau = kp (q_ref - q) - kd qd, exchanged every communication step
h = the FMU's internal step), and compared with the FMU built with the PD
controller inside, driven by the same set-point step (j2: q0 -> 0.8 rad at
t = 10 ms, q0 the FMUs' start posture). With h equal to the internal step both evaluate the law at the
same instants, so q(t) must agree to TOL (default 1e-12). Writes
cosim_two_fmus.csv (time, q of both) next to PLANT_NONE.fmu.
"""
import csv
import os
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def open_slave(path, name):
    md = read_model_description(path)
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    return md, slave, {v.name: v for v in md.modelVariables}


def main(argv):
    plant_path, pd_path = argv[:2]
    tol = float(argv[2]) if len(argv) > 2 else 1e-12
    md_p, plant, vp = open_slave(plant_path, 'plant')
    md_c, closed, vc = open_slave(pd_path, 'pd')
    coords = [n[:-4] for n in vp if n.endswith('.tau') and not n.endswith('_applied')]
    # The PD FMU's gains: one `kp`/`kd` or one `c.kp`/`c.kd` per coordinate.
    kp = [float(vc[f'{c}.kp' if f'{c}.kp' in vc else 'kp'].start) for c in coords]
    kd = [float(vc[f'{c}.kd' if f'{c}.kd' in vc else 'kd'].start) for c in coords]
    h = float(vc['step'].start)
    q_vr_p = [vp[f'{c}.q'].valueReference for c in coords]
    qd_vr_p = [vp[f'{c}.qd'].valueReference for c in coords]
    tau_vr = [vp[f'{c}.tau'].valueReference for c in coords]
    q_vr_c = [vc[f'{c}.q'].valueReference for c in coords]
    ref_vr = [vc[f'{c}.q_ref'].valueReference for c in coords]
    # Before the step the set-point is the FMU's start posture q0 (the
    # start value of every q_ref: inside the limits, off the stops).
    q_start = [float(vc[f'{c}.q_ref'].start) for c in coords]
    n_steps = 1000
    rows, worst = [], 0.0
    for k in range(n_steps):
        t = k * h
        q_ref = list(q_start)
        if t >= 0.01 - 1e-12:
            q_ref[1] = 0.8
        # Controller in Python around the torque-input plant.
        q = plant.getReal(q_vr_p)
        qd = plant.getReal(qd_vr_p)
        plant.setReal(tau_vr, [p * (r - a) - d * b for p, d, r, a, b in zip(kp, kd, q_ref, q, qd)])
        plant.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        # The FMU with the controller inside.
        closed.setReal(ref_vr, q_ref)
        closed.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        qa, qb = plant.getReal(q_vr_p), closed.getReal(q_vr_c)
        worst = max(worst, max(abs(a - b) for a, b in zip(qa, qb)))
        rows.append([t + h] + qa + qb)
    for s in (plant, closed):
        s.terminate()
        s.freeInstance()
    out = os.path.join(os.path.dirname(os.path.abspath(plant_path)), 'cosim_two_fmus.csv')
    with open(out, 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['time'] + [f'plant_{c}.q' for c in coords] + [f'pd_{c}.q' for c in coords])
        w.writerows(rows)
    # j2 is held near q0 (off its stops, below 0.4 rad) before the
    # set-point step, then the (lightly damped) PD loop carries it past
    # 0.8 rad.
    j2 = [r[2] for r in rows]
    before = max(j2[:int(0.01 / h) - 1])
    peak = max(j2)
    ok = worst <= tol and 0.0 < min(j2[:int(0.01 / h) - 1]) and before < 0.4 and peak > 0.8
    print(f'{"PASS" if ok else "FAIL"} two-FMU co-simulation: {n_steps} steps of {h} s, '
          f'max |q_python_pd - q_fmu_pd| = {worst:.3e} (tol {tol:g}), j2 before the step {before:.3g}, '
          f'peak {peak:.4f} rad; wrote {out}')
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
