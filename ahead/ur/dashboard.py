"""Client for the UR dashboard server (TCP 29999): power, brakes, program start/stop and status queries.

The protocol is one ASCII command per line, one reply line per command, after a welcome line
(``Connected: Universal Robots Dashboard Server``). Replies are plain text meant for people, so
:func:`parse_reply` is the one place that knows their shape; it is pure and tested without a socket.
On e-series controllers every command that changes the robot needs the pendant in Remote Control,
and the server decides that when the connection opens: switching to Remote means reconnecting.
"""

from __future__ import annotations

import asyncio
import re
from types import TracebackType

from ahead.errors import RobotError
from ahead.ur.stream import close_stream, open_stream

DASHBOARD_PORT = 29999
WELCOME = "Connected: Universal Robots Dashboard Server"

#: The controller's words when the pendant is in Local control (PolyScope 5).
NOT_REMOTE = (
    "Command is not allowed due to safety reasons, please switch robot to Remote Control mode and "
    "reconnect to port 29999."
)

_VERSION = re.compile(r"\d+\.\d+\.\d+(?:\.\d+)?")

#: Commands that succeed with exactly one fixed reply.
_ACK: dict[str, str] = {
    "play": "Starting program",
    "stop": "Stopped",
    "pause": "Pausing program",
    "power on": "Powering on",
    "power off": "Powering off",
    "brake release": "Brake releasing",
    "unlock protective stop": "Protective stop releasing",
    "close safety popup": "closing safety popup",
    "close popup": "closing popup",
    "restart safety": "Restarting safety",
}

#: Status commands whose reply is ``<Prefix>: <VALUE>``.
_PREFIXED: dict[str, str] = {
    "robotmode": "Robotmode:",
    "safetymode": "Safetymode:",
    "safetystatus": "Safetystatus:",
}

DashboardReply = str | bool


class DashboardError(RobotError):
    """The dashboard server refused a command, gave an unexpected reply or could not be reached.

    ``command`` is what was sent and ``reply`` the controller's words (``""`` when there were none).
    """

    def __init__(self, message: str, *, command: str = "", reply: str = "") -> None:
        super().__init__(message)
        self.command = command
        self.reply = reply


def _refused(command: str, reply: str, hint: str) -> DashboardError:
    return DashboardError(f"dashboard refused {command!r}: {reply!r}; {hint}", command=command, reply=reply)


def parse_reply(command: str, line: str) -> DashboardReply:
    """Turn one reply line into a value, or raise :class:`DashboardError` quoting the controller.

    Status queries give their value (``"RUNNING"``, ``True``, ``"5.15.0.0"``); action commands give
    the reply text back once it is the documented success reply.
    """
    cmd = command.strip()
    key = cmd.lower()
    reply = line.strip()
    if reply.lower().startswith("could not understand"):
        raise _refused(cmd, reply, "this PolyScope version does not know the command; check the spelling")
    if "not allowed due to safety reasons" in reply:
        raise _refused(cmd, reply, "switch the teach pendant to Remote Control, then reconnect the dashboard")
    if key in _ACK:
        if reply == _ACK[key]:
            return reply
        if key == "unlock protective stop":
            hint = "wait 5 s after the stop, inspect its cause, then ask again"
        elif key == "play":
            hint = "load a program, power on and release the brakes first, and clear any safety stop"
        else:
            hint = "check the robot state on the teach pendant"
        raise _refused(cmd, reply, hint)
    if key in _PREFIXED:
        prefix = _PREFIXED[key]
        if not reply.startswith(prefix) or not reply[len(prefix) :].strip():
            raise _refused(cmd, reply, f"expected '{prefix} <MODE>'; check the controller is PolyScope 5")
        return reply[len(prefix) :].strip()
    if key in ("is in remote control", "running", "isprogramsaved"):
        word = reply.split(":")[-1].strip().split(" ")[0].lower()
        if word in ("true", "false"):
            return word == "true"
        raise _refused(cmd, reply, "expected true or false; PolyScope 5.6 or newer is needed")
    if key in ("polyscopeversion", "version"):
        match = _VERSION.search(reply)
        if match is None:
            raise _refused(cmd, reply, "expected a version such as 'URSoftware 5.15.0.0'")
        return match.group(0)
    if key == "get serial number":
        if not reply.isdigit():
            raise _refused(cmd, reply, "expected digits; PolyScope 5.6 or newer is needed")
        return reply
    if key == "get robot model":
        if not reply.startswith("UR"):
            raise _refused(cmd, reply, "expected a model such as 'UR10'")
        return reply
    if key == "programstate":
        state = reply.split(" ", 1)[0]
        if state not in ("STOPPED", "PLAYING", "PAUSED"):
            raise _refused(cmd, reply, "expected STOPPED, PLAYING or PAUSED")
        return state
    if key.startswith("load "):
        if not reply.startswith("Loading program:"):
            raise _refused(cmd, reply, "check the program path on the controller (get loaded program)")
        return reply
    if key == "get loaded program":
        if reply.startswith("Loaded program:"):
            return reply.split(":", 1)[1].strip()
        if reply.startswith("No program loaded"):
            return ""
        raise _refused(cmd, reply, "expected 'Loaded program: <path>'")
    return reply


