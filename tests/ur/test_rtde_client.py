"""Our RTDE client against our controller emulator over 127.0.0.1 (ephemeral ports)."""

from __future__ import annotations

import asyncio
import re
import time
from collections.abc import AsyncIterator

import pytest

from ahead.ur.emulator.rtde_server import ControllerState, RTDEServer, RTDESession
from ahead.ur.rtde import RTDEClient, RTDEError
from ahead.ur.rtde.codec import (
    ControllerVersion,
    Decoder,
    ProtocolVersionReply,
    RequestProtocolVersion,
    SetupOutputs,
    SetupOutputsReply,
    StartReply,
)
from tests.polling import until

Q = (0.1, -1.5, 1.4, -0.2, 1.57, 0.3)


@pytest.fixture
async def server() -> AsyncIterator[RTDEServer]:
    async with RTDEServer(port=0) as srv:
        yield srv


def client(server: RTDEServer) -> RTDEClient:
    return RTDEClient("127.0.0.1", server.port, timeout=1.0)


async def test_negotiation_and_controller_version(server: RTDEServer) -> None:
    async with client(server) as rtde:
        assert rtde.connected
        version = await rtde.controller_version()
        assert version == ControllerVersion(5, 15, 0, 0)
        assert str(version) == "5.15.0.0"


async def test_outputs_stream_the_state(server: RTDEServer) -> None:
    server.state.set("actual_q", Q)
    async with client(server) as rtde:
        recipe = await rtde.setup_outputs(["timestamp", "actual_q", "robot_mode", "joint_mode"], 125.0)
        assert recipe.types == ("DOUBLE", "VECTOR6D", "INT32", "VECTOR6INT32")
        await rtde.start()
        first = await rtde.receive()
        assert first["actual_q"] == Q
        assert first["robot_mode"] == 7
        server.state.set("actual_q", [0.0] * 6)
        for _ in range(20):
            latest = await rtde.receive()
            if latest["actual_q"] == (0.0,) * 6:
                break
        else:
            pytest.fail("the new joint state never arrived")
        assert latest["timestamp"] > first["timestamp"]  # type: ignore[operator]
        await rtde.pause()


async def test_500_hz_streaming(server: RTDEServer) -> None:
    async with client(server) as rtde:
        await rtde.setup_outputs(["timestamp", "actual_q", "actual_TCP_pose"], 500.0)
        await rtde.start()
        session = next(iter(server.sessions.values()))
        await rtde.receive()
        sent0, t0 = session.packages_sent, time.monotonic()
        count = 0
        async for _ in rtde:
            count += 1
            if time.monotonic() - t0 >= 0.5:
                break
        assert session.packages_sent - sent0 > 100
        assert count > 50  # the client keeps up (it skips to the newest, so it may see fewer)


async def test_not_found_outputs_are_all_named(server: RTDEServer) -> None:
    async with client(server) as rtde:
        with pytest.raises(RTDEError, match=r"NOT_FOUND.*actual_qq, tcp_pose"):
            await rtde.setup_outputs(["timestamp", "actual_qq", "tcp_pose"])
        with pytest.raises(RTDEError, match="refused to start"):
            await rtde.start()


async def test_not_found_inputs_are_named(server: RTDEServer) -> None:
    async with client(server) as rtde:
        with pytest.raises(RTDEError, match="actual_q is NOT_FOUND: not an RTDE input"):
            await rtde.setup_inputs(["input_int_register_24", "actual_q"])


async def test_in_use_when_two_clients_ask_for_one_register(server: RTDEServer) -> None:
    async with client(server) as first, client(server) as second:
        await first.setup_inputs(["input_int_register_24", "input_double_register_24"])
        await first.setup_inputs(["input_double_register_24"])  # its own register again is fine
        message = (
            "input_double_register_24 is IN_USE: another RTDE client (or a fieldbus) owns it; "
            "stop it or choose other registers"
        )
        with pytest.raises(RTDEError, match=re.escape(message)):
            await second.setup_inputs(["input_double_register_25", "input_double_register_24"])
        # the refused recipe claimed nothing: register 25 is still free for the first client
        await first.setup_inputs(["input_double_register_25"])
    # both gone: ownership is released on disconnect
    await until(lambda: not server.sessions, "the server to drop both sessions")
    async with client(server) as third:
        await third.setup_inputs(["input_double_register_24", "input_double_register_25"])


