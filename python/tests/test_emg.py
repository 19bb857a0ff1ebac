"""dexhand.EmgForceModel: a model fitted by `dexhand emg-force fit` loads,
saves and predicts in Python exactly as `dexhand emg-force predict` does."""

import csv
import subprocess

import numpy as np
import pytest

import dexhand

from conftest import shared_dir
from test_against_cli import cli


@pytest.fixture(scope="module")
def fitted(tmp_path_factory):
    folder = tmp_path_factory.mktemp("emg")
    data = shared_dir() / "data" / "emg_grip_force" / "raw"
    model = folder / "model.json"
    subprocess.run(
        [str(cli()), "emg-force", "fit", "--quick", "--data", str(data), "-o", str(model)],
        check=True, capture_output=True,
    )
    return data, model, folder


def test_predictions_equal_the_clis(fitted):
    data, model_path, folder = fitted
    recording = data / "01.csv"
    predictions = folder / "pred.csv"
    subprocess.run(
        [str(cli()), "emg-force", "predict", "--model", str(model_path), "--data", str(recording),
         "--out", str(predictions)],
        check=True, capture_output=True,
    )
    with open(predictions) as f:
        rows = list(csv.DictReader(f))
    emg = np.loadtxt(recording, delimiter=",", skiprows=1)[:, 1:9].copy()
    model = dexhand.EmgForceModel.load(str(model_path))
    out = model.predict(emg, sample_rate_hz=200.0)
    assert len(out["force"]) == len(rows) > 100
    np.testing.assert_array_equal(out["force"], [float(r["force_predicted"]) for r in rows])
    np.testing.assert_array_equal(out["time"], [float(r["t_s"]) for r in rows])


def test_save_load_and_json_round_trip(fitted, tmp_path):
    _, model_path, _ = fitted
    model = dexhand.EmgForceModel.load(str(model_path))
    copy_path = tmp_path / "copy.json"
    model.save(str(copy_path))
    again = dexhand.EmgForceModel.load(str(copy_path))
    emg = np.random.default_rng(0).normal(0.0, 20.0, size=(2000, 8))
    np.testing.assert_array_equal(model.predict(emg)["force"], again.predict(emg)["force"])
    from_text = dexhand.EmgForceModel.from_json(model.to_json())
    np.testing.assert_array_equal(model.predict(emg)["force"], from_text.predict(emg)["force"])


def test_bad_emg_input_is_refused(fitted, tmp_path):
    _, model_path, _ = fitted
    model = dexhand.EmgForceModel.load(str(model_path))
    with pytest.raises(dexhand.ShapeError, match=r"emg has shape \(100, 7\), expected \(N, 8\)"):
        model.predict(np.zeros((100, 7)))
    with pytest.raises(dexhand.InputError, match="sample_rate_hz must be finite and > 0"):
        model.predict(np.zeros((1000, 8)), sample_rate_hz=0.0)
    with pytest.raises(dexhand.ModelError, match="cannot access .*missing.json"):
        dexhand.EmgForceModel.load(str(tmp_path / "missing.json"))
    with pytest.raises(dexhand.Error):
        dexhand.EmgForceModel.from_json('{"format": "something else"}')
