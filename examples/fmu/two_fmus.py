#!/usr/bin/env python3
"""two_fmus.py FINGER_PD.fmu FINGER_PLANT.fmu [OUT_DIR]

Co-simulation across two FMUs (FMI 2.0, fmpy's low-level API), a
leader-follower (teleoperation) setup with a master loop written here:

  * leader: the finger with its PD controller inside (`dexhand fmu build
    seed_finger --controller pd`), set-point j2.q_ref stepping 0 -> 0.8 rad
    at t = 0.05 s;
  * follower: the torque-input finger (`--controller none`), driven by a
    coupling controller in Python, tau = kp (q_leader - q) + kd (qd_leader - qd),
    computed from both FMUs' outputs at every communication point.

Both FMUs advance by the communication step h = 1 ms (one internal implicit
step each); the exchanged values are held constant over a step, which bounds
the coupling gains: a PD torque held over h is stable for
h < min(2 lambda_min(M) / kd, 2 kd / kp) (hand_dynamics::stable_step), 2 ms for
the finger (rotor armature 1e-5 kg.m2 per joint) with kp = 1 N.m/rad and
kd = 0.01 N.m.s/rad, the gains used here and the leader's (given at build by run.sh). Writes
two_fmus.png (j2 of leader and follower, the leader's set-point) and
two_fmus.csv into OUT_DIR (default: beside the leader FMU), and checks that
the follower tracks: both start at rest at q0 (off the joint stops), the
follower stays within 0.02 rad of the leader before the step (it sags by
the gravity error of the coupling), lags it during the transient, and ends
within 0.02 rad of it with both at rest. Exit status 0 when the
checks pass. (scripts/fmu/cosim_two_fmus.py checks the exact counterpart:
a Python PD around the plant equals the FMU with the PD inside.)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402

H, STOP, T_STEP, Q_STEP = 1e-3, 0.6, 0.05, 0.8
KP, KD = 1.0, 0.01  # follower coupling gains (N.m/rad, N.m.s/rad); kd = 0.002 is underdamped at h = 1 ms


def open_slave(path, name):
    md = read_model_description(path)
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    return slave, {v.name: v.valueReference for v in md.modelVariables}


def main(argv):
    leader_path, follower_path = argv[:2]
    out_dir = argv[2] if len(argv) > 2 else os.path.dirname(os.path.abspath(leader_path))
    leader, vl = open_slave(leader_path, 'leader')
    follower, vf = open_slave(follower_path, 'follower')
    coords = [n[:-6] for n in vl if n.endswith('.q_ref')]
    j2 = coords.index('j2')
    ref = [vl[f'{c}.q_ref'] for c in coords]
    ql, qdl = [vl[f'{c}.q'] for c in coords], [vl[f'{c}.qd'] for c in coords]
    qf, qdf = [vf[f'{c}.q'] for c in coords], [vf[f'{c}.qd'] for c in coords]
    tau = [vf[f'{c}.tau'] for c in coords]
    # Before the step the set-point is the FMUs' start posture q0 (the start
    # value of every q_ref: inside the limits, off the stops).
    q_start = [float(v.start) for v in read_model_description(leader_path).modelVariables
               if v.name.endswith('.q_ref')]

    rows = []
    n_steps = round(STOP / H)
    for k in range(n_steps):
        t = k * H
        set_point = list(q_start)
        if t >= T_STEP - 1e-12:
            set_point[j2] = Q_STEP
        leader.setReal(ref, set_point)
        a, ad = leader.getReal(ql), leader.getReal(qdl)
        b, bd = follower.getReal(qf), follower.getReal(qdf)
        follower.setReal(tau, [KP * (x - y) + KD * (xd - yd) for x, y, xd, yd in zip(a, b, ad, bd)])
        rows.append([t, set_point[j2], a[j2], b[j2]])
        leader.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        follower.doStep(currentCommunicationPoint=t, communicationStepSize=H)
    a, b = leader.getReal(ql), follower.getReal(qf)
    ad, bd = leader.getReal(qdl), follower.getReal(qdf)
    rows.append([STOP, Q_STEP, a[j2], b[j2]])
    for s in (leader, follower):
        s.terminate()
        s.freeInstance()

    with open(os.path.join(out_dir, 'two_fmus.csv'), 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['time', 'j2.q_ref', 'leader j2.q', 'follower j2.q'])
        w.writerows(rows)
    t = [r[0] for r in rows]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, [r[2] for r in rows], label='leader j2.q (PD inside the FMU)')
    ax.plot(t, [r[3] for r in rows], '--', label='follower j2.q (plant FMU + Python coupling)')
    ax.step(t, [r[1] for r in rows], 'k:', where='post', label='leader j2.q_ref')
    ax.set_xlabel('time (s)')
    ax.set_ylabel('q (rad)')
    ax.set_title(f'two seed_finger FMUs co-simulated by fmpy, h = {H * 1e3:g} ms')
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    png = os.path.join(out_dir, 'two_fmus.png')
    fig.savefig(png, dpi=120)

    lag = max(abs(r[2] - r[3]) for r in rows)
    final = max(abs(x - y) for x, y in zip(a, b))
    at_rest = max(abs(v) for v in ad + bd)
    start = max(abs(r[2] - r[3]) for r in rows if r[0] < T_STEP)
    ok = start < 0.02 and final < 0.02 and at_rest < 1e-3 and lag > final
    print(f'{"PASS" if ok else "FAIL"} leader-follower co-simulation of two FMUs: {n_steps} steps of '
          f'{H} s; before the step |q_l - q_f| = {start:.1e}, largest lag {lag:.3f} rad, '
          f'final max |q_l - q_f| = {final:.2e} rad, final max |qd| = {at_rest:.1e} rad/s; wrote {png}')
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
