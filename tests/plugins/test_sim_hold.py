"""A hold stops the simulated UR10e quickly: within 0.15 s and 3 cm from the primitives' top speed,
measured from the simulator's own TCP (the hardening issue; bench/hold.py prints the same at several
speeds)."""

from __future__ import annotations

import numpy as np
import pytest

from ahead.config import load_config
from ahead.control.robot_scene import RobotScene
from ahead.core.scene import Scene
from ahead.motion.goals import HoldGoal, HoverGoal
from plugins.ahead_plugins.robot.sim import SimConfig, SimRobot
from tests.polling import until

pytestmark = pytest.mark.asyncio


@pytest.mark.parametrize("abort", [True, False])  # a session end / a tracking (or staleness) hold
async def test_a_hold_mid_move_stops_the_arm_within_3_cm_and_0_15_s(abort: bool) -> None:
    robot = SimRobot(SimConfig(clock="headset"))
    await robot.start(RobotScene.build(Scene(), load_config(None, {}).calibration.build()))
    try:
        world, dt = robot.sim, robot.dt
        robot.advance(0.0)
        start = np.asarray(world.tcp()[0], dtype=np.float64)
        # a fast hover 0.9 m across the front of the base (the hover point is h_clear below the TCP)
        robot.goal(HoverGoal(start + np.array([0.0, -0.9, -robot.cfg.motion.h_clear])))
        t, prev, speed = 0.0, start, 0.0
        while speed < 0.45:  # mid-way, at cruise
            t += dt
            robot.advance(t)
            pos = np.asarray(world.tcp()[0], dtype=np.float64)
            speed, prev = float(np.linalg.norm(pos - prev) / dt), pos
            assert t < 3.0, "the arm never got up to speed"
        robot.goal(HoldGoal(abort=abort))
        t_hold, at_hold, still_since = t, prev.copy(), None
        while t - t_hold < 1.0:
            t += dt
            robot.advance(t)
            pos = np.asarray(world.tcp()[0], dtype=np.float64)
            v = float(np.linalg.norm(pos - prev) / dt)
            prev = pos
            still_since = (t if still_since is None else still_since) if v < 0.01 else None
        assert still_since is not None
        travel, stop_time = float(np.linalg.norm(prev - at_hold)), still_since - t_hold
        assert travel < 0.03, f"the TCP moved {travel * 100:.1f} cm after the hold"
        assert stop_time < 0.15, f"the TCP stood still {stop_time:.3f} s after the hold"
        assert robot.state().status == "hold"
    finally:
        await robot.stop()


@pytest.mark.parametrize("physics", ["loop", "thread"])
async def test_a_starved_wall_clock_simulator_slips_instead_of_stalling_the_service(physics: str) -> None:
    """The simulator starved for 0.6 s (a busy machine: the event loop blocked, with ``physics: loop``;
    the physics thread kept waiting, with ``thread``): it must not then run 0.6 s of physics in one go
    (it did, and each catch-up took longer than the last, up to 7 s stalls), but at most
    ``max_catch_up_s``, letting simulated time slip."""
    import asyncio
    import time

    robot = SimRobot(SimConfig(clock="wall", physics=physics))
    await robot.start(RobotScene.build(Scene(), load_config(None, {}).calibration.build()))
    try:
        world = robot.sim
        await until(lambda: world.time >= 0.05, "the simulator running")
        if physics == "loop":
            before = float(world.time)
            time.sleep(0.6)  # noqa: ASYNC251 (the point: the whole process busy, no task runs)
            for _ in range(100):  # until the simulator's task has had its turn (no other task runs)
                if robot.slipped_s:
                    break
                await asyncio.sleep(0)
            ran = float(world.time) - before
        else:
            # held between two periods for 0.6 s: the next period may catch up one slice, no more
            slipped = robot.slipped_s  # a busy machine may have slipped already
            robot.inspect(lambda w: time.sleep(0.6))
            await until(lambda: robot.slipped_s > slipped, "the physics thread's next period")
            ran = 0.6 - (robot.slipped_s - slipped)  # of the 0.6 s it missed, what it simulated
        assert ran <= robot.cfg.max_catch_up_s + 3 * robot.dt, f"{ran:.3f} s simulated in one go"
        assert robot.slipped_s > 0.5
        t0 = robot.inspect(lambda w: w.time)
        await asyncio.sleep(0.2)
        assert 0.1 < robot.inspect(lambda w: w.time) - t0 < 0.3  # and real time again afterwards
    finally:
        await robot.stop()
