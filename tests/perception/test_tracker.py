"""The tracker on synthetic per-frame poses (no images): filtering, jumps, lost objects, resting on the
table, following the gripper, and the scene it gives the pipeline."""

from __future__ import annotations

import numpy as np
import pytest

from ahead.config import load_config
from ahead.core.scene import Scene
from ahead.perception.intrinsics import Intrinsics
from ahead.perception.layout import MarkerLayout, MarkerSpec, ObjectMarkers
from ahead.perception.pose import FramePoses, ObjectPose
from ahead.perception.tracker import Tracker, TrackerConfig
from ahead.perception.transforms import compose, invert, look_at, make_pose, rotation_angle_deg

CONFIG = load_config()
CAL = CONFIG.calibration.build()
LAYOUT = MarkerLayout(
    objects={
        "red_box": ObjectMarkers(size=(0.05, 0.08, 0.05), markers=[MarkerSpec(id=0, face="+y", size=0.04)]),
        "blue_box": ObjectMarkers(size=(0.05, 0.1, 0.06), markers=[MarkerSpec(id=1, face="+y", size=0.04)]),
    }
)
SCENE = Scene(
    objects=(
        Scene.cuboid("red_box", (-0.2, 0.04, -0.1), (0.05, 0.08, 0.05), (0, 0.259, 0, 0.966)),
        Scene.cuboid("blue_box", (0.1, 0.05, 0.1), (0.05, 0.1, 0.06)),
    )
)
# the camera above the operator's side of the table, looking at its centre (robot base frame)
T_BASE_CAM = look_at(CAL.point_to_robot([0.0, 0.8, -0.7]), CAL.point_to_robot([0.0, 0.0, 0.0]))


def _true_pose(obj_id: str) -> np.ndarray:
    o = next(o for o in SCENE.objects if o.id == obj_id)
    return make_pose(CAL.rotation_to_robot(o.rotation), CAL.point_to_robot(o.position))


def _frame(poses: dict[str, np.ndarray]) -> FramePoses:
    to_cam = invert(T_BASE_CAM)
    return FramePoses({k: ObjectPose(k, compose(to_cam, t), (0,), (), 0.2) for k, t in poses.items()})


def _noisy(t: np.ndarray, rng: np.random.Generator, along_ray_m: float) -> np.ndarray:
    """Noise mostly along the camera ray (a single camera's weak direction), a little across."""
    ray = t[:3, 3] - T_BASE_CAM[:3, 3]
    ray /= np.linalg.norm(ray)
    out = t.copy()
    out[:3, 3] += ray * rng.normal(0, along_ray_m) + rng.normal(0, 0.0008, 3)
    return out


def test_the_scene_from_true_poses_is_the_scene() -> None:
    tr = Tracker(LAYOUT, CAL, T_BASE_CAM)
    tr.update(0.0, _frame({k: _true_pose(k) for k in ("red_box", "blue_box")}))
    out = tr.scene(SCENE)
    for a, b in zip(out.objects, SCENE.objects, strict=True):
        assert np.allclose(a.position, b.position, atol=1e-9)
        assert np.allclose(np.abs(a.rotation @ b.rotation), 1.0, atol=1e-9)


def test_filtering_and_the_table_remove_most_of_the_noise() -> None:
    rng = np.random.default_rng(0)
    truth = _true_pose("red_box")
    results = {}
    for rest in (False, True):
        tr = Tracker(LAYOUT, CAL, T_BASE_CAM, TrackerConfig(rest_on_table=rest))
        for k in range(30):
            tr.update(k / 15, _frame({"red_box": _noisy(truth, rng, 0.006)}))
        results[rest] = np.linalg.norm(tr.objects["red_box"].T_base_obj[:3, 3] - truth[:3, 3])
    assert results[True] < 0.002
    assert results[True] < results[False]


