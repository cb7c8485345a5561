"""The AHEAD service: one asyncio process that owns the pipeline, the sessions and the socket.

A *session* is one controller connection, from its accepted hello to its disconnect; it gets a fresh
pipeline state and its own MCAP recording. Observers receive what the controller receives.
"""

from __future__ import annotations

import asyncio
import contextlib
import gc
import logging
import time
import uuid
from collections import deque
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from pydantic import BaseModel
from websockets.asyncio.server import Server, ServerConnection

from ahead import __version__
from ahead.collect.stage import CollectStage
from ahead.config import AheadConfig
from ahead.control.robot_scene import RobotScene
from ahead.core.scene import Scene
from ahead.errors import RecordingError
from ahead.pipeline import Pipeline, Stage
from ahead.pipeline.items import IntentOut, SceneChanged, SessionEnded, SessionStarted
from ahead.pipeline.stages import ControllerStage, IntentStage, ResampleStage, RobotStage, TransformStage
from ahead.plugins import INTENT, ROBOT, IntentPlugin, RobotPlugin
from ahead.protocol.convert import scene_to_msg
from ahead.protocol.messages import (
    PROTOCOL_VERSION,
    ControllerMsg,
    Cue,
    Error,
    Hello,
    RobotMsg,
    SceneMsg,
    Welcome,
    WindowSpec,
)
from ahead.recording import Recorder
from ahead.scene_io import load_scene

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


