"""A model's probabilities on a WindowSet's windows (:func:`predict`), for calibration, evaluation and
training alike (:mod:`ahead.model.train` re-exports it)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import torch

from ahead.data.windows import WindowSet
from ahead.model.batches import Tensors
from ahead.model.net import IntentNet, PhaseView, Target, UnifiedNet

__all__ = ["predict"]


@torch.no_grad()
def predict(
    net: IntentNet | UnifiedNet,
    windows: WindowSet,
    target: Target,
    rows: npt.NDArray[np.bool_] | None = None,
    batch: int = 50,
) -> npt.NDArray[np.float32]:
    """Softmax probabilities (len(rows), 10) of ``target`` for the selected windows, float32."""
    net.eval()
    view = PhaseView(net, target)
    idx = np.flatnonzero(rows) if rows is not None else np.arange(len(windows))
    tensors = Tensors(windows)
    ent, mask = (
        (tensors.objects, tensors.object_mask) if target == "object" else (tensors.slots, tensors.slot_mask)
    )
    out = np.empty((len(idx), ent.shape[1]), dtype=np.float32)
    for s in range(0, len(idx), batch):
        i = torch.from_numpy(idx[s : s + batch])
        logits = view(tensors.hand[i], tensors.head[i], ent[i], mask[i])
        out[s : s + len(i)] = torch.softmax(logits, dim=-1).numpy()
    return out
