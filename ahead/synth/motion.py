"""What a synthetic operator produces: one trial (``TrialMotion``) or the idle time between trials
(``IdleMotion``), as arrays that can be streamed as protocol messages.

The records are kept apart from the model that fills them (``ahead.synth.operator``) so that code that
only consumes motion, and the model's own modules, need not import the operator.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import numpy.typing as npt

from ahead.core.geometry import FloatArray
from ahead.protocol.messages import Event, Frame, Pose, Select

BoolArray = npt.NDArray[np.bool_]
Interface = Literal["natural", "ui", "dwell"]


@dataclass
class TrialMotion:
    """One trial from its start signal to the release, as the headset would report it.

    Beyond the recorded signals it carries ground truth that no headset reports (``t_move``,
    ``hesitated_toward`` and the rest), for analysis and tests.
    """

    participant: str
    object_id: str
    slot_id: str
    times: FloatArray  # (n,) headset timestamps, s; ~60 Hz with jitter; strictly increasing
    joints: FloatArray  # (n, 26, 3) OpenXR joints, world, metres
    tracked: BoolArray  # (n,) hand tracked; False in dropouts (joints hold their last tracked value)
    head_position: FloatArray  # (n, 3)
    head_rotation: FloatArray  # (n, 4) unit (x, y, z, w); head forward = rotate(q, +z)
    events: list[Event]  # grasp, slot_entry, release (natural, dwell); none for the UI
    selects: list[Select]  # UI: select object, execute, select slot, execute; empty otherwise
    t_start: float  # the start signal (the first frame)
    t_onset: float  # the palm leaves the 0.1 m sphere around its start position
    t_grasp: float  # grasp event (UI: the object's execute)
    t_release: float  # release event (UI: the slot's execute); the last frame
    interface: Interface = "natural"
    t_move: float = 0.0  # ground truth: kinematic start of the reach
    t_head_turn: float = (
        0.0  # ground truth: the reach's head turn starts (toward a distractor first if hesitating)
    )
    t_slot_entry: float | None = None  # slot_entry event (natural, dwell)
    hesitated_toward: str | None = None  # the distractor a hesitation first headed for
    corrections: int = 0  # corrective sub-movements (reach and transport)
    grip_width: float = 0.0  # the object's extent along the grip axis, metres
    object_position: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))  # (n, 3) its centre
    changed_mind_toward: str | None = None  # ground truth: the object a change of mind first reached for
    hovered_toward: str | None = None  # the near object a reach hovered between the target and
    slot_changed_mind_toward: str | None = None  # the slot a change of mind first carried toward
    slot_hovered_toward: str | None = None  # the near slot a carry hovered between the target and
    object_rest: FloatArray | None = None  # (3,) where the item comes to rest in the slot after the
    # release (a drop release: it falls from above and beside the slot); None: where it was released

    def messages(self) -> list[Frame | Event | Select]:
        """Frames, events and selects in time order (an event follows the frame it happened in)."""
        frames = to_frames(self.times, self.joints, self.tracked, self.head_position, self.head_rotation)
        keyed: list[tuple[float, int, Frame | Event | Select]] = [(f.t, 0, f) for f in frames]
        keyed += [(e.t, 1, e) for e in self.events]
        keyed += [(s.t, 1, s) for s in self.selects]
        keyed.sort(key=lambda item: (item[0], item[1]))
        return [m for _, _, m in keyed]


@dataclass
class IdleMotion:
    """Frames between trials: the hand goes back to a rest pose and idles there (``SyntheticOperator.rest``).

    ``end_palm`` is the palm at the last frame; pass it as the next trial's ``start_palm`` for a
    continuous stream.
    """

    participant: str
    times: FloatArray
    joints: FloatArray
    tracked: BoolArray
    head_position: FloatArray
    head_rotation: FloatArray
    end_palm: FloatArray

    def messages(self) -> list[Frame]:
        return to_frames(self.times, self.joints, self.tracked, self.head_position, self.head_rotation)


def to_frames(
    times: FloatArray, joints: FloatArray, tracked: BoolArray, head_p: FloatArray, head_q: FloatArray
) -> list[Frame]:
    """Protocol frames from the per-frame arrays."""
    out = []
    for t, j, tr, hp, hq in zip(
        times.tolist(), joints.tolist(), tracked.tolist(), head_p.tolist(), head_q.tolist(), strict=True
    ):
        out.append(
            Frame(
                t=t,
                joints=[(a, b, c) for a, b, c in j],
                tracked=tr,
                head=Pose(position=(hp[0], hp[1], hp[2]), rotation=(hq[0], hq[1], hq[2], hq[3])),
            )
        )
    return out
