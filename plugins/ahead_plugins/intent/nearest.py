"""The paper's Nearest baseline: the candidate whose centroid is nearest the palm, now.

It is reactive, not anticipatory: all probability goes to the nearest candidate. Distances are taken
in the head-centric frame, which is a rigid transform of the world, so they equal world distances.

As an interface (IV-B) the robot follows the nearest object frame by frame, and the slot is chosen as
in Dwell, when the held object enters a slot's region.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt

from ahead.core.transform import Features
from ahead.plugins import IntentPlugin, Interaction, Phase, PluginConfig, Steering
from ahead.protocol.messages import Event, Select
from ahead_plugins.intent.selection import SlotEntry


class NearestConfig(PluginConfig):
    type: Literal["nearest"] = "nearest"


class NearestIntent(IntentPlugin):
    name = "nearest"
    Config = NearestConfig

    def __init__(self, config: PluginConfig) -> None:
        super().__init__(config)
        self.slot_entry = SlotEntry()

    def reset(self) -> None:
        self.slot_entry = SlotEntry()

    def steering(self, phase: Phase) -> Steering:
        return Steering.FOLLOW if phase is Phase.OBJECT else Steering.SELECT

    def selection(self, phase: Phase) -> str | None:
        return self.slot_entry.slot if phase is Phase.SLOT else None

    def observe(self, message: Event | Select) -> Interaction | None:
        return self.slot_entry.observe(message) if isinstance(message, Event) else None

    def predict(self, features: Features, phase: Phase) -> npt.NDArray[np.float64]:
        entities, mask = features.candidates(phase)
        # A handful of candidates: plain float arithmetic on the centroids costs less than numpy calls.
        # Squared distances (in double precision, from the float32 features) rank like distances. As
        # with argmin, the first of equally near candidates wins, and a NaN distance wins outright.
        px, py, pz = features.palm.tolist()
        best, best_d = -1, 0.0
        count = 0
        for keep, (x, y, z) in zip(mask.tolist(), entities[:, :3].tolist(), strict=True):
            if keep:
                d = (x - px) * (x - px) + (y - py) * (y - py) + (z - pz) * (z - pz)
                if best < 0 or d < best_d or (d != d and best_d == best_d):
                    best, best_d = count, d
                count += 1
        probs = [0.0] * count
        if count:
            probs[best] = 1.0
        return np.array(probs)
