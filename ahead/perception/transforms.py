"""Rigid transforms as 4x4 arrays, and the map from a tracked object's frame to the scene's Unity pose.

An object's marker layout is given in its *Unity body frame* (the frame the scene's ``size`` refers to:
x right, y up, z forward, left-handed). PnP needs a right-handed frame, so markers are placed in the
object's *right-handed body frame* O_r = A (Unity body), with A the protocol's axis change
(x_r = z_u, y_r = -x_u, z_r = y_u). A pose T_base_Or of that frame is then exactly the robot-side
body orientation that ``Calibration.rotation_to_headset`` turns into the Unity rotation.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ahead.core.frames import UNITY_TO_RH, Calibration
from ahead.core.geometry import FloatArray, matrix_to_quat, quat_to_matrix

__all__ = [
    "UNITY_TO_RH",
    "calibration_from_pose",
    "calibration_pose",
    "compose",
    "from_rvec_tvec",
    "invert",
    "look_at",
    "make_pose",
    "pose_to_unity",
    "rotation_angle_deg",
    "to_rvec_tvec",
    "transform_points",
    "unity_body_to_rh",
]


def make_pose(rotation: npt.ArrayLike, translation: npt.ArrayLike) -> FloatArray:
    """A 4x4 pose from a 3x3 rotation matrix or an (x, y, z, w) quaternion, and a translation."""
    r = np.asarray(rotation, dtype=np.float64)
    if r.shape == (4,):
        r = quat_to_matrix(r)
    out = np.eye(4)
    out[:3, :3] = r
    out[:3, 3] = np.asarray(translation, dtype=np.float64)
    return out


def invert(t: FloatArray) -> FloatArray:
    out = np.eye(4)
    out[:3, :3] = t[:3, :3].T
    out[:3, 3] = -t[:3, :3].T @ t[:3, 3]
    return out


def compose(*poses: FloatArray) -> FloatArray:
    """compose(T_ab, T_bc, ...) = T_ab @ T_bc @ ..."""
    out = np.eye(4)
    for t in poses:
        out = out @ t
    return out


def transform_points(t: FloatArray, p: npt.ArrayLike) -> FloatArray:
    """Points (..., 3) through the pose t."""
    pts = np.asarray(p, dtype=np.float64)
    out: FloatArray = pts @ t[:3, :3].T + t[:3, 3]
    return out


def from_rvec_tvec(rvec: npt.ArrayLike, tvec: npt.ArrayLike) -> FloatArray:
    """OpenCV's (rvec, tvec) of a solvePnP (object -> camera) as a 4x4 pose T_cam_obj."""
    import cv2

    r, _ = cv2.Rodrigues(np.asarray(rvec, dtype=np.float64).reshape(3, 1))
    return make_pose(r, np.asarray(tvec, dtype=np.float64).reshape(3))


def to_rvec_tvec(t: FloatArray) -> tuple[FloatArray, FloatArray]:
    import cv2

    rvec, _ = cv2.Rodrigues(np.ascontiguousarray(t[:3, :3]))
    return np.asarray(rvec, dtype=np.float64).reshape(3), t[:3, 3].copy()


def rotation_angle_deg(a: FloatArray, b: FloatArray) -> float:
    """The angle of the rotation between two poses' (or 3x3) rotations, degrees."""
    ra = a[:3, :3]
    rb = b[:3, :3]
    c = (np.trace(ra.T @ rb) - 1.0) / 2.0
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def look_at(eye: npt.ArrayLike, target: npt.ArrayLike, up: npt.ArrayLike = (0.0, 0.0, 1.0)) -> FloatArray:
    """T_base_cam of a camera at ``eye`` looking at ``target``, OpenCV's axes (x right, y down, z forward),
    with ``up`` pointing up in the image."""
    e = np.asarray(eye, dtype=np.float64)
    z = np.asarray(target, dtype=np.float64) - e
    if np.linalg.norm(z) < 1e-9:
        raise ValueError("look_at: eye and target coincide")
    z /= np.linalg.norm(z)
    x = np.cross(z, np.asarray(up, dtype=np.float64))
    if np.linalg.norm(x) < 1e-9:
        raise ValueError("look_at: the view direction is parallel to up")
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return make_pose(np.column_stack([x, y, z]), e)


def unity_body_to_rh(p: npt.ArrayLike) -> FloatArray:
    """Points or directions (..., 3) in an object's Unity body frame -> its right-handed body frame."""
    out: FloatArray = np.asarray(p, dtype=np.float64) @ UNITY_TO_RH.T
    return out


def calibration_pose(calibration: Calibration) -> FloatArray:
    """T_base_Wr: the right-handed headset world (A times Unity) in the robot base, the calibration block."""
    return make_pose(calibration.rotation, calibration.translation)


def calibration_from_pose(t_base_wr: FloatArray) -> Calibration:
    """The service's calibration block from T_base_Wr (the inverse of calibration_pose)."""
    return Calibration(t_base_wr[:3, 3].copy(), matrix_to_quat(t_base_wr[:3, :3]))


def pose_to_unity(t_base_obj: FloatArray, calibration: Calibration) -> tuple[FloatArray, FloatArray]:
    """An object's right-handed body pose in the robot base -> its scene pose: the Unity position of its
    centre and its Unity rotation (x, y, z, w), through the service's calibration."""
    position = calibration.point_to_headset(t_base_obj[:3, 3])
    rotation = calibration.rotation_to_headset(matrix_to_quat(t_base_obj[:3, :3]))
    return position, rotation
