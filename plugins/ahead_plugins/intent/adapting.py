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

import contextlib
import logging
import multiprocessing
import os
from collections.abc import Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Final

import numpy as np
import numpy.typing as npt

from ahead.core.adapt import AdaptConfig, Decision, OperatorLog, PhaseTrial, decide, thin
from ahead.core.fusion import FusionModel, FusionParams, frame_inputs, frame_logits
from ahead.core.intent import Phase

log = logging.getLogger("ahead.intent.adapt")
MAX_PHASE_WINDOWS: Final = 4000  # a phase longer than this (minutes at 90 Hz) keeps its newest windows


#: One worker thread for BLAS and OpenMP: a refit is tiny, and idle BLAS threads spinning on the
#: service's two cores were what showed in the frame path's p99 (bench/pipeline.py, adapt section).
_WORKER_ENV: Final = {v: "1" for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}


def _worker_init() -> None:
    try:
        os.nice(19)  # below the service: a refit waits for frames, never the reverse
    except OSError:  # not permitted here: the fit still runs, only at the same priority
        log.debug("could not lower the adapter worker's priority")


# The worker's copy of the operator's log: the service sends each finished trial once (a few kB), never
# the whole log (up to a megabyte to pickle on the event loop after every trial).
_WORKER_LOG: dict[str, OperatorLog] = {}


def refit(
    phase: str,
    key: str,
    full: OperatorLog | None,
    trial: PhaseTrial | None,
    prior: FusionParams,
    config: AdaptConfig,
    path: Path | None,
) -> Decision:
    """The worker's job: take the operator's log (``full``, when the worker does not hold ``key``'s
    yet) or add one finished ``trial`` to it, save it to ``path``, and decide ``phase``'s gate."""
    if full is not None:
        _WORKER_LOG.clear()
        _WORKER_LOG[key] = full
    log_ = _WORKER_LOG.get(key)
    if log_ is None:
        raise RuntimeError(f"the adapter worker holds no log for session {key}")
    if trial is not None:
        log_.add(phase, trial, config.max_trials)
    if path is not None:
        log_.save(path)
    return decide(log_.trials[phase], prior, config)


@contextlib.contextmanager
def _worker_environment(apply: bool) -> Iterator[None]:
    """:data:`_WORKER_ENV` in ``os.environ`` meanwhile (a spawned process copies it when it starts)."""
    saved = {k: os.environ.get(k) for k in _WORKER_ENV} if apply else {}
    if apply:
        os.environ.update(_WORKER_ENV)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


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
        # the fusion inputs of the phase in progress, one (N, F) array per frame (every candidate valid)
        self._buffers: dict[str, list[npt.NDArray[np.float32]]] = {p.value: [] for p in Phase}
        self._pending: dict[str, Future[Decision]] = {}
        self._generation = 0  # a new operator makes pending fits of the previous one stale
        self._pending_gen: dict[str, int] = {}
        self._pool: ProcessPoolExecutor | None = None
        self._worker_key: str | None = None  # whose log the worker holds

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
        x = frame_inputs(probs, hand, head, centres)  # fusion_inputs of this one window, fast
        if self.adapt:
            xs = self._buffers[phase.value]
            if len(xs) >= MAX_PHASE_WINDOWS:
                del xs[0]
            xs.append(x.astype(np.float32))
        return frame_logits(x, self.serving[phase.value])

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
        xs = self._buffers[phase.value]
        if not self.adapt or index is None or not xs:
            self.discard(phase)
            return
        keep = [i for i, x in enumerate(xs) if x.shape[0] == n_candidates]  # this scene's windows only
        if not keep or not 0 <= index < n_candidates:
            self.discard(phase)
            return
        x, m = thin(
            np.stack([xs[i] for i in keep]).astype(np.float64),
            np.ones((len(keep), n_candidates), dtype=np.bool_),
            self.config.windows_per_trial,
        )
        self.discard(phase)
        trial = PhaseTrial(x.astype(np.float32), m, int(index))
        self.log.add(phase.value, trial, self.config.max_trials)  # the service's copy: for a new worker
        self._submit(phase.value, save=True, trial=trial)

    def discard(self, phase: Phase | None = None) -> None:
        """Forget the windows gathered for ``phase`` (every phase by default): a new scene or session."""
        for p in [phase] if phase is not None else list(Phase):
            self._buffers[p.value].clear()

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

    def _submit(self, phase: str, *, save: bool, trial: PhaseTrial | None = None) -> None:
        key = str(self._generation)
        for attempt in range(2):
            fresh = self._pool is None
            if self._pool is None:
                # spawn: a fresh interpreter, no copy of the service's sockets, threads or onnxruntime
                self._pool = ProcessPoolExecutor(
                    max_workers=1, mp_context=multiprocessing.get_context("spawn"), initializer=_worker_init
                )
                self._worker_key = None
            # The whole log only when the worker does not hold this operator's yet (a new session, a
            # new worker); otherwise just the trial that finished.
            # (A snapshot: the executor pickles it later, in its own thread, when more may have been added.)
            full = self.log.snapshot() if self._worker_key != key else None
            args = (phase, key, full, trial if full is None else None, self.fusion.params(phase), self.config)
            try:
                with _worker_environment(fresh):  # the worker process starts inside this submit
                    self._pending[phase] = self._pool.submit(refit, *args, self._path() if save else None)
                self._pending_gen[phase] = self._generation
                self._worker_key = key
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
