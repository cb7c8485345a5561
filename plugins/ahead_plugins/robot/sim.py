"""The ``sim`` robot: a MuJoCo UR10e with a 2F-85-like gripper, the scene's boxes and slots (``ahead.sim``),
driven by the same motion layer as the real arm (``ahead.motion``: Ruckig, Pinocchio IK, primitives).

Two clocks:

* ``wall`` (serving): the physics runs in real time, one control period at a time (``ahead.sim.stepper``:
  a late period is caught up in slices, beyond one slice simulated time slips). With ``physics:
  thread`` (the default) it steps in a thread of its own, films there too, and publishes a
  ``Snapshot`` after each period: ``state()``, ``object_poses()`` and ``log`` read the latest one, so
  a frame's path never waits for physics or rendering (the mujoco bindings release the GIL while they
  step and render; stepper.py has the measurements). ``physics: loop`` steps in a task on the event
  loop instead, as before (the frame path then waits for each period: kept for comparison,
  bench/pipeline.py).
* ``headset`` (replays, the simulated study, CI): the physics follows the frames' timestamps
  (``advance``), in line, so a session streamed faster than real time is simulated faster than real
  time, deterministically.

The pipeline's arm stage publishes ``state()`` at ``state_hz`` of headset time.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import os
import queue
import threading
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Literal, TypeVar

import numpy as np
from pydantic import Field, field_validator

from ahead.control.robot_scene import RobotScene
from ahead.core.geometry import FloatArray
from ahead.errors import RobotError
from ahead.motion import ur10e
from ahead.motion.arm import ArmMotion, ArmState, joints
from ahead.motion.executor import GripperState, MotionConfig
from ahead.motion.goals import Goal
from ahead.motion.kinematics import UR10eKinematics
from ahead.pipeline.recent import Recent
from ahead.plugins import PluginConfig, RobotPlugin

if TYPE_CHECKING:
    from ahead.sim.stepper import PhysicsThread, Snapshot, WallClock
    from ahead.sim.world import Mp4Writer, SimWorld

log = logging.getLogger(__name__)

T = TypeVar("T")


class SimConfig(PluginConfig):
    type: Literal["sim"] = "sim"
    clock: Literal["wall", "headset"] = Field(
        default="wall",
        description="wall: real time (serving; see physics); headset: follow the frames' timestamps, in line",
    )
    physics: Literal["thread", "loop"] = Field(
        default="thread",
        description="wall clock: step (and film) in a thread of its own, off the frame path; loop: in a "
        "task on the event loop (frames wait for each control period; for comparison)",
    )
    motion: MotionConfig = Field(default_factory=MotionConfig)
    state_hz: float = Field(default=30.0, gt=0, le=500, description="rate of `robot` messages")
    q0: tuple[float, float, float, float, float, float] = tuple(float(v) for v in ur10e.HOME_Q)  # type: ignore[assignment]
    video: Path | None = Field(
        default=None, description="film the session into this MP4 (headless: MUJOCO_GL=egl)"
    )
    video_fps: float = Field(default=30.0, gt=0, le=60, description="frames per second of simulated time")
    video_size: tuple[int, int] = Field(
        default=(1280, 720), description="width, height in pixels (at most 1920 x 1080)"
    )
    video_camera: Literal["operator", "behind", "front", "top"] = Field(
        default="operator",
        description="operator: the operator's eyes across the table (the gripper and the box it carries "
        "in front of the arm); behind: over the base's shoulder; front: further back; top: from above",
    )

    max_catch_up_s: float = Field(
        default=0.05,
        gt=0,
        le=1.0,
        description="wall clock: the most simulated time run in one go when the simulator fell behind; "
        "beyond it simulated time slips (runs slower than the wall) instead of stalling the service",
    )

    @field_validator("video_size")
    @classmethod
    def _fits_the_buffer(cls, v: tuple[int, int]) -> tuple[int, int]:
        if not (16 <= v[0] <= 1920 and 16 <= v[1] <= 1080):
            raise ValueError(f"{v[0]}x{v[1]}: the simulator renders 16x16 up to 1920x1080")
        return v


class SimRobot(RobotPlugin):
    name = "sim"
    Config = SimConfig

    def __init__(self, config: PluginConfig) -> None:
        super().__init__(config)
        assert isinstance(config, SimConfig)
        self.cfg = config
        self.realtime = config.clock == "wall"
        self.threaded = config.clock == "wall" and config.physics == "thread"
        self.state_hz = config.state_hz
        # The live MuJoCo world. In the headset clock, with ``physics: loop`` or after stop() it may be
        # used directly; while the physics thread runs, only through ``inspect``.
        self.world: SimWorld | None = None
        self._task: asyncio.Task[None] | None = None
        self._physics: PhysicsThread | None = None
        self._clock: WallClock | None = None
        self._lock = threading.Lock()  # the physics thread holds it for each period (see inspect)
        self._snapshot: Snapshot | None = None  # the physics thread's latest; readers take it whole
        # Headset clock anchors (headset t, perf_counter at arrival) for the physics thread, which
        # owns _t_offset while it runs; _anchored is the frame path's side of it.
        self._anchors: queue.SimpleQueue[tuple[float, float]] = queue.SimpleQueue()
        self._anchored = False
        self._t_offset: float | None = None  # headset time - simulated time
        self._next_video = 0.0
        self._video: Mp4Writer | None = None
        # Wall clock: how late each control period started, seconds (bench/controller.py reads it).
        self.lateness_s = Recent(100_000, np.float64)
        self.ticks = 0

    @property
    def slipped_s(self) -> float:
        """Wall-clock time the simulation gave up to keep the service responsive."""
        return self._clock.slipped_s if self._clock is not None else 0.0

    # ------------------------------------------------------------------ lifecycle

    async def start(self, scene: RobotScene) -> None:
        from ahead.sim.model import SimObject, SimSlot  # mujoco only when the simulator is used
        from ahead.sim.stepper import PhysicsThread
        from ahead.sim.world import Mp4Writer, SimWorld

        objects = [SimObject(o.id, _xyz(o.centre), _xyz(o.size), o.yaw) for o in scene.objects if o.upright]
        slots = [SimSlot(s.id, _xyz(s.centre), s.radius) for s in scene.slots]
        q0 = np.array(self.cfg.q0)
        self.world = SimWorld(objects, slots, q0)
        if self.cfg.video is not None:
            self._video = Mp4Writer(self.cfg.video, self.cfg.video_fps, self.cfg.video_size)
        self.kin = UR10eKinematics()
        self.motion = ArmMotion(self.cfg.motion, self.kin, q0)
        self.dt = 1.0 / self.cfg.motion.control_hz
        if self.threaded:
            # the GL contexts are the thread's: made there (_prepare), released there when it ends
            self._physics = PhysicsThread(
                self._period, self._lock, prepare=self._prepare, finish=self.world.close
            )
            await asyncio.to_thread(self._physics.start)
        elif self.cfg.clock == "wall":
            self._start_clock()
            self._task = asyncio.create_task(self._run_wall(), name="sim-robot")

    async def stop(self) -> None:
        if self._task is not None:
            self._task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._task
            self._task = None
        if self._physics is not None:
            # joined off the loop: a video frame being rendered finishes first (tens of ms)
            await asyncio.to_thread(self._physics.stop)
        if self._video is not None:
            log.info("simulator video: %s (%d frames)", self.cfg.video, self._video.close())
            self._video = None

    # ------------------------------------------------------------------ the arm contract

    def goal(self, goal: Goal) -> None:
        self._check()
        self.motion.goal(goal)  # a thread-safe queue the next tick drains

    def new_session(self) -> None:
        # A new headset, a new clock: re-anchor it to the simulated time at its first frame.
        if self.threaded:
            self._anchored = False
        else:
            self._t_offset = None

    def frame_path(self, busy: bool) -> None:
        if self._physics is not None:  # the physics thread waits for the frame (ahead.sim.stepper)
            self._physics.frame_path(busy)

    def advance(self, t: float) -> None:
        if self.threaded:
            self._check()
            if not self._anchored:  # the physics thread anchors it at its next period
                self._anchored = True
                self._anchors.put((t, time.perf_counter()))
            return
        if self._t_offset is None:
            self._t_offset = t - float(self.sim.time)
            self.motion.time_offset = self._t_offset
        if self.cfg.clock == "headset":
            self._advance_to(t - self._t_offset)

    def state(self) -> ArmState:
        if self.threaded:
            return self._latest().state
        return self._measure()

    def object_poses(self) -> Mapping[str, FloatArray]:
        """The simulated boxes' centres (base frame): the observers' twin follows what the arm carries."""
        if self.world is None:
            return {}
        if self.threaded:
            return self._latest().object_poses
        return self._poses()

    @property
    def log(self) -> list[tuple[float, str, str]]:
        """(headset time, grasped|grasp_failed|placed|place_failed|aborted, id)."""
        if self.threaded:
            return list(self._snapshot.log) if self._snapshot is not None else []
        return self.motion.log

    @property
    def sim(self) -> SimWorld:
        if self.world is None:
            raise RobotError("the simulator is not started: start() it first")
        return self.world

    def inspect(self, fn: Callable[[SimWorld], T]) -> T:
        """``fn(world)`` between two control periods: how tests and tools query the live world (contacts,
        ``object_in_slot``) while the physics thread steps it. Not for the frame path: it waits for the
        period in progress (a video frame included)."""
        with self._lock:
            return fn(self.sim)

    # ------------------------------------------------------------------ simulation

    def _check(self) -> None:
        if self._physics is not None:
            self._physics.check()

    def _latest(self) -> Snapshot:
        self._check()
        snap = self._snapshot
        if snap is None:
            raise RobotError("the simulator is not started: start() it first")
        return snap

    def _measure(self) -> ArmState:
        world = self.sim
        pos, rot = world.tcp()
        holding = world.holding()
        return ArmState(
            q=joints(world.q),
            tcp_position=np.asarray(pos, dtype=np.float64),
            tcp_rotation=np.asarray(rot, dtype=np.float64),
            gripper_width_m=float(world.gripper_width()),
            gripper_holding=holding is not None,
            status=self.motion.status,
            holding_id=holding,
        )

    def _poses(self) -> dict[str, FloatArray]:
        world = self.sim
        return {o.id: world.object_pose(o.id)[0] for o in world.objects}

    def _start_clock(self) -> None:
        from ahead.sim.stepper import WallClock

        self._clock = WallClock(
            self.sim.time, time.perf_counter(), self.dt, self.cfg.max_catch_up_s, self.lateness_s
        )

    def _prepare(self) -> None:
        """In the physics thread, before its first period: the video's renderer (its GL context is this
        thread's), then the clock starts and the first snapshot is out."""
        if self._video is not None:
            # Mesa's llvmpipe (software GL) rasterises on every core by default: filming 1280x720 then
            # took both cores of a 2-core machine from the frame path (round trip p50 ~1 s behind, vs
            # 6 ms rendering here alone; bench/pipeline.py --video). A user's own value is kept; GPU
            # drivers ignore it.
            os.environ.setdefault("LP_NUM_THREADS", "0")
            self.sim.render(*self.cfg.video_size, camera=self.cfg.video_camera)
        self._start_clock()
        self._publish()

    def _publish(self) -> None:
        """The physics thread's snapshot of this period (fresh arrays, read-only, never changed after)."""
        from ahead.sim.stepper import Snapshot

        state = self._measure()
        poses = self._poses()
        for a in (state.tcp_position, state.tcp_rotation, *poses.values()):
            a.setflags(write=False)
        events, prev = self.motion.log, self._snapshot
        log_ = prev.log if prev is not None and len(prev.log) == len(events) else tuple(events)
        self._snapshot = Snapshot(self.sim.time, time.perf_counter(), state, MappingProxyType(poses), log_)

    async def _run_wall(self) -> None:
        """``physics: loop``: the periods in a task on the event loop."""
        while True:
            due = self._period(time.perf_counter())
            await asyncio.sleep(max(0.0, due - time.perf_counter()))

    def _period(self, now: float) -> float:
        """One wall-clock control period begun at ``now``: catch up with the wall (at most a slice),
        returns when the next period is due."""
        assert self._clock is not None
        world = self.sim
        target, slip = self._clock.begin(now, world.time)
        if slip and self._t_offset is not None:  # headset time runs on: keep the log in headset time
            self._t_offset += slip
            self.motion.time_offset = self._t_offset
        while not self._anchors.empty():  # a new session's first frame (physics thread only)
            t, at = self._anchors.get_nowait()
            self._t_offset = t - self._clock.sim_time_at(at)
            self.motion.time_offset = self._t_offset
        self._advance_to(target)
        if self.threaded:
            self._publish()
        return self._clock.next_due(world.time)

    def _advance_to(self, sim_t: float) -> None:
        world = self.sim
        while float(world.time) + 0.5 * self.dt <= sim_t:
            self._tick()

    def _tick(self) -> None:
        world = self.sim
        self.ticks += 1
        gripper = GripperState(
            width_m=float(world.gripper_width()),
            holding=world.holding() is not None,
            moving=bool(world.gripper_moving()),
        )
        sp = self.motion.tick(np.asarray(world.q), gripper)
        world.set_joint_targets(sp.q, sp.qd)  # the velocity too: no lag behind a moving set-point
        world.set_gripper(sp.gripper_width_m)
        world.advance(self.dt)
        if self._video is not None and float(world.time) >= self._next_video:
            self._next_video += 1.0 / self.cfg.video_fps
            self._video.write(world.render(*self.cfg.video_size, camera=self.cfg.video_camera))


def _xyz(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))
