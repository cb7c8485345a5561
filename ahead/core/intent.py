"""The domain values of intent: phases, what an interface may steer, grasps and releases, predictions.

I/O-free and wire-free: the intent stage produces a ``Prediction``, the controller reads it, and only
the sink at the edge turns it into a protocol ``intent`` message.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Literal, Protocol

from ahead.core.geometry import FloatArray
from ahead.core.resampler import HoldReason


class Phase(StrEnum):
    """Which candidates are predicted: objects before a grasp, slots until its release."""

    OBJECT = "object"
    SLOT = "slot"


class Steering(StrEnum):
    """How the controller turns predictions into robot motion, per phase (III-D, IV-B)."""

    GATED = "gated"  # distance-gated preview/commit with hysteresis (the learned model, III-D)
    FOLLOW = "follow"  # go to the top-1 of every frame, no gate (the Nearest baseline's objects)
    SELECT = "select"  # go only to an explicit selection (UI; Dwell; slot entry for Nearest)


@dataclass(frozen=True, slots=True)
class Interaction:
    """A grasp or release as the interface defines it (a grasp event, or a UI ``execute``)."""

    kind: Literal["grasp", "release", "abandon"]
    id: str | None  # the object grasped or released; None for abandon
    t: float
    slot_id: str | None = None  # a release into a slot the interface names (the UI's execute)


@dataclass(frozen=True, slots=True)
class Prediction:
    """One frame's intent: a distribution over the phase's candidates, or why there is none.

    ``probs`` follows ``candidates`` (scene order); it is empty when ``hold`` says why no window was
    ready. ``palm`` is the newest palm in the headset world frame (the controller gates on it).
    """

    t: float
    phase: Phase
    candidates: tuple[str, ...]
    probs: tuple[float, ...]
    palm: FloatArray | None
    selected: str | None  # the interface's explicit selection of this phase, if any
    model: str  # the intent model's name
    hold: HoldReason | None = None

    @property
    def ready(self) -> bool:
        return self.hold is None

    @property
    def top1(self) -> str | None:
        """The first most probable candidate (as argmax), None without a distribution."""
        if not self.probs:
            return None
        return self.candidates[self.probs.index(max(self.probs))]


class SessionView(Protocol):
    """What stages and interfaces read of the session (``ahead.pipeline.state.SessionState`` owns it)."""

    @property
    def phase(self) -> Phase: ...
    @property
    def holding(self) -> str | None: ...
    @property
    def slot_entry(self) -> str | None: ...
