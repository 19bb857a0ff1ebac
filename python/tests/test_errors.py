"""Bad input raises a dexhand.Error subclass naming what is wrong, before Rust sees it."""

import numpy as np
import pytest

import dexhand


@pytest.fixture(scope="module")
def hand() -> dexhand.Model:
    return dexhand.builtin("seed_hand")


def test_the_hierarchy_derives_from_the_builtin_exceptions():
    assert issubclass(dexhand.ShapeError, dexhand.InputError)
    assert issubclass(dexhand.NonFiniteError, ValueError)
    assert issubclass(dexhand.DtypeError, TypeError)
    assert issubclass(dexhand.UnknownNameError, LookupError)
    for cls in (dexhand.InputError, dexhand.DtypeError, dexhand.ModelError,
                dexhand.UnsupportedError, dexhand.SingularError, dexhand.NotConvergedError):
        assert issubclass(cls, dexhand.Error)


def test_a_list_is_not_an_array(hand):
    with pytest.raises(dexhand.DtypeError, match="q must be a numpy float64 array, got list"):
        dexhand.crba(hand, [0.0] * hand.nq)


def test_integer_arrays_are_refused(hand):
    with pytest.raises(dexhand.DtypeError, match="qd must have dtype float64, got int64"):
        dexhand.rnea(hand, hand.neutral(), np.zeros(hand.nq, dtype=np.int64), hand.neutral())


def test_a_wrong_length_or_rank_names_the_argument_and_both_shapes(hand):
    with pytest.raises(dexhand.ShapeError, match=r"qdd has shape \(19,\), expected \(20,\)"):
        dexhand.rnea(hand, hand.neutral(), hand.neutral(), np.zeros(19))
    with pytest.raises(dexhand.ShapeError, match=r"q has shape \(1, 20\), expected \(20,\)"):
        dexhand.gravity(hand, hand.neutral()[None, :])


def test_the_derivatives_name_the_argument_of_the_wrong_shape(hand):
    q, z = hand.neutral(), np.zeros(hand.nq)
    with pytest.raises(dexhand.ShapeError, match=r"qdd has shape \(19,\), expected \(20,\)"):
        dexhand.rnea_derivatives(hand, q, z, np.zeros(19))
    with pytest.raises(dexhand.ShapeError, match=r"qd has shape \(1, 20\), expected \(20,\)"):
        dexhand.rnea_derivatives(hand, q, z[None, :], z)
    with pytest.raises(dexhand.ShapeError, match=r"tau has shape \(21,\), expected \(20,\)"):
        dexhand.aba_derivatives(hand, q, z, np.zeros(21))
    with pytest.raises(dexhand.ShapeError, match=r"q has shape \(3,\), expected \(20,\)"):
        dexhand.aba_derivatives(hand, q[:3], z, z)
    bad = z.copy()
    bad[2] = np.nan
    with pytest.raises(dexhand.NonFiniteError, match=r"qd\[2\] is NaN"):
        dexhand.aba_derivatives(hand, q, bad, z)


def test_nan_and_inf_name_the_entry(hand):
    q = hand.neutral()
    q[5] = np.nan
    with pytest.raises(dexhand.NonFiniteError, match=r"q\[5\] is NaN"):
        dexhand.forward_kinematics(hand, q)
    tau = np.zeros(hand.nq)
    tau[0] = -np.inf
    with pytest.raises(dexhand.NonFiniteError, match=r"tau\[0\] is -inf"):
        dexhand.aba(hand, hand.neutral(), np.zeros(hand.nq), tau)


def test_unknown_frames_and_models(hand):
    with pytest.raises(dexhand.UnknownNameError, match="unknown frame `nail`"):
        dexhand.compute_frame_jacobian(hand, hand.neutral(), "nail")
    with pytest.raises(dexhand.UnknownNameError, match="frame index 99 out of range"):
        dexhand.frame_placement(hand, hand.neutral(), 99)
    with pytest.raises(dexhand.UnknownNameError, match="frame index -1 out of range"):
        dexhand.frame_placement(hand, hand.neutral(), -1)
    with pytest.raises(dexhand.DtypeError, match="frame must be a frame name"):
        dexhand.frame_placement(hand, hand.neutral(), 1.5)
    with pytest.raises(dexhand.UnknownNameError, match="unknown model `no_such_hand`"):
        dexhand.builtin("no_such_hand")


def test_unreadable_and_malformed_files(tmp_path):
    with pytest.raises(dexhand.ModelError, match="cannot access URDF file"):
        dexhand.Model.from_urdf(str(tmp_path / "missing.urdf"))
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(dexhand.ModelError):
        dexhand.Model.from_urdf(str(broken))
    bad_hand = tmp_path / "bad.toml"
    bad_hand.write_text("this is = not [ a hand file")
    with pytest.raises(dexhand.ModelError, match="cannot parse"):
        dexhand.Model.from_hand_file(str(bad_hand))


def test_aba_on_a_coupled_model_is_unsupported_with_dexhands_message():
    coupled = dexhand.builtin("seed_finger_coupled")
    z = np.zeros(coupled.nq)
    with pytest.raises(dexhand.UnsupportedError, match="has coupled joints; use forward_dynamics"):
        dexhand.aba(coupled, z, z, z)
    # forward_dynamics handles it.
    assert np.all(np.isfinite(dexhand.forward_dynamics(coupled, z, z, z)))


def test_the_model_is_usable_after_an_error(hand):
    q = hand.neutral()
    before = dexhand.rnea(hand, q, q, q)
    with pytest.raises(dexhand.ShapeError):
        dexhand.rnea(hand, q, q, q[:3])
    np.testing.assert_array_equal(dexhand.rnea(hand, q, q, q), before)