async def test_fieldbus_registers_are_in_use() -> None:
    async with RTDEServer(port=0, fieldbus_registers=range(24)) as srv, client(srv) as rtde:
        with pytest.raises(RTDEError, match="input_int_register_23 is IN_USE"):
            await rtde.setup_inputs(["input_int_register_23"])
        await rtde.setup_inputs(["input_int_register_24"])


async def test_inputs_land_in_the_state(server: RTDEServer) -> None:
    async with client(server) as rtde:
        recipe = await rtde.setup_inputs(["input_int_register_24", "input_double_register_24"])
        assert recipe.id == 1 and recipe.types == ("INT32", "DOUBLE")
        await rtde.send(recipe, {"input_int_register_24": 3, "input_double_register_24": 1.5})
        await until(
            lambda: server.state.inputs.get("input_double_register_24") == 1.5, "the input package to land"
        )
        assert server.state.inputs["input_int_register_24"] == 3
        # and any client can read an input register back as an output
        await rtde.setup_outputs(["input_double_register_24"], 100.0)
        await rtde.start()
        assert (await rtde.receive())["input_double_register_24"] == 1.5


async def test_connection_loss_mid_stream_raises(server: RTDEServer) -> None:
    async with client(server) as rtde:
        await rtde.setup_outputs(["timestamp"], 500.0)
        await rtde.start()
        await rtde.receive()
        await server.disconnect_clients()
        with pytest.raises(RTDEError, match=rf"connection to 127.0.0.1:{server.port} lost"):
            for _ in range(1000):
                await rtde.receive()
        assert not rtde.connected
        with pytest.raises(RTDEError, match="lost"):
            await rtde.controller_version()


async def test_connect_refused_is_clear() -> None:
    async with RTDEServer(port=0) as srv:
        port = srv.port
    with pytest.raises(RTDEError, match=f"cannot connect to RTDE at 127.0.0.1:{port}"):
        await RTDEClient("127.0.0.1", port, timeout=1.0).connect()


async def test_request_timeout_is_clear() -> None:
    async def silent(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        await reader.read()  # never answers
        writer.close()

    srv = await asyncio.start_server(silent, "127.0.0.1", 0)
    port = srv.sockets[0].getsockname()[1]
    try:
        with pytest.raises(RTDEError, match=r"did not answer RequestProtocolVersion within 0\.2 s"):
            await RTDEClient("127.0.0.1", port, timeout=0.2).connect()
    finally:
        srv.close()
        await srv.wait_closed()


async def test_bad_frequency_is_refused_before_sending(server: RTDEServer) -> None:
    async with client(server) as rtde:
        with pytest.raises(RTDEError, match=r"frequency must be in \(0, 500\]"):
            await rtde.setup_outputs(["timestamp"], 1000.0)


def test_session_is_io_free_and_speaks_v1() -> None:
    """The session alone: version 1 has no frequency in setup outputs and no recipe id in the reply."""
    state = ControllerState()
    session = RTDESession(state)
    session.receive_data(RequestProtocolVersion(1).encode() + SetupOutputs(("robot_mode",), None).encode())
    reader = Decoder("controller", 1)
    assert reader.decode(session.data_to_send()) == [
        ProtocolVersionReply(True),
        SetupOutputsReply(None, ("INT32",)),
    ]
    session.receive_data(RequestProtocolVersion(3).encode())
    assert reader.decode(session.data_to_send()) == [ProtocolVersionReply(False)]
    session.receive_data(b"\x00\x03S")
    assert reader.decode(session.data_to_send()) == [StartReply(True)]
    assert session.output_period == pytest.approx(1 / 500)
    session.emit_output()
    (package,) = reader.decode(session.data_to_send())
    assert session.output_recipe is not None
    assert session.output_recipe.unpack(package.data) == {"robot_mode": 7}  # type: ignore[union-attr]


def test_state_checks_types() -> None:
    state = ControllerState()
    with pytest.raises(RTDEError, match="actual_q is VECTOR6D: give 6 numbers"):
        state.set("actual_q", [1.0, 2.0])
    with pytest.raises(RTDEError, match="not an RTDE output"):
        state.set("actual_qq", 1.0)
    with pytest.raises(RTDEError, match="holds integers"):
        state.set("robot_mode", 7.5)
    state.update({"actual_q": [0, 1, 2, 3, 4, 5], "timestamp": 12.0})
    assert state.values["actual_q"] == (0.0, 1.0, 2.0, 3.0, 4.0, 5.0)
    assert state.get("timestamp") == 12.0  # set explicitly: no longer follows the clock
