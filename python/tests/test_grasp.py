"""dexhand.grasp, dexhand.grasp_plan and dexhand.sweep.grasps: one trial
equals `dexhand grasp … --json` of the same arguments (palm-up and pick),
the plans equal `dexhand grasp-plan … --json`, a sweep on a 2-process
LocalCluster gives the rows of the direct calls, the GIL is released while
a trial runs, and bad input raises dexhand's errors naming the item."""

import json
import subprocess
import threading

import numpy as np
import pytest

import dexhand
from dexhand import sweep

from test_against_cli import cli

MODEL = "modular_hand"
# Short pushes keep each trial about 2 s of simulated time.
PUSH = 0.2


def run_cli(*args: str):
    binary = cli()
    if not binary.is_file():
        pytest.fail(f"no dexhand binary at {binary}: cargo build --release -p hand-cli (or set DEXHAND_CLI)")
    out = subprocess.run([str(binary), *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def assert_same_trial(py, js):
    for key in ("model", "object", "controller", "held", "failed_push", "fingers"):
        assert py[key] == js[key], key
    for key in ("stiffness", "damping", "displacement", "rotation_deg", "max_penetration"):
        assert py[key] == pytest.approx(js[key], rel=1e-12, abs=1e-15), key
    for key in ("palm_position", "palm_orientation", "gravity"):
        np.testing.assert_allclose(py[key], js[key], rtol=0, atol=1e-15)
    samples = js["samples"]
    assert len(py["time"]) == len(samples)
    np.testing.assert_allclose(py["time"], [s["time"] for s in samples], rtol=0, atol=1e-12)
    assert py["phase"] == [s["phase"] for s in samples]
    assert py["status"] == [s["status"] for s in samples]
    for key in ("q", "qd", "object_position", "object_orientation", "palm_offset",
                "finger_forces", "palm_force"):
        np.testing.assert_allclose(py[key], np.array([s[key] for s in samples]),
                                   rtol=1e-9, atol=1e-12, err_msg=key)
    for got, want in zip(py["contacts"], (s["contacts"] for s in samples)):
        assert [c["link"] for c in got] == [c["link"] for c in want]
        assert [c["finger"] for c in got] == [c["finger"] for c in want]
        for c, w in zip(got, want):
            np.testing.assert_allclose(c["force"], w["force"], rtol=1e-9, atol=1e-12)
            np.testing.assert_allclose(c["point"], w["point"], rtol=1e-9, atol=1e-12)


def test_a_palm_up_trial_is_the_clis(tmp_path):
    args = dict(controller="hybrid", target_force=0.5, push_duration=PUSH, kp=0.8)
    py = dexhand.grasp(dexhand.builtin(MODEL), "rubber-ball", **args)
    js = run_cli("grasp", MODEL, "--object", "rubber-ball", "--controller", "hybrid",
                 "--target-force", "0.5", "--duration", str(PUSH), "--kp", "0.8", "--json")
    assert_same_trial(py, js)
    assert py["plan"] is None
    # The samples' shapes: one row per sample.
    nq, nf = dexhand.builtin(MODEL).nq, len(py["fingers"])
    t = len(py["time"])
    assert py["q"].shape == (t, nq) and py["finger_forces"].shape == (t, nf)
    assert py["phase"][0] == "close" and py["phase"][-1] == "push"


def test_a_pick_trial_is_the_clis_and_carries_its_plan():
    # The seed hand lifts the ball and holds it through every phase.
    py = dexhand.grasp("seed_hand", "rubber-ball", protocol="pick", push_duration=PUSH)
    js = run_cli("grasp", "seed_hand", "--object", "rubber-ball", "--protocol", "pick",
                 "--duration", str(PUSH), "--json")
    assert_same_trial(py, js)
    assert py["held"]
    assert set(py["phase"]) == {"approach", "close", "lift", "hold", "push"}
    # Positions are in the frame that moves with the palm: lifted 10 cm.
    assert py["palm_offset"][-1][2] == pytest.approx(0.1, abs=1e-9)
    plan = py["plan"]
    assert plan["force_closure"] and plan["epsilon"] > 0
    # Ranked by the weight it resists (the pick plans under a load).
    assert plan["load_resistance"] is not None and plan["load_resistance"] >= plan["epsilon"]


def quaternion_matrix(w, x, y, z):
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def test_the_plans_are_the_clis():
    py = dexhand.grasp_plan(MODEL, "metal-tool", n=3, seed=4)
    js = run_cli("grasp-plan", MODEL, "--object", "metal-tool", "--n", "3", "--seed", "4",
                 "--json")
    for key in ("model", "object", "candidates", "closed", "scored", "unscorable"):
        assert py[key] == js[key], key
    assert len(py["plans"]) == len(js["plans"]) >= 1
    for p, j in zip(py["plans"], js["plans"]):
        for key in ("kind", "fingers", "fingers_in_contact", "force_closure", "coordinates"):
            assert p[key] == j[key], key
        for key in ("epsilon", "mu", "torque_scale"):
            assert p[key] == pytest.approx(j[key], rel=1e-12), key
        for key in ("palm_position", "palm_quaternion_wxyz", "open", "q"):
            np.testing.assert_allclose(p[key], j[key], rtol=0, atol=1e-15, err_msg=key)
        assert p["load_resistance"] is None  # no load without a table
        # The 4 × 4 pose is the position and quaternion.
        pose = p["palm_pose"]
        np.testing.assert_allclose(pose[:3, :3], quaternion_matrix(*p["palm_quaternion_wxyz"]),
                                   atol=1e-12)
        np.testing.assert_allclose(pose[:3, 3], p["palm_position"], atol=0)
        np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])
        contacts = p["contacts"]
        assert contacts["link"] == [c["link"] for c in j["contacts"]]
        assert contacts["finger"] == [c["finger"] for c in j["contacts"]]
        np.testing.assert_allclose(contacts["point"], [c["point"] for c in j["contacts"]], atol=0)
        np.testing.assert_allclose(contacts["normal"], [c["normal"] for c in j["contacts"]],
                                   atol=0)
        np.testing.assert_allclose(np.linalg.norm(contacts["normal"], axis=1), 1.0, atol=1e-12)


