"""The ``ahead`` plugin's fusion gate and per-operator adapter, as the service runs them (issue 22).

Per frame (the hot path): the model's log-probabilities and the goal features make the fusion inputs
(:mod:`ahead.core.fusion`); the gate serving the operator turns them into log-scores; the inputs are
kept for the phase in progress. When a phase ends with its true target known (``outcome``), its
inputs become one labelled trial of the operator's log, and the gate is refitted and re-checked
(:func:`ahead.core.adapt.decide`) **in a worker process**, so neither the fit nor the GIL ever stands
in a frame's way; the new gate is picked up at the first frame after it is ready. The worker also
writes the operator's log to disk (``adapt_dir/<operator>.npz``), so the operator's next session
starts from it.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Final

import numpy as np
import numpy.typing as npt

from ahead.core.adapt import AdaptConfig, Decision, OperatorLog, PhaseTrial, decide, thin
from ahead.core.fusion import (
    FusionModel,
    FusionParams,
    endpoint_features,
    fused_logits,
    fusion_inputs,
    gate_distance,
)
from ahead.core.goal import goal_features
from ahead.core.intent import Phase

log = logging.getLogger("ahead.intent.adapt")
MAX_PHASE_WINDOWS: Final = 4000  # a phase longer than this (minutes at 90 Hz) keeps its newest windows


def _worker_init() -> None:
    try:
        os.nice(10)  # below the service: a refit waits for frames, never the reverse
    except OSError:  # not permitted here: the fit still runs, only at the same priority
        log.debug("could not lower the adapter worker's priority")


def refit(
    phase: str, log_: OperatorLog, prior: FusionParams, config: AdaptConfig, path: Path | None
) -> Decision:
    """The worker's job: the decision for ``phase`` over the operator's log; the log saved to ``path``."""
    if path is not None:
        log_.save(path)
    return decide(log_.trials[phase], prior, config)


class Adapter:
    """Fusion gate + per-operator adaptation for one service (one controller at a time)."""

    def __init__(
        self,
        fusion: FusionModel,
        *,
        adapt: bool,
        directory: Path,
        config: AdaptConfig | None = None,
    ) -> None:
        self.fusion = fusion
        self.adapt = adapt
        self.directory = Path(directory)
        self.config = config or AdaptConfig()
        self.operator: str | None = None
        self.log = OperatorLog()
        self.serving: dict[str, FusionParams] = {p.value: fusion.params(p.value) for p in Phase}
        self.decisions: dict[str, Decision | None] = {p.value: None for p in Phase}
        self._buffers: dict[str, tuple[list[npt.NDArray[np.float32]], list[npt.NDArray[np.bool_]]]] = {
            p.value: ([], []) for p in Phase
        }
        self._pending: dict[str, Future[Decision]] = {}
        self._generation = 0  # a new operator makes pending fits of the previous one stale
        self._pending_gen: dict[str, int] = {}
        self._pool: ProcessPoolExecutor | None = None

    # ------------------------------------------------------------------ per frame

    def scores(
        self,
        phase: Phase,
        probs: npt.NDArray[np.float64],
        hand: npt.NDArray[np.float32],
        head: npt.NDArray[np.float32],
        centres: npt.NDArray[np.float32],
    ) -> npt.NDArray[np.float64]:
        """Fused log-scores over the valid candidates (the model's ``probs``, their ``centres``)."""
        if self._pending:
            self._collect()
        logp = np.log(np.maximum(probs, 1e-12))
        x = fusion_inputs(logp, goal_features(hand, head, centres), endpoint_features(hand, centres))
        if self.adapt:
            xs, ms = self._buffers[phase.value]
            if len(xs) >= MAX_PHASE_WINDOWS:
                del xs[0], ms[0]
            xs.append(x.astype(np.float32))
            ms.append(np.ones(len(probs), dtype=np.bool_))
        z: npt.NDArray[np.float64] = fused_logits(x, gate_distance(x), self.serving[phase.value])
        return z

    # ------------------------------------------------------------------ per trial

    def set_operator(self, operator: str | None) -> None:
        """A new controller: its operator's log (from disk when named and known), or an empty one."""
        self._generation += 1
        self._pending.clear()
        self._pending_gen.clear()
        self.discard()
        self.operator = operator
        self.serving = {p.value: self.fusion.params(p.value) for p in Phase}
        self.decisions = {p.value: None for p in Phase}
        self.log = OperatorLog(name=operator)
        if not (self.adapt and operator):
            return
        path = self._path()
        if path is None or not path.exists():
            log.info("operator %s: no adapter yet (%s); it starts with this session", operator, path)
            return
        try:
            self.log = OperatorLog.load(path)
            self.log.name = operator
        except ValueError as exc:
            bad = path.with_name(path.name + ".unreadable")
            path.replace(bad)  # kept for a look, never silently overwritten
            log.warning("operator %s: %s; moved to %s, starting afresh", operator, exc, bad)
            return
        n = {p: len(t) for p, t in self.log.trials.items()}
        log.info("operator %s: %s finished trials from earlier sessions", operator, n)
        for phase in Phase:
            self._submit(phase.value, save=False)

    def outcome(self, phase: Phase, index: int | None, n_candidates: int) -> None:
        """The ``phase`` just ended with candidate ``index`` as its target (None: unknown, dropped)."""
        xs, ms = self._buffers[phase.value]
        if not self.adapt or index is None or not xs:
            self.discard(phase)
            return
        keep = [i for i, x in enumerate(xs) if x.shape[0] == n_candidates]  # this scene's windows only
        if not keep or not 0 <= index < n_candidates:
            self.discard(phase)
            return
        x, m = thin(
            np.stack([xs[i] for i in keep]).astype(np.float64),
            np.stack([ms[i] for i in keep]),
            self.config.windows_per_trial,
        )
        self.discard(phase)
        self.log.add(phase.value, PhaseTrial(x.astype(np.float32), m, int(index)), self.config.max_trials)
        self._submit(phase.value, save=True)

    def discard(self, phase: Phase | None = None) -> None:
        """Forget the windows gathered for ``phase`` (every phase by default): a new scene or session."""
        for p in [phase] if phase is not None else list(Phase):
            xs, ms = self._buffers[p.value]
            xs.clear()
            ms.clear()

    def wait(self, timeout: float = 30.0) -> None:
        """Block until every pending refit is in (tests and offline runs; never the service)."""
        for future in list(self._pending.values()):
            future.result(timeout=timeout)
        self._collect()

    def close(self) -> None:
        """Let the refit in progress finish (it writes the operator's log), drop queued ones."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        self._pending.clear()

    # ------------------------------------------------------------------ internals

    def _path(self) -> Path | None:
        return self.directory / f"{self.operator}.npz" if self.operator else None

    def _submit(self, phase: str, *, save: bool) -> None:
        args = (phase, self.log, self.fusion.params(phase), self.config, self._path() if save else None)
        for attempt in range(2):
            if self._pool is None:
                # spawn: a fresh interpreter, no copy of the service's sockets, threads or onnxruntime
                self._pool = ProcessPoolExecutor(
                    max_workers=1, mp_context=multiprocessing.get_context("spawn"), initializer=_worker_init
                )
            try:
                self._pending[phase] = self._pool.submit(refit, *args)
                self._pending_gen[phase] = self._generation
                return
            except BrokenProcessPool:  # the worker died (killed, out of memory): one fresh worker
                self._pool = None
                if attempt:
                    raise
                log.warning("the adapter worker died; starting a new one")

    def _collect(self) -> None:
        for phase, future in list(self._pending.items()):
            if not future.done():
                continue
            del self._pending[phase]
            if self._pending_gen.pop(phase, None) != self._generation:
                continue
            try:
                decision = future.result()
            except Exception:  # a failed refit keeps the gate being served; the traceback goes to the log
                log.exception(
                    "operator %s: the %s refit failed; the current gate stays", self.operator, phase
                )
                continue
            self.decisions[phase] = decision
            self.serving[phase] = decision.params
            log.info("operator %s, %s: %s", self.operator or "(unnamed)", phase, decision.describe())


__all__ = ["Adapter", "refit"]
