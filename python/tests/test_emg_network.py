"""dexhand.EmgNetwork.train: hand-nn's trainer from numpy arrays. With the
same data and seed it gives the network `dexhand emg-force train-features`
trains, bit for bit; it fits a linear map; bad arrays and options raise
before training."""

import json
import subprocess

import numpy as np
import pytest

import dexhand

from conftest import shared_dir
from test_against_cli import cli


def rms_windows(window: int = 100, hop: int = 50):
    """RMS of the 8 EMG channels over windows of the shared recording 01 and
    the mean grip force of each window: X (N, 8), Y (N,)."""
    raw = np.loadtxt(shared_dir() / "data" / "emg_grip_force" / "raw" / "01.csv",
                     delimiter=",", skiprows=1)
    starts = range(0, len(raw) - window + 1, hop)
    x = np.array([np.sqrt(np.mean(raw[s:s + window, 1:9] ** 2, axis=0)) for s in starts])
    y = np.array([np.mean(raw[s:s + window, 0]) for s in starts])
    return x, y


def cli_train(tmp_path, x, y, *options):
    table = tmp_path / "features.csv"
    y2 = y.reshape(len(y), -1)
    header = ",".join([f"x{j}" for j in range(x.shape[1])] + [f"y{k}" for k in range(y2.shape[1])])
    np.savetxt(table, np.hstack([x, y2]), delimiter=",", fmt="%.17g", header=header, comments="")
    out = tmp_path / "cli.json"
    subprocess.run([str(cli()), "emg-force", "train-features", str(table), "--targets",
                    str(y2.shape[1]), *options, "-o", str(out)], check=True, capture_output=True)
    return out


@pytest.mark.parametrize("python_options, cli_options, two_targets", [
    ({"seed": 3}, ["--seed", "3"], False),
    ({"hidden": 5, "max_epochs": 25}, ["--hidden", "5", "--quick"], False),
    ({"seed": 11}, ["--seed", "11"], True),
])
def test_the_network_is_the_clis_bit_for_bit(python_options, cli_options, two_targets, tmp_path):
    x, y = rms_windows()
    if two_targets:
        y = np.stack([y, x[:, 0] * x[:, 1]], axis=1)
    network, report = dexhand.EmgNetwork.train(x, y, **python_options)
    theirs = dexhand.EmgNetwork.load(cli_train(tmp_path, x, y, *cli_options))
    assert json.loads(network.to_json()) == json.loads(theirs.to_json())
    assert np.array_equal(network.predict(x), theirs.predict(x))
    assert report["epochs"] >= 1


def test_the_report_carries_the_cost_history_and_the_validation_error():
    x, y = rms_windows()
    network, report = dexhand.EmgNetwork.train(x, y, seed=1)
    epochs = report["epochs"]
    assert report["train_cost"].shape == (epochs + 1,)
    assert report["validation_cost"].shape == (epochs + 1,)
    assert report["grad_norm"].shape == (epochs + 1,)
    best = report["best_epoch"]
    assert report["validation_mse"] == report["validation_cost"][best]
    assert report["validation_mse"] == np.min(report["validation_cost"])
    assert report["train_mse"] == report["train_cost"][best] < report["train_cost"][0]
    assert report["stop_reason"] in ("max_epochs", "validation_failures", "min_gradient", "goal",
                                     "line_search_failed")
    n = len(x)
    assert len(report["validation_indices"]) == round(0.15 * n)
    assert sorted(report["train_indices"] + report["validation_indices"]) == list(range(n))
    assert (network.inputs, network.outputs) == (8, 1)
    assert network.predict(x).shape == (n, 1)


def linear_map(n: int, seed: int):
    rng = np.random.default_rng(seed)
    a = np.array([[1.5, -0.5], [0.25, 2.0], [-1.0, 0.75]])
    x = rng.uniform(-1.0, 1.0, size=(n, 3))
    return x, x @ a + np.array([0.5, -1.0])


