"""The paper's Nearest baseline: the candidate whose centroid is nearest the palm, now.

It is reactive, not anticipatory: all probability goes to the nearest candidate. Distances are taken
in the head-centric frame, which is a rigid transform of the world, so they equal world distances.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt

from ahead.core.transform import Features
from ahead.plugins import IntentPlugin, Phase, PluginConfig


class NearestConfig(PluginConfig):
    type: Literal["nearest"] = "nearest"


class NearestIntent(IntentPlugin):
    name = "nearest"
    Config = NearestConfig

    def predict(self, features: Features, phase: Phase) -> npt.NDArray[np.float64]:
        if phase is Phase.OBJECT:
            centroids, mask = features.objects[:, :3], features.object_mask
        else:
            centroids, mask = features.slots[:, :3], features.slot_mask
        valid = centroids[mask]
        probs = np.zeros(len(valid))
        if len(valid):
            probs[int(np.argmin(np.linalg.norm(valid - features.palm, axis=1)))] = 1.0
        return probs
