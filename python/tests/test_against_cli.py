"""The bindings equal the Rust CLI's `dexhand eval` on the same states: the
same Rust functions behind both, so the JSON numbers (printed to round-trip)
match exactly."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import dexhand

from conftest import REPO, random_states, urdf_path


def cli() -> pathlib.Path:
    """The `dexhand` binary: $DEXHAND_CLI, else the release build in the target directory."""
    if os.environ.get("DEXHAND_CLI"):
        return pathlib.Path(os.environ["DEXHAND_CLI"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "dexhand"


@pytest.fixture(scope="module", params=["seed_hand", "biomimetic_hand", "allegro", "leap"])
def case(request, tmp_path_factory):
    binary = cli()
    if not binary.is_file():
        pytest.fail(f"no dexhand binary at {binary}: cargo build --release -p hand-cli (or set DEXHAND_CLI)")
    name = request.param
    spec = str(urdf_path(name)) if name in ("allegro", "leap") else name
    model = dexhand.Model.from_urdf(spec) if name in ("allegro", "leap") else dexhand.builtin(name)
    q, qd, qdd = random_states(model, 4, seed=17)
    tau = np.random.default_rng(18).uniform(-0.5, 0.5, size=q.shape)
    states = [
        {"q": list(q[i]), "qd": list(qd[i]), "qdd": list(qdd[i]), "tau": list(tau[i])}
        for i in range(len(q))
    ]
    folder = tmp_path_factory.mktemp(name)
    (folder / "states.json").write_text(json.dumps(states))
    subprocess.run(
        [str(binary), "eval", spec, "--states", str(folder / "states.json"), "-o", str(folder / "out.json")],
        check=True,
        capture_output=True,
    )
    out = json.loads((folder / "out.json").read_text())
    return model, q, qd, qdd, tau, out


def test_frames_jacobians_and_dexterity_equal_the_cli(case):
    model, q, _, _, _, out = case
    assert [f["tip_frame"] for f in out["fingers"]] == model.tip_frames
    for i, state in enumerate(out["states"]):
        poses = dexhand.forward_kinematics(model, q[i])
        for name, pose in state["frames"].items():
            np.testing.assert_array_equal(poses[model.frame_index(name)], np.array(pose), err_msg=name)
        for finger, tip in zip(model.fingers, model.tip_frames):
            np.testing.assert_array_equal(
                dexhand.compute_frame_jacobian(model, q[i], tip),
                np.array(state["fingertip_jacobians"][tip]),
            )
            d = dexhand.dexterity(model, q[i], finger)
            assert d["inverse_condition"] == state["dexterity"][tip]["inverse_condition"]
            assert d["manipulability"] == state["dexterity"][tip]["manipulability"]


def test_dynamics_and_energies_equal_the_cli(case):
    model, q, qd, qdd, tau, out = case
    for i, s in enumerate(out["states"]):
        np.testing.assert_array_equal(dexhand.crba(model, q[i]), np.array(s["mass_matrix"]))
        np.testing.assert_array_equal(
            dexhand.coriolis_matrix(model, q[i], qd[i]), np.array(s["coriolis_matrix"])
        )
        np.testing.assert_array_equal(dexhand.gravity(model, q[i]), s["gravity"])
        np.testing.assert_array_equal(dexhand.nonlinear_effects(model, q[i], qd[i]), s["nonlinear_effects"])
        np.testing.assert_array_equal(dexhand.rnea(model, q[i], qd[i], qdd[i]), s["tau_rnea"])
        np.testing.assert_array_equal(
            dexhand.forward_dynamics(model, q[i], qd[i], tau[i]), s["qdd_forward_dynamics"]
        )
        assert dexhand.kinetic_energy(model, q[i], qd[i]) == s["kinetic_energy"]
        assert dexhand.potential_energy(model, q[i]) == s["potential_energy"]


@pytest.mark.parametrize("name", ["seed_hand", "allegro"])
def test_collision_distances_equal_the_clis_collide(name, tmp_path):
    binary = cli()
    spec = str(urdf_path(name)) if name == "allegro" else name
    model = dexhand.Model.from_urdf(spec) if name == "allegro" else dexhand.builtin(name)
    q = model.random_configuration(31)
    run = subprocess.run(
        [str(binary), "collide", spec, "--q", ",".join(repr(float(x)) for x in q),
         "--tolerance-mm", "0.5", "--top", "100000", "--json"],
        check=True, capture_output=True, text=True,
    )
    summary = json.loads(run.stdout)
    ours = dexhand.collision_distances(model, q, tolerance=0.5 * 1e-3)
    assert len(ours["distance"]) == summary["self_pairs_checked"] > 0
    cli_mm = {(p["first"], p["second"]): p for p in summary["closest"]}
    for i, pair in enumerate(zip(ours["first"], ours["second"])):
        record = cli_mm[pair]
        assert 1e3 * ours["distance"][i] == record["distance_mm"], pair
        assert bool(ours["colliding"][i]) == record["colliding"]
        np.testing.assert_array_equal(1e3 * ours["witness_first"][i], record["witness_first_mm"])
    assert summary["min_distance_mm"] == 1e3 * ours["distance"].min()
