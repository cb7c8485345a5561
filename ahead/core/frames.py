"""Mapping between the headset world frame and the robot base frame.

The mapping is composed of two steps, always in this order:

1. **Axis change** (fixed, not configurable). The headset world frame is Unity's: left-handed, x right,
   y up, z forward, metres. It is re-expressed in a right-handed frame with x forward, y left, z up::

       x_r = z_u,   y_r = -x_u,   z_r = y_u,   i.e.   p_r = A p_u,   A = [[0, 0, 1], [-1, 0, 0], [0, 1, 0]]

   ``A`` has determinant -1: it is the change of handedness, not a rotation. Units stay metres.

2. **Calibration** (configured, rigid). ``translation`` (3,) and ``rotation`` (a unit quaternion x, y, z, w)
   give the pose of that right-handed frame in the robot base frame (right-handed, z up)::

       p_robot = R_cal (A p_u) + translation

Hence, for a point ``p_robot = R_cal A p_u + translation``; for a direction (velocity, ray, axis of a
position difference) ``d_robot = R_cal A d_u`` with no translation; and back to the headset
``p_u = A^T R_cal^T (p_robot - translation)``.

An orientation ``R_u`` of a body (its local axes, given in Unity components as Unity reports them) maps
to ``R_robot = R_cal A R_u A^T``: the body's local axes go through the same axis change as the world, so
a body whose Unity axes are (right, up, forward) has robot-side local axes (forward, left, up), and
``R_robot`` is a proper rotation (det +1) because ``A`` appears twice. In quaternion form,
``q_u = (v, w)`` becomes ``q_A = (-A v, w)`` (the vector part of a quaternion is an axial vector, so it
picks up ``det A = -1``), then ``q_robot = q_cal * q_A`` (Hamilton product), returned with ``w >= 0``.

With the identity calibration, Unity up (0, 1, 0) is robot +z, Unity forward (0, 0, 1) is robot +x and
Unity right (1, 0, 0) is robot -y.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Final

import numpy as np
import numpy.typing as npt

from ahead.core.geometry import FloatArray, quat_multiply, quat_normalize, quat_to_matrix

# p_r = A p_u: Unity (x right, y up, z forward; left-handed) -> (x forward, y left, z up; right-handed).
UNITY_TO_RH: Final = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
UNITY_TO_RH.flags.writeable = False


def _points(p: npt.ArrayLike) -> FloatArray:
    arr = np.asarray(p, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"expected (..., 3) coordinates, got shape {arr.shape}")
    return arr


def _quats(q: npt.ArrayLike) -> FloatArray:
    arr = np.asarray(q, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 4:
        raise ValueError(f"expected (..., 4) quaternions x, y, z, w, got shape {arr.shape}")
    return quat_normalize(arr)


def _canonical(q: FloatArray) -> FloatArray:
    """q and -q are the same rotation; pick w >= 0 so equal rotations compare equal."""
    return np.where(q[..., 3:4] < 0, -q, q)


@dataclass(frozen=True, eq=False)
class Calibration:
    """Pose of the right-handed headset frame (after the fixed axis change) in the robot base frame."""

    translation: FloatArray  # (3,) metres
    rotation: FloatArray  # (4,) x, y, z, w
    # Cached 3x3 maps, row-vector form: p_robot = p_u @ _to_robot.T + translation.
    _to_robot: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        translation = np.asarray(self.translation, dtype=np.float64)
        rotation = np.asarray(self.rotation, dtype=np.float64)
        if translation.shape != (3,) or not np.all(np.isfinite(translation)):
            raise ValueError(f"calibration translation must be 3 finite numbers, got {self.translation!r}")
        if rotation.shape != (4,) or not np.all(np.isfinite(rotation)):
            raise ValueError(f"calibration rotation must be a quaternion x, y, z, w, got {self.rotation!r}")
        norm = float(np.linalg.norm(rotation))
        if abs(norm - 1.0) > 1e-3:  # a typo, not rounding: refuse rather than silently rescale
            raise ValueError(f"calibration rotation must be a unit quaternion, got norm {norm:.6f}")
        rotation = rotation / norm
        object.__setattr__(self, "translation", translation)
        object.__setattr__(self, "rotation", rotation)
        object.__setattr__(self, "_to_robot", quat_to_matrix(rotation) @ UNITY_TO_RH)

    @classmethod
    def identity(cls) -> Calibration:
        """Robot base = the axis-changed headset frame (Unity origin, x forward, y left, z up)."""
        return cls(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]))

    def point_to_robot(self, p: npt.ArrayLike) -> FloatArray:
        """Unity world points (..., 3) -> robot base points (..., 3)."""
        out: FloatArray = _points(p) @ self._to_robot.T + self.translation
        return out

    def point_to_headset(self, p: npt.ArrayLike) -> FloatArray:
        """Robot base points (..., 3) -> Unity world points (..., 3); the inverse of point_to_robot."""
        out: FloatArray = (_points(p) - self.translation) @ self._to_robot
        return out

    def direction_to_robot(self, d: npt.ArrayLike) -> FloatArray:
        """Unity directions (..., 3) -> robot base directions: rotation and axis change, no translation."""
        out: FloatArray = _points(d) @ self._to_robot.T
        return out

    def direction_to_headset(self, d: npt.ArrayLike) -> FloatArray:
        """Robot base directions (..., 3) -> Unity directions; the inverse of direction_to_robot."""
        out: FloatArray = _points(d) @ self._to_robot
        return out

    def rotation_to_robot(self, q: npt.ArrayLike) -> FloatArray:
        """Orientation (..., 4) of a body in Unity -> its orientation in the robot base (det +1, w >= 0)."""
        qu = _quats(q)
        qa = np.empty_like(qu)
        qa[..., :3] = -(qu[..., :3] @ UNITY_TO_RH.T)  # axial vector: picks up det A = -1
        qa[..., 3] = qu[..., 3]
        return _canonical(quat_normalize(quat_multiply(self.rotation, qa)))

    def rotation_to_headset(self, q: npt.ArrayLike) -> FloatArray:
        """Orientation (..., 4) in the robot base -> Unity (w >= 0); the inverse of rotation_to_robot."""
        qr = _quats(q)
        conj = self.rotation * np.array([-1.0, -1.0, -1.0, 1.0])
        qa = quat_multiply(conj, qr)
        qu = np.empty_like(qa)
        qu[..., :3] = -(qa[..., :3] @ UNITY_TO_RH)  # A^{-1} = A^T, and the same sign flip
        qu[..., 3] = qa[..., 3]
        return _canonical(quat_normalize(qu))
