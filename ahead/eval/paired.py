"""A paired comparison of two fixed models on the same windows: the difference of Top-1 with a 95 %
bootstrap interval over episodes (trials), the unit that is independent (windows of one trial are not).

Used by ``ahead eval --checkpoints`` for a fine-tuning's before/after table: is the gain more than the
trial-to-trial spread of one operator's held-out trials?
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ahead.data.windows import WindowSet
from ahead.eval.heldout import Predictor
from ahead.eval.loso import PROTOCOL_STRIDE, TARGETS
from ahead.model.net import Target

__all__ = ["PairedDifference", "paired_difference"]


@dataclass(frozen=True)
class PairedDifference:
    target: Target
    a: str
    b: str
    top1_a: float  # mean over episodes of each episode's Top-1
    top1_b: float
    diff: float  # b - a
    low: float  # the 95 % bootstrap interval of the difference
    high: float
    episodes: int


def _per_episode_top1(windows: WindowSet, target: Target, predictor: Predictor) -> dict[int, float]:
    from ahead.model.rows import phase_rows, window_rank

    rows = phase_rows(windows, target)
    probs = predictor(windows, target, rows)
    _, _, tgt = windows.candidates(target)
    keep = (window_rank(windows)[rows] % PROTOCOL_STRIDE) == 0
    correct = (np.argmax(probs, axis=1) == tgt[rows])[keep]
    episodes = windows.episode[rows][keep]
    return {int(e): float(correct[episodes == e].mean()) for e in np.unique(episodes)}


def paired_difference(
    windows: WindowSet,
    methods: Mapping[str, Predictor],
    a: str,
    b: str,
    *,
    resamples: int = 4000,
    seed: int = 0,
) -> list[PairedDifference]:
    """Top-1 of ``b`` minus ``a`` per phase, episodes resampled with replacement."""
    rng = np.random.default_rng(seed)
    out = []
    for target in TARGETS:
        ta = _per_episode_top1(windows, target, methods[a])
        tb = _per_episode_top1(windows, target, methods[b])
        ids = sorted(set(ta) & set(tb))
        va = np.array([ta[i] for i in ids])
        vb = np.array([tb[i] for i in ids])
        d = vb - va
        picks = rng.integers(0, len(d), size=(resamples, len(d)))
        boot = d[picks].mean(axis=1)
        low, high = np.percentile(boot, [2.5, 97.5])
        out.append(
            PairedDifference(
                target,
                a,
                b,
                float(va.mean()),
                float(vb.mean()),
                float(d.mean()),
                float(low),
                float(high),
                len(ids),
            )
        )
    return out
