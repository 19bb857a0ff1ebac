"""dexhand.sweep on the seed finger's PD FMU (semi-implicit Euler): serial
and a 2-process LocalCluster give the same DataFrame, a diverging or refused
run is reported in its row, cancelling leaves no worker process behind."""

import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pandas as pd
import pytest

from dexhand import sweep

from test_against_cli import cli

SWEEP = dict(output="j2.q", reference="j2.q_ref", stop_time=0.3)


@pytest.fixture(scope="module")
def fmu(tmp_path_factory) -> str:
    path = tmp_path_factory.mktemp("fmu") / "seed_finger_pd_euler.fmu"
    subprocess.run(
        [str(cli()), "fmu", "build", "seed_finger", "--fmi", "2", "--controller", "pd",
         "--integrator", "euler", "--kp", "1", "--kd", "0.01", "-o", str(path)],
        check=True, capture_output=True,
    )
    return str(path)


def runs():
    grid = sweep.grid(kp=[0.5, 5.0], kd=[0.001, 0.01], **{"j2.q_ref": [0.3, 0.6]})
    # One run blows up (explicit Euler with a damping gain far above its
    # stable bound), one is refused by the FMU (a negative gain).
    return grid[:3] + [{"kp": 0.1, "kd": 1.0, "j2.q_ref": 0.5},
                       {"kp": 1.0, "kd": -1.0, "j2.q_ref": 0.5}] + grid[3:]


def test_metrics_of_a_known_step_response():
    t = np.arange(6) * 0.1
    y = np.array([0.0, 0.5, 1.2, 0.99, 1.0, 1.0])
    m = sweep.metrics(t, y, 1.0, np.array([[0.1, -0.3], [0.2, 0.0]]))
    assert m["overshoot"] == pytest.approx(0.2)
    assert m["settling_time"] == pytest.approx(0.3)
    assert m["final_error"] == 0.0 and m["max_torque"] == pytest.approx(0.3)
    never = sweep.metrics(t, np.array([0, 0.1, 0.2, 0.3, 0.4, 0.5]), 1.0, np.zeros((6, 1)))
    assert np.isnan(never["settling_time"]) and never["final_error"] == pytest.approx(0.5)


def test_grid_and_random_sample():
    assert sweep.grid(a=[1, 2], b=[3, 4]) == [
        {"a": 1, "b": 3}, {"a": 1, "b": 4}, {"a": 2, "b": 3}, {"a": 2, "b": 4}]
    sample = sweep.random_sample(50, 7, kp=(1.0, 2.0), kd=(0.0, 0.1))
    assert sample == sweep.random_sample(50, 7, kp=(1.0, 2.0), kd=(0.0, 0.1))
    assert all(1.0 <= s["kp"] <= 2.0 and 0.0 <= s["kd"] <= 0.1 for s in sample)


def test_a_diverging_and_a_refused_run_are_reported_and_the_sweep_goes_on(fmu):
    frame = sweep.run(fmu, runs(), chunk_size=3, **SWEEP)
    assert len(frame) == 10
    blown = frame.iloc[3]
    assert blown["diverged"] and ".qd = " in blown["error"]
    refused = frame.iloc[4]
    assert refused["diverged"] and "fmi2SetReal" in refused["error"]
    healthy = frame.drop(index=[3, 4])
    assert not healthy["diverged"].any() and (healthy["error"] == "").all()
    assert np.isfinite(healthy["final_error"]).all()
    # A stiffer PD tracks better at the end of the run.
    soft = frame[(frame.kp == 0.5) & (frame.kd == 0.01) & (frame["j2.q_ref"] == 0.6)]
    stiff = frame[(frame.kp == 5.0) & (frame.kd == 0.01) & (frame["j2.q_ref"] == 0.6)]
    assert stiff.final_error.iloc[0] < soft.final_error.iloc[0]


