"""The emulator against an independent client: ur_rtde 1.6 (RTDEReceiveInterface, RTDEIOInterface).

ur_rtde always dials port 30004 and blocks in its own threads, so the emulator runs on 30004 in a
child process. Quirks of ur_rtde 1.6.5 these tests pin down: RTDEIOInterface writes input
registers 18-22 only (42-46 with ``use_upper_range_registers``), tagging each package with a command
in input_int_register_23 (47); it never sends start; its recipe ids are hard-coded 1..16.
"""

from __future__ import annotations

import asyncio
import contextlib
import multiprocessing
from collections.abc import Iterator
from multiprocessing.connection import Connection
from typing import Any

import pytest

from ahead.ur.emulator.rtde_server import ControllerState, RTDEServer
from tests.polling import wait_until

rtde_receive = pytest.importorskip("rtde_receive")
rtde_io = pytest.importorskip("rtde_io")

Q = [0.1, -1.5, 1.4, -0.2, 1.57, 0.3]
POSE = [0.5, -0.2, 0.4, 0.0, 3.14, 0.0]


class ProcessEmulator:
    """The RTDE emulator on 127.0.0.1:30004 in a child process, driven over a pipe.

    A process, not a thread: ur_rtde's bindings keep the GIL while they block on the socket, so an
    emulator thread in this interpreter could never answer them.
    """

    def __init__(self, **kwargs: object) -> None:
        ctx = multiprocessing.get_context("fork")
        self.conn, child = ctx.Pipe()
        self.process = ctx.Process(target=_child, args=(child, kwargs), daemon=True)
        self.process.start()
        if not self.conn.poll(5):
            self.stop()
            raise RuntimeError("the emulator process did not start")
        status = self.conn.recv()
        if status != "ready":
            self.process.join(timeout=5)
            pytest.skip(f"port 30004 is in use ({status}); ur_rtde only dials 30004: stop the other server")

    def _ask(self, *command: object) -> Any:
        self.conn.send(command)
        if not self.conn.poll(5):
            raise RuntimeError(f"the emulator process did not answer {command[0]}")
        return self.conn.recv()

    def set(self, name: str, value: object) -> None:
        self._ask("set", name, value)

    def inputs(self) -> dict[str, Any]:
        result: dict[str, Any] = self._ask("inputs")
        return result

    def stop(self) -> None:
        if self.process.is_alive():
            with contextlib.suppress(Exception):
                self._ask("stop")
        self.process.join(timeout=5)
        if self.process.is_alive():
            self.process.kill()
            self.process.join()


def _child(conn: Connection, kwargs: dict[str, Any]) -> None:
    asyncio.run(_serve(conn, kwargs))


async def _serve(conn: Connection, kwargs: dict[str, Any]) -> None:
    server = RTDEServer(ControllerState(), port=30004, **kwargs)
    try:
        await server.start()
    except OSError as exc:
        conn.send(str(exc))
        return
    conn.send("ready")
    done = asyncio.Event()
    loop = asyncio.get_running_loop()

    def on_command() -> None:
        command = conn.recv()
        if command[0] == "set":
            server.state.set(command[1], command[2])
            conn.send(None)
        elif command[0] == "inputs":
            conn.send(dict(server.state.inputs))
        else:
            done.set()

    loop.add_reader(conn.fileno(), on_command)
    await done.wait()
    loop.remove_reader(conn.fileno())
    await server.close()
    conn.send(None)


@pytest.fixture
def emulator() -> Iterator[ProcessEmulator]:
    emu = ProcessEmulator()
    try:
        yield emu
    finally:
        emu.stop()


def test_receive_interface_reads_the_state(emulator: ProcessEmulator) -> None:
    emulator.set("actual_q", Q)
    emulator.set("actual_TCP_pose", POSE)
    emulator.set("output_int_register_12", 42)
    receiver = rtde_receive.RTDEReceiveInterface("127.0.0.1", 500.0)
    try:
        wait_until(lambda: receiver.getActualQ() == pytest.approx(Q), "the joints to arrive")
        assert receiver.getActualTCPPose() == pytest.approx(POSE)
        assert receiver.getRobotMode() == 7
        assert receiver.getSafetyMode() == 1
        assert receiver.getOutputIntRegister(12) == 42
        emulator.set("actual_q", [0.0] * 6)
        wait_until(lambda: receiver.getActualQ() == pytest.approx([0.0] * 6), "the new joints")
        t0 = receiver.getTimestamp()
        wait_until(lambda: receiver.getTimestamp() > t0, "a newer package")
    finally:
        receiver.disconnect()


def test_io_interface_writes_input_registers(emulator: ProcessEmulator) -> None:
    # The brief's registers 24/25 are out of ur_rtde's range; its upper range is 42-46.
    io = rtde_io.RTDEIOInterface("127.0.0.1", False, True)
    try:
        with pytest.raises(ValueError, match=r"supported range .* is \[42-46\]"):
            io.setInputDoubleRegister(24, 1.5)
        assert io.setInputDoubleRegister(42, 1.5)
        assert io.setInputIntRegister(43, 7)
        wait_until(lambda: emulator.inputs().get("input_double_register_42") == 1.5, "register 42")
        wait_until(lambda: emulator.inputs().get("input_int_register_43") == 7, "register 43")
        assert emulator.inputs()["input_int_register_47"] in (49, 50)  # ur_rtde's command tag rides along
    finally:
        io.disconnect()


def test_receive_and_io_at_once_lower_range(emulator: ProcessEmulator) -> None:
    receiver = rtde_receive.RTDEReceiveInterface("127.0.0.1", 500.0)
    io = rtde_io.RTDEIOInterface("127.0.0.1")
    try:
        assert io.setInputDoubleRegister(18, -2.25)
        assert io.setInputIntRegister(19, 11)
        wait_until(lambda: emulator.inputs().get("input_double_register_18") == -2.25, "register 18")
        wait_until(lambda: emulator.inputs().get("input_int_register_19") == 11, "register 19")
        wait_until(lambda: receiver.getTimestamp() > 0, "a data package")
    finally:
        io.disconnect()
        receiver.disconnect()


def test_fieldbus_owned_registers_make_ur_rtde_refuse() -> None:
    emu = ProcessEmulator(fieldbus_registers=range(24))
    try:
        with pytest.raises(RuntimeError, match="already in use"):
            rtde_io.RTDEIOInterface("127.0.0.1")
    finally:
        emu.stop()
