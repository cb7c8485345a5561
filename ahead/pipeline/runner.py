"""Chain stages as coroutines: each item runs through every stage in turn, in one pipeline task.

Ingest hands items over through one bounded queue, so the socket reader never waits on inference;
from there an item and everything it produces go depth-first through the stages (``await
stage.process(...)`` of the next stage for each output) and into the sink. Awaiting a coroutine that
does not suspend is a plain call, so a frame crosses the whole chain in one turn of the event loop
instead of one turn per stage: on this 2-core machine each extra turn costs tens of microseconds,
which matters against a 1 ms budget.

Stages must not block. One that talks to hardware (a robot driver) keeps its I/O in a task of its
own and only exchanges the latest values in ``process``.

The queue applies backpressure rather than dropping: the resampler must see every frame, and a slow
pipeline slows the socket reader (and so the client, through TCP) instead of silently losing data.
A stage that raises loses only the item it was handling; the error is logged with the stage's name
and counted.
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


class _Stop:
    pass


_STOP = _Stop()


class Pipeline:
    def __init__(self, stages: Sequence[Stage], sink: Sink, queue_size: int = 256) -> None:
        if not stages:
            raise ValueError("a pipeline needs at least one stage")
        self.stages = list(stages)
        self._sink = sink
        self._inbox: asyncio.Queue[object] = asyncio.Queue(queue_size)
        self._task: asyncio.Task[None] | None = None
        self.errors: dict[str, int] = {s.name: 0 for s in self.stages}
        self.errors["sink"] = 0

    @property
    def running(self) -> bool:
        return self._task is not None and not self._task.done()

    def start(self) -> None:
        if self._task is not None:
            raise RuntimeError("pipeline already started")
        self._task = asyncio.create_task(self._run(), name="pipeline")

    async def submit(self, item: object) -> None:
        await self._inbox.put(item)

    async def drain(self) -> None:
        """Wait until every submitted item has left the last stage."""
        await self._inbox.join()

    async def stop(self) -> None:
        """Finish the items already submitted, then end the pipeline task."""
        if self._task is None:
            return
        await self._inbox.put(_STOP)
        await self._task
        self._task = None

    async def _run(self) -> None:
        while True:
            item = await self._inbox.get()
            try:
                if item is _STOP:
                    return
                await self._through(item, 0)
            finally:
                self._inbox.task_done()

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
