"""The Nearest baseline picks the candidate closest to the palm, in either phase."""

from __future__ import annotations

import numpy as np
from ahead_plugins.intent.nearest import NearestConfig, NearestIntent

from ahead.core.scene import MAX_ENTITIES
from ahead.core.transform import Features
from ahead.plugins import Phase


def features(
    palm: tuple[float, float, float],
    objects: list[tuple[float, float, float]],
    slots: list[tuple[float, float, float]],
    t: float = 1.0,
) -> Features:
    hand = np.zeros((30, 21, 3), np.float32)
    hand[-1, 0] = palm  # model index 0 is the palm
    obj = np.zeros((MAX_ENTITIES, 27), np.float32)
    obj[: len(objects), :3] = np.reshape(objects, (-1, 3))
    slot = np.zeros((MAX_ENTITIES, 4), np.float32)
    slot[: len(slots), :3] = np.reshape(slots, (-1, 3))
    return Features(
        t=t,
        hand=hand,
        head=np.zeros((30, 6), np.float32),
        objects=obj,
        object_mask=np.arange(MAX_ENTITIES) < len(objects),
        slots=slot,
        slot_mask=np.arange(MAX_ENTITIES) < len(slots),
    )


def test_nearest_object_and_slot() -> None:
    plugin = NearestIntent(NearestConfig())
    f = features((0.0, 0.0, 1.0), [(0, 0, 3), (0, 0, 1.2), (0, 0, 0)], [(5, 0, 0), (0, 1, 1)])
    assert plugin.predict(f, Phase.OBJECT).tolist() == [0.0, 1.0, 0.0]
    assert plugin.predict(f, Phase.SLOT).tolist() == [0.0, 1.0]


def test_padding_is_never_chosen() -> None:
    # The zero-padded entries sit at the origin, right at the palm: they must be ignored.
    plugin = NearestIntent(NearestConfig())
    f = features((0.0, 0.0, 0.0), [(1, 0, 0), (2, 0, 0)], [])
    assert plugin.predict(f, Phase.OBJECT).tolist() == [1.0, 0.0]
    assert plugin.predict(f, Phase.SLOT).shape == (0,)
