#!/usr/bin/env python3
"""A set-point at 40 % of every joint range, reached by an FMU's default gains.

usage: setpoint_hands.py TOLERANCE [--gravity-off] FMU...

For each FMU (controller pd or computed-torque): every `c.q_ref` is set to
lower + 0.4 (upper - lower) of its coordinate (the limits read from the
FMU's resources/model.json; a coordinate without a finite range gets its
start posture + 0.5 rad), with --gravity-off also `gravity_z` = 0;
fmpy.simulate_fmu runs 1 s at 1 ms communication steps and the worst
|q(1 s) - q_ref| over the coordinates is printed, one line per FMU:
`NAME: PASS|FAIL worst E rad at COORDINATE (tolerance T)`. Exit 0 only when
every FMU is within TOLERANCE (a tolerance of `inf` only reports).
"""

import json
import math
import sys
import zipfile

import fmpy


def setpoints(path):
    """{c.q_ref: value} from the model packaged in the FMU."""
    with zipfile.ZipFile(path) as z:
        package = json.loads(z.read("resources/model.json"))
    md = fmpy.read_model_description(path, validate=False)
    starts = {v.name: float(v.start) for v in md.modelVariables if v.start is not None}
    refs = {}
    for c in package["model"]["coordinates"]:
        lower, upper = c["limits"]["lower"], c["limits"]["upper"]
        name = f"{c['name']}.q_ref"
        if lower is None or upper is None or not (math.isfinite(lower) and math.isfinite(upper)):
            refs[name] = starts[name] + 0.5
        else:
            refs[name] = lower + 0.4 * (upper - lower)
    return refs


def worst_error(path, gravity_off):
    refs = setpoints(path)
    start = dict(refs)
    if gravity_off:
        start["gravity_z"] = 0.0
    outputs = [name[: -len(".q_ref")] + ".q" for name in refs]
    result = fmpy.simulate_fmu(path, fmi_type="CoSimulation", stop_time=1.0, step_size=1e-3,
                               output_interval=1e-3, start_values=start, output=outputs,
                               validate=False)
    errors = {name: abs(float(result[name][-1]) - refs[name[:-2] + ".q_ref"]) for name in outputs}
    worst = max(errors, key=lambda n: errors[n] if math.isfinite(errors[n]) else math.inf)
    return errors[worst], worst[:-2]


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    tolerance = float(argv[1])
    rest = argv[2:]
    gravity_off = "--gravity-off" in rest
    fmus = [a for a in rest if a != "--gravity-off"]
    failed = False
    for path in fmus:
        error, coordinate = worst_error(path, gravity_off)
        ok = math.isfinite(error) and error <= tolerance
        failed |= not ok
        name = path.rsplit("/", 1)[-1]
        print(f"{name}: {'PASS' if ok else 'FAIL'} worst {error:.3e} rad at {coordinate} "
              f"(tolerance {tolerance:g})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
