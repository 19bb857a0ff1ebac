#!/usr/bin/env python3
"""The project's FMU checker: is a co-simulation / model-exchange .fmu well formed and does it run?

usage: check_fmu.py FMU [--stop-time T] [--step H]

Four checks, each printed as `NAME: PASS|FAIL detail`, then one last line
`SUMMARY: PASS` or `SUMMARY: FAIL (names of the failed checks)`; exit 0 only
when all pass (2 on bad usage).

  archive   a zip with modelDescription.xml at its root, no absolute, `..` or
            backslash entry names, and the binary <modelIdentifier>.so (of
            <CoSimulation>, else <ModelExchange>) of this
            platform where the FMI version puts it (FMI 2.0: binaries/linux64,
            FMI 3.0: binaries/x86_64-linux), an x86-64 ELF shared object
  schema    fmpy.validation.validate_fmu: modelDescription.xml against the
            standard's XSD and fmpy's rules (value references, units, ...)
  symbols   the binary exports every function the FMI headers fmpy ships
            declare for its interfaces (FMI 2.0: the common group of
            fmi2Functions.h and the co-simulation and/or model-exchange
            groups; FMI 3.0: all of fmi3Functions.h), read
            with ctypes in a child process (a library whose loading crashes
            fails the check, not the checker)
  simulate  fmpy.simulate_fmu from 0 to T at communication step H (defaults:
            the default experiment's stop time, else 1 s; 1e-3 s), in a child
            process, once per interface offered (model exchange with CVode,
            output every H): the run reaches T and every recorded value is
            finite

Needs fmpy (scripts/fmu/venv.sh installs the pinned version).
"""

import argparse
import math
import os
import re
import subprocess
import sys
import tempfile
import zipfile

PLATFORM_DIR = {"2": "binaries/linux64", "3": "binaries/x86_64-linux"}
# fmi2Functions.h opens each group of function names with one of these.
FMI2_GROUP = re.compile(r"Functions for FMI2 for (Model Exchange|Co-Simulation)")
DEFINE = re.compile(r"#define\s+(fmi[23]\w+)\s+fmi[23]FullName\(")


def required_functions(version, groups):
    """The exported names the standard's header requires of an FMU whose
    interfaces are `groups` ("Co-Simulation", "Model Exchange")."""
    import fmpy

    header = os.path.join(os.path.dirname(fmpy.__file__), "c-code", f"fmi{version}Functions.h")
    with open(header, encoding="utf-8") as f:
        text = f.read()
    if version == "3":
        return sorted(set(DEFINE.findall(text)))
    # The names are #defined once, group by group, before the prototypes.
    names, group = [], "common"
    for line in text.splitlines():
        heading = FMI2_GROUP.search(line)
        if heading:
            group = heading.group(1)
            continue
        match = DEFINE.search(line)
        if match and group in ("common", *groups) and match.group(1) not in names:
            names.append(match.group(1))
    return names


def check_archive(path):
    """(ok, detail, FMI version or None, model identifier or None, binary entry or None)."""
    if not zipfile.is_zipfile(path):
        return False, f"{path} is not a zip archive", None, None, None
    with zipfile.ZipFile(path) as archive:
        names = archive.namelist()
        bad = [n for n in names if "\\" in n or n.startswith("/") or ".." in n.split("/")]
        if bad:
            return False, f"entry names not relative POSIX paths: {bad}", None, None, None
        if "modelDescription.xml" not in names:
            return False, "no modelDescription.xml at the archive root", None, None, None
        xml = archive.read("modelDescription.xml").decode("utf-8", errors="replace")
        version = re.search(r'fmiVersion="([23])\.', xml)
        identifier = (re.search(r'<CoSimulation[^>]*\smodelIdentifier="([^"]+)"', xml)
                      or re.search(r'<ModelExchange[^>]*\smodelIdentifier="([^"]+)"', xml))
        if not version:
            return False, "modelDescription.xml has no fmiVersion 2.x or 3.x", None, None, None
        if not identifier:
            return (False, "modelDescription.xml declares no <CoSimulation> or <ModelExchange> "
                    "modelIdentifier", None, None, None)
        version, identifier = version.group(1), identifier.group(1)
        binary = f"{PLATFORM_DIR[version]}/{identifier}.so"
        if binary not in names:
            return False, f"FMI {version}.0 archive without {binary}", version, identifier, None
        head = archive.read(binary)[:20]
    # ELF magic, 64-bit, little-endian, e_type ET_DYN (3), e_machine x86-64 (62).
    if head[:4] != b"\x7fELF" or head[4] != 2 or head[5] != 1:
        return False, f"{binary} is not a 64-bit little-endian ELF file", version, identifier, None
    if int.from_bytes(head[16:18], "little") != 3 or int.from_bytes(head[18:20], "little") != 62:
        return False, f"{binary} is not an x86-64 shared object", version, identifier, None
    return True, f"FMI {version}.0, {binary}, {len(names)} entries", version, identifier, binary


def check_schema(path):
    from fmpy.validation import validate_fmu

    problems = validate_fmu(path)
    if problems:
        return False, "; ".join(str(p) for p in problems)
    return True, "modelDescription.xml valid"


