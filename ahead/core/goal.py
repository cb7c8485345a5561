"""Training-free goal inference over the candidates: the ``goal`` baseline, I/O-free (numpy only).

Bayesian goal inference as in shared autonomy (Dragan & Srinivasa 2013; Javdani et al. 2015): an
operator heading for goal g moves so as to reduce the cost-to-go to g, so the likelihood of the motion
seen over a window grows with the *progress* it made toward g, ``d(start, g) - d(now, g)``. Beside that
the log-score has a distance prior (people reach for what is near), a von Mises term on the direction
of the palm's velocity (gated by speed, so a resting hand says nothing), and one on the angle between
the head's forward ray and the candidate (the head leads the hand to the target: Land & Hayhoe 2001).
Each term is a feature of the candidate; the log-score is their weighted sum, so the posterior is a
softmax. Over time it is filtered: the log-scores are averaged with an exponential forgetting of time
constant ``tau_s`` (headset time, so it holds at any frame rate). The few weights are fitted on training
participants only (:func:`ahead.eval.goalfit.fit_goal`) and stored in ``weights/goal.json``.

All positions are head-centric (the service's :class:`ahead.core.transform.Features`); distances are
rigid-motion invariant, so they equal world distances.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from ahead.core.hand import PALM21

FloatArray = npt.NDArray[np.float64]
#: Names of the per-candidate features, in order (the weights follow this order).
FEATURES: Final = ("distance", "log_distance", "progress", "heading", "head_ray")
VELOCITY_FRAMES: Final = 3  # the palm velocity is taken over the window's last three frame intervals
SPEED_GATE: Final = 0.10  # m/s: the heading term counts half at this palm speed
LOG_EPS: Final = 0.03  # m: log(d + eps) flattens near the target
WINDOW_S: Final = 0.5


@dataclass(frozen=True)
class GoalParams:
    """Weights of :data:`FEATURES` for one phase, and the filter's time constant."""

    weights: tuple[float, ...] = (-4.0, -1.0, 6.0, 2.0, 2.0)
    tau_s: float = 0.1

    def __post_init__(self) -> None:
        if len(self.weights) != len(FEATURES):
            raise ValueError(
                f"goal weights: expected {len(FEATURES)} ({', '.join(FEATURES)}), got {self.weights}"
            )
        if not (math.isfinite(self.tau_s) and self.tau_s >= 0):
            raise ValueError(f"goal tau_s must be a finite time >= 0 s, got {self.tau_s}")


@dataclass(frozen=True)
class GoalModel:
    """Parameters of both phases, with where they came from (saved as JSON)."""

    object: GoalParams = field(default_factory=GoalParams)
    slot: GoalParams = field(default_factory=GoalParams)
    about: dict[str, Any] = field(default_factory=dict)

    def params(self, target: str) -> GoalParams:
        return self.object if target == "object" else self.slot

    def save(self, path: Path) -> None:
        data = {"format": "ahead-goal", "version": 1, "features": list(FEATURES), **asdict(self)}
        Path(path).write_text(json.dumps(data, indent=1) + "\n")

    @classmethod
    def load(cls, path: Path) -> GoalModel:
        try:
            data = json.loads(Path(path).read_text())
        except FileNotFoundError:
            raise ValueError(f"{path} does not exist; fit one with `ahead goal fit --out {path}`") from None
        if data.get("format") != "ahead-goal" or tuple(data.get("features", ())) != FEATURES:
            raise ValueError(
                f"{path} is not a goal model with features {', '.join(FEATURES)}; "
                "fit one with `ahead goal fit`"
            )
        return cls(
            object=GoalParams(tuple(data["object"]["weights"]), float(data["object"]["tau_s"])),
            slot=GoalParams(tuple(data["slot"]["weights"]), float(data["slot"]["tau_s"])),
            about=dict(data.get("about", {})),
        )


