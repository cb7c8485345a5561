"""The ``follow`` interface, the Nearest condition of the user study (IV-B).

The robot follows the intent model's top-1 object frame by frame (with ``intent: {type: nearest}``,
the object nearest the palm), and the slot is chosen as in Dwell: when the held object enters a
slot's region (the session's slot entry). Grasps and releases are the headset's.
"""

from __future__ import annotations

from typing import Literal

from ahead.core.intent import Interaction, Phase, SessionView, Steering
from ahead.plugins import Interface, PluginConfig, headset_interaction
from ahead.protocol.messages import Event, Select


class FollowConfig(PluginConfig):
    type: Literal["follow"] = "follow"


class FollowInterface(Interface):
    name = "follow"
    Config = FollowConfig

    def steering(self, phase: Phase) -> Steering:
        return Steering.FOLLOW if phase is Phase.OBJECT else Steering.SELECT

    def selection(self, session: SessionView) -> str | None:
        return session.slot_entry if session.phase is Phase.SLOT else None

    def observe(self, message: Event | Select, session: SessionView) -> Interaction | None:
        return headset_interaction(message)
