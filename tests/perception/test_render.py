"""The marker-scene renderer (ahead/perception/render.py): rendered markers land where OpenCV projects the
layout's corners, with the right ids; an occluder hides a marker; a moved object's markers move.

Rendering runs once per module (a fixture); without a usable OpenGL backend the rendered tests skip.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest

from ahead.config import load_config
from ahead.core.geometry import FloatArray
from ahead.errors import PerceptionError
from ahead.perception.aruco import charuco_board, charuco_detector, detect_markers, marker_detector
from ahead.perception.layout import MarkerLayout
from ahead.perception.render import (
    MarkerScene,
    Occluder,
    box_extents_rh,
    look_at,
    pinhole_intrinsics,
    rig_layout,
)
from ahead.perception.transforms import invert, make_pose, transform_points
from ahead.scene_io import load_scene

ROOT = Path(__file__).resolve().parents[2]
TABLETOP = ROOT / "configs" / "scenes" / "tabletop.yaml"
SIZE = (1280, 720)
FOVY = 40.0
CENTRE = np.array([0.64, 0.0, 0.0])  # the tabletop's objects, in the robot base
MOVED = "red_box"
HIDDEN = "green_box"  # its top marker is hidden by the occluder


def _tabletop() -> tuple[MarkerLayout, dict[str, FloatArray]]:
    """The tabletop's objects (a marker on each face but the bottom) at their poses in the robot base,
    through the default calibration: the Unity rotation mapped to the robot IS the O_r body pose."""
    cal = load_config(ROOT / "configs" / "default.yaml").calibration.build()
    scene = load_scene(TABLETOP)
    layout = rig_layout({o.id: tuple(o.size) for o in scene.objects})
    poses = {
        o.id: make_pose(cal.rotation_to_robot(o.rotation), cal.point_to_robot(o.position))
        for o in scene.objects
    }
    return layout, poses


def _camera() -> FloatArray:
    """0.9 m from the table centre, looking down at 50 degrees, from the robot's side, a little off axis."""
    el, az = math.radians(50.0), math.radians(205.0)
    eye = CENTRE + 0.9 * np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    return look_at(eye, CENTRE)


def _marker_world(layout: MarkerLayout, poses: dict[str, FloatArray], marker_id: int) -> FloatArray:
    name, _ = layout.marker_owner()[marker_id]
    return transform_points(poses[name], layout.corners_rh(name)[marker_id])


def _moved_pose(t: FloatArray) -> FloatArray:
    yaw = math.radians(30.0)
    rz = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1.0]])
    return make_pose(rz @ t[:3, :3], t[:3, 3] + np.array([-0.04, 0.06, 0.0]))


def _occluder(layout: MarkerLayout, poses: dict[str, FloatArray], cam: FloatArray) -> tuple[FloatArray, int]:
    """A 5 cm square card a quarter of the way from the hidden object's top marker to the camera."""
    top = next(m.id for m in layout.objects[HIDDEN].markers if m.face == "+y")
    centre = _marker_world(layout, poses, top).mean(axis=0)
    pos = centre + 0.25 * (cam[:3, 3] - centre)
    return make_pose(cam[:3, :3], pos), top


