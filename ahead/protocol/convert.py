"""Conversions between protocol messages and the core's numpy types."""

from __future__ import annotations

from operator import itemgetter

import numpy as np

from ahead.core.hand import JOINTS21
from ahead.core.resampler import Sample
from ahead.core.scene import Scene
from ahead.protocol.messages import Frame, SceneMsg, SceneObject, SceneSlot

_USED = itemgetter(*JOINTS21)  # the model's 21 joints, in plain Python (no numpy call)


def frame_to_sample(frame: Frame) -> Sample:
    tracked = frame.tracked
    joint_tracked = frame.joint_tracked
    if tracked and joint_tracked is not None:
        # The model needs every one of its 21 joints; an untracked metacarpal does not matter.
        tracked = all(_USED(joint_tracked))
    head = frame.head
    return Sample(
        t=frame.t,
        joints=np.asarray(frame.joints, dtype=np.float64),
        hand_tracked=tracked,
        head_position=np.asarray(head.position, dtype=np.float64),
        head_rotation=np.asarray(head.rotation, dtype=np.float64),
    )


def scene_from_msg(msg: SceneMsg) -> Scene:
    return Scene(
        objects=tuple(Scene.cuboid(o.id, o.position, o.size, o.rotation) for o in msg.objects),
        slots=tuple(Scene.sphere(s.id, s.centre, s.radius) for s in msg.slots),
    )


def scene_to_msg(scene: Scene) -> SceneMsg:
    def vec3(a: np.ndarray) -> tuple[float, float, float]:
        return (float(a[0]), float(a[1]), float(a[2]))

    return SceneMsg(
        objects=[
            SceneObject(
                id=o.id,
                position=vec3(o.position),
                rotation=(
                    float(o.rotation[0]),
                    float(o.rotation[1]),
                    float(o.rotation[2]),
                    float(o.rotation[3]),
                ),
                size=vec3(o.size),
            )
            for o in scene.objects
        ],
        slots=[SceneSlot(id=s.id, centre=vec3(s.centre), radius=s.radius) for s in scene.slots],
    )
