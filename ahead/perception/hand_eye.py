"""The hand-eye solve of ``ahead calibrate base --method hand-eye``: a board rigidly on the flange and a
fixed camera give ``T_base_cam`` and ``T_flange_fboard`` (frames as in ``base_calibration``).

For each of several arm poses, the TCP pose ``T_base_flange`` (RTDE) and the board in the camera
``T_cam_fboard``; ``T_cam_fboard = T_cam_base T_base_flange T_flange_fboard`` is OpenCV's robot-world/hand-eye
problem AX = ZB (``cv2.calibrateRobotWorldHandEye``: its "world" is our flange board, its "gripper" our base,
its "base" our flange; so R_world2cam = T_cam_fboard, R_base2gripper = T_base_flange as read, and it returns
R_base2world = T_fboard_flange and R_gripper2cam = T_cam_base). ``cv2.calibrateHandEye`` in its
eye-to-hand form cross-checks it (R_gripper2base = inv(T_base_flange), R_target2cam = T_cam_fboard, and
its R_cam2gripper is then T_base_cam). The solution whose board corners agree best between the two
chains is kept, then both unknowns are refined by least squares on the corners' pixels over all poses
(a single PnP pose is least sure of its depth and tilt; the pixels weigh that right).
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Final

import cv2
import numpy as np

from ahead.core.geometry import FloatArray
from ahead.errors import PerceptionError
from ahead.perception.board_views import _deviation, average_poses
from ahead.perception.intrinsics import Intrinsics
from ahead.perception.layout import BoardSpec
from ahead.perception.transforms import from_rvec_tvec, invert, make_pose, to_rvec_tvec, transform_points

__all__ = [
    "MIN_AXIS_SPREAD_DEG",
    "MIN_MOTION_DEG",
    "MIN_POSES",
    "HandEyeResult",
    "HandEyeSample",
    "PoseResidual",
    "check_pose_diversity",
    "rotation_diversity",
    "solve_hand_eye",
]

MIN_POSES: Final = 4  # hand-eye: OpenCV needs 3; 10-15 are recommended
MIN_MOTION_DEG: Final = 5.0  # a motion between two poses counts towards the axis spread if it turns this much
MIN_AXIS_SPREAD_DEG: Final = 15.0  # hand-eye: the motions' rotation axes must differ by at least this


# ------------------------------------------------------------------------------------------------ hand-eye


@dataclass(frozen=True)
class HandEyeSample:
    """One arm pose: the TCP in the base (``actual_TCP_pose``) and the flange board in the camera."""

    T_base_flange: FloatArray
    T_cam_board: FloatArray
    rms_px: float = 0.0
    n_corners: int = 0
    object_points: FloatArray | None = None  # the corners seen (n, 3), board frame: for the refinement
    image_points: FloatArray | None = None  # ... and their pixels (n, 2)


@dataclass(frozen=True)
class PoseResidual:
    """How one pose's two chains to the flange board disagree: base->cam->board vs base->flange->board."""

    mm: float  # board origins
    deg: float  # board orientations
    corners_mm: float  # RMS over the board's corners
    px: float | None = None  # the corners seen, reprojected through the arm chain (RMS)


@dataclass(frozen=True)
class HandEyeResult:
    T_base_cam: FloatArray
    T_flange_board: FloatArray
    method: str
    residuals: tuple[PoseResidual, ...]
    candidates: dict[str, float]  # method -> corner RMS (mm) of each solution OpenCV gave
    cross_check_mm: float  # the best robot-world vs the best hand-eye solution (T_base_cam)
    cross_check_deg: float
    axis_spread_deg: float
    max_motion_deg: float
    notes: list[str] = field(default_factory=list)

    @property
    def rms_mm(self) -> float:
        return float(np.sqrt(np.mean([r.mm**2 for r in self.residuals])))

    @property
    def rms_deg(self) -> float:
        return float(np.sqrt(np.mean([r.deg**2 for r in self.residuals])))

    @property
    def rms_px(self) -> float | None:
        px = [r.px for r in self.residuals if r.px is not None]
        return float(np.sqrt(np.mean(np.square(px)))) if px else None


