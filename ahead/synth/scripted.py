"""A scripted pick-and-place: analytic, deterministic motion for exercising the pipeline.

This is *not* a model of a person. The palm follows minimum-jerk straight-line segments (rest ->
above the object -> the slot -> rest), the hand is a rigid open-hand template, and the head keeps
looking at the current target. It exists so that the service, recording and replay can run end to end
without a headset; the human-like synthetic operators are a separate, larger piece of work.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from ahead.core.geometry import FloatArray, matrix_to_quat
from ahead.core.hand import NUM_OPENXR_JOINTS, OPENXR_JOINTS
from ahead.core.scene import Scene
from ahead.protocol.messages import Event, Frame, Pose

HEAD = np.array([0.0, 0.45, -0.65])  # seated operator, eyes 0.45 m above the table, facing +z
REST = np.array([0.12, 0.12, -0.42])  # palm at rest near the table's near edge


def _hand_template() -> FloatArray:
    """26 OpenXR joints of an open right hand, palm down, fingers along +z, relative to the palm."""
    j = np.zeros((NUM_OPENXR_JOINTS, 3))
    j[OPENXR_JOINTS.index("wrist")] = (0.0, 0.01, -0.045)
    fingers = {"index": -0.025, "middle": 0.0, "ring": 0.02, "little": 0.038}
    lengths = {
        "index": (0.045, 0.028, 0.022, 0.02),
        "middle": (0.048, 0.031, 0.024, 0.021),
        "ring": (0.045, 0.029, 0.022, 0.02),
        "little": (0.04, 0.022, 0.018, 0.017),
    }
    # A right hand seen from above, palm down, fingers forward: the thumb is on the left (-x).
    for name, x in fingers.items():
        j[OPENXR_JOINTS.index(f"{name}_metacarpal")] = (x * 0.6, 0.005, -0.025)
        z = 0.04
        j[OPENXR_JOINTS.index(f"{name}_proximal")] = (x, 0.0, z)
        for seg, length in zip(("intermediate", "distal", "tip"), lengths[name][1:], strict=True):
            z += length
            j[OPENXR_JOINTS.index(f"{name}_{seg}")] = (x * 1.05, -0.004 * (z - 0.04) / 0.02, z)
    thumb = [(-0.025, 0.0, -0.03), (-0.045, -0.005, -0.005), (-0.06, -0.01, 0.015), (-0.07, -0.012, 0.035)]
    for seg, p in zip(("metacarpal", "proximal", "distal", "tip"), thumb, strict=True):
        j[OPENXR_JOINTS.index(f"thumb_{seg}")] = p
    return j


HAND = _hand_template()


def minimum_jerk(u: FloatArray) -> FloatArray:
    """Minimum-jerk position profile s(u) = 10u^3 - 15u^4 + 6u^5 on u in [0, 1]."""
    u = np.clip(u, 0.0, 1.0)
    return u**3 * (10 - 15 * u + 6 * u * u)


def _look_rotation(forward: FloatArray) -> FloatArray:
    """Unity LookRotation(forward, up=+y) as a quaternion (x, y, z, w)."""
    f = forward / np.linalg.norm(forward)
    right = np.cross(np.array([0.0, 1.0, 0.0]), f)  # Unity is left-handed: right = up x forward
    right /= np.linalg.norm(right)
    up = np.cross(f, right)
    return matrix_to_quat(np.column_stack([right, up, f]))


@dataclass(frozen=True)
class Segment:
    start: FloatArray
    end: FloatArray
    duration: float
    lift: float  # height of the arc over the straight line, metres


def _reach_time(a: FloatArray, b: FloatArray) -> float:
    return 0.7 + 0.8 * float(np.linalg.norm(b - a))  # grows with distance, ~1-1.5 s for a table reach


def scripted_trials(
    scene: Scene,
    trials: Sequence[tuple[str, str]],
    *,
    rate_hz: float = 60.0,
    t0: float = 100.0,
) -> Iterator[Frame | Event]:
    """Frames and events of ``trials`` (object id, slot id) performed one after another."""
    objects = {o.id: o for o in scene.objects}
    slots = {s.id: s for s in scene.slots}
    t = t0
    dt = 1.0 / rate_hz
    for obj_id, slot_id in trials:
        obj, slot = objects[obj_id], slots[slot_id]
        grasp_at = obj.position + np.array([0.0, obj.size[1] / 2 + 0.02, 0.0])
        place_at = slot.centre.copy()
        plan: list[tuple[Segment, Event | None]] = [
            (Segment(REST, REST, 0.6, 0.0), None),  # settle, so the window fills before the reach
            (
                Segment(REST, grasp_at, _reach_time(REST, grasp_at), 0.05),
                Event(t=0.0, kind="grasp", object_id=obj_id),
            ),
            (
                Segment(grasp_at, place_at, _reach_time(grasp_at, place_at), 0.12),
                Event(t=0.0, kind="release", object_id=obj_id),
            ),
            (Segment(place_at, REST, _reach_time(place_at, REST), 0.05), None),
        ]
        for seg, closing_event in plan:
            steps = max(1, round(seg.duration * rate_hz))
            entered = False
            for k in range(1, steps + 1):
                u = minimum_jerk(np.array(k / steps))
                palm = (
                    seg.start + (seg.end - seg.start) * u + np.array([0.0, seg.lift * 4 * u * (1 - u), 0.0])
                )
                target = seg.end
                yield _frame(t, palm, target)
                in_slot = np.linalg.norm(palm - slot.centre) < slot.radius
                if closing_event is not None and closing_event.kind == "release" and in_slot and not entered:
                    entered = True
                    yield Event(t=t, kind="slot_entry", slot_id=slot_id)
                t += dt
            if closing_event is not None:
                yield closing_event.model_copy(update={"t": t - dt})


def _frame(t: float, palm: FloatArray, target: FloatArray) -> Frame:
    joints = palm + HAND
    look = _look_rotation(target - HEAD)
    return Frame(
        t=round(t, 6),
        joints=[(float(x), float(y), float(z)) for x, y, z in joints],
        head=Pose(
            position=(float(HEAD[0]), float(HEAD[1]), float(HEAD[2])),
            rotation=(float(look[0]), float(look[1]), float(look[2]), float(look[3])),
        ),
    )
