"""The distance-gated preview/commit policy of one phase (III-D.1, III-D.2), I/O-free.

Per frame it takes the plugin's distribution over the phase's candidates and the palm position and
decides one of three states:

* ``idle``    the palm is farther than d_top3 from the hypothesis i1: the robot is not asked to move;
* ``preview`` within d_top3: hover above the centroid of N(i1) = Top3NN(i1) within r_nbr of i1;
* ``commit``  a latched hypothesis within d_top1: hover above it and hold it.

The hypothesis is hysteretic: a candidate is latched once its probability reaches ``latch`` (0.65),
and another replaces it only after staying above ``latch`` for ``switch_s`` (0.1 s) without a break.
Before anything is latched the raw top-1 is the hypothesis (it may preview, never commit).

Baseline interfaces steer differently (``Steering``): ``follow`` commits to every frame's top-1 (the
Nearest baseline), ``select`` commits only to an explicit selection (UI, Dwell).

Only transitions come out, each with its reason; a transition the table below does not allow raises
``ControllerError`` (a bug, never an input problem).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Final

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ahead.core.geometry import FloatArray
from ahead.core.intent import Steering
from ahead.errors import ControllerError


class State(StrEnum):
    IDLE = "idle"
    PREVIEW = "preview"
    COMMIT = "commit"


# (from, to) pairs a policy may take; a preview may move to a new set, a commit may switch target.
LEGAL: Final = frozenset(
    {
        (State.IDLE, State.PREVIEW),
        (State.IDLE, State.COMMIT),
        (State.PREVIEW, State.IDLE),
        (State.PREVIEW, State.PREVIEW),
        (State.PREVIEW, State.COMMIT),
        (State.COMMIT, State.COMMIT),
        (State.COMMIT, State.IDLE),
    }
)


class PhaseThresholds(BaseModel):
    """Distances (palm to the Top-1 candidate, metres) at which prediction becomes reliable (III-D.1)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    d_top1: float | None = Field(default=None, gt=0, description="identity-reliable: Top-1 accuracy >= 0.8")
    d_top3: float | None = Field(default=None, gt=0, description="neighbour-reliable: Top-3 accuracy >= 0.8")


class ThresholdsConfig(BaseModel):
    """Written by ``ahead eval --write-config`` from the leave-one-subject-out curves; read by the
    preview/commit controller. ``None`` means the model never reached 0.8 for that phase."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    object: PhaseThresholds = Field(default_factory=PhaseThresholds)
    slot: PhaseThresholds = Field(default_factory=PhaseThresholds)
    source: str | None = Field(default=None, description="the evaluation that produced them")


class PolicyConfig(BaseModel):
    """The controller's constants (III-D); the distance thresholds come from ``thresholds:``."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    latch: float = Field(default=0.65, gt=0, le=1, description="probability that latches a hypothesis")
    switch_s: float = Field(
        default=0.1, ge=0, description="how long a challenger must stay above `latch` to replace it"
    )
    r_nbr: float = Field(default=0.3, gt=0, description="preview neighbourhood radius around i1, metres")
    neighbours: int = Field(default=3, ge=1, description="Top-k nearest candidates (i1 included)")
    leave_s: float = Field(
        default=0.1, ge=0, description="a commit is dropped after the palm stays beyond d_top3 this long"
    )
    commit_p: float | None = Field(
        default=None,
        gt=0,
        le=1,
        description="a commit (or a switch) also needs the latched hypothesis at or above this probability "
        "in the frame itself (a latch outlives its evidence); none: the paper's rule",
    )
    commit_speed: float | None = Field(
        default=None,
        gt=0,
        description="a commit (or a switch) also needs the palm slower than this, m/s, over the last "
        "`speed_window_s` (a change of mind redirects a fast hand); none: no speed gate",
    )
    speed_window_s: float = Field(
        default=0.1, gt=0, description="the palm's speed is its displacement over this long, seconds"
    )
    hold_after_s: float = Field(
        default=0.1,
        gt=0,
        description="no frame from the controller for this long: the arm holds as for a tracking loss "
        "(a frozen or a dead headset alike), and resumes when frames come back",
    )


