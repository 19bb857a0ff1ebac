"""IK reaches targets made by forward kinematics; dexterity equals numpy's
SVD of the finger Jacobian, itself the tip Jacobian's columns."""

import numpy as np
import pytest

import dexhand


@pytest.fixture(scope="module")
def hand() -> dexhand.Model:
    return dexhand.builtin("seed_hand")


def test_ik_reaches_fingertip_positions_of_a_posture_within_the_limits(hand):
    goal = hand.random_configuration(21)
    poses = dexhand.forward_kinematics(hand, goal)
    targets = [(tip, poses[hand.frame_index(tip)][:3, 3].copy()) for tip in hand.tip_frames]
    q, report = dexhand.inverse_kinematics(hand, hand.neutral(), targets)
    assert report["converged"] and report["max_position_error"] < 1e-9
    assert report["initial_cost"] > 1e-6 > report["cost"]
    assert np.all((hand.lower_limits <= q) & (q <= hand.upper_limits))
    reached = dexhand.forward_kinematics(hand, q)
    for tip, target in targets:
        np.testing.assert_allclose(reached[hand.frame_index(tip)][:3, 3], target, atol=1e-9)


def test_ik_with_a_full_pose_target():
    finger = dexhand.builtin("seed_finger")
    goal = finger.random_configuration(3)
    tip = finger.tip_frames[0]
    pose = dexhand.frame_placement(finger, goal, tip)
    q, report = dexhand.inverse_kinematics(finger, finger.neutral(), [(tip, pose)])
    assert report["converged"], report
    np.testing.assert_allclose(dexhand.frame_placement(finger, q, tip), pose, atol=1e-7)


def test_an_unreachable_target_is_reported_not_raised(hand):
    far = np.array([5.0, 5.0, 5.0])
    q, report = dexhand.inverse_kinematics(hand, hand.neutral(), [(hand.tip_frames[1], far)])
    assert not report["converged"] and report["max_position_error"] > 4.0
    assert np.all(np.isfinite(q))


def test_ik_refuses_bad_targets(hand):
    with pytest.raises(dexhand.ShapeError, match=r"targets\[0\] has shape \(2,\)"):
        dexhand.inverse_kinematics(hand, hand.neutral(), [("index_tip", np.zeros(2))])
    not_a_rotation = np.eye(4)
    not_a_rotation[0, 0] = 2.0
    with pytest.raises(dexhand.InputError, match=r"targets\[0\] is not a homogeneous pose"):
        dexhand.inverse_kinematics(hand, hand.neutral(), [("index_tip", not_a_rotation)])
    with pytest.raises(dexhand.UnknownNameError, match="unknown frame `nail`"):
        dexhand.inverse_kinematics(hand, hand.neutral(), [("nail", np.zeros(3))])
    with pytest.raises(dexhand.ShapeError, match=r"weights has shape \(2,\), expected \(1,\)"):
        dexhand.inverse_kinematics(
            hand, hand.neutral(), [("index_tip", np.zeros(3))], weights=np.ones(2)
        )


def test_finger_jacobian_is_the_tip_jacobian_on_the_fingers_coordinates(hand):
    q = hand.random_configuration(8)
    for finger, tip in zip(hand.fingers, hand.tip_frames):
        full = dexhand.compute_frame_jacobian(hand, q, tip)
        used = np.flatnonzero(np.any(full != 0.0, axis=0))
        np.testing.assert_array_equal(dexhand.finger_jacobian(hand, q, finger), full[:3, used])
        np.testing.assert_array_equal(dexhand.finger_jacobian(hand, q, finger, full=True), full[:, used])


def test_dexterity_equals_numpys_svd(hand):
    q = hand.random_configuration(9)
    for finger in hand.fingers:
        j = dexhand.finger_jacobian(hand, q, finger)
        sigma = np.linalg.svd(j, compute_uv=False)
        d = dexhand.dexterity(hand, q, finger)
        np.testing.assert_allclose(d["singular_values"], sigma, rtol=1e-12)
        assert d["inverse_condition"] == pytest.approx(sigma[-1] / sigma[0], rel=1e-12)
        assert d["manipulability"] == pytest.approx(np.sqrt(np.linalg.det(j @ j.T)), rel=1e-9)
    with pytest.raises(dexhand.UnknownNameError, match="unknown finger `sixth`"):
        dexhand.dexterity(hand, q, "sixth")
