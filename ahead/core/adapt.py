"""Learning each operator while they work: a per-operator refit of the fusion gate (issue 22).

Every finished trial labels itself: the grasp names the object, the release (its slot entry) names
the slot. The service keeps, per phase of each finished trial, the fusion inputs of some of its windows
(:mod:`ahead.core.fusion`) and the candidate that turned out to be the target. After each trial the
operator's gate weights are refitted on all their trials, pulled towards the global fit (a Gaussian
prior of strength ``l2``), and the refit is *applied only while it beats the global gate on the
operator's own finished trials, each scored by a fit that never saw it* (leave one trial out; beyond
``max_folds`` trials, that many folds of whole trials). An operator the global fit already serves well
therefore keeps it.

I/O-free apart from :meth:`OperatorLog.save` / :meth:`OperatorLog.load` (one ``.npz`` per operator).
"""

from __future__ import annotations

import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Final

import numpy as np
import numpy.typing as npt

from ahead.core.fusion import FEATURES, FusionParams, fit_fusion, fused_logits, gate_distance

FloatArray = npt.NDArray[np.float64]
PHASES: Final = ("object", "slot")
#: An operator name is also a file name: letters, digits, ``_ . -``; the protocol's ``hello.operator``.
OPERATOR_NAME: Final = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")
LOG_FORMAT: Final = "ahead-operator-log"


@dataclass(frozen=True)
class AdaptConfig:
    """How hard and how often the gate adapts."""

    l2: float = 0.02  # pull towards the global gate (per weight, against the mean log-loss per window)
    min_trials: int = 3  # finished trials of a phase before an adapted gate may be applied
    # Top-1 the refit must gain on left-out trials to be applied: with 0, mind-changers (fam-mind) lost
    # 0.021 on trials 11-20 to refits that won their left-out trials by chance; 0.02 halved that
    margin: float = 0.02
    max_trials: int = 60  # trials kept per operator (the newest)
    max_folds: int = 10  # left-out folds of whole trials; one trial per fold up to this many trials
    windows_per_trial: int = 40  # windows kept per phase of a trial (evenly spaced)


@dataclass(frozen=True)
class PhaseTrial:
    """One phase of one finished trial: fusion inputs (W, N, F), candidate mask (W, N), target."""

    x: npt.NDArray[np.float32]
    mask: npt.NDArray[np.bool_]
    target: int

    def __post_init__(self) -> None:
        if self.x.ndim != 3 or self.x.shape[2] != len(FEATURES) or self.mask.shape != self.x.shape[:2]:
            raise ValueError(f"PhaseTrial: x {self.x.shape} and mask {self.mask.shape} do not match")
        if len(self.x) and not (0 <= self.target < self.x.shape[1] and self.mask[:, self.target].all()):
            raise ValueError(f"PhaseTrial: target {self.target} is not a valid candidate of every window")


def thin(x: FloatArray, mask: npt.NDArray[np.bool_], keep: int) -> tuple[FloatArray, npt.NDArray[np.bool_]]:
    """At most ``keep`` windows, evenly spaced over the phase (the last one always kept)."""
    if len(x) <= keep:
        return x, mask
    idx = np.unique(np.round(np.linspace(0, len(x) - 1, keep)).astype(np.int64))
    return x[idx], mask[idx]


@dataclass(frozen=True)
class Decision:
    """What the adapter serves for one phase, and why."""

    params: FusionParams  # the gate to serve (the global one unless ``applied``)
    applied: bool
    trials: int
    loo_top1: float  # Top-1 of the refit on left-out trials (nan before ``min_trials``)
    base_top1: float  # Top-1 of the global gate on the same trials

    def describe(self) -> str:
        if math.isnan(self.loo_top1):
            return f"{self.trials} trials: too few to adapt"
        verdict = "applied" if self.applied else "not applied"
        return (
            f"{self.trials} trials: left-out Top-1 {self.loo_top1:.3f} adapted vs {self.base_top1:.3f} "
            f"global ({verdict})"
        )


def _stack(
    trials: list[PhaseTrial],
) -> tuple[FloatArray, npt.NDArray[np.bool_], npt.NDArray[np.int64], FloatArray]:
    x = np.concatenate([t.x for t in trials]).astype(np.float64)
    mask = np.concatenate([t.mask for t in trials])
    y = np.concatenate([np.full(len(t.x), t.target, np.int64) for t in trials])
    w = np.concatenate([np.full(len(t.x), 1.0 / len(t.x)) for t in trials])  # every trial counts once
    return x, mask, y, w