def _rotation_axes(poses: Sequence[FloatArray]) -> tuple[list[FloatArray], float]:
    """The unit rotation axes (flange frame) of the motions between pose pairs that turn at least
    MIN_MOTION_DEG, and the largest turn between any two poses (deg)."""
    axes: list[FloatArray] = []
    biggest = 0.0
    for i in range(len(poses)):
        for j in range(i + 1, len(poses)):
            rel = poses[i][:3, :3].T @ poses[j][:3, :3]
            rvec, _ = cv2.Rodrigues(np.ascontiguousarray(rel))
            v = np.asarray(rvec, dtype=np.float64).reshape(3)
            angle = math.degrees(float(np.linalg.norm(v)))
            biggest = max(biggest, angle)
            if angle >= MIN_MOTION_DEG:
                axes.append(v / np.linalg.norm(v))
    return axes, biggest


def rotation_diversity(poses: Sequence[FloatArray]) -> tuple[float, float]:
    """(the largest angle between the rotation axes of the motions between poses, the largest turn), deg."""
    axes, biggest = _rotation_axes(poses)
    spread = 0.0
    for i in range(len(axes)):
        for j in range(i + 1, len(axes)):
            c = abs(float(axes[i] @ axes[j]))
            spread = max(spread, math.degrees(math.acos(min(1.0, c))))
    return spread, biggest


def check_pose_diversity(poses: Sequence[FloatArray]) -> tuple[float, float]:
    """Refuse arm poses that cannot determine hand-eye; returns (axis spread, largest turn) in degrees."""
    if len(poses) < MIN_POSES:
        raise PerceptionError(
            f"hand-eye needs at least {MIN_POSES} arm poses (10-15 recommended), got {len(poses)}"
        )
    spread, biggest = rotation_diversity(poses)
    if biggest < MIN_MOTION_DEG:
        raise PerceptionError(
            f"the arm poses differ by at most {biggest:.1f} deg in orientation: hand-eye needs the flange to "
            f"turn between poses (15-45 deg), about at least two non-parallel axes, not only to translate"
        )
    if spread < MIN_AXIS_SPREAD_DEG:
        raise PerceptionError(
            f"the arm only rotated about one axis (the rotation axes of its motions are within "
            f"{spread:.1f} deg of each other): hand-eye needs rotations about at least two non-parallel "
            "axes, or the translation along that axis is unknown; tilt the flange about a second axis in "
            "some poses"
        )
    return spread, biggest


def _residuals(
    samples: Sequence[HandEyeSample],
    t_base_cam: FloatArray,
    t_flange_board: FloatArray,
    points: FloatArray,
    intrinsics: Intrinsics | None,
) -> tuple[PoseResidual, ...]:
    out: list[PoseResidual] = []
    for s in samples:
        seen = t_base_cam @ s.T_cam_board
        arm = s.T_base_flange @ t_flange_board
        mm, deg = _deviation(seen, arm)
        d = transform_points(seen, points) - transform_points(arm, points)
        corners_mm = float(1000.0 * np.sqrt(np.mean(np.sum(d**2, axis=1))))
        px = None
        if intrinsics is not None:
            k, dist = intrinsics.camera_matrix, intrinsics.distortion
            chain = invert(t_base_cam) @ arm
            if s.object_points is not None and s.image_points is not None:
                a, b = s.image_points, _project(s.object_points, chain, k, dist)
            else:  # no corners kept: against the board's measured pose
                a, b = _project(points, s.T_cam_board, k, dist), _project(points, chain, k, dist)
            px = float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))
        out.append(PoseResidual(mm, deg, corners_mm, px))
    return tuple(out)


