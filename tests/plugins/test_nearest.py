"""The Nearest baseline picks the candidate closest to the palm, in either phase."""

from __future__ import annotations

import numpy as np
from ahead_plugins.intent.nearest import NearestConfig, NearestIntent

from ahead.core.scene import MAX_ENTITIES
from ahead.core.transform import Features
from ahead.plugins import Interaction, Phase, Steering
from ahead.protocol.messages import Event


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


def test_as_an_interface_it_follows_objects_and_selects_slots_on_entry() -> None:
    plugin = NearestIntent(NearestConfig())
    assert plugin.steering(Phase.OBJECT) is Steering.FOLLOW and plugin.steering(Phase.SLOT) is Steering.SELECT
    assert plugin.observe(Event(t=1.0, kind="grasp", object_id="a")) == Interaction("grasp", "a", 1.0)
    assert plugin.selection(Phase.SLOT) is None
    plugin.observe(Event(t=2.0, kind="slot_entry", slot_id="s2"))
    assert plugin.selection(Phase.SLOT) == "s2"
    plugin.observe(Event(t=3.0, kind="release", object_id="a"))
    assert plugin.selection(Phase.SLOT) is None
