"""Object poses from the markers seen in one image: joint PnP over every visible marker of an object, with
the markers that disagree rejected.

Per object, each visible marker alone gives pose hypotheses (IPPE on its four corners: two solutions
for a planar square); with two or more markers, a joint SQPnP over all corners is one more. Every
hypothesis scores the markers by their mean corner reprojection error; the one with the most inliers
(then the lowest error) wins, and a Levenberg-Marquardt refinement over the inliers' corners gives the
pose. A marker is an inlier when its error is under ``max(min_px, rel * its side in pixels)``: a marker
misread elsewhere in the image, or a face that is not where the layout says, is left out and reported.
With one marker only, IPPE's two solutions can be close in error (a small marker seen head-on): the
one nearer ``prior`` (the tracker's last pose) is taken, else the lower error.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np

from ahead.core.geometry import FloatArray
from ahead.perception.aruco import Detections
from ahead.perception.intrinsics import Intrinsics
from ahead.perception.layout import MarkerLayout
from ahead.perception.transforms import from_rvec_tvec, invert, make_pose, rotation_angle_deg, to_rvec_tvec

__all__ = ["FramePoses", "ObjectPose", "PoseConfig", "estimate_poses"]


@dataclass(frozen=True)
class PoseConfig:
    min_px: float = 2.0  # inlier threshold floor, pixels of mean corner error
    rel: float = 0.08  # ... or this fraction of the marker's side in pixels, whichever is larger
    max_rms_px: float = 4.0  # a pose whose inliers reproject worse than this is refused
    ambiguity: float = 1.5  # one marker: IPPE solutions within this error ratio count as ambiguous


@dataclass(frozen=True)
class ObjectPose:
    object_id: str
    T_cam_obj: FloatArray  # (4, 4): the object's right-handed body frame in the camera
    markers: tuple[int, ...]  # the marker ids the pose rests on
    rejected: tuple[int, ...]  # visible markers of this object left out as outliers
    rms_px: float  # reprojection RMS over the inliers' corners


@dataclass(frozen=True)
class FramePoses:
    poses: dict[str, ObjectPose]
    unknown_ids: tuple[int, ...] = ()  # seen, but neither the board's nor any object's
    board_ids: tuple[int, ...] = ()  # the board's markers (not objects)
    refused: dict[str, str] = field(default_factory=dict)  # object id -> why no pose


def _project(points: FloatArray, t: FloatArray, intr: Intrinsics) -> FloatArray:
    rvec, tvec = to_rvec_tvec(t)
    img, _ = cv2.projectPoints(points, rvec, tvec, intr.camera_matrix, intr.distortion)
    return np.asarray(img, dtype=np.float64).reshape(-1, 2)


@dataclass(frozen=True)
class _Marker:
    """One marker's geometry, prepared once per layout: its corners in the object frame, the square
    IPPE_SQUARE wants in its own frame, and the map from that frame back to the object's."""

    corners: FloatArray  # (4, 3) object frame
    square: FloatArray  # (4, 3) marker frame, IPPE_SQUARE's order
    to_object: FloatArray  # (4, 4) T_marker_obj: a marker-frame pose @ this = the object's pose


def _marker(corners: FloatArray) -> _Marker:
    x = corners[1] - corners[0]
    y = corners[0] - corners[3]
    side = float(np.linalg.norm(x))
    x, y = x / side, y / np.linalg.norm(y)
    z = np.array([x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]])
    h = side / 2
    square = np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])
    T_obj_marker = make_pose(np.column_stack([x, y, z]), corners.mean(axis=0))
    return _Marker(corners, square, invert(T_obj_marker))


# Prepared marker geometry per layout (a frozen layout does not change): id(layout) -> (layout, table).
_PREPARED: dict[int, tuple[MarkerLayout, dict[str, dict[int, _Marker]]]] = {}


def _prepared(layout: MarkerLayout) -> dict[str, dict[int, _Marker]]:
    hit = _PREPARED.get(id(layout))
    if hit is not None and hit[0] is layout:
        return hit[1]
    table = {name: {i: _marker(c) for i, c in layout.corners_rh(name).items()} for name in layout.objects}
    if len(_PREPARED) > 16:
        _PREPARED.clear()
    _PREPARED[id(layout)] = (layout, table)
    return table


def _ippe(marker: _Marker, img: FloatArray, intr: Intrinsics) -> list[tuple[FloatArray, float]]:
    """IPPE's two poses of one square marker: solved in the marker's own frame (IPPE_SQUARE's corner
    layout; the generic IPPE is far off for a square off the z = 0 plane), put back in the object's."""
    n, rvecs, tvecs, errs = cv2.solvePnPGeneric(
        marker.square, img, intr.camera_matrix, intr.distortion, flags=cv2.SOLVEPNP_IPPE_SQUARE
    )
    errors = np.asarray(errs).reshape(-1) if errs is not None else np.zeros(n)
    return [(from_rvec_tvec(rvecs[k], tvecs[k]) @ marker.to_object, float(errors[k])) for k in range(n)]


def _in_front(t: FloatArray, points: FloatArray) -> bool:
    cam = points @ t[:3, :3].T + t[:3, 3]
    return bool(np.all(cam[:, 2] > 0.01))


