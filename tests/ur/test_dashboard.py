"""The dashboard client against the emulator's dashboard server (and ur_rtde's client against it too)."""

from __future__ import annotations

import asyncio
import socket
from collections.abc import AsyncIterator

import pytest

from ahead.ur.dashboard import NOT_REMOTE, DashboardClient, DashboardError, parse_reply
from ahead.ur.emulator.dashboard import UNLOCK_TOO_EARLY, DashboardServer, DashboardState


class FakeClock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


@pytest.fixture
def clock() -> FakeClock:
    return FakeClock()


@pytest.fixture
async def server(clock: FakeClock) -> AsyncIterator[DashboardServer]:
    async with DashboardServer(DashboardState(clock=clock), port=0) as srv:
        yield srv


@pytest.fixture
async def client(server: DashboardServer) -> AsyncIterator[DashboardClient]:
    async with DashboardClient("127.0.0.1", server.port, timeout=1.0) as dash:
        yield dash


@pytest.mark.parametrize(
    ("command", "line", "value"),
    [
        ("robotmode", "Robotmode: RUNNING", "RUNNING"),
        ("robotmode", "Robotmode: POWER_OFF\n", "POWER_OFF"),
        ("safetymode", "Safetymode: NORMAL", "NORMAL"),
        ("safetymode", "Safetymode: PROTECTIVE_STOP", "PROTECTIVE_STOP"),
        ("safetystatus", "Safetystatus: SAFEGUARD_STOP", "SAFEGUARD_STOP"),
        ("is in remote control", "true", True),
        ("is in remote control", "false", False),
        ("running", "Program running: true", True),
        ("running", "Program running: False", False),
        ("PolyscopeVersion", "URSoftware 5.12.0.1101319 (Mar 22 2022)", "5.12.0.1101319"),
        ("version", "5.13.0.11013", "5.13.0.11013"),
        ("get robot model", "UR10", "UR10"),
        ("get serial number", "20195501197", "20195501197"),
        ("programState", "PLAYING ahead.urp", "PLAYING"),
        ("play", "Starting program", "Starting program"),
        ("stop", "Stopped", "Stopped"),
        ("power on", "Powering on", "Powering on"),
        ("brake release", "Brake releasing", "Brake releasing"),
        ("unlock protective stop", "Protective stop releasing", "Protective stop releasing"),
        ("close safety popup", "closing safety popup", "closing safety popup"),
        ("get loaded program", "Loaded program: /programs/a.urp", "/programs/a.urp"),
        ("get loaded program", "No program loaded", ""),
    ],
)
def test_parse_reply_values(command: str, line: str, value: str | bool) -> None:
    assert parse_reply(command, line) == value


@pytest.mark.parametrize(
    ("command", "line", "words"),
    [
        ("play", "Failed to execute: play", "load a program"),
        ("unlock protective stop", UNLOCK_TOO_EARLY, "wait 5 s"),
        ("power on", NOT_REMOTE, "Remote Control"),
        ("robotmode", "garbage", "Robotmode:"),
        ("is in remote control", "could not understand: 'is in remote control'", "does not know"),
        ("PolyscopeVersion", "hello", "version"),
        ("get serial number", "n/a", "digits"),
    ],
)
def test_parse_reply_refusals_quote_the_controller(command: str, line: str, words: str) -> None:
    with pytest.raises(DashboardError) as info:
        parse_reply(command, line)
    assert words in str(info.value)
    assert info.value.reply == line.strip()
    assert line.strip() in str(info.value)


async def test_status_queries(client: DashboardClient) -> None:
    assert await client.polyscope_version() == "5.15.0.0"
    assert await client.robot_mode() == "RUNNING"
    assert await client.safety_mode() == "NORMAL"
    assert await client.safety_status() == "NORMAL"
    assert await client.is_in_remote_control() is True
    assert await client.robot_model() == "UR10"
    assert (await client.serial_number()).isdigit()
    assert await client.program_state() == "STOPPED"


async def test_power_up_and_play(server: DashboardServer, client: DashboardClient) -> None:
    server.state.power_off()
    assert await client.robot_mode() == "POWER_OFF"
    with pytest.raises(DashboardError, match="load a program"):
        await client.play()
    await client.power_on()
    assert await client.robot_mode() == "IDLE"
    await client.brake_release()
    assert await client.robot_mode() == "RUNNING"
    await client.load_program("/programs/ahead.urp")
    await client.play()
    assert await client.program_running() is True
    await client.stop()
    assert await client.program_state() == "STOPPED"


