"""What a plugin must provide. Each kind is an abstract class with a pydantic config model.

A plugin's config is chosen by its ``type`` key (``intent: {type: nearest}``); the plugin's ``Config``
declares ``type: Literal["<name>"]`` and forbids unknown keys, so a typo fails at start-up.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from enum import StrEnum
from typing import ClassVar

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict

from ahead.core.transform import Features


class PluginConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    type: str


class Phase(StrEnum):
    """Which candidates are predicted: objects before a grasp event, slots until its release."""

    OBJECT = "object"
    SLOT = "slot"


class IntentPlugin(ABC):
    """Turns one head-centric window into a distribution over the current phase's candidates.

    ``predict`` is called once per frame on the hot path and must not block: keep it to pure compute
    (the whole frame-to-intent path has a budget of about 1 ms).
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
    async def start(self) -> None:
        """Connect to the robot and make it safe to command; raise ``RobotError`` if it is not."""

    @abstractmethod
    async def stop(self) -> None:
        """Hold the robot and disconnect. Must be safe to call twice."""

    @abstractmethod
    async def handle(self, item: object) -> Sequence[object]:
        """React to one pipeline item; return the items to publish."""
