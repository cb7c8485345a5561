"""A headset-side client of the protocol, used by replay, the demo and the tests.

It speaks exactly what docs/protocol.md documents, over the ``websockets`` client, and collects what
the server sends back.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import ssl as ssl_module
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, Literal

from pydantic import BaseModel
from websockets.asyncio.client import ClientConnection, connect
from websockets.exceptions import ConnectionClosed, InvalidHandshake, InvalidURI

from ahead import __version__
from ahead.errors import AheadError
from ahead.protocol.messages import PROTOCOL_VERSION, Hello


class ClientError(AheadError):
    """The server refused the session (its error message is included)."""


@dataclass
class Received:
    """Everything the server sent, by type, in order of arrival."""

    welcome: dict[str, Any] | None = None
    scene: dict[str, Any] | None = None
    intents: list[dict[str, Any]] = field(default_factory=list)
    cues: list[dict[str, Any]] = field(default_factory=list)
    controller: list[dict[str, Any]] = field(default_factory=list)  # controller transitions
    robot: list[dict[str, Any]] = field(default_factory=list)  # robot states
    load: list[dict[str, Any]] = field(default_factory=list)  # overloaded / recovered (protocol 1.7)
    errors: list[dict[str, Any]] = field(default_factory=list)
    other: list[dict[str, Any]] = field(default_factory=list)


class HeadsetClient:
    def __init__(
        self,
        url: str,
        *,
        client: str = f"ahead-client {__version__}",
        tracking_hz: float = 60.0,
        role: Literal["controller", "observer"] = "controller",
        handedness: Literal["right", "left"] = "right",
        auth_token: str | None = None,
        ssl: ssl_module.SSLContext | None = None,
        operator: str | None = None,
        realtime: bool = False,
        on_message: Callable[[dict[str, Any]], None] | None = None,
    ) -> None:
        """``realtime``: say so in the hello (``hello.realtime``) only when True: then the service treats
        this client as a live headset, shedding frames that back up and holding the arm on late ones.
        This client replays, simulates and tests, so by default every frame it sends is answered.
        ``on_message``: called with each server message (decoded JSON) as it arrives, after it is kept
        in ``received``: to act on an intent at once, or to time it."""
        self.url = url
        self.hello = Hello(
            protocol=PROTOCOL_VERSION,
            client=client,
            tracking_hz=tracking_hz,
            role=role,
            handedness=handedness,
            auth_token=auth_token,
            operator=operator,
            realtime=None if realtime else False,
        )
        self._ssl = ssl
        self._on_message = on_message
        self.ws: ClientConnection | None = None
        self.received = Received()
        self._reader: asyncio.Task[None] | None = None
        self._arrived = asyncio.Event()  # set whenever a message arrives (or the connection ends)
        self.closed = False

    async def __aenter__(self) -> HeadsetClient:
        await self.open()
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    async def open(self, timeout: float = 5.0) -> None:
        """Connect, say hello and wait for the welcome and the scene."""
        try:
            self.ws = await connect(self.url, ssl=self._ssl, compression=None, max_size=1 << 22)
        except (OSError, ValueError, InvalidURI, InvalidHandshake) as exc:
            raise ClientError(
                f"cannot connect to {self.url!r}: {exc}; is `ahead serve` (or `ahead collect`) running there?"
            ) from None
        await self.ws.send(self.hello.model_dump_json(exclude_none=True))
        async with asyncio.timeout(timeout):
            while self.received.welcome is None or self.received.scene is None:
                msg = json.loads(await self.ws.recv())
                self._dispatch(msg)
                if msg.get("type") == "error" and msg.get("fatal"):
                    raise ClientError(f"server refused the session: {msg['code']}: {msg['message']}")
        self._reader = asyncio.create_task(self._read())

    async def close(self) -> None:
        if self.ws is not None:
            await self.ws.close()
        if self._reader is not None:
            self._reader.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._reader

    async def send(self, message: BaseModel | str) -> None:
        if self.ws is None:
            raise RuntimeError("open() the client first")
        await self.ws.send(
            message if isinstance(message, str) else message.model_dump_json(exclude_none=True)
        )

    async def send_all(self, messages: Iterable[BaseModel | str]) -> None:
        for m in messages:
            await self.send(m)

    async def stream(
        self, messages: Iterable[tuple[float, BaseModel | str]], speed: float = 1.0, on_sent: Any = None
    ) -> int:
        """Send ``(headset time, message)`` pairs spaced as their times, divided by ``speed``.

        ``speed=0`` sends as fast as the server accepts: just under the rate limit from its welcome.
        """
        if speed < 0:
            raise ValueError("speed must be >= 0 (0 = as fast as the server accepts)")
        assert self.received.welcome is not None, "open() the client first"
        min_gap = 1.0 / (0.9 * float(self.received.welcome["max_rate_hz"]))
        start = time.perf_counter()
        t_first: float | None = None
        last = -min_gap
        sent = 0
        for t, message in messages:
            t_first = t if t_first is None else t_first
            due = start + (t - t_first) / speed if speed > 0 else 0.0
            due = max(due, last + min_gap)
            delay = due - time.perf_counter()
            if delay > 0:
                await asyncio.sleep(delay)
            last = time.perf_counter()
            await self.send(message)
            sent += 1
            if on_sent is not None:
                on_sent()
        return sent

    async def wait_for_intents(self, count: int, timeout: float = 10.0) -> None:
        """Wait until ``count`` intents in total have arrived."""
        await self.wait_until(lambda r: len(r.intents) >= count, timeout)

    async def wait_until(self, predicate: Callable[[Received], bool], timeout: float = 10.0) -> None:
        """Wait until ``predicate(self.received)`` holds; ``ClientError`` if the server hangs up first."""
        async with asyncio.timeout(timeout):
            while not predicate(self.received):
                if self.closed:
                    raise ClientError("the server closed the connection")
                self._arrived.clear()
                await self._arrived.wait()

    async def _read(self) -> None:
        assert self.ws is not None
        with contextlib.suppress(ConnectionClosed):
            async for data in self.ws:
                self._dispatch(json.loads(data))
        self.closed = True
        self._arrived.set()

    def _dispatch(self, msg: dict[str, Any]) -> None:
        kind = msg.get("type")
        if kind == "welcome":
            self.received.welcome = msg
        elif kind == "scene":
            self.received.scene = msg
        elif kind == "intent":
            self.received.intents.append(msg)
        elif kind == "cue":
            self.received.cues.append(msg)
        elif kind == "controller":
            self.received.controller.append(msg)
        elif kind == "robot":
            self.received.robot.append(msg)
        elif kind == "load":
            self.received.load.append(msg)
        elif kind == "error":
            self.received.errors.append(msg)
        else:
            self.received.other.append(msg)
        if self._on_message is not None:
            self._on_message(msg)
        self._arrived.set()