async def test_protective_stop_unlocks_only_after_5_s(
    server: DashboardServer, client: DashboardClient, clock: FakeClock
) -> None:
    await client.load_program("a.urp")
    await client.play()
    server.state.protective_stop()
    assert await client.safety_mode() == "PROTECTIVE_STOP"
    assert await client.program_state() == "PAUSED"
    clock.now += 2.0
    with pytest.raises(DashboardError, match="wait 5 s"):
        await client.unlock_protective_stop()
    assert await client.safety_mode() == "PROTECTIVE_STOP"
    clock.now += 3.5
    await client.close_safety_popup()
    await client.unlock_protective_stop()
    assert await client.safety_mode() == "NORMAL"


async def test_local_mode_refuses_actions_until_reconnect(
    server: DashboardServer, client: DashboardClient
) -> None:
    server.state.set_remote(False)
    assert await client.is_in_remote_control() is False
    assert await client.robot_mode() == "RUNNING"  # queries still work in Local control
    with pytest.raises(DashboardError, match="Remote Control"):
        await client.power_on()
    async with DashboardClient("127.0.0.1", server.port, timeout=1.0) as local:
        server.state.set_remote(True)
        with pytest.raises(DashboardError, match="reconnect"):
            await local.stop()  # this connection was opened in Local control
    async with DashboardClient("127.0.0.1", server.port, timeout=1.0) as fresh:
        await fresh.stop()


async def test_unknown_command_is_quoted(client: DashboardClient) -> None:
    assert await client.request("fly away") == "could not understand: 'fly away'"
    with pytest.raises(DashboardError, match="could not understand"):
        await client.query("fly away")


async def test_silent_server_times_out() -> None:
    async def greet_only(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        writer.write(b"Connected: Universal Robots Dashboard Server\n")
        await reader.read()  # never answers
        writer.close()
        await writer.wait_closed()

    server = await asyncio.start_server(greet_only, "127.0.0.1", 0)
    port = server.sockets[0].getsockname()[1]
    try:
        dash = DashboardClient("127.0.0.1", port, timeout=0.2)
        await dash.connect()
        with pytest.raises(DashboardError, match="no dashboard reply"):
            await dash.robot_mode()
        assert not dash.connected
    finally:
        server.close()
        await server.wait_closed()


async def test_unreachable_server_says_what_to_check() -> None:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    with pytest.raises(DashboardError, match="cannot reach the dashboard"):
        await DashboardClient("127.0.0.1", port, timeout=0.5).connect()


async def test_not_connected_is_an_error() -> None:
    with pytest.raises(DashboardError, match="connect"):
        await DashboardClient().robot_mode()


# -- ur_rtde's own client, as a second opinion on the emulator's replies ----------------------------

try:
    import dashboard_client  # type: ignore[import-not-found]  # ur_rtde
except ImportError:  # pragma: no cover - ur_rtde is an optional test dependency
    dashboard_client = None

needs_ur_rtde = pytest.mark.skipif(dashboard_client is None, reason="ur_rtde is not installed")


async def _ur_rtde_session(port: int | None) -> dict[str, object]:
    def run() -> dict[str, object]:
        dash = (
            dashboard_client.DashboardClient("127.0.0.1")
            if port is None
            else (dashboard_client.DashboardClient("127.0.0.1", port))
        )
        dash.connect()
        try:
            return {
                "connected": dash.isConnected(),
                "robotmode": dash.robotmode(),
                "remote": dash.isInRemoteControl(),
                "version": dash.polyscopeVersion(),
                "safety": dash.safetymode(),
            }
        finally:
            dash.disconnect()

    return await asyncio.to_thread(run)


def _expect_ur_rtde(seen: dict[str, object]) -> None:
    assert seen == {
        "connected": True,
        "robotmode": "Robotmode: RUNNING",
        "remote": True,
        "version": "5.15.0.0",
        "safety": "Safetymode: NORMAL",
    }


@needs_ur_rtde
async def test_ur_rtde_client_against_emulator(server: DashboardServer) -> None:
    _expect_ur_rtde(await _ur_rtde_session(server.port))


@needs_ur_rtde
async def test_ur_rtde_client_on_default_port() -> None:
    try:
        srv = DashboardServer(port=29999)
        await srv.start()
    except OSError as exc:
        pytest.skip(f"127.0.0.1:29999 is in use ({exc}); the ephemeral-port test covers ur_rtde")
    try:
        _expect_ur_rtde(await _ur_rtde_session(None))
    finally:
        await srv.close()
