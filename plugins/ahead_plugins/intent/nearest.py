"""The paper's Nearest baseline: the candidate whose centroid is nearest the palm, now.

It is reactive, not anticipatory: all probability goes to the nearest candidate. Distances are taken
in the head-centric frame, which is a rigid transform of the world, so they equal world distances.

The user study's Nearest condition (IV-B) is this model with the ``follow`` interface: the robot
follows the nearest object frame by frame and takes the slot the held object enters.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt

from ahead.core.intent import Phase
from ahead.core.transform import Features
from ahead.plugins import IntentModel, PluginConfig


class NearestConfig(PluginConfig):
    type: Literal["nearest"] = "nearest"


class NearestIntent(IntentModel):
    name = "nearest"
    Config = NearestConfig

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
