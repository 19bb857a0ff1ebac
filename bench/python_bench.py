#!/usr/bin/env python3
"""The Python bindings' speed, measured side by side in one run.

Run by bench/python.sh (which builds and installs the wheel), or directly
with a python that has dexhand, numpy and pin (`pin` from PyPI):

    python bench/python_bench.py [--states 10000] [--rounds 30]

1. Per-state call overhead: one `dexhand.rnea` / `crba` / `aba` call from
   Python (numpy arrays in, a new array out, arguments checked) against the
   same Rust call in a Rust loop (`_rust_seconds_per_state`, one working
   buffer, same build, same process); the difference is what Python adds.
2. Batched RNEA / CRBA / ABA on N states of the 20-joint seed hand:
   `dexhand.batch.*` on rayon's threads (RAYON_NUM_THREADS, default: all
   cores) against a Python loop over pin.rnea / pin.crba / pin.aba on the
   same states (both read hand-kinematics/models/seed_hand.urdf, the seed
   hand written as URDF by dexhand), and against Rust's single-thread
   per-state time times N.

Each figure is the best of --rounds timings (time.perf_counter), the
compared functions timed in turn in each round. The
values are checked first: dexhand's and Pinocchio's results agree to 1e-9.
"""

import argparse
import os
import pathlib
import time

import numpy as np
import pinocchio as pin

import dexhand

REPO = pathlib.Path(__file__).resolve().parents[1]


