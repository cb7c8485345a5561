"""Object tracking over time: per-frame marker poses (``pose``) -> filtered poses in the robot base ->
the scene the pipeline, the headset and the motion primitives use.

Per object, in the robot base frame:
- **resting on the table** (``rest_on_table``): a cuboid standing upright on the table (its up axis
  within ``upright_deg`` of the table normal, its bottom within ``rest_gap_m`` of the top) is slid along
  the camera ray until its bottom touches the table, and its tilt removed. A single camera's weak
  direction is depth along the ray; the table fixes it. An object lifted or tipped is left as measured.
- **filter**: exponential smoothing with time constant ``tau_s`` (position lerp, rotation slerp), so a
  still object's estimate averages its frames' noise; a step beyond ``follow_m`` is motion and is taken
  whole (a box pushed along the table is followed without lag);
- **jumps**: an estimate more than ``jump_m`` / ``jump_deg`` from the filtered pose is taken only once
  ``confirm`` consecutive frames agree with each other (a box moved by a hand; one misread frame is not);
- **lost**: an object unseen for ``lost_after_s`` is kept at its last pose and flagged ``visible=False``;
- **grasped** (``hold(object_id, T_base_tcp)``): while the arm holds it, the object follows the
  gripper rigidly (its pose relative to the TCP at the grasp) and the camera is ignored for it;
  ``release`` hands it back to the camera at the released pose.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ahead.core.frames import Calibration
from ahead.core.geometry import FloatArray, matrix_to_quat, quat_to_matrix, slerp_quat
from ahead.core.scene import Cuboid, Scene
from ahead.perception.layout import MarkerLayout
from ahead.perception.pose import FramePoses
from ahead.perception.transforms import compose, invert, pose_to_unity, rotation_angle_deg

__all__ = ["TrackedObject", "Tracker", "TrackerConfig"]


@dataclass(frozen=True)
class TrackerConfig:
    tau_s: float = 0.15
    follow_m: float = 0.01  # a step larger than this (but no jump) is motion: taken whole, not smoothed
    jump_m: float = 0.03
    jump_deg: float = 15.0
    confirm: int = 2
    lost_after_s: float = 0.5
    rest_on_table: bool = True
    upright_deg: float = 12.0
    rest_gap_m: float = 0.03
    scene_change_m: float = 0.01  # a scene update goes out when an object moved this much...
    scene_change_deg: float = 5.0  # ... or turned this much since the last scene sent


@dataclass
class TrackedObject:
    object_id: str
    T_base_obj: FloatArray  # the filtered pose of the right-handed body frame
    last_seen: float
    visible: bool = True
    held: bool = False
    T_tcp_obj: FloatArray | None = None  # while held
    _candidate: list[FloatArray] = field(default_factory=list)


def _blend(a: FloatArray, b: FloatArray, u: float) -> FloatArray:
    out = np.eye(4)
    out[:3, 3] = (1 - u) * a[:3, 3] + u * b[:3, 3]
    q = slerp_quat(matrix_to_quat(a[:3, :3]), matrix_to_quat(b[:3, :3]), u)
    out[:3, :3] = quat_to_matrix(q)
    return out


class Tracker:
    """Filtered object poses in the robot base frame; ``scene`` turns them into the pipeline's scene."""

    def __init__(
        self,
        layout: MarkerLayout,
        calibration: Calibration,
        T_base_cam: FloatArray,
        config: TrackerConfig | None = None,
    ) -> None:
        self.layout = layout
        self.calibration = calibration
        self.T_base_cam = T_base_cam
        self.config = config or TrackerConfig()
        self.objects: dict[str, TrackedObject] = {}
        # the table top (Unity y = 0) in the robot base: a point and the upward normal
        self.table_point = calibration.point_to_robot(np.zeros(3))
        self.table_up = calibration.direction_to_robot(np.array([0.0, 1.0, 0.0]))
        self._sent: dict[str, FloatArray] = {}
        self._sent_visible: dict[str, bool] = {}

    # ------------------------------------------------------------------ inputs

    def update(self, t: float, frame: FramePoses) -> None:
        """One camera frame's poses (camera frame) at time t (seconds, any monotonic clock)."""
        cfg = self.config
        for object_id, pose in frame.poses.items():
            measured = self._rest(object_id, compose(self.T_base_cam, pose.T_cam_obj))
            tracked = self.objects.get(object_id)
            if tracked is None:
                self.objects[object_id] = TrackedObject(object_id, measured, t)
                continue
            if tracked.held:
                continue
            dt = max(t - tracked.last_seen, 0.0)
            if self._far(tracked.T_base_obj, measured):
                tracked._candidate.append(measured)
                # a jump is believed once `confirm` frames in a row agree among themselves
                if len(tracked._candidate) >= cfg.confirm and not any(
                    self._far(tracked._candidate[0], c) for c in tracked._candidate[1:]
                ):
                    tracked.T_base_obj = measured
                    tracked._candidate.clear()
                elif len(tracked._candidate) >= cfg.confirm:
                    tracked._candidate = tracked._candidate[1:]
                tracked.last_seen, tracked.visible = t, True
                continue
            tracked._candidate.clear()
            u = 1.0 - float(np.exp(-dt / cfg.tau_s)) if dt > 0 else 0.5
            if np.linalg.norm(measured[:3, 3] - tracked.T_base_obj[:3, 3]) > cfg.follow_m:
                u = 1.0  # beyond the noise: the object is moving, follow it without lag
            tracked.T_base_obj = _blend(tracked.T_base_obj, measured, u)
            tracked.last_seen, tracked.visible = t, True
        for tracked in self.objects.values():
            if not tracked.held and t - tracked.last_seen > cfg.lost_after_s:
                tracked.visible = False

    def hold(self, object_id: str, T_base_tcp: FloatArray) -> None:
        """The arm grasped ``object_id``: from now on it moves with the TCP."""
        tracked = self.objects.get(object_id)
        if tracked is None:
            return  # never seen: the scene keeps its configured pose
        tracked.held = True
        tracked.T_tcp_obj = compose(invert(T_base_tcp), tracked.T_base_obj)

    def follow(self, T_base_tcp: FloatArray) -> None:
        """The arm's TCP moved: held objects move with it."""
        for tracked in self.objects.values():
            if tracked.held and tracked.T_tcp_obj is not None:
                tracked.T_base_obj = compose(T_base_tcp, tracked.T_tcp_obj)

    def release(self, object_id: str) -> None:
        tracked = self.objects.get(object_id)
        if tracked is not None:
            tracked.held, tracked.T_tcp_obj = False, None
            tracked._candidate.clear()

    def held_ids(self) -> tuple[str, ...]:
        return tuple(k for k, v in self.objects.items() if v.held)

    def priors_cam(self) -> dict[str, FloatArray]:
        """The filtered poses in the camera, for the single-marker ambiguity of the next frame."""
        to_cam = invert(self.T_base_cam)
        return {k: compose(to_cam, v.T_base_obj) for k, v in self.objects.items()}

    # ------------------------------------------------------------------ the scene

    def scene(self, base: Scene) -> Scene:
        """``base`` with every tracked object at its tracked pose (objects never seen keep theirs)."""
        objects: list[Cuboid] = []
        for o in base.objects:
            tracked = self.objects.get(o.id)
            if tracked is None:
                objects.append(o)
                continue
            position, rotation = pose_to_unity(tracked.T_base_obj, self.calibration)
            objects.append(Scene.cuboid(o.id, position, self.layout.objects[o.id].size, rotation))
        return Scene(objects=tuple(objects), slots=base.slots)

    def changed(self) -> bool:
        """Has any object moved beyond the thresholds, or been lost or found, since ``mark_sent``?"""
        cfg = self.config
        for k, v in self.objects.items():
            last = self._sent.get(k)
            if last is None or self._sent_visible.get(k) != (v.visible or v.held):
                return True
            if np.linalg.norm(v.T_base_obj[:3, 3] - last[:3, 3]) > cfg.scene_change_m:
                return True
            if rotation_angle_deg(v.T_base_obj, last) > cfg.scene_change_deg:
                return True
        return False

    def mark_sent(self) -> None:
        self._sent = {k: v.T_base_obj.copy() for k, v in self.objects.items()}
        self._sent_visible = {k: v.visible or v.held for k, v in self.objects.items()}

    def status(self) -> dict[str, dict[str, object]]:
        return {
            k: {
                "visible": v.visible,
                "held": v.held,
                "last_seen": v.last_seen,
                "position": v.T_base_obj[:3, 3].tolist(),
            }
            for k, v in self.objects.items()
        }

    # ------------------------------------------------------------------ helpers

    def _far(self, a: FloatArray, b: FloatArray) -> bool:
        cfg = self.config
        return bool(
            np.linalg.norm(a[:3, 3] - b[:3, 3]) > cfg.jump_m or rotation_angle_deg(a, b) > cfg.jump_deg
        )

    def _rest(self, object_id: str, T: FloatArray) -> FloatArray:
        """Slide an upright object on the table along the camera ray onto the table (see the module doc)."""
        cfg = self.config
        if not cfg.rest_on_table:
            return T
        size_u = self.layout.objects[object_id].size
        up_body = T[:3, 2]  # body z_r = Unity body +y: the object's up
        tilt = float(np.degrees(np.arccos(np.clip(up_body @ self.table_up, -1.0, 1.0))))
        half = size_u[1] / 2
        height = float((T[:3, 3] - self.table_point) @ self.table_up)
        if tilt > cfg.upright_deg or abs(height - half) > cfg.rest_gap_m:
            return T
        cam = self.T_base_cam[:3, 3]
        ray = T[:3, 3] - cam
        along = float(ray @ self.table_up)
        if abs(along) < 1e-6:
            return T
        s = 1.0 + (half - height) / along  # cam + s * ray has the centre at height `half`
        out = np.eye(4)
        out[:3, 3] = cam + s * ray
        # remove the tilt: keep the heading of the body's x axis in the table plane
        x = T[:3, 0] - (T[:3, 0] @ self.table_up) * self.table_up
        x /= np.linalg.norm(x)
        out[:3, 0], out[:3, 2] = x, self.table_up
        out[:3, 1] = np.cross(self.table_up, x)
        return out


def unknown_objects(layout: MarkerLayout, scene: Scene) -> list[str]:
    """Layout objects that the scene does not have (a typo in either file)."""
    ids = set(scene.object_ids)
    return [k for k in layout.objects if k not in ids]
