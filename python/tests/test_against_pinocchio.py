"""dexhand's values on Allegro and LEAP against Pinocchio (`pin` from PyPI),
an independent implementation reading the same URDF with its own parser."""

import numpy as np
import pinocchio as pin
import pytest

import dexhand

from conftest import random_states, urdf_path

# Both sides compute in float64 with different operation orders.
TOL = 1e-10


class Pair:
    """A hand loaded by dexhand and by Pinocchio, with the map between
    dexhand's coordinate order and Pinocchio's idx_q (matched by joint name)."""

    def __init__(self, name: str):
        path = str(urdf_path(name))
        self.dex = dexhand.Model.from_urdf(path)
        self.pin = pin.buildModelFromUrdf(path)
        self.data = self.pin.createData()
        assert self.pin.nq == self.dex.nq, "both parsers find the same coordinates"
        # pin_of[i] = Pinocchio's index of dexhand's coordinate i.
        self.pin_of = np.array(
            [self.pin.joints[self.pin.getJointId(n)].idx_q for n in self.dex.coordinate_names]
        )

    def to_pin(self, x: np.ndarray) -> np.ndarray:
        out = np.empty_like(x)
        out[self.pin_of] = x
        return out

    def from_pin(self, x: np.ndarray) -> np.ndarray:
        """A Pinocchio vector (or matrix columns/rows) in dexhand's order."""
        return x[self.pin_of]


@pytest.fixture(scope="module", params=["allegro", "leap"])
def pair(request) -> Pair:
    return Pair(request.param)


def states(pair: Pair, seed: int = 2026, count: int = 6):
    q, qd, qdd = random_states(pair.dex, count, seed)
    return list(zip(q, qd, qdd))


def test_the_coordinates_are_matched_by_name_not_by_position(pair):
    # The map is not the identity on these hands (Pinocchio orders the
    # thumb differently), so a wrong permutation would fail the tests below.
    assert not np.array_equal(pair.pin_of, np.arange(pair.dex.nq))
    assert sorted(pair.pin_of) == list(range(pair.dex.nq))


def test_rnea_crba_aba_gravity_coriolis_equal_pinocchio(pair):
    for q, qd, qdd in states(pair):
        qp, qdp, qddp = pair.to_pin(q), pair.to_pin(qd), pair.to_pin(qdd)
        tau_pin = pin.rnea(pair.pin, pair.data, qp, qdp, qddp)
        tau = dexhand.rnea(pair.dex, q, qd, qdd)
        np.testing.assert_allclose(tau, pair.from_pin(tau_pin), rtol=0, atol=TOL)

        m_pin = pin.crba(pair.pin, pair.data, qp)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        m = dexhand.crba(pair.dex, q)
        np.testing.assert_allclose(m, m_pin[np.ix_(pair.pin_of, pair.pin_of)], rtol=0, atol=TOL)

        qdd_pin = pin.aba(pair.pin, pair.data, qp, qdp, pair.to_pin(tau))
        np.testing.assert_allclose(
            dexhand.aba(pair.dex, q, qd, tau), pair.from_pin(qdd_pin), rtol=0, atol=1e-7
        )
        # ABA inverts RNEA.
        np.testing.assert_allclose(dexhand.aba(pair.dex, q, qd, tau), qdd, rtol=0, atol=1e-7)

        g_pin = pin.computeGeneralizedGravity(pair.pin, pair.data, qp)
        np.testing.assert_allclose(dexhand.gravity(pair.dex, q), pair.from_pin(g_pin), atol=TOL)

        nle_pin = pin.nonLinearEffects(pair.pin, pair.data, qp, qdp)
        np.testing.assert_allclose(
            dexhand.nonlinear_effects(pair.dex, q, qd), pair.from_pin(nle_pin), atol=TOL
        )

        c_pin = pin.computeCoriolisMatrix(pair.pin, pair.data, qp, qdp)
        np.testing.assert_allclose(
            dexhand.coriolis_matrix(pair.dex, q, qd),
            c_pin[np.ix_(pair.pin_of, pair.pin_of)],
            atol=TOL,
        )


def test_energies_equal_pinocchio(pair):
    for q, qd, _ in states(pair, seed=7):
        qp, qdp = pair.to_pin(q), pair.to_pin(qd)
        t_pin = pin.computeKineticEnergy(pair.pin, pair.data, qp, qdp)
        v_pin = pin.computePotentialEnergy(pair.pin, pair.data, qp)
        assert dexhand.kinetic_energy(pair.dex, q, qd) == pytest.approx(t_pin, abs=TOL)
        assert dexhand.potential_energy(pair.dex, q) == pytest.approx(v_pin, abs=TOL)


