"""dexhand.fmu.build: the FMU written from Python is the CLI's (`dexhand fmu
build`, same options) byte for byte, passes the project's FMU checker
(scripts/fmu/check_fmu.py), and
simulated in fmpy it follows dexhand.simulate with the same PD gains."""

import os
import pathlib
import subprocess
import sys
import warnings
import zipfile

import numpy as np
import pytest

import dexhand

from conftest import REPO, urdf_path
from test_against_cli import cli

fmpy = pytest.importorskip("fmpy")


def library() -> pathlib.Path:
    """The shared library the CLI packages: hand-fmu's search from the CLI
    binary (`deps/libhand_fmu.so` beside it), or $DEXHAND_FMU_LIBRARY."""
    if os.environ.get("DEXHAND_FMU_LIBRARY"):
        return pathlib.Path(os.environ["DEXHAND_FMU_LIBRARY"])
    path = cli().parent / "deps" / "libhand_fmu.so"
    if not path.is_file():
        pytest.fail(f"no {path}: cargo build --release -p hand-cli")
    return path


def cli_build(spec: str, out: pathlib.Path, *options: str) -> None:
    subprocess.run(
        [str(cli()), "fmu", "build", spec, *options, "-o", str(out)],
        check=True, capture_output=True,
        env={**os.environ, "DEXHAND_FMU_LIBRARY": str(library())},
    )


# (model spec, Python options, the CLI's options)
CASES = [
    ("seed_finger", {}, []),
    ("seed_hand", {"fmi_version": 3, "controller": "pd", "kp": 2.0, "kd": 0.05},
     ["--fmi", "3", "--controller", "pd", "--kp", "2", "--kd", "0.05"]),
    ("seed_hand", {"controller": "computed_torque", "integrator": "rk4", "stop_time": 0.5},
     ["--controller", "computed-torque", "--integrator", "rk4", "--stop-time", "0.5"]),
    # 5 ms is above the semi-implicit Euler's stable step: both split it.
    ("seed_finger", {"controller": "pd", "integrator": "euler", "step": 5e-3},
     ["--controller", "pd", "--integrator", "euler", "--step", "5e-3"]),
    ("allegro", {"fmi_version": 3, "controller": "pd"}, ["--fmi", "3", "--controller", "pd"]),
    ("seed_hand", {"controller": "pd", "interface": "model_exchange"},
     ["--controller", "pd", "--interface", "model-exchange"]),
    # Both interfaces: the co-simulation half's explicit step is still split.
    ("seed_finger", {"fmi_version": 3, "controller": "pd", "integrator": "euler", "step": 5e-3,
                     "interface": "both"},
     ["--fmi", "3", "--controller", "pd", "--integrator", "euler", "--step", "5e-3",
      "--interface", "both"]),
]


def load(spec: str) -> dexhand.Model:
    return dexhand.Model.from_urdf(str(urdf_path(spec))) if spec == "allegro" else dexhand.builtin(spec)


@pytest.mark.parametrize("spec, options, cli_options", CASES)
def test_the_python_fmu_is_the_clis_byte_for_byte(spec, options, cli_options, tmp_path):
    ours, theirs = tmp_path / "python.fmu", tmp_path / "cli.fmu"
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        info = dexhand.fmu.build(load(spec), ours, library=library(), **options)
    cli_build(str(urdf_path(spec)) if spec == "allegro" else spec, theirs, *cli_options)
    assert ours.read_bytes() == theirs.read_bytes()
    with zipfile.ZipFile(ours) as archive:
        description = archive.read("modelDescription.xml").decode()
    assert info["guid"] in description
    assert info["path"] == ours


def test_an_explicit_step_above_the_stable_step_is_split_with_a_warning(tmp_path):
    with pytest.warns(UserWarning, match="above the stable step"):
        # Stiff gains (the model's own are soft enough for 5 ms).
        info = dexhand.fmu.build(dexhand.builtin("seed_finger"), tmp_path / "x.fmu",
                                 controller="pd", integrator="euler", step=5e-3,
                                 kp=1.0, kd=0.01, library=library())
    assert info["substeps"] >= 2
    assert info["step"] == pytest.approx(5e-3 / info["substeps"], rel=1e-15)


