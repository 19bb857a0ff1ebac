"""Fixtures of the dexhand Python tests: the shared hand models and seeded states."""

import pathlib
import subprocess

import numpy as np
import pytest

import dexhand

REPO = pathlib.Path(__file__).resolve().parents[2]


def shared_dir() -> pathlib.Path:
    """The third-party data folder by the project's one rule (scripts/shared_dir.sh)."""
    out = subprocess.run(
        [str(REPO / "scripts" / "shared_dir.sh")], check=True, capture_output=True, text=True
    )
    return pathlib.Path(out.stdout.strip())


URDFS = {
    "allegro": ("allegro_hand", "allegro_hand_right.urdf"),
    "leap": ("leap_hand", "leap_hand_right.urdf"),
}


@pytest.fixture(scope="session")
def shared() -> pathlib.Path:
    return shared_dir()


def urdf_path(name: str) -> pathlib.Path:
    folder, file = URDFS[name]
    return shared_dir() / "models" / folder / file


def random_states(model: dexhand.Model, count: int, seed: int):
    """(Q, QD, QDD) of `count` states: q uniform within the limits (dexhand's
    draw), q̇ and q̈ uniform in [-2, 2] (numpy)."""
    rng = np.random.default_rng(seed)
    q = np.stack([model.random_configuration(rng) for _ in range(count)])
    qd = rng.uniform(-2.0, 2.0, size=q.shape)
    qdd = rng.uniform(-2.0, 2.0, size=q.shape)
    return q, qd, qdd
