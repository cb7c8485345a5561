"""The ``headset`` interface (the default): the operator just works in the twin.

Grasps and releases are the headset's own ``grasp`` / ``release`` events (a ``trial_redo`` abandons
the trial), nothing is selected explicitly, and the robot follows the paper's distance-gated
preview/commit controller (III-D) in both phases.
"""

from __future__ import annotations

from typing import Literal

from ahead.core.intent import Interaction, Phase, SessionView, Steering
from ahead.plugins import Interface, PluginConfig, headset_interaction
from ahead.protocol.messages import Event, Select


class HeadsetConfig(PluginConfig):
    type: Literal["headset"] = "headset"


class HeadsetInterface(Interface):
    name = "headset"
    Config = HeadsetConfig

    def steering(self, phase: Phase) -> Steering:
        return Steering.GATED

    def observe(self, message: Event | Select, session: SessionView) -> Interaction | None:
        return headset_interaction(message)
