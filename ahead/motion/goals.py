"""What the controller asks of the robot: motion goals in the robot base frame (metres, radians).

A goal names *where*; the motion layer decides *how* (hover height, descent, gripper, retreat, limits).
Yaw is the tool's rotation about the base z axis with the tool pointing down; ``None`` keeps the
current yaw.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ahead.core.geometry import FloatArray


@dataclass(frozen=True, eq=False)
class HoverGoal:
    """Move to ``h_clear`` above ``point`` with the tool pointing down (preview and commit)."""

    point: FloatArray  # (3,) robot base frame; the hover height is added by the motion layer
    yaw: float | None = None


@dataclass(frozen=True, eq=False)
class GraspGoal:
    """Hover above the object, descend to a grasp height from its pose and size, close, retreat."""

    object_id: str
    centre: FloatArray  # (3,) box centre, robot base frame
    size: FloatArray  # (3,) box extents along its own axes (x, y = horizontal, z = up), metres
    yaw: float  # the box's rotation about base z; the gripper closes across its x extent


@dataclass(frozen=True, eq=False)
class PlaceGoal:
    """Hover above the slot, descend to a release height from its centre and radius, open, retreat."""

    slot_id: str
    centre: FloatArray  # (3,) slot sphere centre, robot base frame
    radius: float


@dataclass(frozen=True, eq=False)
class HoldGoal:
    """Stop smoothly where the robot is and stay there.

    ``abort`` (the operator is gone): drop queued grasps and places too. Without it (hand tracking lost
    for a moment) only hover motion stops: a grasp or place the operator already made is still carried
    out, since the object is already in the virtual hand or the virtual slot.
    """

    abort: bool = True


Goal = HoverGoal | GraspGoal | PlaceGoal | HoldGoal


def point3(p: object) -> FloatArray:
    arr = np.asarray(p, dtype=np.float64).reshape(3)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"goal point must be 3 finite numbers, got {p!r}")
    return arr