@pytest.mark.parametrize("fmi_version", [2, 3])
def test_the_fmu_passes_the_fmu_checker(fmi_version, tmp_path, monkeypatch):
    """With the default library (no library=, no $DEXHAND_FMU_LIBRARY): the
    libhand_fmu.so cargo built with the package, as after a plain `pip
    install ./python`."""
    monkeypatch.delenv("DEXHAND_FMU_LIBRARY", raising=False)
    fmu = tmp_path / f"seed_hand_pd_fmi{fmi_version}.fmu"
    info = dexhand.fmu.build(dexhand.builtin("seed_hand"), fmu, fmi_version=fmi_version,
                             controller="pd")
    assert pathlib.Path(info["library"]).name == "libhand_fmu.so"
    with zipfile.ZipFile(fmu) as archive:
        platform = "linux64" if fmi_version == 2 else "x86_64-linux"
        binary = archive.read(f"binaries/{platform}/hand_fmu.so")
    assert binary[:4] == b"\x7fELF" and len(binary) > 100_000
    checker = REPO / "scripts" / "fmu" / "check_fmu.py"
    result = subprocess.run([sys.executable, str(checker), str(fmu), "--stop-time", "0.2",
                             "--step", "1e-3"], capture_output=True, text=True)
    last = result.stdout.strip().splitlines()[-1]
    assert result.returncode == 0 and last.startswith("SUMMARY: PASS"), result.stdout + result.stderr


@pytest.mark.parametrize("integrator, step", [("implicit", 1e-3), ("rk4", 1e-4)])
def test_fmpy_follows_dexhand_simulate_with_the_same_pd(integrator, step, tmp_path, monkeypatch):
    """The same Rust integrator and PD law behind both (plumbing): the FMU's
    PD inside, its start posture and a constant q_ref equal simulate's q0,
    target and gains; the FMU runs ⌈h / step⌉ sub-steps per communication
    step h = 1 ms, simulate one sample per step. Agreement to 1e-12 rad
    (1.7e-16 measured: round-off of the same operations in another order;
    a wrong gain, unit, sign or sub-step count is off by ≥ 1e-4 on this
    0.3 rad step). The FMU packages the default library."""
    monkeypatch.delenv("DEXHAND_FMU_LIBRARY", raising=False)
    model = dexhand.builtin("seed_finger")
    kp, kd = 0.5, 2e-2
    fmu = tmp_path / "finger.fmu"
    dexhand.fmu.build(model, fmu, controller="pd", integrator=integrator, step=step,
                      kp=kp, kd=kd)
    description = fmpy.read_model_description(str(fmu))
    start = {v.name: float(v.start) for v in description.modelVariables if v.start is not None}
    names = model.coordinate_names
    q0 = np.array([start[f"{n}.q0"] for n in names])
    target = np.minimum(q0 + 0.3, model.upper_limits - 1e-3)
    inputs = {f"{n}.q_ref": float(t) for n, t in zip(names, target)}
    duration = 0.2
    result = fmpy.simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=duration,
                               step_size=1e-3, output_interval=1e-3, start_values=inputs,
                               output=[f"{n}.q" for n in names], validate=False)
    fmu_q = np.stack([result[f"{n}.q"] for n in names], axis=1)
    sim = dexhand.simulate(model, duration, dt=step, q0=q0, target=target, controller="pd",
                           kp=kp, kd=kd, integrator=integrator)
    every = round(1e-3 / step)
    sim_q = sim["q"][::every]
    assert fmu_q.shape == sim_q.shape
    assert np.max(np.abs(target - sim_q[-1])) < 0.5 * np.max(np.abs(target - q0))  # it moves
    np.testing.assert_allclose(fmu_q, sim_q, rtol=0, atol=1e-12)


