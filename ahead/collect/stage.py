"""The collector ahead of the pipeline (``ahead.pipeline.Collect``), and the writer that turns takes
into a dataset."""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from ahead.collect.collector import CollectError, Collector, Discarded, Finished, SceneStarted
from ahead.config import AheadConfig
from ahead.core.scene import Scene
from ahead.data.dataset import episode_entry, episode_path, write_manifest
from ahead.data.episode import TrialInfo, write_episode
from ahead.protocol.messages import Cue, Error, Event, Frame, Select

log = logging.getLogger(__name__)


class EpisodeWriter:
    """Writes finished takes as episodes of a dataset folder, on one background thread (in order),
    and rewrites the manifest after each one so that a crash loses at most the trial in flight."""

    def __init__(self, out: Path, participant: str, scenes: Sequence[Scene], about: dict[str, Any]) -> None:
        self.out = Path(out)
        self.participant = participant
        self.scenes = list(scenes)
        self.about = {"source": "collect", "participant": participant, **about}
        self.entries: dict[str, dict[str, Any]] = {}
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="episode-writer")
        self._pending: list[Future[None]] = []

    def finished(self, take: Finished) -> None:
        self._pending.append(self._pool.submit(self._write, take))

    def discarded(self, take: Discarded) -> None:
        self._pending.append(self._pool.submit(self._discard, take))

    def close(self) -> None:
        """Wait for every write; raises the first write error."""
        self._pool.shutdown(wait=True)
        for f in self._pending:
            f.result()

    def _rel(self, scene_index: int, trial_index: int) -> Path:
        return episode_path(self.participant, scene_index, trial_index)

    def _write(self, done: Finished) -> None:
        take = done.take
        info = TrialInfo(
            participant=self.participant,
            scene_index=take.scene_index,
            trial_index=take.trial_index,
            object_id=take.object_id,
            slot_id=take.slot_id,
            t_start=take.t_start,
            source="collect",
        )
        rel = self._rel(take.scene_index, take.trial_index)
        write_episode(self.out / rel, info, self.scenes[take.scene_index], take.messages)
        frames = sum(isinstance(m, Frame) for m in take.messages)
        self.entries[str(rel)] = episode_entry(rel, info, frames, take.messages[-1].t)
        write_manifest(self.out, self.about, list(self.entries.values()))
        log.info("episode %s written (%d frames)", rel, frames)

    def _discard(self, dropped: Discarded) -> None:
        rel = self._rel(dropped.take.scene_index, dropped.take.trial_index)
        if self.entries.pop(str(rel), None) is not None:
            (self.out / rel).unlink(missing_ok=True)
            write_manifest(self.out, self.about, list(self.entries.values()))
            log.info("episode %s discarded for a redo", rel)


class CollectStage:
    """Feeds every headset message to the collector; answers with cues, scene changes and errors."""

    name = "collect"

    def __init__(self, collector: Collector, writer: EpisodeWriter) -> None:
        self.collector = collector
        self.writer = writer
        self.all_done = asyncio.Event()  # set when the last trial has been advanced past

    @property
    def scene(self) -> Scene:
        return self.collector.scene

    def start(self) -> list[Cue | Scene]:
        return [o for o in self._map(self.collector.start()) if not isinstance(o, Error)]

    def message(self, message: Frame | Event | Select) -> list[Cue | Scene | Error]:
        try:
            outputs = self.collector.on_message(message)
        except CollectError as exc:  # an input problem: answered, the message still goes on
            return [Error(code="invalid_event", message=str(exc), field="kind")]
        return self._map(outputs)

    def _map(self, outputs: Sequence[object]) -> list[Cue | Scene | Error]:
        mapped: list[Cue | Scene | Error] = []
        for out in outputs:
            if isinstance(out, Finished):
                self.writer.finished(out)
            elif isinstance(out, Discarded):
                self.writer.discarded(out)
            elif isinstance(out, SceneStarted):
                mapped.append(out.scene)
            elif isinstance(out, Cue):
                if out.state == "done":
                    self.all_done.set()
                mapped.append(out)
            else:
                raise TypeError(
                    f"the collector returned {type(out).__name__}; expected a take, a scene or a cue"
                )
        return mapped


async def run_collect(
    config: AheadConfig,
    *,
    participant: str,
    scenes: int,
    trials: int,
    out: Path,
    seed: int = 0,
    stop: asyncio.Event | None = None,
    on_ready: Callable[[str], None] | None = None,
) -> int:
    """Serve a data-collection session until every trial is recorded (or ``stop`` is set)."""
    from ahead.data.dataset import MANIFEST, DatasetError, scene_seed
    from ahead.server import Service
    from ahead.synth.scenes import generate_scene

    if (Path(out) / MANIFEST).exists():
        raise DatasetError(f"{out} already holds a dataset; choose another --out")
    scene_list = [generate_scene(np.random.default_rng(scene_seed(seed, k))) for k in range(scenes)]
    collector = Collector(scene_list, trials, seed)
    about = {"seed": seed, "scenes": scenes, "trials_per_scene": trials}
    writer = EpisodeWriter(out, participant, scene_list, about)
    stage = CollectStage(collector, writer)
    try:
        async with Service(config, collect=stage) as service:
            if on_ready is not None:
                on_ready(service.url)
            waits = [asyncio.ensure_future(stage.all_done.wait())]
            if stop is not None:
                waits.append(asyncio.ensure_future(stop.wait()))
            _, pending = await asyncio.wait(waits, return_when=asyncio.FIRST_COMPLETED)
            for p in pending:
                p.cancel()
            await service.pipeline.drain()
    finally:
        await asyncio.get_running_loop().run_in_executor(None, writer.close)
    return len(writer.entries)
