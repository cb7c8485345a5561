"""The perception loop, off the event loop: a thread reads the camera, detects the markers and estimates
the objects' poses, and hands each frame's result to the event loop; the loop's side (``Perception``)
tracks the objects and moves them in the pipeline's scene.

The thread never touches the tracker: it reads the tracker's last poses (priors for a single marker's
ambiguity) from a snapshot the loop replaces whole. A camera that fails is reopened with back-off and
said so once; the service keeps its last good scene all the while.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import threading
import time
from collections.abc import Awaitable, Callable
from dataclasses import dataclass

from ahead.core.frames import Calibration
from ahead.core.geometry import FloatArray
from ahead.core.scene import Scene
from ahead.errors import PerceptionError
from ahead.motion.arm import ArmState
from ahead.perception.aruco import detect_markers, marker_detector
from ahead.perception.intrinsics import Intrinsics
from ahead.perception.layout import MarkerLayout
from ahead.perception.pose import FramePoses, estimate_poses
from ahead.perception.tracker import Tracker, TrackerConfig, unknown_objects
from ahead.perception.transforms import make_pose
from ahead.plugins import CameraPlugin

log = logging.getLogger(__name__)

__all__ = ["CameraResult", "Perception", "PerceptionThread"]


@dataclass(frozen=True)
class CameraResult:
    t: float  # capture time (time.monotonic)
    poses: FramePoses
    detect_ms: float  # detection + pose of this frame
    done: float  # time.monotonic when the thread finished it


class PerceptionThread:
    """Camera -> markers -> poses, at most ``rate_hz``, in a daemon thread."""

    def __init__(
        self,
        camera: CameraPlugin,
        layout: MarkerLayout,
        intrinsics: Intrinsics,
        deliver: Callable[[CameraResult], None],
        *,
        rate_hz: float = 15.0,
    ) -> None:
        self.camera = camera
        self.layout = layout
        self.intrinsics = intrinsics
        self.deliver = deliver
        self.period = 1.0 / rate_hz
        self.priors: dict[str, FloatArray] = {}  # replaced whole by the loop
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="ahead-perception", daemon=True)
        self.frames = 0
        self.failures = 0
        self.ended = threading.Event()  # the stream ended (a file or a folder played out)

    def start(self) -> None:
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        self._stop.set()
        self._thread.join(timeout)

    def _run(self) -> None:
        detector = marker_detector(self.layout)
        backoff = 0.5
        opened = False
        intr = self.intrinsics
        while not self._stop.is_set():
            try:
                if not opened:
                    self.camera.open()
                    opened, backoff = True, 0.5
                got = self.camera.read()
            except PerceptionError as exc:
                self.failures += 1
                if self.failures == 1 or self.failures % 20 == 0:
                    log.warning(
                        "perception: %s (the scene stays as it was; retrying in %.1f s)", exc, backoff
                    )
                self._close()
                opened = False
                self._stop.wait(backoff)
                backoff = min(backoff * 2, 10.0)
                continue
            if got is None:
                log.info("perception: the camera stream ended; the scene keeps the last poses")
                self.ended.set()
                break
            t, image = got
            if image.shape[1] != intr.image_size[0] or image.shape[0] != intr.image_size[1]:
                intr = self.intrinsics.scaled_to((image.shape[1], image.shape[0]))
            started = time.perf_counter()
            poses = estimate_poses(detect_markers(detector, image), self.layout, intr, priors=self.priors)
            self.frames += 1
            self.deliver(CameraResult(t, poses, 1e3 * (time.perf_counter() - started), time.monotonic()))
            wait = self.period - (time.monotonic() - t)
            if wait > 0:
                self._stop.wait(wait)
        self._close()

    def _close(self) -> None:
        try:
            self.camera.close()
        except PerceptionError as exc:
            log.warning("perception: closing the camera: %s", exc)


class Perception:
    """The loop's side: tracks the objects and moves them in the scene through ``move``."""

    def __init__(
        self,
        thread_factory: Callable[[Callable[[CameraResult], None]], PerceptionThread],
        layout: MarkerLayout,
        intrinsics: Intrinsics,
        calibration: Calibration,
        config: TrackerConfig,
        scene: Callable[[], Scene],
        move: Callable[[Scene], Awaitable[None]],
        arm: Callable[[], ArmState | None],
    ) -> None:
        if intrinsics.T_base_cam is None:
            raise PerceptionError(
                "the camera file has no T_base_cam (where the camera is): run `ahead calibrate base`"
            )
        missing = unknown_objects(layout, scene())
        if missing:
            log.warning(
                "perception: the marker layout's %s are not in the scene: not tracked", ", ".join(missing)
            )
        self.tracker = Tracker(layout, calibration, intrinsics.T_base_cam, config)
        self.scene, self.move, self.arm = scene, move, arm
        self.thread = thread_factory(self._deliver)
        self._loop: asyncio.AbstractEventLoop | None = None
        self._queue: asyncio.Queue[CameraResult] = asyncio.Queue(maxsize=2)
        self._task: asyncio.Task[None] | None = None
        self._warned: set[int] = set()
        self._holding: str | None = None
        self.updates = 0  # scene updates sent
        self.latencies_ms: list[float] = []  # capture -> scene in the pipeline, per update

    async def start(self) -> None:
        self._loop = asyncio.get_running_loop()
        self._task = asyncio.create_task(self._consume(), name="ahead-perception")
        self.thread.start()

    async def stop(self) -> None:
        await asyncio.to_thread(self.thread.stop)
        if self._task is not None:
            self._task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._task

    def _deliver(self, result: CameraResult) -> None:  # the perception thread
        loop = self._loop
        if loop is not None and not loop.is_closed():
            loop.call_soon_threadsafe(self._enqueue, result)

    def _enqueue(self, result: CameraResult) -> None:
        if self._queue.full():  # the loop is behind: the newest frame matters, drop the oldest
            self._queue.get_nowait()
        self._queue.put_nowait(result)

    async def _consume(self) -> None:
        while True:
            result = await self._queue.get()
            await self.handle(result)

    async def handle(self, result: CameraResult) -> None:
        """One frame's poses: the arm's grasp state, the tracker, a scene update when it moved."""
        for marker_id in result.poses.unknown_ids:
            if marker_id not in self._warned:
                self._warned.add(marker_id)
                log.warning("perception: marker id %d is in no object of the layout (ignored)", marker_id)
        self._follow_arm()
        self.tracker.update(result.t, result.poses)
        self.thread.priors = self.tracker.priors_cam()
        if self.tracker.changed():
            await self.move(self.tracker.scene(self.scene()))
            self.tracker.mark_sent()
            self.updates += 1
            self.latencies_ms.append(1e3 * (time.monotonic() - result.t))

    def visible(self) -> dict[str, bool]:
        """Per tracked object: does the camera see it now (a held object counts as seen)?"""
        return {k: v.visible or v.held for k, v in self.tracker.objects.items()}

    def _follow_arm(self) -> None:
        state = self.arm()
        if state is None:
            return
        tcp = make_pose(state.tcp_rotation, state.tcp_position)
        held = state.holding_id
        if held != self._holding:
            if self._holding is not None:
                self.tracker.release(self._holding)
            if held is not None:
                self.tracker.hold(held, tcp)
            self._holding = held
        self.tracker.follow(tcp)