def test_a_two_process_sweep_gives_the_rows_of_the_direct_calls():
    objects = ["rubber-ball", "cylinder:r=15mm,h=50mm,m=40g"]
    frame = sweep.grasps(MODEL, objects, trials=2, seed=7, push_duration=PUSH, scheduler=2)
    assert len(frame) == 4
    assert list(frame.columns) == list(sweep.GRASP_COLUMNS)
    assert list(frame.object) == [objects[0]] * 2 + [objects[1]] * 2
    assert list(frame.trial) == [0, 1, 0, 1]
    assert (frame.model == MODEL).all() and (frame.protocol == "palm-up").all()
    assert (frame.error == "").all()
    for row in frame.itertuples():
        direct = dexhand.grasp(MODEL, row.object, trial=row.trial, seed=7, push_duration=PUSH)
        assert row.held == direct["held"]
        assert row.displacement == direct["displacement"]
        assert row.rotation_deg == direct["rotation_deg"]
        assert row.max_penetration == direct["max_penetration"]
    # The jitter moves the start: the two trials of an object differ.
    assert frame.displacement.iloc[0] != frame.displacement.iloc[1]
    # Several seeds: seed 7's trial 1 is the row above, seed 8's another.
    seeds = sweep.grasps(MODEL, objects[:1], trials=[1], seed=[7, 8], push_duration=PUSH)
    assert list(seeds.seed) == [7, 8] and list(seeds.trial) == [1, 1]
    assert seeds.displacement.iloc[0] == frame.displacement.iloc[1]
    assert seeds.displacement.iloc[1] != seeds.displacement.iloc[0]
    # The trials of `dexhand grasp-bench` with that seed.
    assert_bench_rows(frame, run_cli("grasp-bench", MODEL, "--objects", ",".join(objects),
                                     "--trials", "2", "--seed", "7", "--duration", str(PUSH),
                                     "--json"))


def assert_bench_rows(frame, bench):
    """The rows of each object summed as `dexhand grasp-bench --json` sums them."""
    for result in bench:
        rows = frame[frame.object == result["object"]]
        assert len(rows) == result["trials"]
        assert int(rows.held.sum()) == result["held"]
        ran = rows[rows.error == ""]
        assert len(rows) - len(ran) == result["errors"]
        assert ran.displacement.mean() == pytest.approx(result["mean_displacement"], rel=1e-12)
        failed = rows[~rows.held]
        assert list(failed.failed_push.fillna("penetration")) == result["failures"]