def _project(points: FloatArray, t: FloatArray, k: FloatArray, dist: FloatArray) -> FloatArray:
    rvec, tvec = to_rvec_tvec(t)
    img, _ = cv2.projectPoints(points, rvec, tvec, k, dist)
    return np.asarray(img, dtype=np.float64).reshape(-1, 2)


def _pose(r: Any, t: Any) -> FloatArray:
    return make_pose(
        np.asarray(r, dtype=np.float64).reshape(3, 3), np.asarray(t, dtype=np.float64).reshape(3)
    )


def _solutions(samples: Sequence[HandEyeSample]) -> dict[str, tuple[FloatArray, FloatArray | None]]:
    """Method -> (T_base_cam, T_flange_board or None) from each OpenCV solver that succeeds."""
    r_c = [s.T_cam_board[:3, :3] for s in samples]
    t_c = [s.T_cam_board[:3, 3].reshape(3, 1) for s in samples]
    r_b = [s.T_base_flange[:3, :3] for s in samples]
    t_b = [s.T_base_flange[:3, 3].reshape(3, 1) for s in samples]
    inv_f = [invert(s.T_base_flange) for s in samples]
    out: dict[str, tuple[FloatArray, FloatArray | None]] = {}
    for name, method in (
        ("robot-world/Shah", cv2.CALIB_ROBOT_WORLD_HAND_EYE_SHAH),
        ("robot-world/Li", cv2.CALIB_ROBOT_WORLD_HAND_EYE_LI),
    ):
        with contextlib.suppress(cv2.error):
            # AX = ZB with A = T_cam_fboard (world2cam), B = T_base_flange (base2gripper):
            # X = base2world = T_fboard_flange, Z = gripper2cam = T_cam_base
            r_x, t_x, r_z, t_z = cv2.calibrateRobotWorldHandEye(r_c, t_c, r_b, t_b, method=method)
            out[name] = (invert(_pose(r_z, t_z)), invert(_pose(r_x, t_x)))
    for name, method in (
        ("hand-eye/Park", cv2.CALIB_HAND_EYE_PARK),
        ("hand-eye/Tsai", cv2.CALIB_HAND_EYE_TSAI),
    ):
        with contextlib.suppress(cv2.error):
            # eye-to-hand: gripper2base = inv(T_base_flange), target2cam = T_cam_fboard;
            # then cam2gripper = T_base_cam
            r, t = cv2.calibrateHandEye(
                [f[:3, :3] for f in inv_f], [f[:3, 3].reshape(3, 1) for f in inv_f], r_c, t_c, method=method
            )
            out[name] = (_pose(r, t), None)
    return {k: v for k, v in out.items() if np.all(np.isfinite(v[0]))}