def test_a_two_process_local_cluster_gives_exactly_the_serial_results(fmu, tmp_path):
    serial = sweep.run(fmu, runs(), chunk_size=3, **SWEEP)
    parquet = tmp_path / "sweep.parquet"
    distributed = sweep.run(fmu, runs(), chunk_size=3, scheduler=2, parquet=str(parquet), **SWEEP)
    pd.testing.assert_frame_equal(serial, distributed, check_exact=True)
    pd.testing.assert_frame_equal(pd.read_parquet(parquet), serial, check_exact=True)


def descendants(pid: int) -> set:
    """Every process below `pid` (from /proc)."""
    children = {}
    for entry in pathlib.Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                ppid = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(entry.name))
    found, todo = set(), [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.add(child)
            todo.append(child)
    return found


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = pathlib.Path(f"/proc/{pid}/stat")
    return stat.exists() and stat.read_text().rsplit(")", 1)[1].split()[0] != "Z"


def test_cancelling_a_distributed_sweep_leaves_no_process_behind(fmu, tmp_path):
    script = tmp_path / "long_sweep.py"
    script.write_text(textwrap.dedent(f"""
        import signal
        from dexhand import sweep
        if __name__ == "__main__":
            # Ctrl-C raises KeyboardInterrupt even when the test command
            # runs in the background (where SIGINT is inherited ignored).
            signal.signal(signal.SIGINT, signal.default_int_handler)
            runs = sweep.grid(kp=[float(k) for k in range(1, 200)], kd=[0.01])
            print("started", flush=True)
            sweep.run({fmu!r}, runs, output="j2.q", reference="j2.q_ref",
                      stop_time=50.0, chunk_size=1, scheduler=2)
    """))
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "started"
    # Wait until the cluster's two worker processes are up (the nannies
    # live in the sweeping process; multiprocessing may add its tracker).
    deadline = time.time() + 60
    workers = set()
    while time.time() < deadline and len(workers) < 3:
        time.sleep(0.5)
        workers = descendants(proc.pid)
    assert len(workers) >= 3, f"cluster processes not seen: {workers}"
    time.sleep(2.0)  # chunks running
    workers |= descendants(proc.pid)
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=60)
    assert proc.returncode != 0
    deadline = time.time() + 30
    while time.time() < deadline and any(alive(p) for p in workers):
        time.sleep(0.5)
    assert not [p for p in workers if alive(p)], "orphan processes after cancelling"


def test_a_script_without_the_main_guard_gets_one_clear_error(fmu, tmp_path):
    """The README's sweep pasted into a script as is (no `if __name__ ==
    "__main__":`): Dask's spawned workers import the script again, which
    starts the sweep again in them; sweep.run says what to add instead of
    distributed's "Nanny failed to start". The same lines under the guard
    run (the control: only the guard differs)."""
    body = textwrap.dedent(f"""
        from dexhand import sweep
        runs = sweep.grid(kp=[0.5, 5.0], kd=[0.01])
        frame = sweep.run({fmu!r}, runs, output="j2.q", reference="j2.q_ref",
                          stop_time=0.05, scheduler=2)
        print("rows", len(frame))
    """)
    unguarded = tmp_path / "unguarded.py"
    unguarded.write_text(body)
    failed = subprocess.run([sys.executable, str(unguarded)], capture_output=True, text=True,
                            timeout=300)
    assert failed.returncode != 0
    last = failed.stderr.strip().splitlines()
    error = "\n".join(last[-8:])
    assert f"RuntimeError: sweep.run(scheduler=n) starts worker processes that import {unguarded}" \
        in failed.stderr, failed.stderr
    assert 'if __name__ == "__main__":' in error, failed.stderr
    guarded = tmp_path / "guarded.py"
    guarded.write_text("from dexhand import sweep\n\nif __name__ == \"__main__\":\n"
                       + textwrap.indent(body, "    "))
    ran = subprocess.run([sys.executable, str(guarded)], capture_output=True, text=True,
                         timeout=300)
    assert ran.returncode == 0 and ran.stdout.split() == ["rows", "2"], ran.stderr