def estimate_poses(
    detections: Detections,
    layout: MarkerLayout,
    intrinsics: Intrinsics,
    *,
    priors: Mapping[str, FloatArray] | None = None,
    config: PoseConfig | None = None,
) -> FramePoses:
    """Every layout object with a visible marker -> its pose in the camera (see the module doc)."""
    cfg = config or PoseConfig()
    owners = layout.marker_owner()
    board = set(layout.board.ids)
    seen: dict[str, list[tuple[int, FloatArray]]] = {}
    unknown: list[int] = []
    board_seen: list[int] = []
    for marker_id, corners in zip(detections.ids.tolist(), detections.corners, strict=True):
        if marker_id in owners:
            seen.setdefault(owners[marker_id][0], []).append((marker_id, corners))
        elif marker_id in board:
            board_seen.append(marker_id)
        else:
            unknown.append(marker_id)
    poses: dict[str, ObjectPose] = {}
    refused: dict[str, str] = {}
    geometry = _prepared(layout)
    for object_id, markers in seen.items():
        prior = None if priors is None else priors.get(object_id)
        result = _object_pose(object_id, markers, geometry[object_id], intrinsics, prior, cfg)
        if isinstance(result, str):
            refused[object_id] = result
        else:
            poses[object_id] = result
    return FramePoses(poses, tuple(sorted(set(unknown))), tuple(sorted(set(board_seen))), refused)


def _object_pose(
    object_id: str,
    markers: list[tuple[int, FloatArray]],
    geometry: dict[int, _Marker],
    intr: Intrinsics,
    prior: FloatArray | None,
    cfg: PoseConfig,
) -> ObjectPose | str:
    models = [geometry[i] for i, _ in markers]
    img = [c for _, c in markers]
    all_obj = np.concatenate([m.corners for m in models]).astype(np.float64)
    all_img = np.concatenate(img).astype(np.float64)
    side_px = [float(np.mean(np.linalg.norm(c - np.roll(c, 1, axis=0), axis=1))) for c in img]
    thresholds = np.array([max(cfg.min_px, cfg.rel * s) for s in side_px])

    # The joint solve first: when every marker agrees with it (the usual case) the per-marker
    # hypotheses are not needed.
    hypotheses: list[FloatArray] = []
    single: list[tuple[FloatArray, float]] = []
    if len(markers) >= 2:
        ok, rvec, tvec = cv2.solvePnP(
            all_obj, all_img, intr.camera_matrix, intr.distortion, flags=cv2.SOLVEPNP_SQPNP
        )
        if ok:
            hypotheses.append(from_rvec_tvec(rvec, tvec))

    def marker_errors(t: FloatArray) -> FloatArray:
        proj = _project(all_obj, t, intr).reshape(-1, 4, 2)
        err: FloatArray = np.linalg.norm(proj - all_img.reshape(-1, 4, 2), axis=2).mean(axis=1)
        return err

    agreed = False
    if hypotheses and _in_front(hypotheses[0], all_obj):
        agreed = bool(np.all(marker_errors(hypotheses[0]) < thresholds))
    if not agreed:
        for m, i in zip(models, img, strict=True):
            sols = _ippe(m, i, intr)
            hypotheses.extend(t for t, _ in sols)
            if len(markers) == 1:
                single = sols

    best: tuple[int, float, FloatArray] | None = None
    for t in hypotheses:
        if not _in_front(t, all_obj):
            continue
        err = marker_errors(t)
        inl = err < thresholds
        score = (int(inl.sum()), -float(err[inl].mean()) if inl.any() else -np.inf)
        if best is None or score > (best[0], best[1]):
            best = (score[0], score[1], t)
    if best is None or best[0] == 0:
        return "no marker agrees with any pose (a wrong marker size or face in the layout?)"

    t = best[2]
    if len(markers) == 1 and len(single) == 2:
        t = _disambiguate(single, prior, cfg, t)
    err = marker_errors(t)
    inliers = err < thresholds
    sel = np.repeat(inliers, 4)
    rvec, tvec = to_rvec_tvec(t)
    rvec, tvec = cv2.solvePnPRefineLM(
        all_obj[sel],
        all_img[sel],
        intr.camera_matrix,
        intr.distortion,
        rvec.reshape(3, 1),
        tvec.reshape(3, 1),
    )
    t = from_rvec_tvec(rvec, tvec)
    residual = np.linalg.norm(_project(all_obj[sel], t, intr) - all_img[sel], axis=1)
    rms = float(np.sqrt(np.mean(residual**2)))
    if rms > cfg.max_rms_px:
        return f"reprojection RMS {rms:.1f} px > {cfg.max_rms_px} px"
    ids = [i for i, _ in markers]
    used = tuple(i for i, keep in zip(ids, inliers, strict=True) if keep)
    rejected = tuple(i for i, keep in zip(ids, inliers, strict=True) if not keep)
    return ObjectPose(object_id, t, used, rejected, rms)


def _disambiguate(
    sols: list[tuple[FloatArray, float]], prior: FloatArray | None, cfg: PoseConfig, chosen: FloatArray
) -> FloatArray:
    """IPPE's two solutions for one square: ambiguous when their errors are close; the prior decides."""
    (t0, e0), (t1, e1) = sorted(sols, key=lambda s: s[1])
    if prior is None or e1 > cfg.ambiguity * max(e0, 1e-6):
        return chosen
    return min((t0, t1), key=lambda t: rotation_angle_deg(t, prior))


def describe(poses: FramePoses) -> dict[str, Any]:
    """A JSON-able summary (for logs and the benchmark)."""
    return {
        "objects": {
            k: {"markers": list(p.markers), "rejected": list(p.rejected), "rms_px": p.rms_px}
            for k, p in poses.poses.items()
        },
        "unknown_ids": list(poses.unknown_ids),
        "refused": poses.refused,
    }