def test_a_linear_map_is_learnt():
    x, y = linear_map(300, seed=5)
    x_test, y_test = linear_map(100, seed=6)
    # The default network (10 sigmoid neurons), no early stopping: an affine
    # map is smooth, 1000 BFGS epochs bring the test RMS error below 1e-3 of
    # the targets' range (2e-4 measured; 5.6e-3 after 500 epochs).
    network, report = dexhand.EmgNetwork.train(x, y, validation="none", max_epochs=1000)
    error = network.predict(x_test) - y_test
    assert np.sqrt(np.mean(error**2)) / np.ptp(y) < 1e-3, (report["stop_reason"], report["epochs"])
    assert np.max(np.abs(error)) / np.ptp(y) < 5e-3
    assert report["validation_mse"] is None and report["validation_cost"].shape == (0,)
    # A linear hidden layer makes the network an affine map: BFGS solves the
    # least-squares problem to round-off (3.6e-14 measured) in ~50 epochs.
    linear, report = dexhand.EmgNetwork.train(x, y, hidden=[4], activation="linear",
                                              validation="none", max_epochs=500, min_grad=1e-13)
    assert report["stop_reason"] == "min_gradient"
    assert np.max(np.abs(linear.predict(x_test) - y_test)) < 1e-10


def test_save_load_and_json_round_trip(tmp_path):
    x, y = linear_map(60, seed=1)
    network, _ = dexhand.EmgNetwork.train(x, y, hidden=(3, 2), optimiser="lbfgs", memory=5,
                                          validation="tail", validation_fraction=0.2,
                                          max_epochs=30)
    path = tmp_path / "net.json"
    network.save(path)
    for other in (dexhand.EmgNetwork.load(path), dexhand.EmgNetwork.from_json(network.to_json())):
        assert np.array_equal(other.predict(x), network.predict(x))
    assert json.loads(path.read_text())["format"] == "dexhand-mlp"


X, Y = linear_map(20, seed=2)


@pytest.mark.parametrize("features, targets, error, match", [
    (X.astype(np.float32), Y, dexhand.DtypeError, "features must have dtype float64"),
    (X.tolist(), Y, dexhand.DtypeError, "features must be a numpy float64 array"),
    (X[:, :, None], Y, dexhand.ShapeError, r"features has shape \(20, 3, 1\)"),
    (X, Y[:19], dexhand.ShapeError, r"targets has shape \(19, 2\), expected \(20, N\)"),
    (np.where(np.arange(60).reshape(20, 3) == 7, np.nan, X), Y, dexhand.NonFiniteError,
     r"features\[2, 1\] is NaN"),
    (X, np.where(np.arange(40).reshape(20, 2) == 3, np.inf, Y), dexhand.NonFiniteError,
     r"targets\[1, 1\] is inf"),
    (np.zeros((0, 3)), np.zeros((0, 2)), dexhand.ShapeError, "features is empty"),
    (np.zeros((5, 0)), np.zeros((5, 1)), dexhand.ShapeError, "features is empty"),
    (X, np.zeros((20, 0)), dexhand.ShapeError, "targets is empty"),
])
def test_bad_arrays_raise_before_training(features, targets, error, match):
    with pytest.raises(error, match=match):
        dexhand.EmgNetwork.train(features, targets)


@pytest.mark.parametrize("options, match", [
    ({"hidden": 0}, "hidden must hold sizes ≥ 1"),
    ({"hidden": "ten"}, "hidden must be an int or a sequence"),
    ({"activation": "relu"}, "activation must be sigmoid, tanh or linear"),
    ({"output_activation": "softmax"}, "output_activation must be"),
    ({"validation": "kfold"}, "validation must be random, tail or none"),
    ({"validation_fraction": 1.5}, r"validation_fraction must be in \(0, 1\)"),
    ({"optimiser": "adam"}, "optimiser must be bfgs or lbfgs"),
    ({"memory": 5}, "memory is an option of optimiser=\"lbfgs\""),
    ({"max_fail": 0}, "max_fail"),
    ({"min_grad": -1.0}, "min_grad"),
])
def test_bad_options_raise_an_input_error_naming_the_option(options, match):
    with pytest.raises(dexhand.InputError, match=match):
        dexhand.EmgNetwork.train(X, Y, **options)


def test_the_predicted_features_are_checked():
    network, _ = dexhand.EmgNetwork.train(X, Y, max_epochs=5)
    with pytest.raises(dexhand.ShapeError, match=r"features has shape \(20, 2\), expected \(N, 3\)"):
        network.predict(X[:, :2])
    with pytest.raises(dexhand.NonFiniteError):
        network.predict(np.full((1, 3), np.nan))