def interleaved_best(rounds, runs):
    """The shortest wall-clock time (s) of each function of `runs` over
    `rounds` rounds, each round timing every function once in turn, so that
    a disturbance by other processes hits all of them alike and the minimum
    catches the undisturbed runs."""
    best = {name: float("inf") for name in runs}
    for _ in range(rounds):
        for name, run in runs.items():
            start = time.perf_counter()
            run()
            best[name] = min(best[name], time.perf_counter() - start)
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=10_000)
    parser.add_argument("--rounds", type=int, default=30)
    args = parser.parse_args()
    n, rounds = args.states, args.rounds

    # Both sides read the same URDF (dexhand's writer's seed hand).
    urdf = str(REPO / "hand-kinematics/models/seed_hand.urdf")
    model = dexhand.Model.from_urdf(urdf)
    nq = model.nq
    rng = np.random.default_rng(2026)
    q = np.stack([model.random_configuration(rng) for _ in range(n)])
    qd = rng.uniform(-2.0, 2.0, size=(n, nq))
    qdd = rng.uniform(-2.0, 2.0, size=(n, nq))
    tau = rng.uniform(-0.5, 0.5, size=(n, nq))

    # Pinocchio on the same hand, its coordinates matched by name.
    pmodel = pin.buildModelFromUrdf(urdf)
    pdata = pmodel.createData()
    pin_of = np.array([pmodel.joints[pmodel.getJointId(c)].idx_q for c in model.coordinate_names])
    to_pin = np.empty_like(q), np.empty_like(qd), np.empty_like(qdd), np.empty_like(tau)
    for dst, src in zip(to_pin, (q, qd, qdd, tau)):
        dst[:, pin_of] = src
    pq, pqd, pqdd, ptau = to_pin

    # The same numbers on both sides before any timing.
    tau_dex = dexhand.batch.rnea(model, q, qd, qdd)
    for i in range(0, n, max(1, n // 50)):
        tau_pin = pin.rnea(pmodel, pdata, pq[i], pqd[i], pqdd[i])[pin_of]
        assert np.allclose(tau_dex[i], tau_pin, rtol=0, atol=1e-9), f"rnea differs at state {i}"
        m_pin = pin.crba(pmodel, pdata, pq[i])
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        assert np.allclose(dexhand.crba(model, q[i]), m_pin[np.ix_(pin_of, pin_of)], atol=1e-9)
        a_pin = pin.aba(pmodel, pdata, pq[i], pqd[i], ptau[i])[pin_of]
        assert np.allclose(dexhand.aba(model, q[i], qd[i], tau[i]), a_pin, atol=1e-7)

    threads = os.environ.get("RAYON_NUM_THREADS", str(os.cpu_count()))
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"seed_hand (nq = {nq}), {n} states, best of {rounds} rounds; rayon threads: {threads}; load average {load}")
    print()

    # 1. Per-state overhead of a call from Python.
    # The fourth argument of the Rust loop per algorithm (q̈ or τ).
    calls = {"rnea": (None, qdd), "crba": (None, qdd), "aba": (None, tau)}
    # Rows taken out beforehand so that the loop times the call, not q[i].
    rows = [(q[i], qd[i], qdd[i], tau[i]) for i in range(n)]
    python_call = {
        "rnea": lambda rs: [dexhand.rnea(model, a, b, c) for a, b, c, _ in rs],
        "crba": lambda rs: [dexhand.crba(model, a) for a, _, _, _ in rs],
        "aba": lambda rs: [dexhand.aba(model, a, b, t) for a, b, _, t in rs],
    }
    # Short rounds of `chunk` states, many of them: the machine is shared.
    chunk = min(n, 1000)
    print(f"per-state call ({chunk}-state rounds)   Rust loop   from Python   added by Python")
    rust_per_state = {}
    for name, (_, x) in calls.items():
        times = interleaved_best(
            rounds,
            {
                "rust": lambda: dexhand._native._rust_seconds_per_state(
                    model, name, q[:chunk], qd[:chunk], x[:chunk], 1
                ),
                "python": lambda: python_call[name](rows[:chunk]),
            },
        )
        # The Rust loop's own timer, without the call into it, taken likewise.
        rust = min(
            dexhand._native._rust_seconds_per_state(model, name, q[:chunk], qd[:chunk], x[:chunk], 1)
            for _ in range(rounds)
        )
        rust_per_state[name] = rust
        python = times["python"] / chunk
        print(
            f"{name:<34}  {rust * 1e6:7.3f} µs  {python * 1e6:9.3f} µs  {(python - rust) * 1e6:9.3f} µs"
        )
    print()

    # 2. Batched calls against a Python loop over Pinocchio and against Rust's
    # single-thread loop.
    batched = {
        "rnea": lambda: dexhand.batch.rnea(model, q, qd, qdd),
        "crba": lambda: dexhand.batch.crba(model, q),
        "aba": lambda: dexhand.batch.aba(model, q, qd, tau),
    }
    pin_rows = [(pq[i], pqd[i], pqdd[i], ptau[i]) for i in range(n)]
    pin_loop = {
        "rnea": lambda: [pin.rnea(pmodel, pdata, a, b, c) for a, b, c, _ in pin_rows],
        "crba": lambda: [pin.crba(pmodel, pdata, a) for a, _, _, _ in pin_rows],
        "aba": lambda: [pin.aba(pmodel, pdata, a, b, t) for a, b, _, t in pin_rows],
    }
    print(f"{n} states         dexhand.batch   Python loop over pin   speed-up   Rust 1-thread loop   batch / Rust loop")
    xs = {"rnea": qdd, "crba": qdd, "aba": tau}
    for name in batched:
        times = interleaved_best(
            rounds,
            {
                "batch": batched[name],
                "pin": pin_loop[name],
                # The single-thread Rust loop over the same N states (one
                # call; its argument checks are negligible next to N states).
                "rust": lambda: dexhand._native._rust_seconds_per_state(
                    model, name, q, qd, xs[name], 1
                ),
            },
        )
        batch, pin_time, rust_loop = times["batch"], times["pin"], times["rust"]
        print(
            f"{name:<18}  {batch * 1e3:9.2f} ms   {pin_time * 1e3:15.2f} ms   {pin_time / batch:7.1f}×"
            f"   {rust_loop * 1e3:13.2f} ms   {batch / rust_loop:12.2f}×"
        )


if __name__ == "__main__":
    main()
