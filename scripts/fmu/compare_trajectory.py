#!/usr/bin/env python3
"""compare_trajectory.py FMU REFERENCE.csv INPUTS.json STOP STEP [TOL]

Simulates FMU with fmpy (co-simulation, communication step STEP, constant
inputs from INPUTS.json as start values) and compares q and qd of every
communication point with the Rust Simulator trajectory REFERENCE.csv
(written by dexhand-fmu-reference, one row per internal step). Prints the
largest difference; exit 0 when it is <= TOL (default 1e-9), else 1.
"""
import csv
import json
import sys

import fmpy


def main(argv):
    fmu, ref_path, inputs_path, stop, step = argv[:5]
    tol = float(argv[5]) if len(argv) > 5 else 1e-9
    stop, step = float(stop), float(step)
    inputs = json.load(open(inputs_path))
    with open(ref_path) as f:
        rows = list(csv.DictReader(f))
    ref_time = [float(r['time']) for r in rows]
    coords = [k[2:] for k in rows[0] if k.startswith('q_')]
    outputs = [f'{c}.{s}' for c in coords for s in ('q', 'qd')]
    res = fmpy.simulate_fmu(fmu, fmi_type='CoSimulation', stop_time=stop, step_size=step,
                            output_interval=step, start_values=inputs, output=outputs, validate=False)
    worst, where, compared = 0.0, None, 0
    j = 0
    for row in res:
        t = float(row['time'])
        while j < len(ref_time) and ref_time[j] < t - 1e-9:
            j += 1
        if j >= len(ref_time) or abs(ref_time[j] - t) > 1e-9:
            print(f'FAIL no reference sample at t={t}')
            return 1
        for c in coords:
            for fmu_name, ref_name in ((f'{c}.q', f'q_{c}'), (f'{c}.qd', f'qd_{c}')):
                d = abs(float(row[fmu_name]) - float(rows[j][ref_name]))
                if d > worst:
                    worst, where = d, (t, fmu_name)
        compared += 1
    status = 'PASS' if worst <= tol and compared > 1 else 'FAIL'
    print(f'{status} {fmu}: {compared} communication points x {len(outputs)} values, '
          f'max |fmpy - Rust Simulator| = {worst:.3e} (tol {tol:g})' + (f' at {where}' if where else ''))
    return 0 if status == 'PASS' else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