class DashboardClient:
    """An asyncio dashboard connection; every request has a timeout and one request runs at a time."""

    def __init__(self, host: str = "127.0.0.1", port: int = DASHBOARD_PORT, *, timeout: float = 2.0) -> None:
        if timeout <= 0:
            raise ValueError(f"timeout must be > 0 s, got {timeout}")
        self.host = host
        self.port = port
        self.timeout = timeout
        self._reader: asyncio.StreamReader | None = None
        self._writer: asyncio.StreamWriter | None = None
        self._lock = asyncio.Lock()

    @property
    def connected(self) -> bool:
        return self._writer is not None

    async def connect(self) -> None:
        """Open the connection and check the welcome line, so a wrong port fails here and not later."""
        where = f"{self.host}:{self.port}"
        self._reader, self._writer = await open_stream(
            self.host,
            self.port,
            self.timeout,
            lambda why: DashboardError(
                f"cannot reach the dashboard server at {where} ({why}); check the robot is "
                "on, the address is right and nothing blocks TCP 29999"
            ),
        )
        welcome = await self._readline("<connect>")
        if not welcome.startswith("Connected: Universal Robots Dashboard Server"):
            await self.close()
            raise DashboardError(
                f"{where} did not greet like a UR dashboard server ({welcome!r}); check the port",
                reply=welcome,
            )

    async def close(self) -> None:
        writer, self._reader, self._writer = self._writer, None, None
        await close_stream(writer, self.timeout)

    async def __aenter__(self) -> DashboardClient:
        await self.connect()
        return self

    async def __aexit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        await self.close()

    async def _readline(self, command: str) -> str:
        if self._reader is None:
            raise DashboardError("dashboard is not connected; call connect() first", command=command)
        try:
            raw = await asyncio.wait_for(self._reader.readline(), self.timeout)
        except TimeoutError as exc:
            await self.close()
            raise DashboardError(
                f"no dashboard reply to {command!r} within {self.timeout} s; the connection was closed, "
                "check the controller and reconnect",
                command=command,
            ) from exc
        except OSError as exc:
            await self.close()
            raise DashboardError(f"dashboard connection lost ({exc}); reconnect", command=command) from exc
        if not raw.endswith(b"\n"):
            await self.close()
            raise DashboardError(
                f"the dashboard server closed the connection during {command!r}; reconnect", command=command
            )
        return raw.decode("utf-8", "replace").strip()

    async def request(self, command: str) -> str:
        """Send one command and return the raw reply line (no interpretation)."""
        if "\n" in command or "\r" in command:
            raise ValueError(f"command must be a single line, got {command!r}")
        async with self._lock:
            if self._writer is None:
                raise DashboardError("dashboard is not connected; call connect() first", command=command)
            try:
                self._writer.write(command.encode("ascii") + b"\n")
                await asyncio.wait_for(self._writer.drain(), self.timeout)
            except (OSError, TimeoutError) as exc:
                await self.close()
                raise DashboardError(f"cannot send {command!r} ({exc}); reconnect", command=command) from exc
            return await self._readline(command)

    async def query(self, command: str) -> DashboardReply:
        """Send a command and return its value through :func:`parse_reply`."""
        return parse_reply(command, await self.request(command))

    async def _str(self, command: str) -> str:
        value = await self.query(command)
        assert isinstance(value, str)
        return value

    async def _bool(self, command: str) -> bool:
        value = await self.query(command)
        assert isinstance(value, bool)
        return value

    async def polyscope_version(self) -> str:
        """The software version, e.g. ``"5.15.0.0"``: several commands need 5.6 or newer."""
        return await self._str("PolyscopeVersion")

    async def robot_mode(self) -> str:
        """``"POWER_OFF"``, ``"IDLE"``, ``"RUNNING"``, ... (the dashboard's names, not RTDE's integers)."""
        return await self._str("robotmode")

    async def safety_mode(self) -> str:
        """``"NORMAL"``, ``"PROTECTIVE_STOP"``, ``"ROBOT_EMERGENCY_STOP"``, ..."""
        return await self._str("safetymode")

    async def safety_status(self) -> str:
        """Like :meth:`safety_mode`, but names which safeguard stopped the robot (PolyScope 5.4+)."""
        return await self._str("safetystatus")

    async def is_in_remote_control(self) -> bool:
        """Whether the pendant is in Remote Control: without it every action command is refused."""
        return await self._bool("is in remote control")

    async def program_running(self) -> bool:
        return await self._bool("running")

    async def program_state(self) -> str:
        """``"STOPPED"``, ``"PLAYING"`` or ``"PAUSED"``."""
        return await self._str("programState")

    async def serial_number(self) -> str:
        return await self._str("get serial number")

    async def robot_model(self) -> str:
        """``"UR10"`` for a UR10e: the dashboard drops the ``e``."""
        return await self._str("get robot model")

    async def load_program(self, path: str) -> None:
        await self._str(f"load {path}")

    async def play(self) -> None:
        await self._str("play")

    async def stop(self) -> None:
        await self._str("stop")

    async def pause(self) -> None:
        await self._str("pause")

    async def power_on(self) -> None:
        """Power the arm (robot mode goes POWER_OFF -> IDLE); the brakes stay on."""
        await self._str("power on")

    async def power_off(self) -> None:
        await self._str("power off")

    async def brake_release(self) -> None:
        """Release the brakes (IDLE -> RUNNING): the arm may move slightly as they let go."""
        await self._str("brake release")

    async def close_safety_popup(self) -> None:
        await self._str("close safety popup")

    async def unlock_protective_stop(self) -> None:
        """Clear a protective stop. Only ever call this on an explicit operator command.

        A protective stop means something hit the arm or a limit was crossed; AHEAD never clears one by
        itself. The controller refuses within 5 s of the stop.
        """
        await self._str("unlock protective stop")
