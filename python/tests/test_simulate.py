"""dexhand.simulate equals the CLI's `dexhand simulate` (same Simulator and
laws), tracks its target, and refuses bad arguments."""

import json
import subprocess

import numpy as np
import pytest

import dexhand

from test_against_cli import cli


def csv(x):
    return ",".join(repr(float(v)) for v in x)


@pytest.mark.parametrize(
    "model_name,options,kwargs",
    [
        ("seed_finger", ["--controller", "pd", "--kp", "0.3", "--kd", "0.004"],
         dict(controller="pd", kp=0.3, kd=0.004)),
        ("seed_finger_coupled", ["--controller", "pid", "--ki", "0.05", "--gravity-compensation"],
         dict(controller="pid", ki=0.05, gravity_compensation=True)),
        ("seed_hand", ["--controller", "computed-torque", "--omega", "15", "--integrator", "rk4"],
         dict(controller="computed_torque", omega=15.0, integrator="rk4")),
    ],
)
def test_simulate_equals_the_cli(model_name, options, kwargs, tmp_path):
    model = dexhand.builtin(model_name)
    q0 = model.random_configuration(5)
    target = model.random_configuration(6)
    out = tmp_path / "run.json"
    subprocess.run(
        [str(cli()), "simulate", model_name, "--duration", "0.05", "--dt", "0.001",
         "--q0", csv(q0), "--target", csv(target), "--json", str(out), *options],
        check=True, capture_output=True,
    )
    expected = json.loads(out.read_text())
    run = dexhand.simulate(model, 0.05, dt=0.001, q0=q0, target=target, **kwargs)
    assert run["q"].shape == (51, model.nq)
    for key in ("time", "q", "qd", "tau", "kinetic", "potential"):
        np.testing.assert_array_equal(run[key], np.array(expected[key]), err_msg=key)


def test_a_pd_with_gravity_compensation_settles_on_its_target():
    finger = dexhand.builtin("seed_finger")
    target = np.array([0.1, 0.4, 0.3, 0.2])
    run = dexhand.simulate(finger, 3.0, target=target, kp=0.5, kd=0.02, gravity_compensation=True)
    np.testing.assert_allclose(run["q"][-1], target, atol=1e-4)
    assert np.abs(run["qd"][-1]).max() < 1e-3


def test_simulate_refuses_bad_arguments():
    finger = dexhand.builtin("seed_finger")
    with pytest.raises(dexhand.InputError, match="integrator must be implicit, rk4 or euler"):
        dexhand.simulate(finger, 0.1, integrator="leapfrog")
    with pytest.raises(dexhand.InputError, match="controller must be pd, pid or computed_torque"):
        dexhand.simulate(finger, 0.1, target=finger.neutral(), controller="mpc")
    with pytest.raises(dexhand.InputError, match="kp"):
        dexhand.simulate(finger, 0.1, target=finger.neutral(), kp=-1.0)
    with pytest.raises(dexhand.ShapeError, match=r"target has shape \(3,\)"):
        dexhand.simulate(finger, 0.1, target=np.zeros(3))
    with pytest.raises(dexhand.Error, match="dt|step"):
        dexhand.simulate(finger, 0.1, dt=-1e-3)
