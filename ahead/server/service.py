"""The AHEAD service: one asyncio process that owns the pipeline, the sessions and the socket.

A *session* is one controller connection, from its accepted hello to its disconnect; it gets a fresh
session state and its own MCAP recording. Observers receive what the controller receives. The service
is also the pipeline's sink: the one place where domain values become protocol messages.
"""

from __future__ import annotations

import asyncio
import contextlib
import gc
import logging
import math
import time
import uuid
from collections.abc import Mapping
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Final

from pydantic import BaseModel
from websockets.asyncio.server import Server, ServerConnection

from ahead import __version__
from ahead.config import AheadConfig, ServerConfig
from ahead.control.controller import Transition
from ahead.control.robot_scene import RobotScene
from ahead.core.geometry import FloatArray
from ahead.core.intent import Prediction
from ahead.core.scene import Scene
from ahead.motion.arm import ArmState
from ahead.pipeline import Collect, Pipeline, SessionState
from ahead.pipeline.items import EventIn, FrameIn, SelectIn
from ahead.pipeline.recent import Recent
from ahead.pipeline.stages import ArmStage, ControlStage, IntentStage, ResampleStage, TransformStage
from ahead.plugins import CAMERA, INTENT, INTERFACE, ROBOT, IntentModel, Interface, RobotPlugin
from ahead.protocol.convert import scene_to_msg
from ahead.protocol.messages import (
    PROTOCOL_VERSION,
    Cue,
    DwellSpec,
    Error,
    Frame,
    Hello,
    OperatorMsg,
    PerceptionStatus,
    SceneMsg,
    Welcome,
    WindowSpec,
)
from ahead.recording import Recorder
from ahead.scene_io import load_scene
from ahead.server import sending
from ahead.server.backlog import sheds
from ahead.server.host import Session
from ahead.server.load import LoadChange, LoadMonitor
from ahead.server.wire import arm_to_msg, load_to_msg, prediction_to_msg, transition_to_msg

if TYPE_CHECKING:
    from ahead.perception.runtime import Perception

log = logging.getLogger(__name__)

FOLLOW_HZ: Final = 10.0  # the observers' scene follows the arm's objects this often while they move
FOLLOW_MOVE_M: Final = 0.002  # ... when one moved more than this since the last update


