"""What a plugin must provide. Each kind is an abstract class with a pydantic config model.

A plugin's config is chosen by its ``type`` key (``intent: {type: nearest}``); the plugin's ``Config``
declares ``type: Literal["<name>"]`` and forbids unknown keys, so a typo fails at start-up.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING, ClassVar, Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict

from ahead.core.scene import Scene
from ahead.core.transform import Features
from ahead.protocol.messages import Event, Select

if TYPE_CHECKING:
    from ahead.control.robot_scene import RobotScene


class PluginConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    type: str


class Phase(StrEnum):
    """Which candidates are predicted: objects before a grasp event, slots until its release."""

    OBJECT = "object"
    SLOT = "slot"


class Steering(StrEnum):
    """How the controller turns an intent plugin's output into robot motion, per phase (III-D, IV-B)."""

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


class IntentPlugin(ABC):
    """Turns one head-centric window into a distribution over the current phase's candidates.

    ``predict`` is called once per frame on the hot path and must not block: keep it to pure compute
    (the whole frame-to-intent path has a budget of about 1 ms).

    An interface (the user-study conditions) may also *select* candidates explicitly (``selection``)
    and decide what counts as a grasp or a release (``observe``); ``steering`` tells the controller
    which of its outputs to act on.
    """

    name: ClassVar[str]
    Config: ClassVar[type[PluginConfig]]

    def __init__(self, config: PluginConfig) -> None:
        self.config = config

    @abstractmethod
    def predict(self, features: Features, phase: Phase) -> npt.NDArray[np.float64]:
        """Probabilities over the valid candidates of ``phase`` (the True entries of its mask, in
        scene order); non-negative and summing to 1."""

    def reset(self) -> None:  # noqa: B027 - optional hook, most plugins are stateless
        """Forget per-session state (called when a controller connects)."""

    def set_scene(self, scene: Scene) -> None:  # noqa: B027 - optional hook
        """The current scene (at start and whenever it changes): ids in scene order, world geometry."""

    def steering(self, phase: Phase) -> Steering:
        return Steering.GATED

    def selection(self, phase: Phase) -> str | None:
        """The candidate of ``phase`` selected explicitly, if this interface selects (else None)."""
        return None

    def observe(self, message: Event | Select) -> Interaction | None:
        """See an accepted event or selection; return the grasp or release it stands for, if any.

        The default follows the headset's grasp callbacks: ``grasp`` and ``release`` events, and a
        ``trial_redo`` abandons whatever the hand held. Selections mean nothing to it.
        """
        if isinstance(message, Event):
            if message.kind in ("grasp", "release"):
                return Interaction(message.kind, message.object_id, message.t)
            if message.kind == "trial_redo":
                return Interaction("abandon", None, message.t)
        return None


class RobotPlugin(ABC):
    """A robot driver: the last stage of the pipeline.

    It is started before the first client connects and stopped on shutdown; ``handle`` receives every
    pipeline item (intents, controller decisions, events) and returns items to publish (robot states).
    """

    name: ClassVar[str]
    Config: ClassVar[type[PluginConfig]]

    def __init__(self, config: PluginConfig) -> None:
        self.config = config

    @abstractmethod
    async def start(self, scene: RobotScene) -> None:
        """Connect to the robot and make it safe to command; raise ``RobotError`` if it is not.

        ``scene`` is the workspace in the robot base frame (a simulator builds it; a driver may check
        that it is reachable)."""

    @abstractmethod
    async def stop(self) -> None:
        """Hold the robot and disconnect. Must be safe to call twice."""

    @abstractmethod
    async def handle(self, item: object) -> Sequence[object]:
        """React to one pipeline item; return the items to publish."""
