#!/usr/bin/env python3
"""Compare our BFGS-trained MLP with scikit-learn's MLPRegressor on exactly
the same EMG features, targets and train/test splits.

Usage (from anywhere):

    python3 scripts/emg/sklearn_compare.py [EXPORT_DIR]

EXPORT_DIR defaults to <repo>/target/emg_export. If it holds no splits.json,
the Rust side writes it first:

    cargo run --release -p hand-experiments --example emg_force -- export EXPORT_DIR

which stores, per split, <tag>_train.csv / <tag>_test.csv (32 features and
the per-recording normalised force) and, in splits.json, our test MAE and
training wall-clock time on that split. The unseen-recording evaluation
writes the same layout, one protocol per improvement step, one split per
left-out subject (with our pooled test R² as well):

    dexhand emg-force score --loso --steps --export DIR
    python3 scripts/emg/sklearn_compare.py DIR

The script creates its own virtual environment under <repo>/target/sklearn-venv
(pip install scikit-learn==1.9.1 numpy==2.4.6) and re-runs itself there. scikit-learn gets
the same preprocessing as our trainer (min-max scaling of inputs and target
fitted on the training rows only) and is trained as specified:
MLPRegressor(hidden_layer_sizes=(10,), activation="logistic", solver="lbfgs")
with its defaults otherwise (max_iter=200, alpha=1e-4) and random_state=0.
BLAS is limited to one thread, as our trainer is single-threaded.

Both sides report wall-clock seconds and CPU seconds of the training call
(ours: the training thread's CPU time from /proc/thread-self/schedstat;
scikit-learn: time.process_time()); on a machine shared with other work the
CPU time is the fairer figure. scikit-learn's cost/gradient evaluations are
counted by wrapping MLPRegressor._loss_grad_lbfgs (ours are in splits.json).
"""

import json
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
VENV = REPO / "target" / "sklearn-venv"


def ensure_venv():
    if Path(sys.prefix).resolve() == VENV.resolve():
        return
    python = VENV / "bin" / "python"
    if not python.exists():
        print(f"creating {VENV}", file=sys.stderr)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run(
            [str(python), "-m", "pip", "install", "--quiet", "scikit-learn==1.9.1", "numpy==2.4.6"],
            check=True,
        )
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    os.execve(str(python), [str(python), __file__, *sys.argv[1:]], env)


