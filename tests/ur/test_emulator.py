"""The emulated controller as a whole: a servo program uploaded over the secondary interface, set-points
over RTDE, the watchdog and a protective stop, seen through our RTDE and dashboard clients."""

from __future__ import annotations

import asyncio
import contextlib

import numpy as np

from ahead.motion import ur10e
from ahead.ur.dashboard import DashboardClient
from ahead.ur.emulator.controller import EmulatedController, EmulatorPorts
from ahead.ur.rtde.client import RTDEClient
from ahead.ur.urscript import CMD_SERVO, servo_program, upload_program
from tests.polling import until

SETPOINTS = [f"input_double_register_{24 + k}" for k in range(6)]
OUTPUTS = ["actual_q", "robot_mode", "safety_mode", "runtime_state"]


async def _latest(rtde: RTDEClient, seconds: float) -> dict[str, object]:
    """Drain the stream for ``seconds`` and return the newest package."""
    loop = asyncio.get_running_loop()
    end = loop.time() + seconds
    latest = await rtde.receive(timeout=1.0)
    while loop.time() < end:
        latest = await rtde.receive(timeout=1.0)
    return latest


async def test_servo_program_moves_the_arm_until_the_watchdog_stops_it() -> None:
    async with (
        EmulatedController(EmulatorPorts.ephemeral()) as ur,
        RTDEClient("127.0.0.1", ur.rtde.port) as rtde,
    ):
        out = await rtde.setup_outputs(OUTPUTS, frequency=125.0)
        inp = await rtde.setup_inputs([*SETPOINTS, "input_int_register_24"])
        await rtde.start()
        await upload_program(servo_program(), port=ur.secondary.port)
        await until(lambda: ur.arm.program is not None, "the program to play")
        goal = ur10e.HOME_Q + np.array([0.3, -0.1, 0.1, 0.0, 0.0, 0.2])
        values = {name: float(v) for name, v in zip(SETPOINTS, goal, strict=True)}

        async def stream() -> None:
            while True:  # paced on purpose: a client sending set-points at 100 Hz feeds the watchdog
                await rtde.send(inp, {**values, "input_int_register_24": CMD_SERVO})
                await asyncio.sleep(0.01)

        streaming = asyncio.create_task(stream())
        started = ur.arm.time
        await until(lambda: np.allclose(ur.arm.q, goal, atol=1e-6), "the arm to reach the goal")
        assert ur.arm.time - started < 0.6  # emulator time: the base needs 0.14 s at 120 deg/s
        state = await _latest(rtde, 0.05)
        assert np.allclose(state["actual_q"], goal, atol=1e-6)  # type: ignore[arg-type]
        assert state["runtime_state"] == 2  # PLAYING
        streaming.cancel()
        with contextlib.suppress(asyncio.CancelledError):
            await streaming
        stalled = ur.arm.time  # the client stalls: no input package for 0.3 s > 1 / 10 Hz
        await until(lambda: ur.arm.time >= stalled + 0.3, "0.3 s of emulator periods")
        state = await _latest(rtde, 0.05)
        assert state["runtime_state"] == 1 and ur.arm.program is None  # STOPPED
        assert not ur.programs.running and any("watchdog" in e for e in ur.programs.errors)
        assert out.names == tuple(OUTPUTS)


async def test_a_protective_stop_shows_on_rtde_and_the_dashboard() -> None:
    async with (
        EmulatedController(EmulatorPorts.ephemeral()) as ur,
        RTDEClient("127.0.0.1", ur.rtde.port) as rtde,
        DashboardClient(port=ur.dashboard.port) as dash,
    ):
        await rtde.setup_outputs(OUTPUTS, frequency=125.0)
        await rtde.start()
        await upload_program(servo_program(), port=ur.secondary.port)
        await until(lambda: ur.arm.program is not None, "the program to play")
        ur.protective_stop()
        state = await _latest(rtde, 0.05)
        assert state["safety_mode"] == 3 and state["runtime_state"] == 1
        assert await dash.safety_mode() == "PROTECTIVE_STOP"
        received = ur.programs.received
        await upload_program(servo_program(), port=ur.secondary.port)  # refused while stopped
        await until(lambda: ur.programs.received > received, "the emulator to receive the program")
        assert ur.arm.program is None