def goal_features(
    hand: npt.NDArray[np.floating[Any]],
    head: npt.NDArray[np.floating[Any]],
    centres: npt.NDArray[np.floating[Any]],
) -> FloatArray:
    """Per-candidate features (..., N, 5) of windows ``hand`` (..., T, 21, 3), ``head`` (..., T, 6) and
    candidate centres (..., N, 3), all head-centric; the leading dimensions are a batch."""
    palm = np.asarray(hand[..., PALM21, :], dtype=np.float64)  # (..., T, 3)
    head = np.asarray(head, dtype=np.float64)
    c = np.asarray(centres, dtype=np.float64)
    frames = palm.shape[-2]
    dt = WINDOW_S / (frames - 1)
    now, start = palm[..., -1, :], palm[..., 0, :]
    to_c = c - now[..., None, :]  # (..., N, 3)
    d = np.linalg.norm(to_c, axis=-1)
    d0 = np.linalg.norm(c - start[..., None, :], axis=-1)
    v = (now - palm[..., -1 - VELOCITY_FRAMES, :]) / (VELOCITY_FRAMES * dt)  # (..., 3)
    speed = np.linalg.norm(v, axis=-1, keepdims=True)
    gate = speed / (speed + SPEED_GATE)
    heading = gate * np.einsum("...nk,...k->...n", to_c, v) / (np.maximum(d, 1e-6) * np.maximum(speed, 1e-6))
    eye, ray = head[..., -1, :3], head[..., -1, 3:]
    to_eye = c - eye[..., None, :]
    ray_norm = np.maximum(np.linalg.norm(ray, axis=-1, keepdims=True), 1e-6)
    head_ray = np.einsum("...nk,...k->...n", to_eye, ray) / (
        np.maximum(np.linalg.norm(to_eye, axis=-1), 1e-6) * ray_norm
    )
    return np.stack([d, np.log(d + LOG_EPS), d0 - d, heading, head_ray], axis=-1)


def goal_logits(features: FloatArray, params: GoalParams) -> FloatArray:
    """Unfiltered log-scores (..., N) of :func:`goal_features`."""
    out: FloatArray = features @ np.asarray(params.weights, dtype=np.float64)
    return out


def softmax(logits: FloatArray, mask: npt.NDArray[np.bool_] | None = None) -> FloatArray:
    z = np.where(mask, logits, -np.inf) if mask is not None else logits
    z = z - np.max(z, axis=-1, keepdims=True)
    e = np.exp(z)
    out: FloatArray = e / np.sum(e, axis=-1, keepdims=True)
    return out


class GoalFilter:
    """The recursive part: log-scores averaged over time with forgetting ``exp(-dt / tau_s)``.

    One per phase and candidate set: :meth:`reset` when either changes. ``update`` takes the window's
    end time and its unfiltered log-scores over the valid candidates, and returns the posterior.
    """

    def __init__(self, tau_s: float) -> None:
        self.tau_s = tau_s
        self._state: FloatArray | None = None
        self._t = 0.0

    def reset(self) -> None:
        self._state = None

    def update(self, t: float, logits: FloatArray) -> FloatArray:
        state = self._state
        if state is None or state.shape != logits.shape or t <= self._t or self.tau_s == 0:
            state = logits.copy()
        else:
            keep = math.exp(-(t - self._t) / self.tau_s)
            state = keep * state + (1.0 - keep) * logits
        self._state, self._t = state, t
        return softmax(state)


class PhaseFilters:
    """One :class:`GoalFilter` per phase: the evidence restarts whenever the phase changes, and on
    :meth:`reset` (a new session or scene). What the ``goal`` and ``ahead`` plugins keep per session."""

    def __init__(self, taus_s: dict[str, float]) -> None:
        self.filters = {phase: GoalFilter(tau) for phase, tau in taus_s.items()}
        self._last: str | None = None

    def reset(self) -> None:
        for f in self.filters.values():
            f.reset()
        self._last = None

    def update(self, phase: str, t: float, logits: FloatArray) -> FloatArray:
        if phase != self._last:  # a new phase starts its evidence afresh
            self.filters[phase].reset()
            self._last = phase
        return self.filters[phase].update(t, logits)


__all__ = [
    "FEATURES",
    "GoalFilter",
    "GoalModel",
    "GoalParams",
    "PhaseFilters",
    "goal_features",
    "goal_logits",
    "softmax",
]