def solve_hand_eye(
    samples: Sequence[HandEyeSample],
    board: BoardSpec | None = None,
    intrinsics: Intrinsics | None = None,
) -> HandEyeResult:
    """T_base_cam and T_flange_board from arm poses with the flange board in view (fixed camera).

    Refuses degenerate poses (``check_pose_diversity``). Every OpenCV solution is scored by the RMS distance
    of the board's corners between the camera chain and the arm chain over all poses; the best is kept.
    ``board`` gives the corners (default: a 0.2 m square). With ``intrinsics``, the pixel residuals, and
    when the samples carry their corners, the best solution is refined (``_refine``).
    """
    spread, biggest = check_pose_diversity([s.T_base_flange for s in samples])
    if board is not None:
        w, h = board.squares[0] * board.square, board.squares[1] * board.square
    else:
        w = h = 0.2
    points = np.array([[0, 0, 0], [w, 0, 0], [w, h, 0], [0, h, 0], [w / 2, h / 2, 0]], dtype=np.float64)
    scored: dict[str, tuple[float, FloatArray, FloatArray]] = {}
    for name, (t_base_cam, t_flange_board) in _solutions(samples).items():
        if t_flange_board is None:
            t_flange_board = average_poses(
                [invert(s.T_base_flange) @ t_base_cam @ s.T_cam_board for s in samples]
            )
        res = _residuals(samples, t_base_cam, t_flange_board, points, None)
        score = float(np.sqrt(np.mean([r.corners_mm**2 for r in res])))
        scored[name] = (score, t_base_cam, t_flange_board)
    if not scored:
        raise PerceptionError(
            "OpenCV's hand-eye solvers all failed on these poses: collect more varied poses"
        )
    best = min(scored, key=lambda k: scored[k][0])
    _, t_base_cam, t_flange_board = scored[best]
    notes: list[str] = []
    rw = [k for k in scored if k.startswith("robot-world")]
    he = [k for k in scored if k.startswith("hand-eye")]
    cross_mm = cross_deg = float("nan")
    if rw and he:
        a = scored[min(rw, key=lambda k: scored[k][0])][1]
        b = scored[min(he, key=lambda k: scored[k][0])][1]
        cross_mm, cross_deg = _deviation(a, b)
        if cross_mm > 5.0 or cross_deg > 0.5:
            notes.append(
                f"calibrateRobotWorldHandEye and calibrateHandEye disagree by {cross_mm:.1f} mm / "
                f"{cross_deg:.2f} deg: the poses are barely enough, add more varied ones"
            )
    refined = None
    if intrinsics is not None:
        refined = _refine(samples, t_base_cam, t_flange_board, intrinsics)
    if refined is not None:
        t_base_cam, t_flange_board = refined
        best += " + reprojection refinement"
    offset = float(np.linalg.norm(t_flange_board[:3, 3]))
    if offset > 0.5:
        notes.append(f"the flange board came out {offset:.2f} m from the TCP: is it really on the flange?")
    residuals = _residuals(samples, t_base_cam, t_flange_board, points, intrinsics)
    return HandEyeResult(
        t_base_cam,
        t_flange_board,
        best,
        residuals,
        {k: v[0] for k, v in scored.items()},
        cross_mm,
        cross_deg,
        spread,
        biggest,
        notes,
    )


def _refine(
    samples: Sequence[HandEyeSample], t_base_cam: FloatArray, t_flange_board: FloatArray, intr: Intrinsics
) -> tuple[FloatArray, FloatArray] | None:
    """Both poses by least squares on the pixels: every pose's corners projected through
    inv(T_base_cam) T_base_flange T_flange_board against where the camera saw them (a soft-L1 loss, 1 px).

    A PnP pose is least sure about depth and about tilts of the board; the closed-form solvers weigh those
    as much as the rest, the pixels do not. None when the samples carry no corners or it does not converge.
    """
    from scipy.optimize import least_squares

    use = [s for s in samples if s.object_points is not None and s.image_points is not None]
    if len(use) < MIN_POSES:
        return None
    k, dist = intr.camera_matrix, intr.distortion

    def poses(x: FloatArray) -> tuple[FloatArray, FloatArray]:
        return t_base_cam @ from_rvec_tvec(x[0:3], x[3:6]), t_flange_board @ from_rvec_tvec(x[6:9], x[9:12])

    def residuals(x: FloatArray) -> FloatArray:
        base_cam, flange_board = poses(x)
        cam_base = invert(base_cam)
        out = [
            (_project(s.object_points, cam_base @ s.T_base_flange @ flange_board, k, dist) - s.image_points)
            for s in use
            if s.object_points is not None and s.image_points is not None
        ]
        return np.concatenate(out).ravel()

    try:
        sol = least_squares(residuals, np.zeros(12), loss="soft_l1", f_scale=1.0, x_scale="jac")
    except (ValueError, np.linalg.LinAlgError):
        return None
    if not sol.success or not np.all(np.isfinite(sol.x)):
        return None
    return poses(np.asarray(sol.x, dtype=np.float64))
