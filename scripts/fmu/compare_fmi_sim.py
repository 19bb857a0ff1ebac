#!/usr/bin/env python3
"""compare_fmi_sim.py FMU FMI_SIM.csv INPUT.csv STOP H [NAME=VALUE ...]

Simulates FMU with fmpy on the same constant inputs (INPUT.csv: a header
`time,<input names>` and rows; the first row's values are used throughout),
start values NAME=VALUE, communication step H up to STOP, and compares
every column of fmi-sim's output CSV with fmpy's result at the same times.
PASS when every column agrees to 1e-12 relative to its largest magnitude
(at least 1): both importers make the same doStep calls, up to the last bit
of the communication points (fmi-sim accumulates t += h, fmpy does not), so
only rounding separates them.
"""
import csv
import sys

import numpy as np
from fmpy import simulate_fmu


def main(argv):
    fmu, sim_csv, input_csv, stop, h = argv[:5]
    stop, h = float(stop), float(h)
    start = {k: float(v) for k, v in (a.split('=', 1) for a in argv[5:])}
    with open(input_csv) as f:
        rows = list(csv.reader(f))
    names, values = rows[0][1:], [float(v) for v in rows[1][1:]]
    signal = np.array([(0.0, *values), (stop, *values)],
                      dtype=[('time', np.float64)] + [(n, np.float64) for n in names])
    with open(sim_csv) as f:
        reader = csv.reader(f)
        header = next(reader)
        data = np.array([[float(x) for x in r] for r in reader])
    ref = simulate_fmu(fmu, stop_time=stop, output_interval=h, input=signal,
                       start_values=start, output=header[1:])
    if len(ref) != len(data) or np.abs(ref['time'] - data[:, 0]).max() > 1e-12:
        print(f'FAIL {fmu}: {len(data)} fmi-sim rows vs {len(ref)} fmpy rows (or other times)')
        return 1
    worst = max(np.abs(ref[n] - data[:, k + 1]).max() / max(1.0, np.abs(ref[n]).max())
                for k, n in enumerate(header[1:]))
    moved = max(np.abs(data[:, k + 1] - data[0, k + 1]).max() for k, n in enumerate(header[1:])
                if n.endswith('.q'))
    ok = worst <= 1e-12 and moved > 1e-3
    print(f'{"PASS" if ok else "FAIL"} {fmu.split("/")[-1]}: {len(data)} rows x {len(header) - 1} '
          f'outputs, max |fmi-sim - fmpy| / max(1, max |value|) = {worst:.1e}, largest q excursion {moved:.3f} rad')
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
