"""The scene in the robot base frame, through the calibration (see ``ahead.core.frames``).

Objects keep their box geometry: a box's Unity local axes (right, up, forward) become robot-side
local axes (forward, left, up), so its extents are re-ordered to (z_u, x_u, y_u) and its yaw is the
angle of its robot-side x axis about the base z axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ahead.core.frames import Calibration
from ahead.core.geometry import FloatArray, quat_to_matrix
from ahead.core.scene import Scene


@dataclass(frozen=True, eq=False)
class RobotObject:
    id: str
    centre: FloatArray  # (3,) box centre, robot base frame
    size: FloatArray  # (3,) extents along the box's robot-side axes (x, y horizontal when upright; z up)
    yaw: float  # rotation of the box's x axis about base z, radians
    upright: bool  # the box's z axis is within 10 degrees of base z (graspable from above)


@dataclass(frozen=True, eq=False)
class RobotSlot:
    id: str
    centre: FloatArray  # (3,) sphere centre, robot base frame
    radius: float


@dataclass(frozen=True, eq=False)
class RobotScene:
    """The headset scene and the same scene in robot coordinates."""

    scene: Scene
    calibration: Calibration
    objects: tuple[RobotObject, ...]
    slots: tuple[RobotSlot, ...]

    @classmethod
    def build(cls, scene: Scene, calibration: Calibration) -> RobotScene:
        objects = []
        for o in scene.objects:
            rot = quat_to_matrix(calibration.rotation_to_robot(o.rotation))
            objects.append(
                RobotObject(
                    o.id,
                    calibration.point_to_robot(o.position),
                    np.array([o.size[2], o.size[0], o.size[1]]),
                    math.atan2(rot[1, 0], rot[0, 0]),
                    bool(rot[2, 2] > math.cos(math.radians(10.0))),
                )
            )
        slots = tuple(RobotSlot(s.id, calibration.point_to_robot(s.centre), s.radius) for s in scene.slots)
        return cls(scene, calibration, tuple(objects), slots)

    def object(self, id: str) -> RobotObject:
        for o in self.objects:
            if o.id == id:
                return o
        raise KeyError(f"object {id!r} is not in the scene")

    def slot(self, id: str) -> RobotSlot:
        for s in self.slots:
            if s.id == id:
                return s
        raise KeyError(f"slot {id!r} is not in the scene")