def _board_pose() -> FloatArray:
    """The ChArUco board flat on the table, printed side up (OpenCV's board z points down), beside the
    objects."""
    r = np.column_stack([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
    return make_pose(r, [0.5, -0.45, 0.0005])


def _board_camera() -> FloatArray:
    centre = _board_pose()[:3, 3] + [0.14, -0.10, 0.0]
    return look_at(centre + np.array([-0.35, 0.2, 0.55]), centre)


@pytest.fixture(scope="module")
def rendered() -> Iterator[dict[str, Any]]:
    """The tabletop from one camera, then with red_box moved; with an occluder (and the board), and the
    board from a camera of its own. Two scenes, five renders: a few seconds on a software renderer."""
    layout, poses = _tabletop()
    cam = _camera()
    occ_pose, hidden = _occluder(layout, poses, cam)
    moved = _moved_pose(poses[MOVED])
    timings: dict[str, float] = {}
    images: dict[str, np.ndarray] = {}

    def shot(scene: MarkerScene, name: str, camera: FloatArray) -> None:
        t0 = time.perf_counter()
        images[name] = scene.render(camera)
        timings[f"{name}_s"] = time.perf_counter() - t0

    try:
        t0 = time.perf_counter()
        tabletop = MarkerScene(layout, poses, image_size=SIZE, fovy_deg=FOVY)
    except PerceptionError as exc:
        if "no OpenGL backend" not in str(exc):
            raise
        pytest.skip(str(exc))  # nothing renders on this machine
    timings["build_s"] = time.perf_counter() - t0
    with tabletop:
        intrinsics = tabletop.intrinsics()
        shot(tabletop, "base", cam)
        shot(tabletop, "base_again", cam)
        tabletop.move(MOVED, moved)
        shot(tabletop, "moved", cam)
    with MarkerScene(
        layout,
        poses,
        board_pose=_board_pose(),
        occluders=[Occluder(occ_pose, (0.05, 0.05, 0.004))],
        image_size=SIZE,
        fovy_deg=FOVY,
    ) as occluded:
        shot(occluded, "occluded", cam)
        shot(occluded, "board", _board_camera())
    yield {
        "layout": layout,
        "poses": poses,
        "moved": {**poses, MOVED: moved},
        "camera": cam,
        "hidden": hidden,
        "images": images,
        "intrinsics": intrinsics,
        "timings": {k: round(v, 3) for k, v in timings.items()},
    }


def _errors(
    detections: Any, layout: MarkerLayout, poses: dict[str, FloatArray], cam: FloatArray
) -> dict[int, FloatArray]:
    """Per detected id: the distance (4,) of each detected corner from cv2.projectPoints of the layout's."""
    k = pinhole_intrinsics(SIZE, FOVY)
    t_cam_base = invert(cam)
    rvec, _ = cv2.Rodrigues(t_cam_base[:3, :3])
    owner = layout.marker_owner()
    out = {}
    for marker_id, corners in zip(detections.ids.tolist(), detections.corners, strict=True):
        assert marker_id in owner, f"detected id {marker_id} is no marker of the layout"
        world = _marker_world(layout, poses, marker_id)
        proj, _ = cv2.projectPoints(world, rvec, t_cam_base[:3, 3], k.camera_matrix, k.distortion)
        out[marker_id] = np.linalg.norm(proj.reshape(4, 2) - corners, axis=1)
    return out


def _ray_hits_box(p: FloatArray, q: FloatArray, t_box: FloatArray, half: FloatArray) -> bool:
    """Whether the segment p -> q passes through the box (a slab test in the box frame)."""
    a, b = transform_points(invert(t_box), np.array([p, q]))
    d = b - a
    lo, hi = 0.0, 1.0
    for i in range(3):
        if abs(d[i]) < 1e-12:
            if abs(a[i]) > half[i]:
                return False
            continue
        t0, t1 = sorted(((-half[i] - a[i]) / d[i], (half[i] - a[i]) / d[i]))
        lo, hi = max(lo, t0), min(hi, t1)
        if lo > hi:
            return False
    return True


def _visible(
    layout: MarkerLayout, poses: dict[str, FloatArray], cam: FloatArray, max_angle_deg: float = 60.0
) -> set[int]:
    """The markers facing the camera within max_angle_deg, inside the image and not behind another box."""
    k = pinhole_intrinsics(SIZE, FOVY).camera_matrix
    eye = cam[:3, 3]
    out = set()
    for marker_id, (name, _) in layout.marker_owner().items():
        world = _marker_world(layout, poses, marker_id)
        normal = np.cross(world[1] - world[0], world[0] - world[3])
        view = eye - world.mean(axis=0)
        if normal @ view < math.cos(math.radians(max_angle_deg)) * np.linalg.norm(normal) * np.linalg.norm(
            view
        ):
            continue
        pc = transform_points(invert(cam), world)
        uv = (pc[:, :2] / pc[:, 2:]) * [k[0, 0], k[1, 1]] + k[:2, 2]
        if np.any(uv < 5) or np.any(uv > np.array(SIZE) - 5):
            continue
        others = [
            (poses[o], np.asarray(box_extents_rh(layout.objects[o].size)) / 2) for o in poses if o != name
        ]
        if any(_ray_hits_box(c, eye, t, h) for c in world for t, h in others):
            continue
        out.add(marker_id)
    return out


# -- geometry without rendering -------------------------------------------------------------------


def test_look_at_is_an_opencv_camera() -> None:
    eye, target = np.array([0.1, 0.3, 0.8]), np.array([0.6, 0.0, 0.0])
    t = look_at(eye, target)
    r = t[:3, :3]
    assert np.allclose(r @ r.T, np.eye(3)) and np.isclose(np.linalg.det(r), 1.0)
    assert np.allclose(t[:3, 3], eye)
    assert np.allclose(r[:, 2], (target - eye) / np.linalg.norm(target - eye))  # z forward
    assert abs(r[2, 0]) < 1e-12  # x (image right) is horizontal
    assert r[2, 1] < 0  # y (image down) points down in the world
    # the target projects to the image centre; a point above it projects higher (smaller v)
    k = pinhole_intrinsics(SIZE, FOVY)
    for p, check in (
        (target, lambda u, v: np.allclose([u, v], k.camera_matrix[:2, 2])),
        (target + np.array([0, 0, 0.1]), lambda u, v: v < k.camera_matrix[1, 2]),
    ):
        pc = transform_points(invert(t), p)
        u, v = (k.camera_matrix @ (pc / pc[2]))[:2]
        assert check(u, v)
    with pytest.raises(ValueError):
        look_at(eye, eye)
    with pytest.raises(ValueError):
        look_at([0, 0, 1], [0, 0, 0])


def test_pinhole_intrinsics() -> None:
    k = pinhole_intrinsics((1280, 720), 40.0)
    assert k.image_size == (1280, 720)
    assert np.isclose(k.camera_matrix[0, 0], 360 / math.tan(math.radians(20)))
    assert np.allclose(k.camera_matrix[:2, 2], [639.5, 359.5])  # pixel centres at integers
    assert np.allclose(k.distortion, 0)


def test_rig_layout_markers_sit_on_the_box() -> None:
    layout, _ = _tabletop()
    for name, obj in layout.objects.items():
        half = np.asarray(box_extents_rh(obj.size)) / 2
        assert len(obj.markers) == 5 and {m.face for m in obj.markers} == {"+x", "-x", "+y", "+z", "-z"}
        for corners in layout.corners_rh(name).values():
            assert np.all(np.abs(corners) <= half + 1e-12)
            # every corner lies on one face: one coordinate at the box's half extent
            assert np.all(np.isclose(np.abs(corners), half).any(axis=1)), name


# -- rendered ---------------------------------------------------------------------------------------


def test_rendered_corners_match_opencv_projection(rendered: dict[str, Any]) -> None:
    layout, poses, cam = rendered["layout"], rendered["poses"], rendered["camera"]
    k = rendered["intrinsics"]
    assert k.image_size == SIZE and np.allclose(k.camera_matrix, pinhole_intrinsics(SIZE, FOVY).camera_matrix)
    image = rendered["images"]["base"]
    assert image.shape == (SIZE[1], SIZE[0], 3) and image.dtype == np.uint8
    assert np.array_equal(image, rendered["images"]["base_again"])  # deterministic
    detections = detect_markers(marker_detector(layout), image)
    errors = _errors(detections, layout, poses, cam)
    assert len(errors) == len(detections), "an id was detected twice"
    all_err = np.concatenate(list(errors.values()))
    print(
        f"{len(errors)} markers: corner error median {np.median(all_err):.3f} px, "
        f"p90 {np.percentile(all_err, 90):.3f} px, max {all_err.max():.3f} px; "
        f"timings {rendered['timings']}"
    )
    assert np.median(all_err) < 0.5
    # the right id: each marker's corners are near its own projection (a wrong id would be cm off)
    assert all(np.median(e) < 1.5 for e in errors.values()), errors
    visible = _visible(layout, poses, cam)
    assert len(visible) >= 10
    assert visible <= set(errors), f"visible markers not detected: {sorted(visible - set(errors))}"


def test_board_corners_match_opencv_projection(rendered: dict[str, Any]) -> None:
    """The ChArUco board in OpenCV's board frame: its chessboard corners land on cv2.projectPoints."""
    layout, cam = rendered["layout"], _board_camera()
    grey = cv2.cvtColor(rendered["images"]["board"], cv2.COLOR_BGR2GRAY)
    corners, ids, _, _ = charuco_detector(layout).detectBoard(grey)
    assert ids is not None and len(ids) == 24  # all 6 x 4 inner corners of the 7 x 5 board
    board = charuco_board(layout.board, layout.dictionary)
    world = transform_points(_board_pose(), np.asarray(board.getChessboardCorners()))
    k = pinhole_intrinsics(SIZE, FOVY)
    t_cam_base = invert(cam)
    rvec, _ = cv2.Rodrigues(t_cam_base[:3, :3])
    proj, _ = cv2.projectPoints(world, rvec, t_cam_base[:3, 3], k.camera_matrix, k.distortion)
    err = np.linalg.norm(proj.reshape(-1, 2)[ids.ravel()] - corners.reshape(-1, 2), axis=1)
    print(f"{len(ids)} ChArUco corners: median {np.median(err):.3f} px, max {err.max():.3f} px")
    assert np.median(err) < 0.2


def test_occluder_hides_one_marker(rendered: dict[str, Any]) -> None:
    layout, poses, cam, hidden = rendered["layout"], rendered["poses"], rendered["camera"], rendered["hidden"]
    detector = marker_detector(layout)
    base = set(detect_markers(detector, rendered["images"]["base"]).ids.tolist())
    occluded = set(detect_markers(detector, rendered["images"]["occluded"]).ids.tolist())
    assert hidden in base and hidden in _visible(layout, poses, cam)
    assert hidden not in occluded
    owner = layout.marker_owner()
    others = {i for i in base if owner[i][0] != HIDDEN}
    assert others <= occluded, f"the occluder hid more: {sorted(others - occluded)}"


def test_moved_object_markers_move(rendered: dict[str, Any]) -> None:
    layout, cam = rendered["layout"], rendered["camera"]
    detector = marker_detector(layout)
    base = detect_markers(detector, rendered["images"]["base"])
    moved = detect_markers(detector, rendered["images"]["moved"])
    owner = layout.marker_owner()
    mine = [i for i in moved.ids.tolist() if owner[i][0] == MOVED]
    assert len(mine) >= 2
    # where the new pose projects them ...
    errors = _errors(moved, layout, rendered["moved"], cam)
    assert np.median(np.concatenate([errors[i] for i in mine])) < 0.5
    # ... far from where they were; the other objects' markers stay put
    before = dict(zip(base.ids.tolist(), base.corners, strict=True))
    after = dict(zip(moved.ids.tolist(), moved.corners, strict=True))
    for i in mine:
        if i in before:
            assert np.linalg.norm(after[i] - before[i], axis=1).min() > 10.0
    still = [i for i in before if owner[i][0] != MOVED and i in after]
    assert len(still) >= 10
    assert max(np.abs(after[i] - before[i]).max() for i in still) < 0.05


def test_bad_scenes_are_refused_before_any_rendering() -> None:
    layout, poses = _tabletop()
    with pytest.raises(PerceptionError, match="not in the marker layout"):
        MarkerScene(layout, {"no_such_box": np.eye(4)})
    mirrored = np.diag([1.0, 1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="proper rotation"):
        MarkerScene(layout, {**poses, MOVED: mirrored})
    with pytest.raises(ValueError, match="occluder"):
        MarkerScene(layout, poses, occluders=[(np.eye(4), (0.1, 0.0, 0.1))])