def _top1(
    x: FloatArray, mask: npt.NDArray[np.bool_], y: npt.NDArray[np.int64], params: FusionParams
) -> FloatArray:
    z = np.where(mask, fused_logits(x, gate_distance(x, mask), params), -np.inf)
    out: FloatArray = (np.argmax(z, axis=1) == y).astype(np.float64)
    return out


def decide(trials: list[PhaseTrial], prior: FusionParams, config: AdaptConfig | None = None) -> Decision:
    """Refit the gate on ``trials`` and keep it only where it wins on left-out trials."""
    config = config or AdaptConfig()
    trials = [t for t in trials if len(t.x)][-config.max_trials :]
    n = len(trials)
    if n < config.min_trials:
        return Decision(prior, False, n, math.nan, math.nan)
    folds = np.arange(n) % min(n, config.max_folds)
    adapted, base = np.zeros(n), np.zeros(n)
    for k in np.unique(folds):
        train = [t for t, f in zip(trials, folds, strict=True) if f != k]
        x, mask, y, w = _stack(train)
        fitted = fit_fusion(x, mask, y, prior=prior, l2=config.l2, sample_weight=w)
        for j in np.flatnonzero(folds == k):
            xt, mt, yt, _ = _stack([trials[j]])
            adapted[j] = _top1(xt, mt, yt, fitted).mean()
            base[j] = _top1(xt, mt, yt, prior).mean()
    loo, ref = float(adapted.mean()), float(base.mean())
    if loo <= ref + config.margin:
        return Decision(prior, False, n, loo, ref)
    x, mask, y, w = _stack(trials)
    return Decision(fit_fusion(x, mask, y, prior=prior, l2=config.l2, sample_weight=w), True, n, loo, ref)


@dataclass
class OperatorLog:
    """The finished trials of one operator, per phase (what :func:`decide` learns from)."""

    name: str | None = None
    trials: dict[str, list[PhaseTrial]] = field(default_factory=lambda: {p: [] for p in PHASES})

    def snapshot(self) -> OperatorLog:
        """A copy that later ``add`` calls do not change (the trials themselves are immutable)."""
        return OperatorLog(self.name, {p: list(t) for p, t in self.trials.items()})

    def add(self, phase: str, trial: PhaseTrial, max_trials: int) -> None:
        kept = self.trials[phase]
        kept.append(trial)
        del kept[: max(0, len(kept) - max_trials)]

    def save(self, path: Path) -> None:
        """Atomically: the file is either the old log or the new one, never half of either."""
        arrays: dict[str, npt.NDArray[np.generic]] = {
            "format": np.array(LOG_FORMAT),
            "features": np.array(list(FEATURES)),
            "name": np.array(self.name or ""),
        }
        for phase, trials in self.trials.items():
            for i, t in enumerate(trials):
                arrays[f"{phase}/{i}/x"] = t.x
                arrays[f"{phase}/{i}/mask"] = t.mask
                arrays[f"{phase}/{i}/target"] = np.array(t.target)
        buf = io.BytesIO()
        np.savez_compressed(buf, **arrays)  # type: ignore[arg-type]
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_bytes(buf.getvalue())
        tmp.replace(path)

    @classmethod
    def load(cls, path: Path) -> OperatorLog:
        try:
            with np.load(path, allow_pickle=False) as data:
                if str(data["format"]) != LOG_FORMAT or tuple(data["features"].tolist()) != FEATURES:
                    raise ValueError(
                        f"{path} is not an AHEAD operator log with features {', '.join(FEATURES)}"
                    )
                log = cls(name=str(data["name"]) or None)
                for phase in PHASES:
                    i = 0
                    while f"{phase}/{i}/x" in data:
                        log.trials[phase].append(
                            PhaseTrial(
                                data[f"{phase}/{i}/x"],
                                data[f"{phase}/{i}/mask"],
                                int(data[f"{phase}/{i}/target"]),
                            )
                        )
                        i += 1
                return log
        except (OSError, KeyError, ValueError, EOFError) as exc:
            raise ValueError(
                f"{path}: unreadable operator log ({exc}); delete it to start this operator afresh"
            ) from None


__all__ = [
    "OPERATOR_NAME",
    "AdaptConfig",
    "Decision",
    "OperatorLog",
    "PhaseTrial",
    "decide",
    "thin",
]
