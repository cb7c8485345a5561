"""The ``ui`` interface, the UI baseline of the user study (IV-B): every step is an explicit selection
in a UI panel.

``select`` messages pick the object, then the slot; ``execute`` on the selected object grasps it and
``execute`` on the selected slot releases into it. The robot goes only where the operator selected.
A headset may still report natural grasps and releases; they count too.
"""

from __future__ import annotations

from typing import Literal

from ahead.core.intent import Interaction, Phase, SessionView, Steering
from ahead.plugins import Interface, PluginConfig, headset_interaction
from ahead.protocol.messages import Event, Select


class UiConfig(PluginConfig):
    type: Literal["ui"] = "ui"


class UiInterface(Interface):
    name = "ui"
    Config = UiConfig

    def __init__(self, config: PluginConfig) -> None:
        super().__init__(config)
        self.reset()

    def reset(self) -> None:
        self.object: str | None = None  # the selections; what is held is the session's
        self.slot: str | None = None

    def steering(self, phase: Phase) -> Steering:
        return Steering.SELECT

    def selection(self, session: SessionView) -> str | None:
        return self.object if session.phase is Phase.OBJECT else self.slot

    def observe(self, message: Event | Select, session: SessionView) -> Interaction | None:
        holding = session.holding
        if isinstance(message, Event):
            interaction = headset_interaction(message)
        elif message.target == "object":
            if holding is not None:
                return None  # the panel of another object while carrying: ignored, as the UI would
            self.object = message.id  # execute implies selecting what it executes
            if message.action == "select":
                return None
            interaction = Interaction("grasp", message.id, message.t)
        else:
            if holding is None:
                return None  # a slot panel before anything is grasped does nothing
            self.slot = message.id
            if message.action == "select":
                return None
            interaction = Interaction("release", holding, message.t, slot_id=message.id)
        if interaction is not None:
            self.object = self.slot = None  # a grasp or release ends the choices it acted on
        return interaction
