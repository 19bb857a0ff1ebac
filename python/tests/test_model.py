"""Model constructors and properties as Python values."""

import warnings

import numpy as np
import pytest

import dexhand

from conftest import REPO, urdf_path


def test_seed_hand_properties():
    hand = dexhand.builtin("seed_hand")
    assert hand.name == "seed_hand" and hand.nq == 20 and hand.nj == 20
    assert hand.fingers == ["thumb", "index", "middle", "ring", "little"]
    assert len(hand.tip_frames) == 5 and all(t in hand.frame_names for t in hand.tip_frames)
    assert len(hand.coordinate_names) == 20 and hand.joint_names == hand.coordinate_names
    assert hand.lower_limits.shape == (20,) and np.all(hand.lower_limits < hand.upper_limits)
    np.testing.assert_array_equal(hand.gravity, [0.0, 0.0, -9.81])
    assert repr(hand) == 'Model(name="seed_hand", nq=20, nj=20, fingers=5)'


def test_a_coupled_model_has_fewer_coordinates_than_joints():
    finger = dexhand.builtin("seed_finger_coupled")
    assert (finger.nq, finger.nj) == (3, 4)
    assert len(finger.coordinate_names) == 3 and len(finger.joint_names) == 4


def test_hand_file_and_urdf_constructors_give_the_builtin_hand():
    from_file = dexhand.Model.from_hand_file(str(REPO / "hand-kinematics/models/seed_hand.toml"))
    builtin = dexhand.builtin("seed_hand")
    q = builtin.random_configuration(1)
    np.testing.assert_array_equal(
        dexhand.forward_kinematics(from_file, q), dexhand.forward_kinematics(builtin, q)
    )
    # The URDF our writer made of the seed hand: same poses (to rounding).
    from_urdf = dexhand.Model.from_urdf(str(REPO / "hand-kinematics/models/seed_hand.urdf"))
    for tip in builtin.tip_frames:
        np.testing.assert_allclose(
            dexhand.frame_placement(from_urdf, q, tip),
            dexhand.frame_placement(builtin, q, tip),
            atol=1e-12,
        )


def test_neutral_and_random_configuration_stay_within_the_limits():
    hand = dexhand.builtin("biomimetic_hand")
    lo, hi = hand.lower_limits, hand.upper_limits
    neutral = hand.neutral()
    assert np.all((lo <= neutral) & (neutral <= hi))
    draws = np.stack([hand.random_configuration(seed) for seed in range(200)])
    assert np.all((lo <= draws) & (draws <= hi))
    # Spread over the range, not stuck at a bound.
    assert np.all(draws.max(axis=0) - draws.min(axis=0) > 0.8 * (hi - lo))


def test_random_configuration_is_reproducible_from_a_seed_or_a_generator():
    hand = dexhand.builtin("seed_hand")
    np.testing.assert_array_equal(hand.random_configuration(42), hand.random_configuration(42))
    assert not np.array_equal(hand.random_configuration(42), hand.random_configuration(43))
    a = hand.random_configuration(np.random.default_rng(5))
    b = hand.random_configuration(np.random.default_rng(5))
    np.testing.assert_array_equal(a, b)


def test_the_urdf_loaders_warnings_are_user_warnings():
    """Allegro's URDF has 13 link inertias that break the triangle
    inequality: it loads, with one UserWarning naming them; the seed hand's
    URDF loads without one."""
    with pytest.warns(UserWarning, match=r"13 link\(s\).*triangle inequality"):
        model = dexhand.Model.from_urdf(urdf_path("allegro"))
    assert model.nq == 16
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        dexhand.Model.from_urdf(REPO / "hand-kinematics" / "models" / "seed_hand.urdf")
