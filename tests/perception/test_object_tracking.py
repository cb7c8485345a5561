"""Tracking on MuJoCo-rendered images (ahead.perception.render): the tabletop's six marker cuboids seen
from 0.6-1.2 m, one face of one box hidden; then a service whose camera replays a rendered sequence in
which a box is moved, and the scene the pipeline uses (and the headset gets) follows."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest

from ahead.config import load_config
from ahead.core.geometry import quat_to_matrix
from ahead.core.scene import Scene
from ahead.perception.aruco import detect_markers, marker_detector
from ahead.perception.pose import estimate_poses
from ahead.perception.tracker import Tracker
from ahead.perception.transforms import make_pose
from tests.polling import until

render = pytest.importorskip("ahead.perception.render")

CONFIG = load_config()
CAL = CONFIG.calibration.build()


def _truth(scene: Scene) -> dict[str, np.ndarray]:
    return {
        o.id: make_pose(CAL.rotation_to_robot(o.rotation), CAL.point_to_robot(o.position))
        for o in scene.objects
    }


def _camera(distance: float, azimuth_deg: float = 0.0, elevation_deg: float = 50.0) -> np.ndarray:
    """A camera on the operator's side, `distance` from the table centre (Unity origin), looking at it."""
    target = CAL.point_to_robot([0.0, 0.0, 0.0])
    a, e = np.radians(azimuth_deg), np.radians(elevation_deg)
    # towards the operator (Unity -z) and up, turned by the azimuth about up
    back = CAL.direction_to_robot([np.sin(a) * np.cos(e), np.sin(e), -np.cos(a) * np.cos(e)])
    pose: np.ndarray = render.look_at(target + distance * back, target)
    return pose


def _yaw_error_deg(q_a: np.ndarray, q_b: np.ndarray) -> float:
    ra, rb = quat_to_matrix(q_a), quat_to_matrix(q_b)
    c = (np.trace(ra.T @ rb) - 1.0) / 2.0
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


@pytest.fixture(scope="module")
def rig(request: Any) -> Any:
    from ahead.scene_io import load_scene

    scene = load_scene(Path(__file__).resolve().parents[2] / "configs" / "scenes" / "tabletop.yaml")
    layout = render.rig_layout({o.id: o.size for o in scene.objects})
    truth = _truth(scene)
    # a box that hides most of red_box's +z face (Unity: its far side) from the camera... here: the -z
    # face, the one towards the operator's side where the camera is
    red = truth["red_box"]
    towards_camera = CAL.direction_to_robot([0.0, 0.0, -1.0])
    occluder = (make_pose(np.eye(3), red[:3, 3] + 0.06 * towards_camera + [0, 0, 0.0]), (0.015, 0.12, 0.1))
    try:
        ms = render.MarkerScene(layout, truth, occluders=[occluder], image_size=(1280, 720), fovy_deg=55.0)
    except Exception as exc:  # no GL backend on this machine
        pytest.skip(f"MuJoCo cannot render here: {exc}")
    yield scene, layout, truth, ms
    ms.close()


@pytest.mark.parametrize("distance", [0.6, 0.9, 1.2])
def test_every_object_within_5_mm_and_3_degrees(rig: Any, distance: float) -> None:
    scene, layout, _, ms = rig
    T_base_cam = _camera(distance)
    image = ms.render(T_base_cam)
    detector = marker_detector(layout)
    intr = ms.intrinsics().with_pose(T_base_cam)
    tracker = Tracker(layout, CAL, T_base_cam)
    poses = estimate_poses(detect_markers(detector, image), layout, intr)
    tracker.update(0.0, poses)
    tracked = tracker.scene(scene)
    assert set(poses.poses) == set(scene.object_ids), (distance, poses.refused)
    errors = {}
    for got, want in zip(tracked.objects, scene.objects, strict=True):
        errors[got.id] = (
            1e3 * float(np.linalg.norm(got.position - want.position)),
            _yaw_error_deg(got.rotation, want.rotation),
        )
    worst = max(e[0] for e in errors.values()), max(e[1] for e in errors.values())
    print(f"{distance} m: worst {worst[0]:.2f} mm, {worst[1]:.2f} deg")
    assert worst[0] < 5.0 and worst[1] < 3.0, (distance, errors)
    # red_box's face towards the camera is hidden: its pose rests on the faces still seen
    red_ids = {m.id for m in layout.objects["red_box"].markers}
    seen = set(detect_markers(detector, image).ids.tolist()) & red_ids
    assert 0 < len(seen) < len(red_ids)


@pytest.mark.asyncio
async def test_a_moved_box_moves_the_services_scene(rig: Any, tmp_path: Path, running_service: Any) -> None:
    from ahead.client import HeadsetClient

    scene, layout, truth, ms = rig
    T_base_cam = _camera(0.9)
    frames = tmp_path / "frames"
    frames.mkdir()
    green_box = next(o for o in scene.objects if o.id == "green_box")
    moved_unity = green_box.position + np.array([0.12, 0.0, 0.0])
    moved = truth["green_box"].copy()
    moved[:3, 3] = CAL.point_to_robot(moved_unity)
    for k in range(16):
        if k == 8:
            ms.move("green_box", moved)  # a hand moved the box
        cv2.imwrite(str(frames / f"{k:03d}.png"), ms.render(T_base_cam))
    ms.move("green_box", truth["green_box"])
    ms.intrinsics().with_pose(T_base_cam).save(tmp_path / "camera.json")
    (tmp_path / "markers.yaml").write_text(layout.dump())
    perception = {
        "camera": {"type": "opencv", "source": str(frames), "fps": 20.0},
        "intrinsics": str(tmp_path / "camera.json"),
        "markers": str(tmp_path / "markers.yaml"),
        "rate_hz": 20.0,
    }
    async with running_service(perception=perception) as service:
        async with HeadsetClient(service.url) as headset:

            def green(scene_msg: dict[str, Any] | None) -> np.ndarray | None:
                if scene_msg is None:
                    return None
                return np.array(next(o["position"] for o in scene_msg["objects"] if o["id"] == "green_box"))

            # the pipeline's scene and the headset's both get the moved box
            def moved_in_pipeline() -> bool:
                return bool(np.linalg.norm(service.state.scene.objects[2].position - moved_unity) < 0.005)

            def moved_on_headset() -> bool:
                g = green(headset.received.scene)
                return g is not None and bool(np.linalg.norm(g - moved_unity) < 0.005)

            await until(moved_in_pipeline, "green_box moved in the pipeline's scene", timeout=15)
            await until(moved_on_headset, "a scene message with green_box moved", timeout=5)
            assert headset.received.scene is not None
            assert all(o["tracked"] for o in headset.received.scene["objects"])  # every box in view
        assert service.perception is not None
        assert service.perception.updates >= 2  # the first poses, then the move
        assert max(service.perception.latencies_ms) < 1000
    assert service.state.scene.object_ids == scene.object_ids
