"""The wall-clock simulator steps in a thread of its own (``physics: thread``): it keeps real time while
the event loop is blocked, its failures reach the service, and stopping joins it."""

from __future__ import annotations

import asyncio
import logging
import threading
import time

import numpy as np
import pytest

from ahead.config import load_config
from ahead.control.robot_scene import RobotScene
from ahead.errors import RobotError
from ahead.motion.goals import HoverGoal
from ahead.synth.scenes import study_layout
from plugins.ahead_plugins.robot.sim import SimConfig, SimRobot
from tests.polling import until

pytestmark = pytest.mark.asyncio


async def started(**config: object) -> SimRobot:
    robot = SimRobot(SimConfig(clock="wall", **config))
    await robot.start(RobotScene.build(study_layout(), load_config(None, {}).calibration.build()))
    return robot


def physics_threads() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name == "sim-physics"]


async def test_the_physics_keeps_real_time_while_the_event_loop_is_blocked() -> None:
    robot = await started()
    try:
        await until(lambda: robot.state() is not None and robot.ticks > 10, "the physics running")
        t0, ticks0 = robot.state(), robot.ticks
        sim0 = robot.inspect(lambda w: w.time)
        time.sleep(0.5)  # noqa: ASYNC251 (the point: no task runs on the loop meanwhile)
        ran = robot.inspect(lambda w: w.time) - sim0
        assert ran > 0.25, f"{ran:.3f} s simulated while the loop was blocked for 0.5 s"
        assert robot.ticks - ticks0 > 30  # 125 Hz: ~62 periods in 0.5 s, loosely on a shared machine
        assert robot.state() is not t0  # published snapshots went on too
    finally:
        await robot.stop()


async def test_readers_get_whole_snapshots_of_one_period() -> None:
    robot = await started()
    try:
        await until(lambda: robot.ticks > 5, "the physics running")
        state, poses = robot.state(), robot.object_poses()
        assert set(poses) == {o.id for o in study_layout().objects}
        with pytest.raises(ValueError, match="read-only"):
            state.tcp_position[0] = 1.0  # a snapshot never changes under its reader
        with pytest.raises(TypeError):
            poses["obj_0"] = np.zeros(3)  # type: ignore[index]
        # the snapshot is the live world of its period: TCP and boxes agree with it
        live = robot.inspect(lambda w: w.tcp()[0])
        assert np.allclose(robot.state().tcp_position, live, atol=1e-3)  # the arm is at rest
        assert robot.log == []
    finally:
        await robot.stop()


async def test_a_failure_in_the_physics_thread_reaches_the_service(caplog: pytest.LogCaptureFixture) -> None:
    robot = await started()
    try:
        await until(lambda: robot.ticks > 0, "the physics running")
        with caplog.at_level(logging.ERROR):
            robot.goal(HoverGoal(np.array([np.nan, 0.0, 0.3])))  # fails when the next period applies it
            await until(lambda: not physics_threads(), "the physics thread to end")
        failures = [r for r in caplog.records if "physics thread failed" in r.getMessage()]
        assert len(failures) == 1 and failures[0].exc_info is not None  # logged once, with its traceback
        for call in (robot.state, robot.object_poses, lambda: robot.goal(HoverGoal(np.zeros(3)))):
            with pytest.raises(RobotError, match="physics thread failed: ValueError: goal point") as err:
                call()
            assert isinstance(err.value.__cause__, ValueError)
        with pytest.raises(RobotError, match="physics thread failed"):
            robot.advance(1.0)
    finally:
        await robot.stop()  # safe after a failure, and twice
        await robot.stop()


async def test_stop_joins_the_physics_thread() -> None:
    robot = await started()
    await until(lambda: robot.ticks > 0, "the physics running")
    assert len(physics_threads()) == 1
    await robot.stop()
    assert physics_threads() == []
    ticks = robot.ticks
    await asyncio.sleep(0.05)
    assert robot.ticks == ticks  # nothing steps after stop
    assert robot.state().status == "idle"  # the last snapshot stays readable
    await robot.stop()


async def test_physics_loop_keeps_the_task_on_the_event_loop() -> None:
    robot = await started(physics="loop")
    try:
        await until(lambda: robot.ticks > 5, "the physics running")
        assert physics_threads() == []
        assert any(t.get_name() == "sim-robot" for t in asyncio.all_tasks())
    finally:
        await robot.stop()