@dataclass(frozen=True, slots=True)
class Decision:
    """A transition of one phase's policy."""

    t: float
    previous: State
    state: State
    target_id: str | None  # commit: the target; preview: the hypothesis i1; idle: None
    candidates: tuple[str, ...]  # preview: N(i1); commit: (target,); idle: ()
    point: FloatArray | None  # world goal: centroid of N(i1), or the target's centroid
    reason: str


class Latch:
    """Top-1 hysteresis (III-D.1): latch above ``threshold``; switch after ``hold_s`` above it."""

    def __init__(self, threshold: float, hold_s: float) -> None:
        self.threshold = threshold
        self.hold_s = hold_s
        self.latched: str | None = None
        self._challenger: str | None = None
        self._since = 0.0

    def update(self, t: float, ids: Sequence[str], probs: Sequence[float]) -> str | None:
        if not ids:
            return self.latched
        best = max(range(len(ids)), key=probs.__getitem__)
        top, p = ids[best], probs[best]
        if p < self.threshold or top == self.latched:
            self._challenger = None
        elif self.latched is None:
            self.latched = top
        elif top != self._challenger:
            self._challenger, self._since = top, t
        if self._challenger is not None and t - self._since >= self.hold_s - 1e-9:
            self.latched, self._challenger = self._challenger, None
        return self.latched


