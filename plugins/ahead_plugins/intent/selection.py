"""Shared pieces of the selecting interfaces (the user study's UI, Dwell and Nearest conditions)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ahead.core.transform import Features
from ahead.plugins import Interaction, Phase
from ahead.protocol.messages import Event


def one_hot_or_uniform(
    features: Features, phase: Phase, selected_index: int | None
) -> npt.NDArray[np.float64]:
    """All probability on the selection, or none preferred before there is one."""
    n = int((features.object_mask if phase is Phase.OBJECT else features.slot_mask).sum())
    if n == 0:
        return np.zeros(0)
    if selected_index is None or not 0 <= selected_index < n:
        return np.full(n, 1.0 / n)
    probs = np.zeros(n)
    probs[selected_index] = 1.0
    return probs


class SlotEntry:
    """Slot selection by slot entry (IV-B): the slot is chosen when the held object enters its region.

    The headset reports the entry as a ``slot_entry`` event; the choice lasts until the release."""

    def __init__(self) -> None:
        self.slot: str | None = None

    def observe(self, event: Event) -> Interaction | None:
        if event.kind == "slot_entry":
            self.slot = event.slot_id
        elif event.kind in ("grasp", "release", "trial_redo"):
            self.slot = None
        if event.kind in ("grasp", "release"):
            return Interaction(event.kind, event.object_id, event.t)
        if event.kind == "trial_redo":
            return Interaction("abandon", None, event.t)
        return None
