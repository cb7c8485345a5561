"""Joint PnP over an object's visible markers, from corners projected through a known camera (no image):
accuracy, outlier rejection, one marker only, unknown ids."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from ahead.perception.aruco import Detections
from ahead.perception.intrinsics import Intrinsics
from ahead.perception.layout import MarkerLayout, MarkerSpec, ObjectMarkers
from ahead.perception.pose import estimate_poses
from ahead.perception.transforms import make_pose, rotation_angle_deg, to_rvec_tvec

INTR = Intrinsics.pinhole(900.0, 900.0, 640.0, 360.0, (1280, 720))
FACES = ("+x", "-x", "+y", "+z", "-z")
LAYOUT = MarkerLayout(
    board={"first_id": 60},
    objects={
        "red_box": ObjectMarkers(
            size=(0.05, 0.08, 0.05),
            markers=[MarkerSpec(id=i, face=f, size=0.04) for i, f in enumerate(FACES)],
        ),
        "blue_box": ObjectMarkers(
            size=(0.06, 0.06, 0.06),
            markers=[MarkerSpec(id=5 + i, face=f, size=0.045) for i, f in enumerate(FACES)],
        ),
    },
)


def _rot(axis: str, deg: float) -> np.ndarray:
    v = {"x": [1, 0, 0], "y": [0, 1, 0], "z": [0, 0, 1]}[axis]
    r, _ = cv2.Rodrigues(np.radians(deg) * np.array(v, dtype=float))
    return np.asarray(r)


def _detections(truth: dict[str, np.ndarray], noise_px: float, rng: np.random.Generator) -> Detections:
    """Every marker facing the camera, its corners projected (+ noise)."""
    ids, corners = [], []
    for name, t in truth.items():
        for mid, pts in LAYOUT.corners_rh(name).items():
            cam = pts @ t[:3, :3].T + t[:3, 3]
            normal = np.cross(cam[1] - cam[0], cam[3] - cam[0])  # towards the viewer when it faces us
            if normal @ cam.mean(axis=0) >= -1e-6 * np.linalg.norm(normal):
                continue
            rvec, tvec = to_rvec_tvec(t)
            img, _ = cv2.projectPoints(pts, rvec, tvec, INTR.camera_matrix, INTR.distortion)
            ids.append(mid)
            corners.append(img.reshape(4, 2) + rng.normal(0, noise_px, (4, 2)))
    return Detections(np.array(ids), np.array(corners))


@pytest.fixture
def truth() -> dict[str, np.ndarray]:
    # the camera 0.9 m away, looking down ~50 deg at two boxes standing on a table (object z up)
    look = _rot("x", -130.0)  # camera axes: the object's up points up in the image, seen from above
    return {
        "red_box": make_pose(look @ _rot("z", 30.0), [-0.08, 0.02, 0.9]),
        "blue_box": make_pose(look @ _rot("z", -65.0), [0.1, -0.03, 1.0]),
    }


def test_joint_pnp_recovers_each_object(truth: dict[str, np.ndarray]) -> None:
    exact = estimate_poses(_detections(truth, 0.0, np.random.default_rng(0)), LAYOUT, INTR)
    for name, t in truth.items():
        assert np.allclose(exact.poses[name].T_cam_obj, t, atol=1e-9), name
    # corner noise of 0.15 px (sub-pixel refined corners): one frame, before any filtering
    det = _detections(truth, 0.15, np.random.default_rng(0))
    assert len(det) >= 4
    out = estimate_poses(det, LAYOUT, INTR)
    assert set(out.poses) == set(truth)
    for name, t in truth.items():
        p = out.poses[name]
        assert np.linalg.norm(p.T_cam_obj[:3, 3] - t[:3, 3]) < 0.005, name
        assert rotation_angle_deg(p.T_cam_obj, t) < 1.5, name
        assert len(p.markers) >= 2 and not p.rejected and p.rms_px < 1.0


def test_a_misplaced_marker_is_rejected(truth: dict[str, np.ndarray]) -> None:
    det = _detections(truth, 0.2, np.random.default_rng(1))
    k = int(np.flatnonzero(np.isin(det.ids, [0, 1, 2, 3, 4]))[0])
    corners = det.corners.copy()
    corners[k] += [60.0, -25.0]  # one of red_box's markers read 6 cm off
    out = estimate_poses(Detections(det.ids, corners), LAYOUT, INTR)
    red = out.poses["red_box"]
    assert red.rejected == (int(det.ids[k]),)
    assert np.linalg.norm(red.T_cam_obj[:3, 3] - truth["red_box"][:3, 3]) < 0.005


def test_one_marker_and_unknown_ids(truth: dict[str, np.ndarray]) -> None:
    det = _detections(truth, 0.2, np.random.default_rng(2))
    keep = det.ids == det.ids[np.isin(det.ids, [0, 1, 2, 3, 4])][0]  # one of red_box's markers only
    extra = np.array([[[10, 10], [40, 10], [40, 40], [10, 40]]], dtype=float)
    one = Detections(
        np.concatenate([det.ids[keep], [42, 61]]), np.concatenate([det.corners[keep], extra, extra])
    )
    out = estimate_poses(one, LAYOUT, INTR, priors={"red_box": truth["red_box"]})
    assert set(out.poses) == {"red_box"}
    assert out.unknown_ids == (42,) and out.board_ids == (61,)
    assert np.linalg.norm(out.poses["red_box"].T_cam_obj[:3, 3] - truth["red_box"][:3, 3]) < 0.01
    assert rotation_angle_deg(out.poses["red_box"].T_cam_obj, truth["red_box"]) < 5