@dataclass
class PhasePolicy:
    """One phase (objects or slots): candidates' world centroids, thresholds and steering."""

    centroids: Mapping[str, FloatArray]
    d_top1: float | None
    d_top3: float | None
    steering: Steering
    config: PolicyConfig = field(default_factory=PolicyConfig)
    state: State = State.IDLE
    target_id: str | None = None
    candidates: tuple[str, ...] = ()
    history: list[Decision] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.latch = Latch(self.config.latch, self.config.switch_s)
        self._away_since: float | None = None
        self._trail: deque[tuple[float, FloatArray]] = deque()  # (t, palm) over speed_window_s
        self._xyz = {i: (float(c[0]), float(c[1]), float(c[2])) for i, c in self.centroids.items()}
        ids = list(self.centroids)
        pts = np.array([self.centroids[i] for i in ids]).reshape(-1, 3)
        # Top3NN within r_nbr, per candidate: fixed for the scene, so computed once.
        self._neighbourhood: dict[str, tuple[str, ...]] = {}
        for k, i in enumerate(ids):
            d = np.linalg.norm(pts - pts[k], axis=1)
            order = np.argsort(d, kind="stable")[: self.config.neighbours]
            self._neighbourhood[i] = tuple(ids[j] for j in order if d[j] <= self.config.r_nbr)

    def neighbourhood(self, id: str) -> tuple[str, ...]:
        """N(i) = Top3NN(i) within r_nbr of i (i itself first)."""
        return self._neighbourhood[id]

    def step(
        self,
        t: float,
        ids: Sequence[str],
        probs: Sequence[float],
        palm: FloatArray,
        selected: str | None = None,
    ) -> Decision | None:
        """One frame; returns the transition it causes, if any."""
        if self.steering is Steering.SELECT:
            if selected is not None and selected != self.target_id:
                return self._go(t, State.COMMIT, selected, f"{selected} selected")
            return None
        if not ids:
            return None
        if self.steering is Steering.FOLLOW:
            top = ids[max(range(len(ids)), key=probs.__getitem__)]
            if top != self.target_id:
                return self._go(t, State.COMMIT, top, f"{top} is the top-1")
            return None
        return self._gated(t, ids, probs, palm)

    def _gated(
        self, t: float, ids: Sequence[str], probs: Sequence[float], palm: FloatArray
    ) -> Decision | None:
        latched = self.latch.update(t, ids, probs)
        cfg = self.config
        speed = self._speed(t, palm) if cfg.commit_speed is not None else None
        hyp = latched if latched is not None else ids[max(range(len(ids)), key=probs.__getitem__)]
        d1, d3 = self.d_top1, self.d_top3
        # the commit gates: the latch probable in this frame (commit_p) and the hand slowing (commit_speed)
        probable = latched is not None and (
            cfg.commit_p is None or (latched in ids and probs[ids.index(latched)] >= cfg.commit_p)
        )
        slow = cfg.commit_speed is None or (speed is not None and speed <= cfg.commit_speed)
        supported = probable and slow
        if self.state is State.COMMIT:
            assert self.target_id is not None
            if supported and latched != self.target_id and d1 is not None:
                assert latched is not None
                d = self._distance(palm, latched)
                if d <= d1:
                    return self._go(
                        t,
                        State.COMMIT,
                        latched,
                        f"{latched} held above {self.config.latch:g} for {self.config.switch_s:g} s, "
                        f"palm {d:.3f} m from it (d_top1 {d1:.3f} m)",
                    )
            away = self._distance(palm, self.target_id)
            leave = d3 if d3 is not None else d1
            if leave is not None and away > leave:
                self._away_since = t if self._away_since is None else self._away_since
                if t - self._away_since >= self.config.leave_s - 1e-9:
                    return self._go(
                        t, State.IDLE, None, f"palm {away:.3f} m from {self.target_id}, beyond {leave:.3f} m"
                    )
            else:
                self._away_since = None
            return None
        d = self._distance(palm, hyp)
        if d1 is not None and supported and latched is not None and self._distance(palm, latched) <= d1:
            return self._go(
                t, State.COMMIT, latched, f"palm {d:.3f} m from latched {latched} (d_top1 {d1:.3f} m)"
            )
        if d3 is not None and d <= d3:
            nbrs = self.neighbourhood(hyp)
            if self.state is not State.PREVIEW or nbrs != self.candidates:
                return self._go(
                    t, State.PREVIEW, hyp, f"palm {d:.3f} m from top-1 {hyp} (d_top3 {d3:.3f} m)", nbrs
                )
            return None
        if self.state is State.PREVIEW:
            limit = f"{d3:.3f}" if d3 is not None else "none"
            return self._go(t, State.IDLE, None, f"palm {d:.3f} m from top-1 {hyp}, beyond d_top3 {limit} m")
        return None

    def _speed(self, t: float, palm: FloatArray) -> float | None:
        """The palm's mean speed over the last ``speed_window_s`` (None until that much is seen):
        a displacement over 0.1 s, not a frame difference, so millimetres of tracking jitter at 90 Hz
        stay centimetres per second."""
        trail = self._trail
        trail.append((t, np.asarray(palm, dtype=np.float64)))
        window = self.config.speed_window_s
        while len(trail) > 2 and t - trail[1][0] >= window - 1e-9:
            trail.popleft()
        t0, p0 = trail[0]
        if t - t0 < window - 1e-9:
            return None
        return float(np.linalg.norm(trail[-1][1] - p0)) / (t - t0)

    def _distance(self, palm: FloatArray, id: str) -> float:
        c = self.centroids[id]
        return math.dist(
            (float(palm[0]), float(palm[1]), float(palm[2])), (float(c[0]), float(c[1]), float(c[2]))
        )

    def _go(
        self,
        t: float,
        state: State,
        target: str | None,
        reason: str,
        candidates: tuple[str, ...] | None = None,
    ) -> Decision:
        if (self.state, state) not in LEGAL:
            raise ControllerError(f"illegal policy transition {self.state} -> {state} ({reason})")
        if state is State.COMMIT:
            assert target is not None
            if target not in self.centroids:
                raise ControllerError(f"cannot commit to {target!r}: not a candidate of this phase")
            candidates = (target,)
            point: FloatArray | None = np.asarray(self.centroids[target], dtype=np.float64)
        elif state is State.PREVIEW:
            assert candidates
            point = np.mean([self.centroids[i] for i in candidates], axis=0)
        else:
            candidates, point = (), None
        decision = Decision(t, self.state, state, target, candidates, point, reason)
        self.state, self.target_id, self.candidates = state, target, candidates
        self._away_since = None
        self.history.append(decision)
        return decision
