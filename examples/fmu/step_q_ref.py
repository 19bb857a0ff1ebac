#!/usr/bin/env python3
"""step_q_ref.py FINGER_PD.fmu [OUT_DIR]

fmpy simulates the PD-controlled finger FMU (`dexhand fmu build seed_finger
--controller pd`, FMI 2.0 or 3.0) for a step of the set-point j2.q_ref from
the start posture q0 (the start value of every q_ref, inside the limits and
off the stops) to 0.8 rad at t = 0.1 s (the other set-points stay at q0),
twice: with the
FMU's gravity and with gravity_z = 0, at the FMU's default gains (run.sh
builds it with kp = 1 N.m/rad, kd = 0.01 N.m.s/rad; both are tunable
parameters). Every other input
(fingertip forces and force set-points) is given as 0.

Writes step_q_ref.png (q(t) of every coordinate, both runs) and
step_q_ref.csv into OUT_DIR (default: beside the FMU), and checks:
  * before the step j2 stays at q0 without gravity (1e-9 rad) and within
    the PD's gravity error (0.05 rad) with gravity;
  * both responses settle: over the last 0.2 s every coordinate moves less
    than 1e-4 rad;
  * without gravity the PD loop has no steady-state error: |q_j2 - 0.8| and
    every other |q - q0| end below 1e-3 rad;
  * with gravity j2 ends within 0.05 rad of 0.8 (error = gravity torque / kp).
Exit status 0 when every check passes.
"""
import os
import sys

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import read_model_description, simulate_fmu  # noqa: E402

T_STEP, Q_STEP, STOP = 0.1, 0.8, 0.6
TAIL = 0.2  # the window (s) at the end that must be still


def simulate(fmu, inputs, start_values, gravity):
    # Every input is given: j2.q_ref steps, the others stay at their start values.
    signal = np.zeros(4, dtype=[('time', np.float64)] + [(name, np.float64) for name in inputs])
    signal['time'] = [0.0, T_STEP, T_STEP, STOP]
    for name in inputs:
        signal[name] = start_values[name]
    q0 = start_values['j2.q_ref']
    signal['j2.q_ref'] = [q0, q0, Q_STEP, Q_STEP]
    coords = [name[:-6] for name in inputs if name.endswith('.q_ref')]
    start = {}
    if not gravity:
        start['gravity_z'] = 0.0
    return simulate_fmu(fmu, stop_time=STOP, output_interval=5e-4, input=signal,
                        start_values=start, output=[f'{c}.q' for c in coords])


def main(argv):
    fmu = argv[0]
    out_dir = argv[1] if len(argv) > 1 else os.path.dirname(os.path.abspath(fmu))
    md = read_model_description(fmu)
    coords = [v.name[:-6] for v in md.modelVariables if v.name.endswith('.q_ref')]
    inputs = [v.name for v in md.modelVariables if v.causality == 'input']
    start_values = {v.name: float(v.start) for v in md.modelVariables if v.causality == 'input'}
    q0 = {c: start_values[f'{c}.q_ref'] for c in coords}
    runs = {'gravity': simulate(fmu, inputs, start_values, True),
            'no gravity': simulate(fmu, inputs, start_values, False)}

    failures = []
    for label, r in runs.items():
        t = r['time']
        j2 = r['j2.q']
        allowed = 0.05 if label == 'gravity' else 1e-9
        if np.abs(j2[t < T_STEP - 1e-9] - q0['j2']).max() > allowed:
            failures.append(f'{label}: j2 left q0 by more than {allowed} rad before the step')
        tail = t >= STOP - TAIL
        for c in coords:
            spread = np.ptp(r[f'{c}.q'][tail])
            if spread > 1e-4:
                failures.append(f'{label}: {c} still moves {spread:.2e} rad in the last {TAIL} s')
        peak = j2.max()
        print(f'{label:>10}: j2 peak {peak:.4f} rad ({100 * (peak / Q_STEP - 1):.1f} % overshoot), '
              f'final {j2[-1]:.6f} rad, others final '
              + ', '.join(f'{c} {r[c + ".q"][-1]:.2e}' for c in coords if c != 'j2'))
    free = runs['no gravity']
    if abs(free['j2.q'][-1] - Q_STEP) > 1e-3 or any(
            abs(free[f'{c}.q'][-1] - q0[c]) > 1e-3 for c in coords if c != 'j2'):
        failures.append('no gravity: the PD loop did not settle on the set-point')
    if abs(runs['gravity']['j2.q'][-1] - Q_STEP) > 0.05:
        failures.append('gravity: j2 ended more than 0.05 rad from its set-point')

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for label, style in (('gravity', '-'), ('no gravity', '--')):
        r = runs[label]
        for c in coords:
            ax.plot(r['time'], r[f'{c}.q'], style, label=f'{c}.q ({label})')
    ax.step([0, T_STEP, STOP], [q0['j2'], Q_STEP, Q_STEP], 'k:', where='post', label='j2.q_ref')
    ax.set_xlabel('time (s)')
    ax.set_ylabel('q (rad)')
    ax.set_title(f'{md.modelName} FMU (FMI {md.fmiVersion}, fmpy): step of j2.q_ref at the default gains')
    ax.legend(fontsize=7, ncol=2)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    png = os.path.join(out_dir, 'step_q_ref.png')
    fig.savefig(png, dpi=120)
    csv = os.path.join(out_dir, 'step_q_ref.csv')
    header = ['time'] + [f'{c}.q {label}' for label in runs for c in coords]
    columns = [runs['gravity']['time']] + [runs[label][f'{c}.q'] for label in runs for c in coords]
    np.savetxt(csv, np.column_stack(columns), delimiter=',', header=','.join(header), comments='')
    for f in failures:
        print('FAIL', f)
    print(f'{"PASS" if not failures else "FAIL"} step of j2.q_ref: wrote {png} and {csv}')
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