def main():
    ensure_venv()
    import time
    import warnings

    import numpy as np
    import sklearn
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.metrics import r2_score
    from sklearn.neural_network import MLPRegressor

    out = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "target" / "emg_export"
    manifest_path = out / "splits.json"
    if not manifest_path.exists():
        subprocess.run(
            ["cargo", "run", "--release", "-p", "hand-nn", "--example", "emg_force", "--",
             "export", str(out)],
            cwd=REPO,
            check=True,
        )
    manifest = json.loads(manifest_path.read_text())

    def load(name):
        data = np.loadtxt(out / name, delimiter=",", skiprows=1, ndmin=2)
        return data[:, :-1], data[:, -1]

    def minmax(train):
        lo, hi = train.min(axis=0), train.max(axis=0)
        span = np.where(hi > lo, hi - lo, 1.0)
        return lo, span

    class CountingMLPRegressor(MLPRegressor):
        """MLPRegressor that counts the cost/gradient evaluations of lbfgs."""

        evaluations = 0

        def _loss_grad_lbfgs(self, *args, **kwargs):
            CountingMLPRegressor.evaluations += 1
            return super()._loss_grad_lbfgs(*args, **kwargs)

    def r2_of(o):
        v = o.get("test_r_squared")
        return float("nan") if v is None else v

    def cpu_of(o):
        v = o.get("train_cpu_seconds")
        return float("nan") if v is None else v

    print(f"scikit-learn {sklearn.__version__}, numpy {np.__version__}")
    print()
    variants = [o["label"] for o in manifest[0]["ours"]]
    for k, v in enumerate(variants):
        print(f"ours[{k}] = {v}")
    print()
    head = ("| split | train rows | test rows | sklearn MAE | sklearn R² | sklearn s | sklearn CPU s "
            "| sklearn iters | sklearn evals |")
    rule = "|---|---|---|---|---|---|---|---|---|"
    for k in range(len(variants)):
        head += (f" ours[{k}] MAE | ours[{k}] R² | ours[{k}] s | ours[{k}] CPU s "
                 f"| ours[{k}] epochs | ours[{k}] evals |")
        rule += "---|---|---|---|---|---|"
    print(head)
    print(rule)
    rows = []
    for s in manifest:
        x_train, y_train = load(s["train_csv"])
        x_test, y_test = load(s["test_csv"])
        lo, span = minmax(x_train)
        ylo, yspan = minmax(y_train[:, None])
        model = CountingMLPRegressor(hidden_layer_sizes=(10,), activation="logistic",
                                     solver="lbfgs", random_state=0)
        CountingMLPRegressor.evaluations = 0
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            start, cpu_start = time.perf_counter(), time.process_time()
            model.fit((x_train - lo) / span, (y_train - ylo[0]) / yspan[0])
            seconds = time.perf_counter() - start
            cpu = time.process_time() - cpu_start
        pred = model.predict((x_test - lo) / span) * yspan[0] + ylo[0]
        mae = float(np.mean(np.abs(pred - y_test)))
        r2 = float(r2_score(y_test, pred))
        rows.append((s, mae, seconds, cpu, r2))
        line = (f"| {s['tag']} | {s['n_train']} | {s['n_test']} | {mae:.4f} | {r2:.3f} | {seconds:.3f} "
                f"| {cpu:.3f} | {model.n_iter_} | {CountingMLPRegressor.evaluations} |")
        for o in s["ours"]:
            line += (f" {o['test_mae']:.4f} | {r2_of(o):.3f} | {o['train_seconds']:.3f} | {cpu_of(o):.3f} "
                     f"| {o['epochs']} | {o['evaluations']} |")
        print(line)
    print()
    print("| protocol | splits | trainer | mean test MAE ± sd | max MAE | min R² | MAE ≤ sklearn on "
          "| total train s | total train CPU s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for protocol in sorted({r[0]["protocol"] for r in rows}):
        sel = [r for r in rows if r[0]["protocol"] == protocol]
        n = len(sel)
        maes = [r[1] for r in sel]
        print(f"| {protocol} | {n} | sklearn MLPRegressor lbfgs | "
              f"{np.mean(maes):.4f} ± {np.std(maes, ddof=1):.4f} | {max(maes):.4f} | "
              f"{min(r[4] for r in sel):.3f} | "
              f"| {sum(r[2] for r in sel):.2f} | {sum(r[3] for r in sel):.2f} |")
        for k, v in enumerate(variants):
            ours = [r[0]["ours"][k]["test_mae"] for r in sel]
            better = sum(r[0]["ours"][k]["test_mae"] <= r[1] for r in sel)
            total = sum(r[0]["ours"][k]["train_seconds"] for r in sel)
            total_cpu = sum(cpu_of(r[0]["ours"][k]) for r in sel)
            min_r2 = min(r2_of(r[0]["ours"][k]) for r in sel)
            print(f"| {protocol} | {n} | ours: {v} | {np.mean(ours):.4f} ± "
                  f"{np.std(ours, ddof=1):.4f} | {max(ours):.4f} | {min_r2:.3f} | {better}/{n} "
                  f"| {total:.2f} | {total_cpu:.2f} |")
    # Paired differences (ours − sklearn) per split: mean and its standard error.
    print()
    print("| protocol | trainer | mean MAE difference ours − sklearn ± standard error |")
    print("|---|---|---|")
    for protocol in sorted({r[0]["protocol"] for r in rows}):
        sel = [r for r in rows if r[0]["protocol"] == protocol]
        for k, v in enumerate(variants):
            diff = np.array([r[0]["ours"][k]["test_mae"] - r[1] for r in sel])
            se = np.std(diff, ddof=1) / np.sqrt(len(diff))
            print(f"| {protocol} | ours: {v} | {diff.mean():+.4f} ± {se:.4f} |")


if __name__ == "__main__":
    main()
