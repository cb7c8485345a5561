"""The intent's Top-1 accuracy during a session's trials, against the time to the event (the grasp for
the object phase, the release for the slot phase) and against the palm's distance to the true target.

Every ready ``intent`` message of a trial's phase is one sample: object-phase intents from the trial's
start to the grasp, slot-phase intents from the grasp to the release. An intent that is not ready (the
window warming up, a gap, the hand untracked) has no prediction and is counted apart. The bins are
those of ``ahead eval`` (:data:`ahead.eval.metrics.TIME_EDGES`, :data:`~ahead.eval.metrics.DIST_EDGES`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ahead.core.geometry import FloatArray
from ahead.eval.metrics import DIST_EDGES, TIME_EDGES, accuracy_curve
from ahead.report.session import Session
from ahead.report.trials import PhaseName, Trial

__all__ = ["PHASES", "Samples", "curves", "intent_samples", "pooled"]

PHASES: tuple[PhaseName, PhaseName] = ("object", "slot")


@dataclass
class Samples:
    """One phase's intents: time to the event (s), palm to the true target (m), Top-1 correct."""

    tte: list[float] = field(default_factory=list)
    dist: list[float] = field(default_factory=list)
    correct: list[bool] = field(default_factory=list)
    not_ready: int = 0

    def extend(self, other: Samples) -> None:
        self.tte += other.tte
        self.dist += other.dist
        self.correct += other.correct
        self.not_ready += other.not_ready

    @property
    def top1(self) -> float | None:
        return float(np.mean(self.correct)) if self.correct else None


def intent_samples(session: Session, trials: Sequence[Trial]) -> dict[PhaseName, Samples]:
    """Per phase, the samples of every trial (see the module docstring)."""
    out: dict[PhaseName, Samples] = {p: Samples() for p in PHASES}
    keep = session.tracked
    ft, fp = session.t[keep], session.palm[keep]
    intents = session.intents
    times = np.array([float(m["t"]) for m in intents])
    for trial in trials:
        scene = session.scene_at(trial.t_grasp) or {}
        spans: list[tuple[PhaseName, str | None, float, float, FloatArray | None]] = []
        obj = next((o for o in scene.get("objects", []) if o["id"] == trial.object_id), None)
        spans.append(("object", trial.object_id, trial.t_start, trial.t_grasp, _pos(obj, "position")))
        if trial.t_release is not None:
            slot = next((s for s in scene.get("slots", []) if s["id"] == trial.slot_id), None)
            spans.append(("slot", trial.slot_id, trial.t_grasp, trial.t_release, _pos(slot, "centre")))
        for phase, target, t0, t1, where in spans:
            if target is None:
                continue
            lo, hi = np.searchsorted(times, t0, side="left"), np.searchsorted(times, t1, side="right")
            samples = out[phase]
            for m in intents[lo:hi]:
                if m.get("phase") != phase or (phase == "slot" and float(m["t"]) <= t0):
                    continue
                if not m.get("ready") or m.get("top1") is None:
                    samples.not_ready += 1
                    continue
                t = float(m["t"])
                samples.tte.append(t1 - t)
                samples.correct.append(m["top1"] == target)
                samples.dist.append(_distance(ft, fp, t, where))
    return out


def _pos(entity: dict[str, Any] | None, key: str) -> FloatArray | None:
    return None if entity is None else np.array(entity[key], dtype=np.float64)


def _distance(ft: FloatArray, fp: FloatArray, t: float, where: FloatArray | None) -> float:
    """The palm (its last tracked frame at or before ``t``) to ``where``; nan when unknown."""
    i = int(np.searchsorted(ft, t, side="right")) - 1
    if where is None or i < 0:
        return float("nan")
    return float(np.linalg.norm(fp[i] - where))


def pooled(groups: Sequence[dict[PhaseName, Samples]]) -> dict[PhaseName, Samples]:
    out: dict[PhaseName, Samples] = {p: Samples() for p in PHASES}
    for g in groups:
        for p in PHASES:
            out[p].extend(g[p])
    return out


def curves(samples: dict[PhaseName, Samples]) -> dict[str, Any]:
    """Per phase: Top-1 overall, and the binned curves against time to the event and distance."""
    out: dict[str, Any] = {}
    for phase, s in samples.items():
        correct = np.array(s.correct, dtype=bool)
        out[phase] = {
            "n": len(s.correct),
            "not_ready": s.not_ready,
            "top1": s.top1,
            "vs_time": accuracy_curve(np.array(s.tte), correct, TIME_EDGES).to_dict(),
            "vs_distance": accuracy_curve(np.array(s.dist), correct, DIST_EDGES).to_dict(),
        }
    return out
