"""The ``dwell`` interface, the Dwell baseline of the user study (IV-B): an object is selected after
the palm dwells near it for 1 s; the slot is selected when the grasped object enters its region (the
session's slot entry, from a ``slot_entry`` event).

"Near" is the palm within ``radius`` of the object's centroid. The dwell restarts whenever the
nearest object within the radius changes or the palm leaves it; a selection lasts until the grasp.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from ahead.core.intent import Interaction, Phase, SessionView, Steering
from ahead.core.transform import Features
from ahead.plugins import Interface, PluginConfig, headset_interaction
from ahead.protocol.messages import Event, Select


class DwellConfig(PluginConfig):
    type: Literal["dwell"] = "dwell"
    dwell_s: float = Field(default=1.0, gt=0, description="how long the palm stays near an object")
    radius: float = Field(default=0.10, gt=0, description="palm to object centroid that counts as near, m")


class DwellInterface(Interface):
    name = "dwell"
    Config = DwellConfig

    def __init__(self, config: PluginConfig) -> None:
        super().__init__(config)
        assert isinstance(config, DwellConfig)
        self.dwell_s = config.dwell_s
        self.radius = config.radius
        self.reset()

    def reset(self) -> None:
        self.object: str | None = None
        self._near: int | None = None
        self._since = 0.0

    def steering(self, phase: Phase) -> Steering:
        return Steering.SELECT

    def dwell_rule(self) -> tuple[float, float]:
        return self.dwell_s, self.radius

    def selection(self, session: SessionView) -> str | None:
        return self.object if session.phase is Phase.OBJECT else session.slot_entry

    def frame(self, features: Features, session: SessionView, candidates: tuple[str, ...]) -> None:
        if session.phase is not Phase.OBJECT or self.object is not None:
            return
        n = int(features.object_mask.sum())
        if n == 0:
            return
        d = np.linalg.norm(features.objects[:n, :3] - features.palm, axis=1)
        k = int(np.argmin(d))
        near = k if d[k] <= self.radius else None
        if near != self._near:
            self._near, self._since = near, features.t
        elif near is not None and features.t - self._since >= self.dwell_s and near < len(candidates):
            self.object = candidates[near]

    def observe(self, message: Event | Select, session: SessionView) -> Interaction | None:
        interaction = headset_interaction(message) if isinstance(message, Event) else None
        if interaction is not None:
            self.object, self._near = None, None
        return interaction
