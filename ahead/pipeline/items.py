"""Values that flow through the pipeline. Every stage passes on what it does not handle.

``received_ns`` is the ``time.perf_counter_ns()`` at which the originating message arrived; it rides
along so the end of the pipeline can measure frame-to-output latency.
"""

from __future__ import annotations

from dataclasses import dataclass

from ahead.core.geometry import FloatArray
from ahead.core.resampler import Hold, Sample, Window
from ahead.core.scene import Scene
from ahead.core.transform import Features
from ahead.motion.goals import Goal
from ahead.plugins.base import Interaction
from ahead.protocol.messages import Event, Frame, Intent, Select


@dataclass(frozen=True, slots=True)
class SessionStarted:
    session_id: str
    mirror: bool  # left-handed operator: mirror into the right-hand convention


@dataclass(frozen=True, slots=True)
class SessionEnded:
    session_id: str


@dataclass(frozen=True, slots=True)
class SceneChanged:
    scene: Scene


@dataclass(frozen=True, slots=True)
class FrameIn:
    frame: Frame  # as received (validated)
    sample: Sample  # the same frame as the core's numpy sample
    received_ns: int


@dataclass(frozen=True, slots=True)
class EventIn:
    event: Event
    received_ns: int


@dataclass(frozen=True, slots=True)
class SelectIn:
    select: Select
    received_ns: int


@dataclass(frozen=True, slots=True)
class WindowReady:
    window: Window
    received_ns: int


@dataclass(frozen=True, slots=True)
class WindowHeld:
    hold: Hold
    received_ns: int


@dataclass(frozen=True, slots=True)
class FeaturesReady:
    features: Features
    palm: FloatArray  # (3,) the newest palm, headset world frame (the controller gates on it)
    received_ns: int


@dataclass(frozen=True, slots=True)
class IntentOut:
    message: Intent
    palm: FloatArray | None  # (3,) world palm of the frame; None when the window was not ready
    received_ns: int


@dataclass(frozen=True, slots=True)
class InteractionIn:
    """A grasp or release as the interface defines it (``IntentPlugin.observe``)."""

    interaction: Interaction
    received_ns: int


@dataclass(frozen=True, slots=True)
class GoalOut:
    """A new goal for the arm from the controller, in the robot base frame."""

    goal: Goal
    t: float  # headset time of the frame or event behind it
    received_ns: int
