"""dexhand.rnea_derivatives and dexhand.aba_derivatives against central
finite differences of dexhand.rnea and dexhand.forward_dynamics on hands
with mimic couplings (Pinocchio has no mimic joints to compare with; the
hands without are in test_against_pinocchio.py).

Step h = 1e-5: truncation ~h², rounding ~1e-16/h of the function's size;
an entry passes when |analytic − FD| ≤ 1e-6 · max(max |analytic|, 1e-3)."""

import numpy as np
import pytest

import dexhand

H = 1e-5
TOL = 1e-6
COUPLED = ["seed_finger_coupled", "biomimetic_hand"]


@pytest.fixture(scope="module", params=COUPLED)
def coupled(request) -> dexhand.Model:
    model = dexhand.builtin(request.param)
    assert model.nj > model.nq, "the model has mimic joints"
    return model


def states(model: dexhand.Model, seed: int, count: int = 3):
    """q within the limits, |q̇| in [0.2, 2] (away from the friction's jump
    at θ̇ = 0), q̈ in [−2, 2], τ in [−0.5, 0.5]."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        q = model.random_configuration(rng)
        qd = rng.choice([-1.0, 1.0], size=model.nq) * rng.uniform(0.2, 2.0, size=model.nq)
        yield q, qd, rng.uniform(-2.0, 2.0, model.nq), rng.uniform(-0.5, 0.5, model.nq)


def central_differences(f, x: np.ndarray) -> np.ndarray:
    columns = []
    for c in range(x.size):
        step = np.zeros_like(x)
        step[c] = H
        columns.append((f(x + step) - f(x - step)) / (2 * H))
    return np.stack(columns, axis=1)


def assert_matches(analytic: np.ndarray, fd: np.ndarray, what: str):
    scale = max(np.abs(analytic).max(), 1e-3)
    assert np.abs(analytic - fd).max() <= TOL * scale, what


def test_rnea_derivatives_are_the_finite_differences_of_rnea(coupled):
    for q, qd, qdd, _ in states(coupled, seed=23):
        dq, dqd = dexhand.rnea_derivatives(coupled, q, qd, qdd)
        assert_matches(dq, central_differences(lambda x: dexhand.rnea(coupled, x, qd, qdd), q), "dq")
        assert_matches(
            dqd, central_differences(lambda x: dexhand.rnea(coupled, q, x, qdd), qd), "dqd"
        )
        # Not trivially zero: the couplings move every coordinate.
        assert np.abs(dq).max() > 0 and np.abs(dqd).max() > 0


def test_aba_derivatives_are_the_finite_differences_of_forward_dynamics(coupled):
    def fd(q, qd, tau):
        return dexhand.forward_dynamics(coupled, q, qd, tau)

    for q, qd, _, tau in states(coupled, seed=29):
        dq, dqd, dtau = dexhand.aba_derivatives(coupled, q, qd, tau)
        assert_matches(dq, central_differences(lambda x: fd(x, qd, tau), q), "dq")
        assert_matches(dqd, central_differences(lambda x: fd(q, x, tau), qd), "dqd")
        assert_matches(dtau, central_differences(lambda x: fd(q, qd, x), tau), "dtau")
        # ∂q̈/∂τ is M⁻¹ of crba's M (armature included).
        np.testing.assert_allclose(
            dtau @ dexhand.crba(coupled, q), np.eye(coupled.nq), rtol=0, atol=1e-9
        )
