"""WebSocket ingest: the thin glue between a socket, ``ConnectionRules`` and the host (the service).

Every decision about a message, admission included, is made by the I/O-free ``ConnectionRules``; this
module only reads, answers, forwards and records. A bad message is answered with an ``error`` and
dropped; the connection, the pipeline and the robot carry on. A pipeline stage that fails (a bug) ends
the session: the client gets a fatal ``internal_error`` and the connection closes (the arm holds).
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import re
import time
from collections.abc import Callable
from http import HTTPStatus
from typing import Any

from pydantic import BaseModel
from websockets.asyncio.server import Server, ServerConnection
from websockets.asyncio.server import serve as ws_serve
from websockets.exceptions import ConnectionClosed
from websockets.http11 import Request, Response
from websockets.protocol import State as WsState

from ahead.pipeline import StageFailed
from ahead.pipeline.items import EventIn, FrameIn, SelectIn
from ahead.protocol.codec import encode
from ahead.protocol.convert import frame_to_sample
from ahead.protocol.messages import Error, Event, Frame, Hello, Select
from ahead.protocol.session import Accepted, ConnectionRules, Rejected, State
from ahead.server.host import Host, Session
from ahead.server.tls import server_context
from ahead.server.web import StaticSite, forbidden_origin, origin_allowed

log = logging.getLogger(__name__)

# The transport refuses frames beyond this outright (close 1009); below it, oversize messages
# get a polite error from ConnectionRules and the connection stays open.
HARD_LIMIT_FACTOR = 4

_TOKEN_FIELD = re.compile(r'("auth_token"\s*:\s*")[^"]*')

# A connection that is not the controller (no hello yet, or an observer) waits this long after each
# refused message before the next is read, doubling up to the cap: a client that made one mistake
# hardly notices, a flood is read at about one message a second. While it waits, websockets stops
# reading its socket once 16 messages are queued, so the flood backs up in the kernel and the sender,
# and the event loop serves the controller's frames (bench/flood.py).
STRIKE_DELAY_S = 0.05
MAX_STRIKE_DELAY_S = 1.0


async def serve(service: Host, site: StaticSite | None = None) -> Server:
    """Listen: WebSocket upgrades go to a ``_Connection``, other requests get the browser client's files
    (*site*, default the package's ``ahead/web/dist``)."""
    cfg = service.settings
    ssl = server_context(cfg.tls_cert, cfg.tls_key) if cfg.tls_cert and cfg.tls_key else None
    site = site or StaticSite()
    pending = _Pending(cfg.max_pending, cfg.max_pending_per_address)

    def process_request(ws: ServerConnection, request: Request) -> Response | None:
        if "websocket" not in request.headers.get("Upgrade", "").lower():
            return site.respond(request.method, request.path)
        origin = request.headers.get("Origin")
        if not origin_allowed(origin, request.headers.get("Host"), cfg.allowed_origins):
            assert origin is not None
            log.warning(
                "refused a WebSocket from a page on %r: not this service's page nor in "
                "server.allowed_origins",
                origin,
            )
            service.count("refused_origins")
            return forbidden_origin(origin)
        refusal = pending.admit(ws)
        if refusal is not None:
            service.count("refused_pending")
            log.info("refused a WebSocket from %s: %s", _address(ws), refusal)
            return ws.respond(HTTPStatus.SERVICE_UNAVAILABLE, refusal + "\n")
        return None

    async def handler(ws: ServerConnection) -> None:
        try:
            await _Connection(service, ws, admitted=lambda: pending.release(ws)).run()
        finally:
            pending.release(ws)

    return await ws_serve(
        handler,
        cfg.host,
        cfg.port,
        ssl=ssl,
        process_request=process_request,
        max_size=max(cfg.max_message_bytes * HARD_LIMIT_FACTOR, 1 << 20),
        compression=None,  # per-message deflate costs latency on every 2 KB frame
        logger=_Redacting(logging.getLogger("websockets.server"), cfg.auth_token),
    )


def _address(ws: ServerConnection) -> str:
    try:
        return str(ws.remote_address[0])
    except (AttributeError, IndexError, TypeError):  # not a socket with an address (a test double)
        return "?"


class _Pending:
    """Connections that have not had a hello accepted yet, capped in all and per remote address.

    A connection is counted from its upgrade request until its hello is accepted or it closes. Beyond
    either cap the upgrade is answered with HTTP 503 before any WebSocket state exists: cheap, and the
    headset's own connection gets in again as soon as the silent ones time out (``hello_timeout_s``).
    """

    def __init__(self, max_total: int, max_per_address: int) -> None:
        self.max_total = max_total
        self.max_per_address = max_per_address
        self._waiting: dict[ServerConnection, str] = {}

    def admit(self, ws: ServerConnection) -> str | None:
        """Count *ws* as pending and return None, or the reason it is refused."""
        # An upgrade that failed after this check never reaches the handler: forget closed ones here.
        for other in [w for w in self._waiting if w.state is WsState.CLOSED]:
            del self._waiting[other]
        address = _address(ws)
        if len(self._waiting) >= self.max_total:
            return (
                f"{len(self._waiting)} connections have not sent hello yet (server.max_pending = "
                f"{self.max_total}); try again after they time out"
            )
        if sum(a == address for a in self._waiting.values()) >= self.max_per_address:
            return (
                f"{address} has {self.max_per_address} connections that have not sent hello yet "
                "(server.max_pending_per_address); send hello on those or close them"
            )
        self._waiting[ws] = address
        return None

    def release(self, ws: ServerConnection) -> None:
        self._waiting.pop(ws, None)


class _Redacting(logging.LoggerAdapter[logging.Logger]):
    """websockets' logger with the auth token blanked out: at DEBUG it logs every frame, hello included."""

    def __init__(self, logger: logging.Logger, secret: str | None) -> None:
        super().__init__(logger, None)
        self.secret = secret

    def log(self, level: int, msg: object, *args: object, **kwargs: Any) -> None:
        if not self.isEnabledFor(level):
            return
        if self.secret:
            text = str(msg) % args if args else str(msg)
            if self.secret in text or '"auth_token"' in text:  # a frame's text may be cut mid-token
                msg, args = _TOKEN_FIELD.sub(r"\1<token>", text.replace(self.secret, "<token>")), ()
        self.logger.log(level, msg, *args, **kwargs)


class _Connection:
    def __init__(
        self, service: Host, ws: ServerConnection, admitted: Callable[[], None] = lambda: None
    ) -> None:
        self.service = service
        self.ws = ws
        self._admitted = admitted  # called once a hello is accepted: no longer a pending connection
        cfg = service.settings
        self.rules = ConnectionRules(
            auth_token=cfg.auth_token,
            max_message_bytes=cfg.max_message_bytes,
            max_rate_hz=cfg.max_rate_hz,
            object_ids=lambda: service.scene.object_ids,
            slot_ids=lambda: service.scene.slot_ids,
            now=time.monotonic(),
            collect=service.collecting,
            controller=service.controller_client,
            observers_free=service.observers_free,
            max_observers=cfg.max_observers,
            max_clock_jump_s=cfg.max_clock_jump_s,
        )
        self.session: Session | None = None
        self.observer = False
        self._strikes = 0  # refused messages from a connection that is not the controller

    async def run(self) -> None:
        try:
            await self._loop()
        except ConnectionClosed:
            pass
        except StageFailed as exc:  # a bug, logged and counted by the pipeline: end this session
            await self._failed(exc)
        finally:
            if self.session is not None:
                await self.service.close_session(self.session)
            self.service.remove_observer(self.ws)

    async def _failed(self, exc: StageFailed) -> None:
        self.service.count("failed_sessions")
        error = Error(
            code="internal_error",
            message=f"{exc}; the robot holds and this session ends (see the server log); reconnect",
            field="$",
            fatal=True,
        )
        self._record("/error", error)
        self.rules.close()
        with contextlib.suppress(ConnectionClosed):  # the client went away first: nothing to tell it
            await self._fatal(error, close_code=1011)

    async def _loop(self) -> None:
        if not await self._handshake():
            return
        self._admitted()
        async for data in self.ws:
            if not await self._handle(data):
                return

    async def _handshake(self) -> bool:
        """Read until a hello is accepted; False when the connection must close. The deadline covers
        the whole handshake: what arrives meanwhile (garbage answered with errors, a fragmented
        message that never ends) does not extend it."""
        limit = self.service.settings.hello_timeout_s
        deadline = asyncio.get_running_loop().time() + limit
        while True:
            try:
                async with asyncio.timeout_at(deadline):
                    data = await self.ws.recv()
                    received_ns = time.perf_counter_ns()
                    result = self.rules.receive(data, time.monotonic())
                    if isinstance(result, Rejected):  # answering garbage is still within the deadline
                        if not await self._refused(result):
                            return False
                        await self._strike()
                        continue
            except TimeoutError:
                await self._hello_timeout(limit)
                return False
            if self.rules.state is State.ACTIVE:  # accepted: only a hello is, before the hello
                return await self._accepted(result, received_ns)

    async def _hello_timeout(self, limit: float) -> None:
        error = Error(
            code="hello_timeout",
            message=f"no hello accepted within {limit:g} s of connecting; send hello first",
            field="type",
            fatal=True,
        )
        # A client that reads nothing (or whose flood filled our queue, so its closing reply is never read)
        # must not hold the connection open past the deadline: the close frame is sent, then it is cut.
        try:
            async with asyncio.timeout(0.5):
                await self._fatal(error)
        except TimeoutError:
            self.ws.transport.abort()

    async def _handle(self, data: str | bytes) -> bool:
        """Handle one message; False when the connection must close."""
        received_ns = time.perf_counter_ns()
        result = self.rules.receive(data, time.monotonic())
        if isinstance(result, Rejected):
            if not await self._refused(result):
                return False
            if self.session is None:  # an observer writing: slowed down like garbage before hello
                await self._strike()
            return True
        return await self._accepted(result, received_ns)

    async def _strike(self) -> None:
        """Slow down a connection that keeps sending what is refused (not the controller's: its frames
        are never delayed)."""
        self._strikes += 1
        self.service.count("strikes")
        await asyncio.sleep(min(STRIKE_DELAY_S * 2 ** min(self._strikes - 1, 16), MAX_STRIKE_DELAY_S))

    async def _refused(self, result: Rejected) -> bool:
        self._record("/error", result.error)
        if result.fatal:
            await self._fatal(result.error)
            return False
        await self._send_error(result.error)
        return True

    async def _accepted(self, result: Accepted, received_ns: int) -> bool:
        msg = result.message
        if isinstance(msg, Frame):
            self._record("/frame", msg, publish_time_ns=int(msg.t * 1e9))
            await self.service.frame(FrameIn(msg, frame_to_sample(msg), received_ns))
        elif isinstance(msg, Event):
            self._record("/event", msg, publish_time_ns=int(msg.t * 1e9))
            await self.service.event(EventIn(msg, received_ns))
        elif isinstance(msg, Select):
            self._record("/select", msg, publish_time_ns=int(msg.t * 1e9))
            await self.service.select(SelectIn(msg, received_ns))
        elif isinstance(msg, Hello):
            return await self._hello(msg)
        return True

    async def _hello(self, hello: Hello) -> bool:
        """An accepted hello (``ConnectionRules`` decided admission): open the session or join as an
        observer, then welcome the client and send it the scene."""
        service = self.service
        if hello.role == "controller":
            self.session = await service.open_session(hello, self.ws)
            session_id = self.session.id
        else:
            self.observer = True
            service.add_observer(self.ws)
            session_id = service.session_id
        welcome = service.welcome(session_id, hello.role)
        await self.ws.send(encode(welcome))
        await self.ws.send(encode(service.scene_msg))
        self._record("/welcome", welcome)
        self._record("/scene", service.scene_msg)
        return True

    def _record(self, topic: str, message: BaseModel, publish_time_ns: int | None = None) -> None:
        if self.session is not None:
            self.session.record(topic, message, publish_time_ns)

    async def _send_error(self, error: Error) -> None:
        self.service.count("errors_sent")
        await self.ws.send(encode(error))

    async def _fatal(self, error: Error, close_code: int = 1008) -> None:
        await self._send_error(error)
        await self.ws.close(code=close_code, reason=error.code)
