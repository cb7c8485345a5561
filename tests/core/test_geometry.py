"""Quaternion algebra and SLERP against closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ahead.core.geometry import (
    FORWARD,
    FloatArray,
    matrix_to_quat,
    quat_conjugate,
    quat_from_axis_angle,
    quat_from_rotvec,
    quat_multiply,
    quat_normalize,
    quat_to_matrix,
    rotate,
    slerp_quat,
    slerp_vec,
)


def rodrigues(axis: FloatArray, angle: float) -> FloatArray:
    k = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    m: FloatArray = np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx
    return m


def angle_between(q0: FloatArray, q1: FloatArray) -> FloatArray:
    """Rotation angle of q1 relative to q0, in [0, pi]."""
    d = np.clip(np.abs(np.sum(q0 * q1, axis=-1)), 0, 1)
    angle: FloatArray = 2 * np.arccos(d)
    return angle


def random_quats(rng: np.random.Generator, n: int) -> FloatArray:
    return quat_normalize(rng.normal(size=(n, 4)))


def test_quat_to_matrix_matches_rodrigues_and_is_a_rotation() -> None:
    rng = np.random.default_rng(0)
    for _ in range(50):
        axis = rng.normal(size=3)
        angle = rng.uniform(-np.pi, np.pi)
        m = quat_to_matrix(quat_from_axis_angle(axis, angle))
        np.testing.assert_allclose(m, rodrigues(axis, angle), atol=1e-12)
        np.testing.assert_allclose(m @ m.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(m) == pytest.approx(1.0, abs=1e-12)


def test_quat_to_matrix_batches_and_normalises() -> None:
    rng = np.random.default_rng(1)
    q = random_quats(rng, 12).reshape(3, 4, 4)
    m = quat_to_matrix(3.0 * q)
    assert m.shape == (3, 4, 3, 3)
    np.testing.assert_allclose(m[1, 2], quat_to_matrix(q[1, 2]), atol=1e-12)


def test_matrix_to_quat_round_trips_on_every_branch() -> None:
    rng = np.random.default_rng(2)
    qs = list(random_quats(rng, 50))
    # Half-turns about each axis exercise the three trace <= 0 branches.
    qs += [quat_from_axis_angle(a, np.pi - 1e-3) for a in np.eye(3)]
    qs += [quat_from_axis_angle(a, np.pi) for a in np.eye(3)]
    for q in qs:
        back = matrix_to_quat(quat_to_matrix(q))
        assert back[3] >= 0
        assert abs(float(np.dot(back, q))) == pytest.approx(1.0, abs=1e-12)


def test_quat_multiply_composes_like_matrices() -> None:
    rng = np.random.default_rng(3)
    a, b = random_quats(rng, 2)
    np.testing.assert_allclose(
        quat_to_matrix(quat_multiply(a, b)), quat_to_matrix(a) @ quat_to_matrix(b), atol=1e-12
    )
    v = rng.normal(size=3)
    np.testing.assert_allclose(rotate(quat_multiply(a, b), v), rotate(a, rotate(b, v)), atol=1e-12)


def test_rotate_known_values_and_forward() -> None:
    yaw90 = quat_from_axis_angle([0, 1, 0], np.pi / 2)
    np.testing.assert_allclose(rotate(yaw90, FORWARD), [1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(
        rotate(quat_from_axis_angle([0, 0, 1], np.pi / 2), [1, 0, 0]), [0, 1, 0], atol=1e-15
    )
    np.testing.assert_array_equal(FORWARD, [0.0, 0.0, 1.0])
    many = rotate(yaw90, np.eye(3))  # one rotation, many vectors
    np.testing.assert_allclose(many, quat_to_matrix(yaw90).T, atol=1e-15)


def test_quat_from_axis_angle_batches_over_angles() -> None:
    axis = np.array([1.0, -2.0, 0.5])
    angles = np.linspace(-3.0, 3.0, 12).reshape(3, 4)
    q = quat_from_axis_angle(axis, angles)
    assert q.shape == (3, 4, 4)
    for idx in np.ndindex(angles.shape):
        np.testing.assert_array_equal(q[idx], quat_from_axis_angle(axis, float(angles[idx])))
    unit = axis / np.linalg.norm(axis)
    np.testing.assert_array_equal(quat_from_axis_angle(unit, angles, normalize=False), q)
    # normalize=False takes the axis as it is: a longer one gives a non-unit quaternion.
    assert np.linalg.norm(quat_from_axis_angle(2 * unit, 1.0, normalize=False)) > 1.0


def test_quat_conjugate_inverts_a_rotation() -> None:
    rng = np.random.default_rng(6)
    q = random_quats(rng, 8)
    v = rng.normal(size=(8, 3))
    np.testing.assert_allclose(rotate(quat_conjugate(q), rotate(q, v)), v, atol=1e-12)
    np.testing.assert_allclose(
        quat_multiply(q, quat_conjugate(q)), np.tile([0, 0, 0, 1.0], (8, 1)), atol=1e-12
    )


def test_quat_from_rotvec_matches_axis_angle_and_zero() -> None:
    rng = np.random.default_rng(7)
    axes = quat_normalize(rng.normal(size=(10, 3)))
    angles = rng.uniform(-np.pi, np.pi, 10)
    q = quat_from_rotvec(axes * angles[:, None])
    expected = np.array([quat_from_axis_angle(a, x) for a, x in zip(axes, angles, strict=True)])
    np.testing.assert_allclose(q, expected, atol=1e-12)
    np.testing.assert_array_equal(quat_from_rotvec(np.zeros((2, 3))), np.tile([0, 0, 0, 1.0], (2, 1)))
    tiny = quat_from_rotvec([1e-14, 0.0, 0.0])  # below the cut-off: the small-angle limit
    np.testing.assert_allclose(tiny, [5e-15, 0.0, 0.0, 1.0], atol=1e-20)


# --- slerp_quat ----------------------------------------------------------------------------------------


def test_slerp_quat_endpoints() -> None:
    rng = np.random.default_rng(4)
    q0, q1 = random_quats(rng, 2)
    out = slerp_quat(q0, q1, np.array([0.0, 1.0]))
    np.testing.assert_allclose(out[0], q0, atol=1e-12)
    assert abs(float(np.dot(out[1], q1))) == pytest.approx(1.0, abs=1e-12)


def test_slerp_quat_constant_angular_velocity() -> None:
    axis = np.array([1.0, -2.0, 0.5])
    q0 = quat_from_axis_angle([0.3, 0.1, 1.0], 0.7)
    theta = 2.0
    q1 = quat_multiply(quat_from_axis_angle(axis, theta), q0)
    u = np.linspace(0, 1, 11)
    out = slerp_quat(np.broadcast_to(q0, (11, 4)), np.broadcast_to(q1, (11, 4)), u)
    expected = np.array([quat_multiply(quat_from_axis_angle(axis, theta * x), q0) for x in u])
    np.testing.assert_allclose(out, expected, atol=1e-12)
    np.testing.assert_allclose(np.diff(angle_between(q0, out)), theta / 10, atol=1e-9)


def test_slerp_quat_goes_the_short_way_round() -> None:
    q0 = np.array([0.0, 0.0, 0.0, 1.0])
    q1 = quat_from_axis_angle([0, 0, 1], 1.5 * np.pi)  # 270 deg = -90 deg the short way
    mid = slerp_quat(q0, q1, 0.5)
    np.testing.assert_allclose(
        rotate(mid, [1, 0, 0]), [np.cos(-np.pi / 4), np.sin(-np.pi / 4), 0], atol=1e-12
    )
    # -q1 is the same rotation and must give the same path.
    mid2 = slerp_quat(q0, -q1, 0.5)
    assert abs(float(np.dot(mid, mid2))) == pytest.approx(1.0, abs=1e-12)


def test_slerp_quat_unit_norm_and_near_identical_inputs() -> None:
    rng = np.random.default_rng(5)
    q0 = random_quats(rng, 100)
    q1 = random_quats(rng, 100)
    out = slerp_quat(q0, q1, rng.uniform(0, 1, 100))
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1.0, atol=1e-12)
    for eps in (0.0, 1e-15, 1e-9, 1e-7, 1e-5):
        a = quat_from_axis_angle([0, 1, 0], 0.3)
        b = quat_from_axis_angle([0, 1, 0], 0.3 + eps)
        mid = slerp_quat(a, b, 0.25)
        assert np.all(np.isfinite(mid))
        np.testing.assert_allclose(mid, quat_from_axis_angle([0, 1, 0], 0.3 + 0.25 * eps), atol=1e-12)


# --- slerp_vec -------------------------------------------------------------------------------------------


def test_slerp_vec_endpoints_rate_and_norm() -> None:
    v0 = np.array([1.0, 0.0, 0.0])
    v1 = np.array([np.cos(2.0), np.sin(2.0), 0.0])  # 115 deg: no short-way flip for directions
    u = np.linspace(0, 1, 9)
    out = slerp_vec(np.broadcast_to(v0, (9, 3)), np.broadcast_to(v1, (9, 3)), u)
    expected = np.stack([np.cos(2.0 * u), np.sin(2.0 * u), np.zeros(9)], axis=-1)
    np.testing.assert_allclose(out, expected, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1.0, atol=1e-12)


def test_slerp_vec_normalises_inputs_and_handles_near_identical() -> None:
    out = slerp_vec([2.0, 0.0, 0.0], [0.0, 0.0, 5.0], 0.5)
    np.testing.assert_allclose(out, [np.sqrt(0.5), 0, np.sqrt(0.5)], atol=1e-12)
    for eps in (0.0, 1e-12, 1e-8):
        a = np.array([0.0, 0.0, 1.0])
        b = np.array([np.sin(eps), 0.0, np.cos(eps)])
        mid = slerp_vec(a, b, 0.5)
        assert np.all(np.isfinite(mid))
        np.testing.assert_allclose(mid, [np.sin(eps / 2), 0, np.cos(eps / 2)], atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(
    st.lists(st.floats(-1, 1), min_size=8, max_size=8).filter(
        lambda x: np.linalg.norm(x[:4]) > 0.1 and np.linalg.norm(x[4:]) > 0.1
    ),
    st.floats(0, 1),
)
def test_property_slerp_quat_splits_the_angle(xs: list[float], u: float) -> None:
    q0 = quat_normalize(xs[:4])
    q1 = quat_normalize(xs[4:])
    out = slerp_quat(q0, q1, u)
    total = angle_between(q0, q1)
    assert np.linalg.norm(out) == pytest.approx(1.0, abs=1e-12)
    assert angle_between(q0, out) == pytest.approx(u * total, abs=1e-6)
    assert angle_between(out, q1) == pytest.approx((1 - u) * total, abs=1e-6)
