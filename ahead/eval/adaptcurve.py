"""The adaptation curve offline: each held-out operator's trials replayed in order through the
per-operator adapter of the service (:mod:`ahead.core.adapt`), trial k scored by the gate decided on
trials 1..k-1 only, against the global gate on the same windows (issue 22, bench/adapt.py).

As in the service, a finished trial is kept as ``windows_per_trial`` evenly spaced windows of its
phase; trial k is scored on all of its windows, each trial counting once in a bin's mean.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from ahead.core.adapt import AdaptConfig, PhaseTrial, decide, thin
from ahead.core.fusion import FusionParams, fused_logits, gate_distance

#: Trial bins of the curve (1-based, inclusive), as issue 22 asks for them.
BINS: tuple[tuple[int, int], ...] = ((1, 5), (6, 10), (11, 20), (21, 30))


@dataclass
class OperatorCurve:
    """Per trial of one operator and phase: Top-1 adapted and global, and whether the adapted gate was
    applied for it."""

    operator: str
    adapted: list[float] = field(default_factory=list)
    base: list[float] = field(default_factory=list)
    applied: list[bool] = field(default_factory=list)


def _top1(x: npt.NDArray[np.float64], mask: npt.NDArray[np.bool_], y: int, params: FusionParams) -> float:
    z = np.where(mask, fused_logits(x, gate_distance(x, mask), params), -np.inf)
    return float(np.mean(np.argmax(z, axis=1) == y))


def operator_curve(
    operator: str,
    trials: Sequence[tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_], int]],
    prior: FusionParams,
    config: AdaptConfig | None = None,
) -> OperatorCurve:
    """``trials``: one phase of the operator's trials in the order performed, each (x (W, N, F),
    mask (W, N), target)."""
    config = config or AdaptConfig()
    curve = OperatorCurve(operator)
    kept: list[PhaseTrial] = []
    for x, mask, y in trials:
        decision = decide(kept, prior, config)
        curve.adapted.append(_top1(x, mask, y, decision.params))
        curve.base.append(_top1(x, mask, y, prior))
        curve.applied.append(decision.applied)
        tx, tm = thin(x, mask, config.windows_per_trial)
        kept.append(PhaseTrial(tx.astype(np.float32), tm, int(y)))
        del kept[: max(0, len(kept) - config.max_trials)]
    return curve


def summarise(curves: Sequence[OperatorCurve], bins: Sequence[tuple[int, int]] = BINS) -> dict[str, Any]:
    """Mean Top-1 per trial bin (adapted, global, gain) over the operators that reached the bin."""
    out: dict[str, Any] = {"operators": len(curves)}
    for lo, hi in bins:
        a = [v for c in curves for v in c.adapted[lo - 1 : hi]]
        b = [v for c in curves for v in c.base[lo - 1 : hi]]
        applied = [v for c in curves for v in c.applied[lo - 1 : hi]]
        if not a:
            continue
        out[f"{lo}-{hi}"] = {
            "trials": len(a),
            "adapted": float(np.mean(a)),
            "global": float(np.mean(b)),
            "gain": float(np.mean(a) - np.mean(b)),
            "applied": float(np.mean(applied)),
        }
    return out


__all__ = ["BINS", "OperatorCurve", "operator_curve", "summarise"]
