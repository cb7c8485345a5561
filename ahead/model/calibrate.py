"""Temperature scaling (Guo et al. 2017): make the model's confidence mean what it says.

The controller latches a hypothesis at p >= 0.65 (III-D), so a probability must be calibrated, not
only ranked. One temperature per model is fitted on validation windows (held-out episodes of the
training participants) by minimising the negative log-likelihood, then folded into the last layers
(logits are linear in them), so the exported graph is unchanged.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import torch
from torch import Tensor, nn

from ahead.data.windows import WindowSet
from ahead.model.inference import predict
from ahead.model.net import IntentNet
from ahead.model.rows import phase_rows, split_episodes, window_rank

if TYPE_CHECKING:
    from ahead.model.trainconfig import TrainConfig


@torch.no_grad()
def fit_temperature(logits: Tensor, target: Tensor) -> float:
    """The T > 0 minimising the NLL of ``softmax(logits / T)``, by a 1-D search over log T."""
    logits = logits.float()

    def nll(log_t: float) -> float:
        return float(nn.functional.cross_entropy(logits / math.exp(log_t), target))

    lo, hi = math.log(0.05), math.log(20.0)
    for _ in range(60):  # golden-section search; NLL is unimodal in log T
        a = hi - (hi - lo) / 1.618034
        b = lo + (hi - lo) / 1.618034
        if nll(a) < nll(b):
            hi = b
        else:
            lo = a
    return math.exp(0.5 * (lo + hi))


@torch.no_grad()
def fold_temperature(net: IntentNet, temperature: float) -> None:
    """Divide the model's logits by ``temperature`` by scaling its last linear layers in place."""
    if net.args.kind == "relational":
        last = [m for m in net.core.head if isinstance(m, nn.Linear)][-1]
        layers = [last, net.core.prior]
    else:
        layers = [[m for m in net.branch.head if isinstance(m, nn.Linear)][-1]]
    for layer in layers:
        layer.weight.div_(temperature)
        if layer.bias is not None:
            layer.bias.div_(temperature)


def validation_rows(config: TrainConfig, windows: WindowSet) -> npt.NDArray[np.bool_]:
    """The validation windows of a training run (the same held-out episodes ``train`` used)."""
    target = config.model.target
    assert target is not None, "calibration is per phase: the model needs a target"
    rows = phase_rows(windows, target) & ~np.isin(windows.participant, list(config.exclude))
    val = split_episodes(windows, rows, config.val_fraction, config.seed)
    return np.asarray(val & (window_rank(windows) % config.val_stride == 0))


@torch.no_grad()
def calibrate(net: IntentNet, config: TrainConfig, windows: WindowSet) -> dict[str, float]:
    """Fit the temperature on the run's validation windows and fold it into ``net``; returns the
    temperature and the validation NLL before and after."""
    target = net.args.target
    assert target is not None
    rows = validation_rows(config, windows)
    _, _, tgt = windows.candidates(target)
    probs = torch.from_numpy(predict(net, windows, target, rows, batch=500)).double()
    logits = torch.log(probs.clamp_min(1e-30))  # masked candidates stay at ~-69, far below the rest
    y = torch.from_numpy(tgt[rows])
    temperature = fit_temperature(logits, y)
    before = float(nn.functional.cross_entropy(logits, y))
    after = float(nn.functional.cross_entropy(logits / temperature, y))
    fold_temperature(net, temperature)
    return {"temperature": temperature, "val_nll_before": before, "val_nll_after": after}
