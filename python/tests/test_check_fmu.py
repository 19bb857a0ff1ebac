"""scripts/fmu/check_fmu.py, the project's FMU checker: a dexhand FMU passes
all four checks, and each kind of defect fails the check that owns it (and
the summary), named."""

import _ctypes
import pathlib
import subprocess
import sys
import zipfile

import pytest

import dexhand

from conftest import REPO

pytest.importorskip("fmpy")

CHECKER = REPO / "scripts" / "fmu" / "check_fmu.py"
BINARY = "binaries/linux64/hand_fmu.so"


def check(fmu: pathlib.Path) -> tuple[int, dict[str, str], str]:
    run = subprocess.run([sys.executable, str(CHECKER), str(fmu), "--stop-time", "0.05"],
                         capture_output=True, text=True, timeout=600)
    lines = run.stdout.strip().splitlines()
    verdicts = {line.split(":")[0]: line.split()[1] for line in lines[:-1]}
    return run.returncode, verdicts, lines[-1]


def rewritten(source: pathlib.Path, out: pathlib.Path, change) -> pathlib.Path:
    """A copy of `source` with each entry passed through change(name, bytes)
    (None drops it)."""
    with zipfile.ZipFile(source) as original, zipfile.ZipFile(out, "w") as copy:
        for name in original.namelist():
            data = change(name, original.read(name))
            if data is not None:
                copy.writestr(name, data)
    return out


@pytest.fixture(scope="module")
def good(tmp_path_factory) -> pathlib.Path:
    fmu = tmp_path_factory.mktemp("checker") / "seed_finger.fmu"
    dexhand.fmu.build(dexhand.builtin("seed_finger"), fmu, controller="pd")
    return fmu


def test_a_dexhand_fmu_passes_every_check(good):
    code, verdicts, summary = check(good)
    assert code == 0 and summary == "SUMMARY: PASS", verdicts
    assert verdicts == {n: "PASS" for n in ("archive", "schema", "symbols", "simulate")}


def test_an_fmu_without_its_binary_fails_the_archive_check(good, tmp_path):
    fmu = rewritten(good, tmp_path / "no_binary.fmu",
                    lambda name, data: None if name == BINARY else data)
    code, verdicts, summary = check(fmu)
    assert code == 1 and verdicts["archive"] == "FAIL" and "archive" in summary


def test_an_invalid_model_description_fails_the_schema_check(good, tmp_path):
    def change(name, data):
        if name == "modelDescription.xml":
            return data.replace(b'causality="output"', b'causality="sideways"', 1)
        return data

    code, verdicts, summary = check(rewritten(good, tmp_path / "bad_xml.fmu", change))
    assert code == 1 and verdicts["schema"] == "FAIL" and verdicts["archive"] == "PASS", summary


def test_a_library_without_the_fmi_functions_fails_the_symbols_and_run_checks(good, tmp_path):
    # Python's own _ctypes extension: an x86-64 shared object, no fmi2*.
    other = pathlib.Path(_ctypes.__file__).read_bytes()
    fmu = rewritten(good, tmp_path / "foreign.fmu",
                    lambda name, data: other if name == BINARY else data)
    code, verdicts, summary = check(fmu)
    assert code == 1 and verdicts["archive"] == "PASS", summary
    assert verdicts["symbols"] == "FAIL" and verdicts["simulate"] == "FAIL", summary
