"""The Dwell baseline of the user study (IV-B): an object is selected after the palm dwells near it
for 1 s; the slot is selected when the grasped object enters its region (a ``slot_entry`` event).

"Near" is the palm within ``radius`` of the object's centroid. The dwell restarts whenever the
nearest object within the radius changes or the palm leaves it; a selection lasts until the grasp.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt
from pydantic import Field

from ahead.core.scene import Scene
from ahead.core.transform import Features
from ahead.plugins import IntentPlugin, Interaction, Phase, PluginConfig, Steering
from ahead.protocol.messages import Event, Select
from ahead_plugins.intent.selection import SlotEntry, one_hot_or_uniform


class DwellConfig(PluginConfig):
    type: Literal["dwell"] = "dwell"
    dwell_s: float = Field(default=1.0, gt=0, description="how long the palm stays near an object")
    radius: float = Field(default=0.10, gt=0, description="palm to object centroid that counts as near, m")


class DwellIntent(IntentPlugin):
    name = "dwell"
    Config = DwellConfig

    def __init__(self, config: PluginConfig) -> None:
        super().__init__(config)
        assert isinstance(config, DwellConfig)
        self.dwell_s = config.dwell_s
        self.radius = config.radius
        self._object_ids: tuple[str, ...] = ()
        self._slot_ids: tuple[str, ...] = ()
        self.reset()

    def reset(self) -> None:
        self.slot_entry = SlotEntry()
        self.object: str | None = None
        self._near: int | None = None
        self._since = 0.0

    def set_scene(self, scene: Scene) -> None:
        self._object_ids, self._slot_ids = scene.object_ids, scene.slot_ids

    def steering(self, phase: Phase) -> Steering:
        return Steering.SELECT

    def selection(self, phase: Phase) -> str | None:
        return self.object if phase is Phase.OBJECT else self.slot_entry.slot

    def predict(self, features: Features, phase: Phase) -> npt.NDArray[np.float64]:
        if phase is Phase.SLOT:
            slot = self.slot_entry.slot
            index = self._slot_ids.index(slot) if slot in self._slot_ids else None
            return one_hot_or_uniform(features, phase, index)
        if self.object is None:
            self._dwell(features)
        index = self._object_ids.index(self.object) if self.object in self._object_ids else None
        return one_hot_or_uniform(features, phase, index)

    def _dwell(self, features: Features) -> None:
        n = int(features.object_mask.sum())
        if n == 0:
            return
        d = np.linalg.norm(features.objects[:n, :3] - features.palm, axis=1)
        k = int(np.argmin(d))
        near = k if d[k] <= self.radius else None
        if near != self._near:
            self._near, self._since = near, features.t
        elif near is not None and features.t - self._since >= self.dwell_s and near < len(self._object_ids):
            self.object = self._object_ids[near]

    def observe(self, message: Event | Select) -> Interaction | None:
        if not isinstance(message, Event):
            return None
        interaction = self.slot_entry.observe(message)
        if interaction is not None:
            self.object, self._near = None, None
        return interaction
