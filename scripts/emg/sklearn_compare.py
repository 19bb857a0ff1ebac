#!/usr/bin/env python3
"""Compare our BFGS-trained MLP with scikit-learn's MLPRegressor on exactly
the same EMG features, targets and train/test splits.

Usage (from anywhere):

    python3 scripts/emg/sklearn_compare.py [EXPORT_DIR]

EXPORT_DIR defaults to <repo>/target/emg_export. If it holds no splits.json,
the Rust side writes it first:

    cargo run --release -p hand-nn --example emg_force -- export EXPORT_DIR

which stores, per split, <tag>_train.csv / <tag>_test.csv (32 features and
the per-recording normalised force) and, in splits.json, our test MAE and
training wall-clock time on that split.

The script creates its own virtual environment under <repo>/target/sklearn-venv
(pip install scikit-learn numpy) and re-runs itself there. scikit-learn gets
the same preprocessing as our trainer (min-max scaling of inputs and target
fitted on the training rows only) and is trained as specified:
MLPRegressor(hidden_layer_sizes=(10,), activation="logistic", solver="lbfgs")
with its defaults otherwise (max_iter=200, alpha=1e-4) and random_state=0.
BLAS is limited to one thread, as our trainer is single-threaded.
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
            [str(python), "-m", "pip", "install", "--quiet", "scikit-learn", "numpy"],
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

    print(f"scikit-learn {sklearn.__version__}, numpy {np.__version__}")
    print()
    variants = [o["label"] for o in manifest[0]["ours"]]
    for k, v in enumerate(variants):
        print(f"ours[{k}] = {v}")
    print()
    head = "| split | train rows | test rows | sklearn MAE | sklearn s | sklearn iters |"
    rule = "|---|---|---|---|---|---|"
    for k in range(len(variants)):
        head += f" ours[{k}] MAE | ours[{k}] s | ours[{k}] epochs |"
        rule += "---|---|---|"
    print(head)
    print(rule)
    rows = []
    for s in manifest:
        x_train, y_train = load(s["train_csv"])
        x_test, y_test = load(s["test_csv"])
        lo, span = minmax(x_train)
        ylo, yspan = minmax(y_train[:, None])
        model = MLPRegressor(hidden_layer_sizes=(10,), activation="logistic", solver="lbfgs",
                             random_state=0)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            start = time.perf_counter()
            model.fit((x_train - lo) / span, (y_train - ylo[0]) / yspan[0])
            seconds = time.perf_counter() - start
        pred = model.predict((x_test - lo) / span) * yspan[0] + ylo[0]
        mae = float(np.mean(np.abs(pred - y_test)))
        rows.append((s, mae, seconds))
        line = (f"| {s['tag']} | {s['n_train']} | {s['n_test']} | {mae:.4f} | {seconds:.3f} "
                f"| {model.n_iter_} |")
        for o in s["ours"]:
            line += f" {o['test_mae']:.4f} | {o['train_seconds']:.3f} | {o['epochs']} |"
        print(line)
    print()
    print("| protocol | splits | trainer | mean test MAE | MAE ≤ sklearn on | total train s |")
    print("|---|---|---|---|---|---|")
    for protocol in sorted({s["protocol"] for s, _, _ in rows}):
        sel = [(s, m, t) for s, m, t in rows if s["protocol"] == protocol]
        n = len(sel)
        print(f"| {protocol} | {n} | sklearn MLPRegressor lbfgs | "
              f"{np.mean([m for _, m, _ in sel]):.4f} | | {sum(t for _, _, t in sel):.2f} |")
        for k, v in enumerate(variants):
            ours = np.mean([s["ours"][k]["test_mae"] for s, _, _ in sel])
            better = sum(s["ours"][k]["test_mae"] <= m for s, m, _ in sel)
            total = sum(s["ours"][k]["train_seconds"] for s, _, _ in sel)
            print(f"| {protocol} | {n} | ours: {v} | {ours:.4f} | {better}/{n} | {total:.2f} |")


if __name__ == "__main__":
    main()