def test_frame_poses_equal_pinocchio(pair):
    names = [n for n in pair.dex.frame_names if pair.pin.existFrame(n)]
    # Every body and tip frame of dexhand is one of Pinocchio's link frames.
    assert len(names) == len(pair.dex.frame_names)
    for q, _, _ in states(pair, seed=11):
        poses = dexhand.forward_kinematics(pair.dex, q)
        assert poses.shape == (len(pair.dex.frame_names), 4, 4)
        pin.framesForwardKinematics(pair.pin, pair.data, pair.to_pin(q))
        for i, name in enumerate(pair.dex.frame_names):
            expected = pair.data.oMf[pair.pin.getFrameId(name)].homogeneous
            np.testing.assert_allclose(poses[i], expected, atol=TOL, err_msg=name)
            np.testing.assert_array_equal(dexhand.frame_placement(pair.dex, q, name), poses[i])


def test_tip_jacobians_and_their_time_variation_equal_pinocchio(pair):
    world_aligned = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for q, qd, _ in states(pair, seed=13):
        qp, qdp = pair.to_pin(q), pair.to_pin(qd)
        pin.computeJointJacobiansTimeVariation(pair.pin, pair.data, qp, qdp)
        pin.updateFramePlacements(pair.pin, pair.data)
        for tip in pair.dex.tip_frames:
            fid = pair.pin.getFrameId(tip)
            j_pin = pin.getFrameJacobian(pair.pin, pair.data, fid, world_aligned)
            j = dexhand.compute_frame_jacobian(pair.dex, q, tip)
            assert j.shape == (6, pair.dex.nq)
            np.testing.assert_allclose(j, j_pin[:, pair.pin_of], atol=TOL, err_msg=tip)
            jd_pin = pin.getFrameJacobianTimeVariation(pair.pin, pair.data, fid, world_aligned)
            jd = dexhand.frame_jacobian_time_variation(pair.dex, q, qd, tip)
            np.testing.assert_allclose(jd, jd_pin[:, pair.pin_of], atol=TOL, err_msg=tip)
        # A frame given by index is the same frame.
        index = pair.dex.frame_index(pair.dex.tip_frames[0])
        np.testing.assert_array_equal(
            dexhand.compute_frame_jacobian(pair.dex, q, index),
            dexhand.compute_frame_jacobian(pair.dex, q, pair.dex.tip_frames[0]),
        )


def test_limits_equal_pinocchio(pair):
    np.testing.assert_array_equal(
        pair.dex.lower_limits, pair.from_pin(pair.pin.lowerPositionLimit)
    )
    np.testing.assert_array_equal(
        pair.dex.upper_limits, pair.from_pin(pair.pin.upperPositionLimit)
    )
    np.testing.assert_array_equal(pair.dex.velocity_limits, pair.from_pin(pair.pin.velocityLimit))
    np.testing.assert_array_equal(pair.dex.effort_limits, pair.from_pin(pair.pin.effortLimit))


def symmetric_from_upper(m: np.ndarray) -> np.ndarray:
    """A symmetric matrix of which Pinocchio filled only the upper triangle."""
    return np.triu(m) + np.triu(m, 1).T


def assert_close_relative(actual, expected, rtol, err_msg=""):
    """|actual − expected| ≤ rtol · max(max |expected|, 1) entrywise."""
    scale = max(np.abs(expected).max(), 1.0)
    np.testing.assert_allclose(actual, expected, rtol=0, atol=rtol * scale, err_msg=err_msg)


def test_rnea_derivatives_equal_pinocchios_compute_rnea_derivatives(pair):
    square = np.ix_(pair.pin_of, pair.pin_of)
    for q, qd, qdd in states(pair, seed=17):
        dq_pin, dqd_pin, _ = pin.computeRNEADerivatives(
            pair.pin, pair.data, pair.to_pin(q), pair.to_pin(qd), pair.to_pin(qdd)
        )
        dq, dqd = dexhand.rnea_derivatives(pair.dex, q, qd, qdd)
        assert dq.shape == dqd.shape == (pair.dex.nq, pair.dex.nq)
        assert_close_relative(dq, dq_pin[square], 1e-10, "dtau/dq")
        assert_close_relative(dqd, dqd_pin[square], 1e-10, "dtau/dqd")


def test_aba_derivatives_equal_pinocchios_compute_aba_derivatives(pair):
    square = np.ix_(pair.pin_of, pair.pin_of)
    for q, qd, _ in states(pair, seed=19):
        # A τ of the size of the gravity torques, so that q̈ is moderate.
        tau = 0.5 * dexhand.gravity(pair.dex, q)
        dq_pin, dqd_pin, minv_pin = pin.computeABADerivatives(
            pair.pin, pair.data, pair.to_pin(q), pair.to_pin(qd), pair.to_pin(tau)
        )
        dq, dqd, dtau = dexhand.aba_derivatives(pair.dex, q, qd, tau)
        # M⁻¹ of a light hand has entries ~1e5: relative to the largest entry.
        assert_close_relative(dtau, symmetric_from_upper(minv_pin)[square], 1e-9, "dqdd/dtau")
        assert_close_relative(dq, dq_pin[square], 1e-9, "dqdd/dq")
        assert_close_relative(dqd, dqd_pin[square], 1e-9, "dqdd/dqd")