def test_a_pick_sweep_gives_the_trials_of_the_pick_bench():
    frame = sweep.grasps("seed_hand", ["rubber-ball"], trials=2, seed=3, protocols=["pick"],
                         push_duration=PUSH)
    assert list(frame.protocol) == ["pick", "pick"] and (frame.error == "").all()
    assert_bench_rows(frame, run_cli("grasp-bench", "seed_hand", "--objects", "rubber-ball",
                                     "--trials", "2", "--seed", "3", "--protocol", "pick",
                                     "--duration", str(PUSH), "--json"))


def test_the_gil_is_released_while_a_trial_runs():
    result = {}
    worker = threading.Thread(target=lambda: result.update(
        dexhand.grasp(MODEL, "rubber-ball", push_duration=PUSH, record_every=1000)))
    spins = 0
    worker.start()
    while worker.is_alive():
        spins += 1
    worker.join()
    # Holding the GIL through the trial would leave this loop no turn.
    assert spins > 1000 and "held" in result


@pytest.mark.parametrize("kwargs, error, match", [
    (dict(object="rubber-balll"), dexhand.InputError, "rubber-balll"),
    (dict(object="cylinder:r=20mm,h=60mm,m=-5g"), dexhand.InputError, "mass -0.005 kg"),
    (dict(controller="pid"), dexhand.InputError, "controller `pid`"),
    (dict(protocol="drop"), dexhand.InputError, "protocol"),
    (dict(dt=-1e-3), dexhand.InputError, "dt: .*time step -0.001"),
    (dict(kd=-1.0), dexhand.InputError, "kd: .*damping"),
    (dict(push_duration=float("nan")), dexhand.InputError, "push_duration"),
    (dict(record_every=0), dexhand.InputError, "record_every"),
    (dict(trial=-1), dexhand.InputError, "trial must be ≥ 0"),
    (dict(seed=-1), dexhand.InputError, "seed must be ≥ 0"),
    (dict(model="no_such_hand"), dexhand.UnknownNameError, "no_such_hand"),
    (dict(model=3.5), dexhand.DtypeError, "model must be"),
])
def test_bad_input_raises_naming_the_item(kwargs, error, match):
    args = dict(model=MODEL, object="rubber-ball", **{"push_duration": PUSH})
    args.update(kwargs)
    with pytest.raises(error, match=match):
        dexhand.grasp(args.pop("model"), args.pop("object"), **args)


def test_bad_plan_and_sweep_input_raises(monkeypatch):
    # A sweep that would fail starts no cluster.
    def no_cluster(workers):
        raise AssertionError("a cluster was started")

    monkeypatch.setattr(sweep, "_local_cluster", no_cluster)
    with pytest.raises(dexhand.InputError, match="rubber-balll"):
        sweep.grasps(MODEL, ["rubber-ball", "rubber-balll"], scheduler=2)
    with pytest.raises(dexhand.UnknownNameError, match="no_such_hand"):
        sweep.grasps([MODEL, "no_such_hand"], ["rubber-ball"], scheduler=2)
    with pytest.raises(dexhand.InputError, match="protocol"):
        sweep.grasps(MODEL, ["rubber-ball"], protocols=["palm-up", "drop"], scheduler=2)
    with pytest.raises(dexhand.InputError, match="n must be ≥ 1, got 0"):
        dexhand.grasp_plan(MODEL, "rubber-ball", n=0)
    with pytest.raises(dexhand.NoGraspError, match="no grasp found of object `card`"):
        dexhand.grasp(MODEL, "card", protocol="pick")
    assert issubclass(dexhand.NoGraspError, dexhand.Error)
    assert issubclass(dexhand.BlewUpError, dexhand.Error)
    with pytest.raises(dexhand.InputError, match="controller `pid`"):
        sweep.grasps(MODEL, ["rubber-ball"], controllers=["pid"])
    with pytest.raises(dexhand.InputError, match="dt: "):
        sweep.grasps(MODEL, ["rubber-ball"], protocols=["pick"], dt=-1.0)
