"""dexhand.batch: every row equals the per-state call.

RNEA, CRBA and ABA run on hand_dynamics::batch (SIMD lanes across states,
the same formulas with the world rotations composed in another order and
ABA dividing through 1/D), so they equal the per-state calls to rounding:
|batch − per state| ≤ 1e-12 · max(1, max |per-state row|) for τ and M,
1e-9 for q̈ (which carries M⁻¹), the tolerances of the Rust batch tests
(hand-dynamics/tests/suite/batch.rs). Every other batched function is a
loop over the per-state call and equals it bit for bit.
"""

import numpy as np
import pytest

import dexhand

from conftest import random_states, urdf_path

MODELS = ["seed_hand", "seed_finger_coupled", "allegro", "leap"]


def load(name: str) -> dexhand.Model:
    if name in ("allegro", "leap"):
        return dexhand.Model.from_urdf(str(urdf_path(name)))
    return dexhand.builtin(name)


@pytest.fixture(scope="module", params=MODELS)
def model(request) -> dexhand.Model:
    return load(request.param)


# More states than rayon's smallest task (64) and than a SIMD task (256), and
# not a multiple of the lane count, so that several threads, several working
# buffers and a short last block take part.
N = 301


def assert_rounding_equal(batch_row, state_row, tolerance):
    """|batch − per state| ≤ tolerance · max(1, max |per state|)."""
    scale = max(1.0, float(np.max(np.abs(state_row))))
    np.testing.assert_allclose(batch_row, state_row, rtol=0, atol=tolerance * scale)


def test_batched_rnea_crba_gravity_nle_equal_the_per_state_calls(model):
    q, qd, qdd = random_states(model, N, seed=3)
    tau = dexhand.batch.rnea(model, q, qd, qdd)
    mass = dexhand.batch.crba(model, q)
    grav = dexhand.batch.gravity(model, q)
    nle = dexhand.batch.nonlinear_effects(model, q, qd)
    assert tau.shape == (N, model.nq) and tau.dtype == np.float64
    assert mass.shape == (N, model.nq, model.nq)
    for i in range(N):
        assert_rounding_equal(tau[i], dexhand.rnea(model, q[i], qd[i], qdd[i]), 1e-12)
        assert_rounding_equal(mass[i], dexhand.crba(model, q[i]), 1e-12)
        np.testing.assert_array_equal(grav[i], dexhand.gravity(model, q[i]))
        np.testing.assert_array_equal(nle[i], dexhand.nonlinear_effects(model, q[i], qd[i]))
    # Different states give different rows (the rows are not one state repeated).
    assert not np.array_equal(tau[0], tau[1])


def test_batched_forward_dynamics_and_aba_equal_the_per_state_calls(model):
    q, qd, tau = random_states(model, N, seed=4)
    fd = dexhand.batch.forward_dynamics(model, q, qd, tau)
    for i in range(N):
        np.testing.assert_array_equal(fd[i], dexhand.forward_dynamics(model, q[i], qd[i], tau[i]))
    if model.nq == model.nj:
        qdd = dexhand.batch.aba(model, q, qd, tau)
        for i in range(N):
            assert_rounding_equal(qdd[i], dexhand.aba(model, q[i], qd[i], tau[i]), 1e-9)
    else:
        with pytest.raises(dexhand.UnsupportedError, match="state .*coupled"):
            dexhand.batch.aba(model, q, qd, tau)


def test_batched_derivatives_equal_the_per_state_calls_bit_for_bit(model):
    q, qd, qdd = random_states(model, N, seed=8)
    tau = 0.1 * qdd
    dq, dqd = dexhand.batch.rnea_derivatives(model, q, qd, qdd)
    fq, fqd, ftau = dexhand.batch.aba_derivatives(model, q, qd, tau)
    for m in (dq, dqd, fq, fqd, ftau):
        assert m.shape == (N, model.nq, model.nq) and m.dtype == np.float64
    for i in range(N):
        rq, rqd = dexhand.rnea_derivatives(model, q[i], qd[i], qdd[i])
        np.testing.assert_array_equal(dq[i], rq)
        np.testing.assert_array_equal(dqd[i], rqd)
        aq, aqd, atau = dexhand.aba_derivatives(model, q[i], qd[i], tau[i])
        np.testing.assert_array_equal(fq[i], aq)
        np.testing.assert_array_equal(fqd[i], aqd)
        np.testing.assert_array_equal(ftau[i], atau)
    assert not np.array_equal(dq[0], dq[1])


def test_non_contiguous_inputs_give_the_same_rows():
    model = dexhand.builtin("seed_hand")
    q, qd, qdd = random_states(model, 40, seed=5)
    wide = np.zeros((40, 2 * model.nq))
    wide[:, ::2] = q
    strided = wide[:, ::2]
    assert not strided.flags.c_contiguous
    np.testing.assert_array_equal(
        dexhand.batch.rnea(model, strided, qd, qdd), dexhand.batch.rnea(model, q, qd, qdd)
    )
    np.testing.assert_array_equal(
        dexhand.rnea(model, strided[7], qd[7], qdd[7]), dexhand.rnea(model, q[7], qd[7], qdd[7])
    )


def test_an_empty_batch_gives_empty_results():
    model = dexhand.builtin("seed_finger")
    empty = np.zeros((0, model.nq))
    assert dexhand.batch.rnea(model, empty, empty, empty).shape == (0, model.nq)
    assert dexhand.batch.crba(model, empty).shape == (0, model.nq, model.nq)
    for m in dexhand.batch.aba_derivatives(model, empty, empty, empty):
        assert m.shape == (0, model.nq, model.nq)


def test_batched_calls_check_every_argument():
    model = dexhand.builtin("seed_hand")
    q, qd, qdd = random_states(model, 10, seed=6)
    with pytest.raises(dexhand.ShapeError, match=r"QD has shape \(9, 20\), expected \(10, 20\)"):
        dexhand.batch.rnea(model, q, qd[:9], qdd)
    with pytest.raises(dexhand.ShapeError, match=r"Q has shape \(20,\), expected \(N, 20\)"):
        dexhand.batch.crba(model, q[0])
    bad = qdd.copy()
    bad[4, 17] = np.inf
    with pytest.raises(dexhand.NonFiniteError, match=r"QDD\[4, 17\] is inf"):
        dexhand.batch.rnea(model, q, qd, bad)
    with pytest.raises(dexhand.DtypeError, match="Q must have dtype float64, got float32"):
        dexhand.batch.gravity(model, q.astype(np.float32))
    with pytest.raises(dexhand.ShapeError, match=r"QDD has shape \(10, 19\), expected \(10, 20\)"):
        dexhand.batch.rnea_derivatives(model, q, qd, qdd[:, :19])
    with pytest.raises(dexhand.ShapeError, match=r"TAU has shape \(9, 20\), expected \(10, 20\)"):
        dexhand.batch.aba_derivatives(model, q, qd, qdd[:9])
    with pytest.raises(dexhand.NonFiniteError, match=r"QDD\[4, 17\] is inf"):
        dexhand.batch.rnea_derivatives(model, q, qd, bad)