class Service:
    """Use as ``async with Service(config) as service: await service.serve_forever()``.

    ``collect`` (data collection) runs ahead of the pipeline and owns the scene: it changes per block.
    """

    def __init__(
        self,
        config: AheadConfig,
        *,
        scene: Scene | None = None,
        collect: Collect | None = None,
    ) -> None:
        self.config = config
        self.collect = collect
        if collect is not None:
            scene = collect.scene
        if scene is None:
            scene = load_scene(config.scene) if config.scene is not None else Scene()
        self.scene_msg: SceneMsg = scene_to_msg(scene)
        # The one owner of the session's state; headset world -> robot base is its calibration.
        self.state = SessionState(scene, config.calibration.build())
        self.intent: IntentModel = INTENT.create(config.intent_config())
        self.interface: Interface = INTERFACE.create(config.interface_config())
        robot_config = config.robot_config()
        self.robot: RobotPlugin | None = ROBOT.create(robot_config) if robot_config else None
        w = config.window
        control = arm = None
        if self.robot is not None:
            control = ControlStage(self.state, self.interface, config.thresholds, config.controller)
            arm = ArmStage(self.robot, self.robot.state_hz)
        self.pipeline = Pipeline(
            self.state,
            resample=ResampleStage(w.frames, w.seconds, w.max_gap_s),
            transform=TransformStage(),
            intent=IntentStage(self.intent, self.interface),
            control=control,
            arm=arm,
            collect=collect,
            sink=self,
        )
        self.perception = self._perception() if config.perception is not None else None
        self.scene_msg = self._scene_msg(scene)
        self.controller: Session | None = None
        self._sink_session: Session | None = None  # where outputs go: the controller's, until it has ended
        self.observers: set[ServerConnection] = set()
        self._sessions: dict[str, Session] = {}  # opened and not yet ended
        self._observer_sends: set[asyncio.Future[None]] = set()
        self._dropping: Session | None = None  # the session whose messages are being dropped, if any
        self._server: Server | None = None
        self._flusher: asyncio.Task[None] | None = None
        # The frame staleness rule: the controller's newest frame (monotonic arrival, headset t); the
        # session's watchdog holds the arm once per stall when it gets older than hold_after_s.
        self._watchdog: asyncio.Task[None] | None = None
        self._last_frame: tuple[float, float] | None = None
        self._stalled = False
        # A live controller's load (ahead.server.load): each frame's age, overloaded or not.
        self._load: LoadMonitor | None = None
        # Frame-to-output latencies (ns) of the most recent intents, for benchmarks and `inspect`.
        self.latencies_ns = Recent(100_000)
        self.counters = {
            "frames": 0,
            "intents": 0,
            "errors_sent": 0,
            "sessions": 0,
            "failed_sessions": 0,
            "operator_sent": 0,
            "scene_follows": 0,
            # messages dropped, not sent, because the peer was not reading (ahead.server.sending)
            "sends_dropped": 0,  # to the controller
            "observer_sends_dropped": 0,  # to observers and to connections without a hello yet
            "frames_shed": 0,  # by the ingest: a newer frame had arrived (ahead.server.backlog)
            "late_frames": 0,  # handled while older than controller.hold_after_s: the arm held
            "overloads": 0,  # times a session became overloaded (a `load` message)
        }
        self._operator_t: float | None = None  # headset time of the last `operator` message
        # The observers' scene follows the arm's own objects (the simulator's boxes): the positions
        # last sent to them, None when they should get a full update (a new observer).
        self._followed: dict[str, tuple[float, float, float]] | None = None
        self._follower: asyncio.Task[None] | None = None

    def _perception(self) -> Perception:
        """ArUco tracking of the objects: the camera plugin and its files, checked before anything runs."""
        from ahead.perception.layout import load_layout
        from ahead.perception.runtime import Perception, PerceptionThread, load_camera
        from ahead.perception.tracker import TrackerConfig

        p = self.config.perception
        camera_config = self.config.camera_config()
        assert p is not None and camera_config is not None
        camera = CAMERA.create(camera_config)
        layout = load_layout(p.markers, field="perception.markers")
        intrinsics = load_camera(p.intrinsics)
        tracker = TrackerConfig(
            tau_s=p.tau_s,
            lost_after_s=p.lost_after_s,
            rest_on_table=p.rest_on_table,
            scene_change_m=p.scene_change_m,
            scene_change_deg=p.scene_change_deg,
        )
        return Perception(
            lambda deliver: PerceptionThread(
                camera, layout, intrinsics, deliver, rate_hz=p.rate_hz, camera_file=str(p.intrinsics)
            ),
            layout,
            intrinsics,
            self.state.calibration,
            tracker,
            scene=lambda: self.state.scene,
            move=self.pipeline.move_objects,
            arm=lambda: self.robot.state() if self.robot is not None else None,
            publish=lambda: self.send_scene(self.state.scene),
        )

    @property
    def scene(self) -> Scene:
        return self.state.scene

    @property
    def robot_scene(self) -> RobotScene:
        """The workspace in robot coordinates, always the current scene's."""
        return self.state.robot_scene

    @property
    def arm(self) -> ArmStage | None:
        return self.pipeline.arm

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
        self.intent.set_scene(self.scene)
        if self.robot is not None:
            await self.robot.start(self.robot_scene)
        if self.perception is not None:
            await self.perception.start()
        self._server = await serve(self)
        self._flusher = asyncio.create_task(self._flush_recordings(), name="recording-flush")
        if self.robot is not None and self.robot.object_poses():
            self._follower = asyncio.create_task(self._follow_objects(), name="observers-follow")

    async def _follow_objects(self) -> None:
        """The observers' scene follows the boxes the arm moves (``RobotPlugin.object_poses``: the
        simulator's) at FOLLOW_HZ while any moved more than FOLLOW_MOVE_M since the last update. Only
        observers get it: the controller's scene is the operator's world, which the arm does not move."""
        assert self.robot is not None
        try:
            while True:
                await asyncio.sleep(1.0 / FOLLOW_HZ)
                if not self.observers:
                    continue
                msg = self._followed_scene(self.robot.object_poses())
                if msg is not None:
                    self.counters["scene_follows"] += 1
                    self.broadcast_observers(msg.model_dump_json())
        except Exception:  # the twin's boxes stop following; the robot and the session go on
            log.exception("the observers' scene no longer follows the arm's objects")

    def _followed_scene(self, poses: Mapping[str, FloatArray]) -> SceneMsg | None:
        cal = self.state.calibration
        last = self._followed or {}
        now: dict[str, tuple[float, float, float]] = {}
        moved = self._followed is None
        for o in self.scene_msg.objects:
            if o.id not in poses:
                continue
            x, y, z = (float(v) for v in cal.point_to_headset(poses[o.id]))
            now[o.id] = (x, y, z)
            before = last.get(o.id, o.position)
            moved |= math.dist(before, now[o.id]) > FOLLOW_MOVE_M
        if not moved or not now:
            return None
        self._followed = now
        objects = [
            o.model_copy(update={"position": now[o.id]}) if o.id in now else o for o in self.scene_msg.objects
        ]
        return self.scene_msg.model_copy(update={"objects": objects})

    async def _flush_recordings(self) -> None:
        # Recorders flush when written to; this covers quiet spells, so a crash loses at most ~1 s.
        interval = self.config.recording.flush_interval_s / 2
        while True:
            await asyncio.sleep(interval)
            for session in list(self._sessions.values()):
                if session.recorder is not None and not session.recorder.closed:
                    session.recorder.flush_if_due()

    async def stop(self) -> None:
        if self._follower is not None:
            self._follower.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._follower
            self._follower = None
        if self.perception is not None:
            await self.perception.stop()
        if self._flusher is not None:
            self._flusher.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._flusher
            self._flusher = None
        if self._server is not None:
            self._server.close()
            await self._server.wait_closed()
            self._server = None
        await self.pipeline.drain()
        self.intent.close()  # e.g. the adapter's last operator log reaches the disk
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

    # ------------------------------------------------------------------ the host of the ingest

    @property
    def settings(self) -> ServerConfig:
        return self.config.server

    @property
    def collecting(self) -> bool:
        return self.collect is not None

    @property
    def session_id(self) -> str:
        return self.controller.id if self.controller is not None else ""

    def count(self, counter: str, n: int = 1) -> None:
        self.counters[counter] = self.counters.get(counter, 0) + n

    async def frame(self, item: FrameIn) -> None:
        self.counters["frames"] += 1
        self._last_frame, self._stalled = (time.monotonic(), item.frame.t), False
        hold = change = None
        if (load := self._load) is not None:  # a live controller: a frame too old to steer by holds the arm
            now = time.perf_counter_ns() / 1e9
            age, change = load.frame(item.frame.t, item.received_ns / 1e9, now, item.shed)
            hold = load.hold_reason(age)
            self.counters["late_frames"] += hold is not None
        await self.pipeline.frame(item, hold)
        self._share_operator(item.frame)
        if change is not None:
            await self._load_changed(change)

    async def _load_changed(self, change: LoadChange) -> None:
        """Tell the controller and the observers that the session is overloaded, or has recovered."""
        self.counters["overloads"] += change.overloaded
        level = logging.WARNING if change.overloaded else logging.INFO
        log.log(level, "session %s: %s", self.session_id, change.message)
        await self._publish(load_to_msg(change))

    def _share_operator(self, frame: Frame) -> None:
        """The operator's head and hand to the observers' twins, at most ``server.operator_hz`` (headset
        time), after the frame's own outputs: never before the controller's intent, never to it."""
        hz = self.config.server.operator_hz
        session = self.controller
        if not self.observers or hz <= 0 or session is None:
            return
        if self._operator_t is not None and 0.0 <= frame.t - self._operator_t < 1.0 / hz - 1e-9:
            return
        self._operator_t = frame.t
        msg = OperatorMsg(
            t=frame.t,
            joints=frame.joints,
            tracked=frame.tracked,
            head=frame.head,
            handedness=session.hello.handedness,
        )
        self.counters["operator_sent"] += 1
        self.broadcast_observers(msg.model_dump_json())

    async def event(self, item: EventIn) -> None:
        await self.pipeline.event(item)

    async def select(self, item: SelectIn) -> None:
        await self.pipeline.select(item)

    def controller_client(self) -> str | None:
        """The connected controller's client name (admission: one controller at a time)."""
        return self.controller.hello.client if self.controller is not None else None

    def observers_free(self) -> int:
        return self.config.server.max_observers - len(self.observers)

    def welcome(self, session_id: str, role: str) -> Welcome:
        s = self.config.server
        controller = self.controller if role == "controller" else None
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
            interface=self.interface.name if self.robot is not None else None,
            dwell=self._dwell_spec(),
            shed_frames=controller is not None and sheds(s, controller.hello),
        )

    def _dwell_spec(self) -> DwellSpec | None:
        rule = self.interface.dwell_rule() if self.robot is not None else None
        return None if rule is None else DwellSpec(dwell_s=rule[0], radius=rule[1])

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
                    "interface": self.interface.name,
                    "robot": self.robot.name if self.robot else "none",
                    "scene": str(self.config.scene or ""),
                    "operator": hello.operator or "",  # since protocol 1.4; older recordings lack it
                    # since 1.7: whether frames that backed up were shed (each one is on /shed)
                    "shed_frames": str(sheds(self.config.server, hello)).lower(),
                },
            )
        session = Session(session_id, hello, connection, recorder)
        self.controller = self._sink_session = session
        self._operator_t = None  # a new headset, a new clock
        s, live = self.config.server, hello.realtime is not False  # a replay's frames have no age
        hold_after = self.config.controller.hold_after_s
        self._load = LoadMonitor(hold_after, s.overload_window_s, s.overload_shed_share) if live else None
        self._sessions[session_id] = session
        self.counters["sessions"] += 1
        # the token is a secret: a recording is shared, replayed and served by `ahead view`
        redacted = hello.model_copy(update={"auth_token": "<redacted>"}) if hello.auth_token else hello
        session.record("/hello", redacted)
        log.info(
            "session %s: controller %r connected, operator %s (recording to %s)",
            session_id,
            hello.client,
            hello.operator or "unnamed",
            recorder.path if recorder else "nowhere",
        )
        try:
            await self.pipeline.start_session(
                session_id, mirror=hello.handedness == "left", operator=hello.operator
            )
        except BaseException:
            await self.close_session(session)
            raise
        if self.robot is not None:
            self._last_frame, self._stalled = None, False
            self._watchdog = asyncio.create_task(self._watch_frames(session), name=f"watchdog-{session_id}")
        return session

    async def _watch_frames(self, session: Session) -> None:
        """The frame staleness rule: no frame for ``controller.hold_after_s`` -> the arm holds (the
        tracking hold), whether the headset froze with its socket open or died without a close (the
        keepalive would take tens of seconds). Checks every 20 ms at most; the next frame resumes."""
        after = self.config.controller.hold_after_s
        every = min(0.02, after / 5)
        while self.controller is session:
            await asyncio.sleep(every)
            last = self._last_frame
            if last is None or self._stalled:
                continue
            age = time.monotonic() - last[0]
            if age < after:
                continue
            self._stalled = True
            log.warning("session %s: no frame for %.3f s; the arm holds", session.id, age)
            try:
                await self.pipeline.stale(last[1] + age, f"no frame for {age:.2f} s")
            except Exception:  # a stage failed: the pipeline held the arm and logged it
                log.exception("session %s: the staleness hold failed", session.id)

    async def close_session(self, session: Session) -> None:
        if self.controller is session:
            self.controller = None  # another controller may connect from now on
            watchdog, self._watchdog = self._watchdog, None
            if watchdog is not None and watchdog is not asyncio.current_task():
                watchdog.cancel()
                with contextlib.suppress(asyncio.CancelledError):
                    await watchdog
            try:
                await self.pipeline.end_session()  # its last transitions still go to its recording
            finally:
                if self._sink_session is session:
                    self._sink_session = None
        self._sessions.pop(session.id, None)
        session.close_recording()
        log.info("session %s ended after %.1f s", session.id, time.monotonic() - session.started)

    def add_observer(self, ws: ServerConnection) -> None:
        self.observers.add(ws)
        self._followed = None  # the newcomer got the headset's scene: send where the boxes are now

    def remove_observer(self, ws: ServerConnection) -> None:
        self.observers.discard(ws)

    # ------------------------------------------------------------------ the pipeline's sink

    async def send_prediction(self, p: Prediction, received_ns: int) -> None:
        msg = prediction_to_msg(p)
        data = msg.model_dump_json()
        session = self._sink_session
        if session is not None:
            await self._send(session, data)
        # Latency ends when the intent is handed to the controller's socket (or dropped there).
        self.latencies_ns.append(time.perf_counter_ns() - received_ns)
        self.counters["intents"] += 1
        if session is not None:
            session.record("/intent", msg, publish_time_ns=int(p.t * 1e9))
        self.broadcast_observers(data)

    async def send_transition(self, tr: Transition) -> None:
        await self._publish(transition_to_msg(tr))

    async def send_arm(self, state: ArmState, t: float) -> None:
        await self._publish(arm_to_msg(state, t, self.state.calibration))

    async def send_scene(self, scene: Scene) -> None:
        # What the ingest checks ids against is the session state's scene; every client is told.
        self.scene_msg = self._scene_msg(scene)
        self._followed = None
        await self._publish(self.scene_msg)

    def _scene_msg(self, scene: Scene) -> SceneMsg:
        """With perception, each object's ``tracked`` and the camera's state (``perception``)."""
        msg = scene_to_msg(scene)
        if self.perception is None:
            return msg
        seen = self.perception.visible()
        ok, reason, failures = self.perception.status()
        return msg.model_copy(
            update={
                "objects": [o.model_copy(update={"tracked": seen.get(o.id, False)}) for o in msg.objects],
                "perception": PerceptionStatus(ok=ok, reason=reason, failures=failures),
            }
        )

    async def send_cue(self, cue: Cue) -> None:
        await self._publish(cue)

    async def send_error(self, error: Error) -> None:
        self.counters["errors_sent"] += 1
        await self._publish(error)

    async def _publish(self, message: BaseModel) -> None:
        """Send a server message to the controller and the observers, and record it."""
        data = message.model_dump_json()
        session = self._sink_session
        if session is not None:
            await self._send(session, data)
            session.record(f"/{message.type}", message)  # type: ignore[attr-defined]
        self.broadcast_observers(data)

    async def _send(self, session: Session, data: str) -> None:
        """The controller's copy, bounded (``ahead.server.sending``): never waits for the headset. While
        its connection holds more than ``server.max_send_buffer_bytes`` unsent, messages are dropped and
        counted (``sends_dropped``); the first drop of each stall is logged."""
        if await sending.send(session.connection, data, self.config.server.max_send_buffer_bytes):
            if self._dropping is session:
                self._dropping = None
                log.info("session %s: the controller reads again; messages to it are sent again", session.id)
            return
        self.counters["sends_dropped"] += 1
        if self._dropping is not session:
            self._dropping = session
            log.warning(
                "session %s: the controller is not reading (%d bytes unsent, server.max_send_buffer_bytes "
                "= %d): messages to it are dropped until it catches up; the pipeline and the arm go on",
                session.id,
                sending.buffered(session.connection),
                self.config.server.max_send_buffer_bytes,
            )

    def broadcast_observers(self, data: str) -> None:
        """Observers are best effort: one that cannot keep up misses messages (``observer_sends_dropped``),
        never stalls the robot. Each send is a task of its own, bounded as the controller's are."""
        bound = self.config.server.max_send_buffer_bytes
        for ws in list(self.observers):
            if sending.buffered(ws) > bound:  # no task for a message that would be dropped anyway
                self.counters["observer_sends_dropped"] += 1
                continue
            task = asyncio.ensure_future(self._send_observer(ws, data, bound))
            self._observer_sends.add(task)
            task.add_done_callback(self._observer_sends.discard)

    async def _send_observer(self, ws: ServerConnection, data: str, bound: int) -> None:
        if not await sending.send(ws, data, bound):  # the buffer grew since the broadcast: dropped
            self.counters["observer_sends_dropped"] += 1