@pytest.mark.parametrize("fmi_version", [2, 3])
def test_a_model_exchange_fmu_runs_in_fmpy_and_follows_the_co_simulation_fmu(fmi_version, tmp_path):
    """Independent integrators: fmpy's CVode over the model-exchange FMU's
    derivatives against the co-simulation FMU's own RK4 at 10 µs, the same
    PD move of 0.3 rad from the start posture over 0.2 s. They agree to
    1e-4 rad (3.6e-5 measured; 2.5e-3 with k_p 2 % off in one of them);
    a wrong sign, gain or mass in the derivatives is off by far more. The
    model-exchange description declares no co-simulation."""
    model = dexhand.builtin("seed_finger")
    me, cs = tmp_path / "me.fmu", tmp_path / "cs.fmu"
    gains = dict(controller="pd", kp=0.5, kd=2e-2, library=library())
    info = dexhand.fmu.build(model, me, fmi_version=fmi_version, interface="model_exchange",
                             **gains)
    assert info["interface"] == "model_exchange" and info["substeps"] == 1
    dexhand.fmu.build(model, cs, fmi_version=fmi_version, integrator="rk4", step=1e-5, **gains)
    description = fmpy.read_model_description(str(me))
    assert description.modelExchange is not None and description.coSimulation is None
    assert description.numberOfContinuousStates == 2 * model.nq
    start = {v.name: float(v.start) for v in description.modelVariables if v.start is not None}
    names = model.coordinate_names
    q0 = np.array([start[f"{n}.q0"] for n in names])
    target = np.minimum(q0 + 0.3, model.upper_limits - 1e-3)
    inputs = {f"{n}.q_ref": float(t) for n, t in zip(names, target)}
    outputs = [f"{n}.q" for n in names]
    common = dict(stop_time=0.2, output_interval=1e-3, start_values=inputs, output=outputs,
                  validate=False)
    ours = fmpy.simulate_fmu(str(me), fmi_type="ModelExchange", solver="CVode",
                             relative_tolerance=1e-8, **common)
    theirs = fmpy.simulate_fmu(str(cs), fmi_type="CoSimulation", step_size=1e-3, **common)
    me_q = np.stack([np.interp(theirs["time"], ours["time"], ours[o]) for o in outputs], axis=1)
    cs_q = np.stack([theirs[o] for o in outputs], axis=1)
    assert np.max(np.abs(target - cs_q[-1])) < 0.5 * np.max(np.abs(target - q0))  # it moves
    np.testing.assert_allclose(me_q, cs_q, rtol=0, atol=1e-4)


@pytest.mark.parametrize("options, match", [
    ({"controller": "p"}, "controller must be none, pd or computed_torque"),
    ({"integrator": "rk45"}, "integrator must be implicit, rk4 or euler"),
    ({"fmi_version": 1}, "fmi_version must be 2 or 3"),
    ({"interface": "model-exchange"}, "interface must be co_simulation, model_exchange or both"),
    ({"step": -1e-3}, "^step: "),
    ({"kp": float("nan")}, "^kp: "),
    ({"kd": -1.0}, "^kd: "),
    ({"stop_time": 0.0}, "^stop_time: "),
    ({"library": "/nonexistent/libhand_fmu.so"}, "^library: "),
])
def test_bad_options_raise_an_input_error_naming_the_option(options, match, tmp_path):
    kwargs = {"library": library(), **options}
    with pytest.raises(dexhand.InputError, match=match):
        dexhand.fmu.build(dexhand.builtin("seed_finger"), tmp_path / "x.fmu", **kwargs)
    assert not (tmp_path / "x.fmu").exists()


def test_options_are_keyword_only(tmp_path):
    with pytest.raises(TypeError):
        dexhand.fmu.build(dexhand.builtin("seed_finger"), tmp_path / "x.fmu", 3)  # type: ignore[misc]
