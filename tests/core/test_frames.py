"""Headset (Unity, left-handed, y up) <-> robot base (right-handed, z up)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ahead.core.frames import UNITY_TO_RH, Calibration
from ahead.core.geometry import FloatArray, quat_from_axis_angle, quat_normalize, quat_to_matrix, rotate

UP = np.array([0.0, 1.0, 0.0])
FORWARD = np.array([0.0, 0.0, 1.0])
RIGHT = np.array([1.0, 0.0, 0.0])


def random_calibration(rng: np.random.Generator) -> Calibration:
    return Calibration(rng.uniform(-2, 2, 3), quat_normalize(rng.normal(size=4)))


def same_rotation(a: FloatArray, b: FloatArray) -> None:
    np.testing.assert_allclose(np.abs(np.sum(a * b, axis=-1)), 1.0, atol=1e-12)


def test_identity_maps_unity_axes_to_forward_left_up() -> None:
    c = Calibration.identity()
    np.testing.assert_allclose(c.point_to_robot(UP), [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(c.direction_to_robot(UP), [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(c.point_to_robot(FORWARD), [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(c.point_to_robot(RIGHT), [0, -1, 0], atol=1e-15)
    np.testing.assert_allclose(c.point_to_robot([0.3, -1.2, 2.5]), [2.5, -0.3, -1.2], atol=1e-15)


def test_axis_change_is_the_documented_reflection() -> None:
    np.testing.assert_array_equal(UNITY_TO_RH, [[0, 0, 1], [-1, 0, 0], [0, 1, 0]])
    assert np.linalg.det(UNITY_TO_RH) == pytest.approx(-1.0)  # left-handed -> right-handed
    with pytest.raises(ValueError):
        UNITY_TO_RH[0, 0] = 1.0


def test_known_calibration() -> None:
    """Robot base rotated 90 deg about z and offset 1 m along x from the axis-changed headset frame."""
    c = Calibration(np.array([1.0, 0.0, 0.5]), quat_from_axis_angle([0, 0, 1], np.pi / 2))
    # Unity forward -> (1, 0, 0) -> rotated (0, 1, 0) -> translated (1, 1, 0.5).
    np.testing.assert_allclose(c.point_to_robot(FORWARD), [1.0, 1.0, 0.5], atol=1e-12)
    np.testing.assert_allclose(c.direction_to_robot(FORWARD), [0.0, 1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(c.point_to_robot(UP), [1.0, 0.0, 1.5], atol=1e-12)
    np.testing.assert_allclose(c.point_to_headset([1.0, 1.0, 0.5]), FORWARD, atol=1e-12)


def test_points_round_trip_and_batch() -> None:
    rng = np.random.default_rng(0)
    for _ in range(20):
        c = random_calibration(rng)
        p = rng.normal(size=(5, 7, 3))
        r = c.point_to_robot(p)
        assert r.shape == (5, 7, 3)
        np.testing.assert_allclose(c.point_to_headset(r), p, atol=1e-12)
        np.testing.assert_allclose(r[2, 3], c.point_to_robot(p[2, 3]), atol=1e-12)
        d = rng.normal(size=(4, 3))
        np.testing.assert_allclose(c.direction_to_headset(c.direction_to_robot(d)), d, atol=1e-12)


def test_directions_ignore_translation_and_keep_length() -> None:
    rng = np.random.default_rng(1)
    c = random_calibration(rng)
    a, b = rng.normal(size=(2, 3))
    # A direction is a difference of points.
    np.testing.assert_allclose(
        c.direction_to_robot(b - a), c.point_to_robot(b) - c.point_to_robot(a), atol=1e-12
    )
    np.testing.assert_allclose(np.linalg.norm(c.direction_to_robot(a)), np.linalg.norm(a), atol=1e-12)


def test_unity_basis_lands_right_handed() -> None:
    """Unity's x right, y up, z forward is left-handed; mapped, forward x left == up, as in any
    right-handed frame (left = -right)."""
    rng = np.random.default_rng(2)
    for c in [Calibration.identity()] + [random_calibration(rng) for _ in range(10)]:
        f, u, r = (c.direction_to_robot(v) for v in (FORWARD, UP, RIGHT))
        np.testing.assert_allclose(np.cross(f, -r), u, atol=1e-12)
        # Mapping as a matrix: det -1, the change of handedness.
        m = c.direction_to_robot(np.eye(3)).T
        assert np.linalg.det(m) == pytest.approx(-1.0, abs=1e-12)


def test_rotation_to_robot_is_a_proper_rotation_consistent_with_points() -> None:
    """A body at pose (q_u, p_u) in Unity with a point l in its own (Unity-convention) axes: the point
    lands where R_robot (A l) + pos_robot says, and R_robot has det +1."""
    rng = np.random.default_rng(3)
    for _ in range(20):
        c = random_calibration(rng)
        q_u = quat_normalize(rng.normal(size=4))
        p_u = rng.normal(size=3)
        local = rng.normal(size=3)
        world_u = rotate(q_u, local) + p_u
        q_r = c.rotation_to_robot(q_u)
        assert q_r[3] >= 0
        m = quat_to_matrix(q_r)
        assert np.linalg.det(m) == pytest.approx(1.0, abs=1e-12)
        expected = m @ (UNITY_TO_RH @ local) + c.point_to_robot(p_u)
        np.testing.assert_allclose(c.point_to_robot(world_u), expected, atol=1e-12)
        same_rotation(c.rotation_to_headset(q_r), q_u)


def test_identity_rotation_and_head_yaw() -> None:
    c = Calibration.identity()
    np.testing.assert_allclose(c.rotation_to_robot([0, 0, 0, 1]), [0, 0, 0, 1], atol=1e-15)
    # Unity yaw about +y by a: (left-handed) turns forward towards +x (right); in the robot frame that
    # is a turn about +z that takes +x (forward) towards -y (right): a rotation by -a about z.
    a = 0.6
    q_r = c.rotation_to_robot(quat_from_axis_angle([0, 1, 0], a))
    same_rotation(q_r, quat_from_axis_angle([0, 0, 1], -a))
    head_forward_robot = rotate(q_r, [1.0, 0.0, 0.0])
    np.testing.assert_allclose(
        head_forward_robot,
        c.direction_to_robot(rotate(quat_from_axis_angle([0, 1, 0], a), FORWARD)),
        atol=1e-12,
    )


def test_rotation_batches() -> None:
    rng = np.random.default_rng(4)
    c = random_calibration(rng)
    q = quat_normalize(rng.normal(size=(6, 4)))
    out = c.rotation_to_robot(q)
    assert out.shape == (6, 4)
    for k in range(6):
        np.testing.assert_allclose(out[k], c.rotation_to_robot(q[k]), atol=1e-15)


@settings(max_examples=50, deadline=None)
@given(
    t=st.lists(st.floats(-5, 5), min_size=3, max_size=3),
    q=st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda x: float(np.linalg.norm(x)) > 0.1),
    p=st.lists(st.floats(-10, 10), min_size=3, max_size=3),
)
def test_property_round_trip(t: list[float], q: list[float], p: list[float]) -> None:
    c = Calibration(np.array(t), quat_normalize(q))
    np.testing.assert_allclose(c.point_to_headset(c.point_to_robot(p)), p, atol=1e-9)


def test_invalid_calibration_raises() -> None:
    with pytest.raises(ValueError, match="unit quaternion"):
        Calibration(np.zeros(3), np.array([0.0, 0.0, 0.0, 2.0]))
    with pytest.raises(ValueError, match="translation"):
        Calibration(np.zeros(2), np.array([0.0, 0.0, 0.0, 1.0]))
    with pytest.raises(ValueError, match="rotation"):
        Calibration(np.zeros(3), np.array([0.0, 0.0, 1.0]))
    with pytest.raises(ValueError):
        Calibration.identity().point_to_robot([1.0, 2.0])
