"""What the ingest needs of the service (``Host``), and one controller session with its recording.

The ingest (``ahead.server.ingest``) owns sockets and nothing else: it asks the host for admission
facts, opens and closes sessions and hands validated messages on. Keeping this interface small keeps
the glue testable and the service free to change.
"""

from __future__ import annotations

import asyncio
import logging
import time
from dataclasses import dataclass, field
from typing import Protocol

from pydantic import BaseModel
from websockets.asyncio.server import ServerConnection

from ahead.config import ServerConfig
from ahead.core.scene import Scene
from ahead.errors import RecordingError
from ahead.pipeline.items import EventIn, FrameIn, SelectIn
from ahead.protocol.messages import Hello, SceneMsg, Welcome
from ahead.recording import Recorder

log = logging.getLogger(__name__)


@dataclass
class Session:
    id: str
    hello: Hello
    connection: ServerConnection
    recorder: Recorder | None
    started: float = field(default_factory=time.monotonic)

    def record(self, topic: str, message: BaseModel, publish_time_ns: int | None = None) -> None:
        """Record off the hot path: the write runs after the current turn of the event loop, so a
        frame's trip to its intent never waits on the disk. Writes and the final close keep their
        order, since the loop runs callbacks first in, first out."""
        if self.recorder is not None:
            asyncio.get_running_loop().call_soon(_write, self.recorder, topic, message, publish_time_ns)

    def close_recording(self) -> None:
        if self.recorder is not None:
            asyncio.get_running_loop().call_soon(_close, self.recorder)


def _write(recorder: Recorder, topic: str, message: BaseModel, publish_time_ns: int | None) -> None:
    try:
        recorder.write(topic, message, publish_time_ns=publish_time_ns)
    except RecordingError as exc:
        log.error("recording %s: %s", recorder.path, exc)


def _close(recorder: Recorder) -> None:
    recorder.close()
    log.info("recording %s closed (%d messages)", recorder.path, recorder.messages_written)


class Host(Protocol):
    """The service as the ingest sees it."""

    @property
    def settings(self) -> ServerConfig: ...
    @property
    def collecting(self) -> bool: ...
    @property
    def scene(self) -> Scene: ...
    @property
    def scene_msg(self) -> SceneMsg: ...
    @property
    def session_id(self) -> str:
        """The controller's session id ("" when none is connected), for an observer's welcome."""
        ...

    def controller_client(self) -> str | None: ...
    def observers_free(self) -> int: ...
    def welcome(self, session_id: str, role: str) -> Welcome: ...
    async def open_session(self, hello: Hello, connection: ServerConnection) -> Session: ...
    async def close_session(self, session: Session) -> None: ...
    def add_observer(self, ws: ServerConnection) -> None: ...
    def remove_observer(self, ws: ServerConnection) -> None: ...
    def count(self, counter: str, n: int = 1) -> None: ...
    async def frame(self, item: FrameIn) -> None: ...
    async def event(self, item: EventIn) -> None: ...
    async def select(self, item: SelectIn) -> None: ...