class Service:
    """Use as ``async with Service(config) as service: await service.serve_forever()``."""

    def __init__(
        self, config: AheadConfig, *, scene: Scene | None = None, collect: CollectStage | None = None
    ) -> None:
        self.config = config
        # Data-collection mode: the collector runs first and owns the scene (it changes per block).
        self.collect = collect
        if collect is not None:
            scene = collect.collector.scene
        if scene is None:
            scene = load_scene(config.scene) if config.scene is not None else Scene()
        self.scene = scene
        self.scene_msg: SceneMsg = scene_to_msg(scene)
        # Headset world -> robot base, for robot plugins (docs/protocol.md, "Units and frames").
        self.calibration = config.calibration.build()
        self.intent: IntentPlugin = INTENT.create(config.intent_config())
        robot_config = config.robot_config()
        self.robot: RobotPlugin | None = ROBOT.create(robot_config) if robot_config else None
        w = config.window
        stages: list[Stage] = [
            *([collect] if collect is not None else []),
            ResampleStage(w.frames, w.seconds, w.max_gap_s),
            TransformStage(scene),
            IntentStage(self.intent, scene),
        ]
        # The workspace in robot coordinates: the controller's goals and the simulator's bodies.
        self.robot_scene = RobotScene.build(scene, self.calibration)
        if self.robot is not None:
            stages.append(
                ControllerStage(self.robot_scene, self.intent, config.thresholds, config.controller)
            )
            stages.append(RobotStage(self.robot))
        self.pipeline = Pipeline(stages, sink=self._sink)
        self.controller: Session | None = None
        self.observers: set[ServerConnection] = set()
        self._sink_session: Session | None = None
        self._sessions: dict[str, Session] = {}  # opened and not yet through the sink's SessionEnded
        self._observer_sends: set[asyncio.Future[None]] = set()
        self._server: Server | None = None
        self._flusher: asyncio.Task[None] | None = None
        # Frame-to-output latencies (ns) of the most recent intents, for benchmarks and `inspect`.
        self.latencies_ns: deque[int] = deque(maxlen=100_000)
        self.counters = {"frames": 0, "intents": 0, "errors_sent": 0, "sessions": 0}

    # ------------------------------------------------------------------ lifecycle

    async def __aenter__(self) -> Service:
        await self.start()
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.stop()

    async def start(self) -> None:
        from ahead.server.ingest import serve

        # Everything allocated so far (modules, plugin weights) lives for the whole process: moving it
        # out of the collector's reach keeps full collections, and their pauses, short mid-session.
        gc.collect()
        gc.freeze()
        self.pipeline.start()
        if self.robot is not None:
            await self.robot.start(self.robot_scene)
        self._server = await serve(self)
        self._flusher = asyncio.create_task(self._flush_recordings(), name="recording-flush")

    async def _flush_recordings(self) -> None:
        # Recorders flush when written to; this covers quiet spells, so a crash loses at most ~1 s.
        interval = self.config.recording.flush_interval_s / 2
        while True:
            await asyncio.sleep(interval)
            for session in list(self._sessions.values()):
                if session.recorder is not None and not session.recorder.closed:
                    session.recorder.flush_if_due()

    async def stop(self) -> None:
        if self._flusher is not None:
            self._flusher.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._flusher
            self._flusher = None
        if self._server is not None:
            self._server.close()
            await self._server.wait_closed()
            self._server = None
        await self.pipeline.stop()
        if self.robot is not None:
            await self.robot.stop()
        for session in self._sessions.values():  # sessions cut short by shutdown
            session.close_recording()
        self._sessions.clear()
        await asyncio.sleep(0)  # run the deferred recording writes and closes queued above
        gc.unfreeze()  # what start() froze may be collected again (a process may start another service)

    async def serve_forever(self) -> None:
        if self._server is None:
            raise RuntimeError("start the service first")
        await self._server.serve_forever()

    @property
    def port(self) -> int:
        if self._server is None:
            raise RuntimeError("the service is not started")
        port: int = next(iter(self._server.sockets)).getsockname()[1]
        return port

    @property
    def url(self) -> str:
        scheme = "wss" if self.config.server.tls_cert else "ws"
        return f"{scheme}://{self.config.server.host}:{self.port}"

    # ------------------------------------------------------------------ sessions (called by ingest)

    def welcome(self, session_id: str, role: str) -> Welcome:
        s = self.config.server
        return Welcome(
            protocol=PROTOCOL_VERSION,
            server=f"ahead {__version__}",
            session_id=session_id,
            role="controller" if role == "controller" else "observer",
            window=WindowSpec(frames=self.config.window.frames, seconds=self.config.window.seconds),
            intent=self.intent.name,
            robot=self.robot.name if self.robot else None,
            max_message_bytes=s.max_message_bytes,
            max_rate_hz=s.max_rate_hz,
            mode="collect" if self.collect is not None else "serve",
        )

    async def open_session(self, hello: Hello, connection: ServerConnection) -> Session:
        session_id = uuid.uuid4().hex[:12]
        recorder = None
        if self.config.recording.enabled:
            stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
            path = Path(self.config.recording.dir) / f"{stamp}-{session_id}.mcap"
            recorder = Recorder(
                path,
                flush_interval_s=self.config.recording.flush_interval_s,
                metadata={
                    "session_id": session_id,
                    "client": hello.client,
                    "protocol": hello.protocol,
                    "server": f"ahead {__version__}",
                    "intent": self.intent.name,
                    "robot": self.robot.name if self.robot else "none",
                    "scene": str(self.config.scene or ""),
                },
            )
        session = Session(session_id, hello, connection, recorder)
        self.controller = session
        self._sessions[session_id] = session
        self.counters["sessions"] += 1
        session.record("/hello", hello)
        await self.pipeline.submit(SessionStarted(session_id, mirror=hello.handedness == "left"))
        log.info(
            "session %s: controller %r connected (recording to %s)",
            session_id,
            hello.client,
            recorder.path if recorder else "nowhere",
        )
        return session

    async def close_session(self, session: Session) -> None:
        if self.controller is session:
            self.controller = None
        await self.pipeline.submit(SessionEnded(session.id))
        log.info("session %s ended after %.1f s", session.id, time.monotonic() - session.started)

    # ------------------------------------------------------------------ pipeline output

    async def _sink(self, item: object) -> None:
        if isinstance(item, IntentOut):
            session = self._sink_session
            data = item.message.model_dump_json()
            if session is not None:
                with contextlib.suppress(Exception):  # a closing socket must not stall the pipeline
                    await session.connection.send(data)
            # Latency ends when the intent is handed to the controller's socket.
            self.latencies_ns.append(time.perf_counter_ns() - item.received_ns)
            self.counters["intents"] += 1
            if session is not None:
                session.record("/intent", item.message, publish_time_ns=int(item.message.t * 1e9))
            self.broadcast_observers(data)
        elif isinstance(item, SessionStarted):
            self._sink_session = self._sessions.get(item.session_id)
        elif isinstance(item, SessionEnded):
            self._sink_session = None
            session = self._sessions.pop(item.session_id, None)
            if session is not None:
                session.close_recording()
        elif isinstance(item, SceneChanged):
            # The scene the ingest checks ids against, and what every client is told.
            self.scene = item.scene
            self.scene_msg = scene_to_msg(item.scene)
            await self._publish(self.scene_msg)
        elif isinstance(item, Cue | ControllerMsg | RobotMsg | Error):
            await self._publish(item)

    async def _publish(self, message: BaseModel) -> None:
        """Send a server message to the controller and the observers, and record it."""
        data = message.model_dump_json()
        session = self._sink_session
        if session is not None:
            with contextlib.suppress(Exception):  # a closing socket must not stall the pipeline
                await session.connection.send(data)
            session.record(f"/{message.type}", message)  # type: ignore[attr-defined]
        self.broadcast_observers(data)

    def broadcast_observers(self, data: str) -> None:
        for ws in list(self.observers):
            # Observers are best effort: one that cannot keep up misses messages, never stalls the robot.
            transport: Any = ws.transport
            if transport is not None and transport.get_write_buffer_size() > 1 << 20:
                continue
            task = asyncio.ensure_future(_send_quietly(ws, data))
            self._observer_sends.add(task)
            task.add_done_callback(self._observer_sends.discard)


async def _send_quietly(ws: ServerConnection, data: str) -> None:
    with contextlib.suppress(Exception):
        await ws.send(data)