SYMBOLS_CHILD = """
import ctypes, sys
library = ctypes.CDLL(sys.argv[1])
print(" ".join(n for n in sys.argv[2:] if not hasattr(library, n)))
"""


def interfaces(path):
    """The interfaces the FMU's modelDescription.xml declares ("CoSimulation",
    "ModelExchange"), read as plain XML so that a description the schema
    refuses still names them; none when it is not XML at all."""
    import xml.etree.ElementTree as ElementTree

    try:
        with zipfile.ZipFile(path) as archive:
            root = ElementTree.fromstring(archive.read("modelDescription.xml"))
    except (KeyError, zipfile.BadZipFile, ElementTree.ParseError):
        return []
    return [name for name in ("CoSimulation", "ModelExchange") if root.find(name) is not None]


GROUPS = {"CoSimulation": "Co-Simulation", "ModelExchange": "Model Exchange"}


def check_symbols(path, version, binary, offered):
    names = required_functions(version, [GROUPS[i] for i in offered])
    with tempfile.TemporaryDirectory() as scratch:
        with zipfile.ZipFile(path) as archive:
            library = archive.extract(binary, scratch)
        child = subprocess.run([sys.executable, "-c", SYMBOLS_CHILD, library, *names],
                               capture_output=True, text=True, timeout=120)
    if child.returncode != 0:
        return False, f"loading {binary} failed (exit {child.returncode}): {child.stderr.strip()}"
    missing = child.stdout.split()
    if missing:
        return False, f"{len(missing)} of {len(names)} functions not exported: {' '.join(missing)}"
    return True, f"all {len(names)} FMI {version}.0 {' + '.join(offered)} functions exported"


SIMULATE_CHILD = """
import math, sys
import fmpy
path, stop, step, kind = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
if kind == "CoSimulation":
    result = fmpy.simulate_fmu(path, fmi_type=kind, stop_time=stop, step_size=step,
                               output_interval=step, validate=False)
else:
    result = fmpy.simulate_fmu(path, fmi_type=kind, solver="CVode", stop_time=stop,
                               output_interval=step, validate=False)
names = [n for n in result.dtype.names if n != "time"]
bad = [n for n in names if not all(math.isfinite(float(x)) for x in result[n])]
print(len(result), float(result["time"][-1]), len(names), " ".join(bad))
"""


def check_simulation(path, stop, step, kind):
    child = subprocess.run([sys.executable, "-c", SIMULATE_CHILD, path, repr(stop), repr(step), kind],
                           capture_output=True, text=True, timeout=1800)
    if child.returncode != 0:
        tail = (child.stderr.strip().splitlines() or ["(no message)"])[-1]
        return False, f"fmpy's simulation failed (exit {child.returncode}): {tail}"
    fields = child.stdout.split()
    rows, last, count, bad = int(fields[0]), float(fields[1]), int(fields[2]), fields[3:]
    if last < stop - 0.5 * step:
        return False, f"the run stopped at t = {last} s before the stop time {stop} s"
    if bad:
        return False, f"values not finite in {len(bad)} of {count} outputs: {' '.join(bad)}"
    if count == 0:
        return False, "the FMU records no outputs"
    return True, f"{kind}: {rows} rows to t = {last:g} s, {count} outputs, all finite"


def default_stop_time(path):
    import fmpy

    try:
        experiment = fmpy.read_model_description(path, validate=False).defaultExperiment
    except Exception:  # an unreadable description fails the schema check already
        return 1.0
    if experiment is not None and experiment.stopTime is not None:
        return float(experiment.stopTime)
    return 1.0


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("fmu")
    parser.add_argument("--stop-time", type=float)
    parser.add_argument("--step", type=float, default=1e-3)
    args = parser.parse_args(argv)
    if not os.path.isfile(args.fmu):
        parser.error(f"{args.fmu} is not a file")
    if not (args.step > 0 and math.isfinite(args.step)):
        parser.error(f"--step {args.step} must be a finite positive number")

    results = []

    def report(name, ok, detail):
        results.append((name, ok))
        print(f"{name}: {'PASS' if ok else 'FAIL'} {detail}", flush=True)

    ok, detail, version, _identifier, binary = check_archive(args.fmu)
    report("archive", ok, detail)
    report("schema", *check_schema(args.fmu))
    if binary is not None:
        offered = interfaces(args.fmu)
        if not offered:
            report("symbols", False, "modelDescription.xml declares no interface (see schema)")
            report("simulate", False, "no interface to run (see schema)")
        else:
            report("symbols", *check_symbols(args.fmu, version, binary, offered))
            stop = args.stop_time if args.stop_time is not None else default_stop_time(args.fmu)
            for kind in offered:
                report("simulate", *check_simulation(args.fmu, stop, args.step, kind))
    else:
        report("symbols", False, "no binary to read (see archive)")
        report("simulate", False, "no binary to run (see archive)")
    failed = [name for name, ok in results if not ok]
    print("SUMMARY: PASS" if not failed else f"SUMMARY: FAIL ({', '.join(failed)})")
    return 0 if not failed else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
