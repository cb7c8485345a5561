"""Which windows a model trains and is scored on, and their order: numpy only, no torch.

Shared by training (:mod:`ahead.model.train`, which re-exports these), calibration and the evaluations
(:mod:`ahead.eval`), which can select rows without importing the training loop.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from ahead.data.windows import WindowPhase, WindowSet

if TYPE_CHECKING:
    from ahead.model.net import Target

__all__ = ["phase_rows", "split_episodes", "window_rank"]


def phase_rows(windows: WindowSet, target: Target) -> npt.NDArray[np.bool_]:
    """Windows a ``target`` model trains and is evaluated on (III-B.3)."""
    if target == "object":
        return np.asarray(windows.phase == WindowPhase.PRE_GRASP)
    return np.asarray(windows.phase != WindowPhase.PRE_GRASP)


def window_rank(windows: WindowSet) -> npt.NDArray[np.int64]:
    """Position of each window within its episode (windows are stored in time order per episode)."""
    episode = windows.episode
    start = np.r_[0, np.flatnonzero(np.diff(episode)) + 1]
    lengths = np.diff(np.r_[start, len(episode)])
    return np.arange(len(episode)) - np.repeat(start, lengths)


def split_episodes(
    windows: WindowSet, rows: npt.NDArray[np.bool_], fraction: float, seed: int
) -> npt.NDArray[np.bool_]:
    """A validation mask over ``rows``: whole episodes, about ``fraction`` of them."""
    episodes = np.unique(windows.episode[rows])
    rng = np.random.default_rng(seed)
    k = max(1, round(fraction * len(episodes)))
    val_eps = rng.choice(episodes, size=min(k, len(episodes) - 1) if len(episodes) > 1 else 0, replace=False)
    return rows & np.isin(windows.episode, val_eps)
