"""The UI baseline of the user study (IV-B): every step is an explicit selection in a UI panel.

``select`` messages pick the object, then the slot; ``execute`` on the selected object grasps it and
``execute`` on the selected slot releases into it. The robot goes only where the operator selected.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt

from ahead.core.scene import Scene
from ahead.core.transform import Features
from ahead.plugins import IntentPlugin, Interaction, Phase, PluginConfig, Steering
from ahead.protocol.messages import Event, Select
from ahead_plugins.intent.selection import one_hot_or_uniform


class UiConfig(PluginConfig):
    type: Literal["ui"] = "ui"


class UiIntent(IntentPlugin):
    name = "ui"
    Config = UiConfig

    def __init__(self, config: PluginConfig) -> None:
        super().__init__(config)
        self._ids: dict[Phase, tuple[str, ...]] = {Phase.OBJECT: (), Phase.SLOT: ()}
        self.reset()

    def reset(self) -> None:
        self.object: str | None = None
        self.slot: str | None = None
        self.holding: str | None = None

    def steering(self, phase: Phase) -> Steering:
        return Steering.SELECT

    def selection(self, phase: Phase) -> str | None:
        return self.object if phase is Phase.OBJECT else self.slot

    def set_scene(self, scene: Scene) -> None:
        self._ids = {Phase.OBJECT: scene.object_ids, Phase.SLOT: scene.slot_ids}

    def predict(self, features: Features, phase: Phase) -> npt.NDArray[np.float64]:
        chosen = self.selection(phase)
        ids = self._ids[phase]
        return one_hot_or_uniform(features, phase, ids.index(chosen) if chosen in ids else None)

    def observe(self, message: Event | Select) -> Interaction | None:
        if isinstance(message, Event):
            interaction = super().observe(message)  # a headset may still report natural grasps
            if interaction is not None:
                self._after(interaction)
            return interaction
        if message.target == "object":
            if self.holding is not None:
                return None  # the panel of another object while carrying: ignored, as the UI would
            if message.action == "select":
                self.object = message.id
                return None
            if message.id != self.object:
                self.object = message.id  # execute implies selecting what it executes
            interaction = Interaction("grasp", message.id, message.t)
        else:
            if self.holding is None:
                return None  # a slot panel before anything is grasped does nothing
            if message.action == "select":
                self.slot = message.id
                return None
            self.slot = message.id
            interaction = Interaction("release", self.holding, message.t, slot_id=message.id)
        self._after(interaction)
        return interaction

    def _after(self, interaction: Interaction) -> None:
        if interaction.kind == "grasp":
            self.holding, self.object, self.slot = interaction.id, None, None
        else:
            self.holding, self.slot, self.object = None, None, None
