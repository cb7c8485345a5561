"""Quaternions, rotations and SLERP on numpy arrays.

Quaternions are ``(x, y, z, w)``, the order Unity and OpenXR use. The algebra does not depend on the
handedness of the frame: Unity's left-handed components go through the same formulas, and the result
is read back in the same frame.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

# Unity's forward axis: the head-forward ray is the head rotation applied to +z.
FORWARD = np.array([0.0, 0.0, 1.0])


def quat_normalize(q: npt.ArrayLike) -> FloatArray:
    arr = np.asarray(q, dtype=np.float64)
    out: FloatArray = arr / np.linalg.norm(arr, axis=-1, keepdims=True)
    return out


def quat_to_matrix(q: npt.ArrayLike) -> FloatArray:
    """Rotation matrices ``(..., 3, 3)`` from unit quaternions ``(..., 4)`` in (x, y, z, w) order."""
    q = quat_normalize(q)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    m = np.empty((*q.shape[:-1], 3, 3))
    m[..., 0, 0] = 1 - 2 * (y * y + z * z)
    m[..., 0, 1] = 2 * (x * y - z * w)
    m[..., 0, 2] = 2 * (x * z + y * w)
    m[..., 1, 0] = 2 * (x * y + z * w)
    m[..., 1, 1] = 1 - 2 * (x * x + z * z)
    m[..., 1, 2] = 2 * (y * z - x * w)
    m[..., 2, 0] = 2 * (x * z - y * w)
    m[..., 2, 1] = 2 * (y * z + x * w)
    m[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def matrix_to_quat(m: npt.ArrayLike) -> FloatArray:
    """Unit quaternion (x, y, z, w) of one rotation matrix, with w >= 0."""
    m = np.asarray(m, dtype=np.float64)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s]
    out = quat_normalize(q)
    return out if out[3] >= 0 else -out


def quat_multiply(a: npt.ArrayLike, b: npt.ArrayLike) -> FloatArray:
    """Hamilton product ``a * b`` (apply ``b`` first, then ``a``)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )


def quat_conjugate(q: npt.ArrayLike) -> FloatArray:
    """Conjugates ``(..., 4)``: for unit quaternions, the inverse rotations."""
    out: FloatArray = np.asarray(q, dtype=np.float64) * np.array([-1.0, -1.0, -1.0, 1.0])
    return out


def quat_from_axis_angle(axis: npt.ArrayLike, angle: npt.ArrayLike, *, normalize: bool = True) -> FloatArray:
    """Quaternions ``(..., 4)`` of rotations by ``angle`` (a scalar or ``(...)``) about one ``axis``.

    ``normalize=False`` uses ``axis`` as given, for one that is unit already: an axis from ``rotate``
    is unit only to rounding, and normalising it again moves the result's last bits.
    """
    axis = np.asarray(axis, dtype=np.float64)
    if normalize:
        axis = axis / np.linalg.norm(axis)
    half = 0.5 * np.asarray(angle, dtype=np.float64)[..., None]
    out: FloatArray = np.concatenate([np.sin(half) * axis, np.cos(half)], axis=-1)
    return out


def quat_from_rotvec(v: npt.ArrayLike) -> FloatArray:
    """Quaternions ``(..., 4)`` of rotation vectors ``(..., 3)`` (unit axis times angle, radians)."""
    v = np.asarray(v, dtype=np.float64)
    angle = np.linalg.norm(v, axis=-1, keepdims=True)
    half = 0.5 * angle
    sinc = np.where(angle > 1e-12, np.sin(half) / np.maximum(angle, 1e-12), 0.5)
    out: FloatArray = np.concatenate([v * sinc, np.cos(half)], axis=-1)
    return out


def rotate(q: npt.ArrayLike, v: npt.ArrayLike) -> FloatArray:
    """Rotate vectors ``(..., 3)`` by quaternions ``(..., 4)`` (broadcasting)."""
    out: FloatArray = np.einsum("...ij,...j->...i", quat_to_matrix(q), np.asarray(v, dtype=np.float64))
    return out


def slerp_quat(q0: npt.ArrayLike, q1: npt.ArrayLike, u: npt.ArrayLike) -> FloatArray:
    """Spherical linear interpolation between unit quaternions, batched over the leading axis.

    Takes the short way round (q and -q are the same rotation) and falls back to normalised linear
    interpolation when the two are nearly equal, where SLERP's formula loses precision.
    """
    q0 = quat_normalize(q0)
    q1 = quat_normalize(q1)
    u = np.asarray(u, dtype=np.float64)[..., None]
    dot = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(dot < 0, -q1, q1)
    dot = np.abs(dot)
    return _slerp(q0, q1, dot, u)


def slerp_vec(v0: npt.ArrayLike, v1: npt.ArrayLike, u: npt.ArrayLike) -> FloatArray:
    """SLERP between unit 3-vectors (directions such as the head-forward ray), batched."""
    a = np.asarray(v0, dtype=np.float64)
    b = np.asarray(v1, dtype=np.float64)
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    w = np.asarray(u, dtype=np.float64)[..., None]
    dot = np.sum(a * b, axis=-1, keepdims=True)
    return _slerp(a, b, dot, w)


def _slerp(a: FloatArray, b: FloatArray, dot: FloatArray, u: FloatArray) -> FloatArray:
    dot = np.clip(dot, -1.0, 1.0)
    theta = np.arccos(dot)
    sin_theta = np.sin(theta)
    near = sin_theta < 1e-6
    safe = np.where(near, 1.0, sin_theta)
    wa = np.where(near, 1.0 - u, np.sin((1.0 - u) * theta) / safe)
    wb = np.where(near, u, np.sin(u * theta) / safe)
    out = wa * a + wb * b
    result: FloatArray = out / np.linalg.norm(out, axis=-1, keepdims=True)
    return result