def test_a_moved_object_is_taken_after_confirmation_and_a_lone_outlier_is_not() -> None:
    tr = Tracker(LAYOUT, CAL, T_BASE_CAM)
    truth = _true_pose("red_box")
    moved = truth.copy()
    moved[:3, 3] += CAL.direction_to_robot([0.15, 0.0, 0.05])
    tr.update(0.0, _frame({"red_box": truth}))
    tr.update(0.1, _frame({"red_box": moved}))  # one frame: not yet
    assert np.allclose(tr.objects["red_box"].T_base_obj, truth)
    tr.update(0.2, _frame({"red_box": truth}))  # it was an outlier
    tr.update(0.3, _frame({"red_box": moved}))
    tr.update(0.4, _frame({"red_box": moved}))  # two agreeing frames: moved
    assert np.linalg.norm(tr.objects["red_box"].T_base_obj[:3, 3] - moved[:3, 3]) < 1e-9
    assert tr.changed()
    tr.mark_sent()
    assert not tr.changed()
    scene = tr.scene(SCENE)
    assert np.allclose(scene.objects[0].position, [-0.05, 0.04, -0.05], atol=1e-6)


def test_lost_objects_stay_and_are_flagged() -> None:
    tr = Tracker(LAYOUT, CAL, T_BASE_CAM)
    tr.update(0.0, _frame({"red_box": _true_pose("red_box"), "blue_box": _true_pose("blue_box")}))
    tr.update(1.0, _frame({"red_box": _true_pose("red_box")}))
    assert tr.objects["red_box"].visible and not tr.objects["blue_box"].visible
    assert np.allclose(tr.objects["blue_box"].T_base_obj, _true_pose("blue_box"))
    # losing it is a change the headset hears of (scene.objects[].tracked), finding it again too
    assert tr.changed()
    tr.mark_sent()
    tr.update(1.1, _frame({"red_box": _true_pose("red_box"), "blue_box": _true_pose("blue_box")}))
    assert tr.changed()


def test_a_held_object_follows_the_gripper_until_released() -> None:
    tr = Tracker(LAYOUT, CAL, T_BASE_CAM)
    truth = _true_pose("red_box")
    tr.update(0.0, _frame({"red_box": truth}))
    tcp = make_pose(np.diag([1.0, -1.0, -1.0]), truth[:3, 3] + [0, 0, 0.02])  # tool down on its top
    tr.hold("red_box", tcp)
    lifted = tcp.copy()
    lifted[:3, 3] += [0.1, -0.2, 0.3]
    tr.follow(lifted)
    tr.update(0.1, _frame({"red_box": truth}))  # the camera's view of it is ignored while held
    held = tr.objects["red_box"].T_base_obj
    assert np.allclose(held[:3, 3], truth[:3, 3] + [0.1, -0.2, 0.3])
    assert rotation_angle_deg(held, truth) < 1e-6
    tr.release("red_box")
    assert tr.held_ids() == ()


@pytest.mark.parametrize("tilt_deg", [25.0])
def test_a_tipped_object_is_left_as_measured(tilt_deg: float) -> None:
    tr = Tracker(LAYOUT, CAL, T_BASE_CAM)
    truth = _true_pose("red_box")
    c, s = np.cos(np.radians(tilt_deg)), np.sin(np.radians(tilt_deg))
    tipped = truth @ make_pose(np.array([[1, 0, 0], [0, c, -s], [0, s, c]]), [0, 0, 0])
    tr.update(0.0, _frame({"red_box": tipped}))
    assert np.allclose(tr.objects["red_box"].T_base_obj, tipped)


def test_intrinsics_without_a_pose_are_refused_by_perception() -> None:
    from ahead.errors import PerceptionError
    from ahead.perception.runtime import Perception

    intr = Intrinsics.pinhole(900, 900, 640, 360, (1280, 720))

    async def move(scene: Scene) -> None:
        raise AssertionError

    with pytest.raises(PerceptionError, match="calibrate base"):
        Perception(lambda d: None, LAYOUT, intr, CAL, TrackerConfig(), lambda: SCENE, move, lambda: None)  # type: ignore[arg-type,return-value]
