"""Chain stages as coroutines: each item runs through every stage in turn, depth-first, to the sink.

``submit`` runs the chain in the caller's task, under a lock that keeps items in order. Awaiting a
coroutine that does not suspend is a plain call, so a frame goes from the socket reader through every
stage and out of the socket in one turn of the event loop. Handing it to another task instead costs
a turn per hop, and a turn (an epoll call) costs tens of microseconds on these machines, against a
1 ms budget for the whole trip.

Stages must not block. One that talks to hardware (a robot driver) keeps its I/O in a task of its own
and only exchanges the latest values in ``process``. Nothing is dropped: a slow pipeline slows the
socket reader, and so the client through TCP, instead of silently losing frames. A stage that raises
loses only the item it was handling; the error is logged with the stage's name and counted.
"""

from __future__ import annotations

import asyncio
import logging
from abc import ABC, abstractmethod
from collections.abc import Awaitable, Callable, Sequence
from typing import ClassVar

log = logging.getLogger(__name__)

Sink = Callable[[object], Awaitable[None]]


class Stage(ABC):
    """One step of the pipeline. ``process`` returns the items to pass on (``(item,)`` to forward)."""

    name: ClassVar[str]

    @abstractmethod
    async def process(self, item: object) -> Sequence[object]: ...


class Pipeline:
    def __init__(self, stages: Sequence[Stage], sink: Sink) -> None:
        if not stages:
            raise ValueError("a pipeline needs at least one stage")
        self.stages = list(stages)
        self._sink = sink
        self._lock = asyncio.Lock()
        self._started = False
        self.errors: dict[str, int] = {s.name: 0 for s in self.stages}
        self.errors["sink"] = 0

    @property
    def running(self) -> bool:
        return self._started

    def start(self) -> None:
        if self._started:
            raise RuntimeError("pipeline already started")
        self._started = True

    async def submit(self, item: object) -> None:
        """Run ``item`` through every stage; returns when its outputs have reached the sink."""
        if not self._started:
            raise RuntimeError("start() the pipeline before submitting items")
        async with self._lock:
            await self._through(item, 0)

    async def drain(self) -> None:
        """Wait until the items submitted so far have left the last stage."""
        async with self._lock:
            pass

    async def stop(self) -> None:
        """Let the item in flight finish, then refuse new ones."""
        await self.drain()
        self._started = False

    async def _through(self, item: object, index: int) -> None:
        if index == len(self.stages):
            try:
                await self._sink(item)
            except Exception:
                self.errors["sink"] += 1
                log.exception("pipeline sink failed on %s", type(item).__name__)
            return
        stage = self.stages[index]
        try:
            outputs = await stage.process(item)
        except Exception:
            self.errors[stage.name] += 1
            log.exception("stage %r failed on %s; item dropped", stage.name, type(item).__name__)
            return
        for out in outputs:
            await self._through(out, index + 1)
