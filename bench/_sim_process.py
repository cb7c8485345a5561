"""A prototype for bench/pipeline.py: the wall-clock simulator in a process of its own, measured against
the physics thread that ships (``ahead/sim/stepper.py`` says why the thread won).

Not a shipped plugin. The child runs ``SimRobot`` (wall clock, on its own event loop: nothing else runs
there) and sends a snapshot (state, object poses, new log events) every control period; the service's
side drains them on its event loop (``add_reader``) and keeps the latest, as the UR10e driver does with
its servo process. Goals and the headset-clock anchor go the other way. It records what crossing the
pipe costs on the service's side: each goal's send, each drain, each snapshot's size.
"""

from __future__ import annotations

import asyncio
import multiprocessing as mp
import pickle
import time
from collections.abc import Mapping
from typing import Any, Literal

import numpy as np
from ahead_plugins.robot.sim import SimConfig, SimRobot

from ahead.control.robot_scene import RobotScene
from ahead.core.geometry import FloatArray
from ahead.errors import RobotError
from ahead.motion.arm import ArmState
from ahead.motion.goals import Goal
from ahead.plugins import PluginConfig, RobotPlugin


class ProcessSimConfig(SimConfig):
    type: Literal["sim-process"] = "sim-process"  # type: ignore[assignment]


def _child(config: dict[str, Any], scene: RobotScene, inbox: Any, outbox: Any) -> None:
    async def main() -> None:
        robot = SimRobot(SimConfig(**{**config, "type": "sim", "clock": "wall", "physics": "loop"}))
        await robot.start(scene)
        loop, stop = asyncio.get_running_loop(), asyncio.Event()

        def read() -> None:
            while inbox.poll():
                message = inbox.recv()
                if message[0] == "goal":
                    robot.goal(message[1])
                elif message[0] == "anchor":  # the frame's headset t, and when it arrived
                    robot.new_session()
                    robot.advance(message[1] + (time.perf_counter() - message[2]))
                else:
                    stop.set()

        loop.add_reader(inbox.fileno(), read)
        sent = 0
        while not stop.is_set():
            events = robot.log
            outbox.send((robot.state(), dict(robot.object_poses()), events[sent:]))
            sent = len(events)
            await asyncio.sleep(robot.dt)
        loop.remove_reader(inbox.fileno())
        await robot.stop()

    asyncio.run(main())


class ProcessSim(RobotPlugin):
    name = "sim-process"
    Config = ProcessSimConfig

    def __init__(self, config: PluginConfig) -> None:
        super().__init__(config)
        assert isinstance(config, ProcessSimConfig)
        self.cfg = config
        self.realtime, self.state_hz = True, config.state_hz
        self._latest: tuple[ArmState, dict[str, FloatArray], list[tuple[float, str, str]]] | None = None
        self._log: list[tuple[float, str, str]] = []
        self._anchored = False
        self.goal_send_us: list[float] = []
        self.drain_us: list[float] = []
        self.snapshots = 0
        self.snapshot_bytes = 0

    async def start(self, scene: RobotScene) -> None:
        ctx = mp.get_context("spawn")
        self._inbox, child_in = ctx.Pipe(duplex=False)[::-1]
        parent_out, self._child_out = ctx.Pipe(duplex=False)
        self._outbox = parent_out
        config = self.cfg.model_dump(exclude={"type"})
        self._proc = ctx.Process(target=_child, args=(config, scene, child_in, self._child_out), daemon=True)
        self._proc.start()
        loop = asyncio.get_running_loop()
        if not await loop.run_in_executor(None, self._outbox.poll, 30.0):
            raise RobotError("the simulator process did not start")
        self._latest = self._outbox.recv()
        self.snapshot_bytes = len(pickle.dumps(self._latest))
        loop.add_reader(self._outbox.fileno(), self._drain)

    def _drain(self) -> None:
        t0 = time.perf_counter()
        while self._outbox.poll():
            self._latest = self._outbox.recv()
            self._log.extend(self._latest[2])
            self.snapshots += 1
        self.drain_us.append((time.perf_counter() - t0) * 1e6)

    async def stop(self) -> None:
        if self._proc.is_alive():
            asyncio.get_running_loop().remove_reader(self._outbox.fileno())
            self._inbox.send(("stop",))
            await asyncio.get_running_loop().run_in_executor(None, self._proc.join, 5.0)
            if self._proc.is_alive():
                self._proc.terminate()

    def goal(self, goal: Goal) -> None:
        t0 = time.perf_counter()
        self._inbox.send(("goal", goal))
        self.goal_send_us.append((time.perf_counter() - t0) * 1e6)

    def new_session(self) -> None:
        self._anchored = False

    def advance(self, t: float) -> None:
        if not self._anchored:
            self._anchored = True
            self._inbox.send(("anchor", t, time.perf_counter()))  # CLOCK_MONOTONIC: the same in the child

    def state(self) -> ArmState | None:
        return self._latest[0] if self._latest is not None else None

    def object_poses(self) -> Mapping[str, FloatArray]:
        return self._latest[1] if self._latest is not None else {}

    @property
    def log(self) -> list[tuple[float, str, str]]:
        return self._log

    def exchange(self) -> dict[str, Any]:
        """What crossing the pipe cost the service's side."""

        def pct(v: list[float], q: float) -> float | None:
            return round(float(np.percentile(v, q)), 1) if v else None

        return {
            "goals_sent": len(self.goal_send_us),
            "goal_send_p50_us": pct(self.goal_send_us, 50),
            "goal_send_p99_us": pct(self.goal_send_us, 99),
            "snapshots_received": self.snapshots,
            "snapshot_bytes": self.snapshot_bytes,
            "drain_p50_us": pct(self.drain_us, 50),
            "drain_p99_us": pct(self.drain_us, 99),
            "drain_calls": len(self.drain_us),
        }
