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
from collections import Counter
from collections.abc import Callable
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
from ahead.server import sending
from ahead.server.backlog import Backlog, Readahead, Ready, ShedRecord, sheds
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

# Frames in one message at most, as websockets' own recv() allows (the bytes are capped by max_size).
MAX_FRAGMENTS = 4096


async def serve(service: Host, site: StaticSite | None = None) -> Server:
    """Listen: WebSocket upgrades go to a ``_Connection``, other requests get the browser client's files
    (*site*, default the package's ``ahead/web/dist``)."""
    cfg = service.settings
    ssl = server_context(cfg.tls_cert, cfg.tls_key) if cfg.tls_cert and cfg.tls_key else None
    site = site or StaticSite()
    pending = _Pending(cfg.max_pending, cfg.max_pending_per_address, lambda: service.count("evicted_pending"))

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
        pending.admit(ws)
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
        write_limit=sending.write_limit(cfg.max_send_buffer_bytes),  # sends never wait (ahead.server.sending)
        logger=_Redacting(logging.getLogger("websockets.server"), cfg.auth_token),
    )


def _address(ws: ServerConnection) -> str:
    try:
        return str(ws.remote_address[0])
    except (AttributeError, IndexError, TypeError):  # not a socket with an address (a test double)
        return "?"


class _Pending:
    """Connections that have not had a hello accepted yet, capped in all and per remote address.

    A connection is counted from its upgrade request until its hello is accepted or it closes. A new
    upgrade is never refused: over ``max_per_address`` it evicts the oldest pending connection from its
    own address; over ``max_total``, the oldest of the address that has the most pending. The evicted
    connection is closed with 1013 (try again later). Silent connections thus never lock the headset
    out: its connection gets in at once, and to evict it before its hello an address must open
    ``max_per_address`` newer ones within that round trip (milliseconds on a LAN), every time.
    """

    def __init__(
        self, max_total: int, max_per_address: int, evicted: Callable[[], None] = lambda: None
    ) -> None:
        self.max_total = max_total
        self.max_per_address = max_per_address
        self._evicted = evicted  # counts an eviction
        self._waiting: dict[ServerConnection, str] = {}  # in order of admission: the oldest first
        self._closing: set[asyncio.Task[None]] = set()

    def admit(self, ws: ServerConnection) -> None:
        """Count *ws* as pending, evicting the connection it displaces over a cap."""
        # An upgrade that failed after this check never reaches the handler: forget closed ones here.
        for other in [w for w in self._waiting if w.state is WsState.CLOSED]:
            del self._waiting[other]
        address = _address(ws)
        mine = [w for w, a in self._waiting.items() if a == address]
        if len(mine) >= self.max_per_address:
            self._evict(mine[0], "server.max_pending_per_address")
        elif len(self._waiting) >= self.max_total:
            counts = Counter(self._waiting.values())
            most = max(counts.values())
            self._evict(next(w for w, a in self._waiting.items() if counts[a] == most), "server.max_pending")
        self._waiting[ws] = address

    def release(self, ws: ServerConnection) -> None:
        self._waiting.pop(ws, None)

    def _evict(self, ws: ServerConnection, cap: str) -> None:
        address = self._waiting.pop(ws)
        self._evicted()
        log.info(
            "evicted a WebSocket from %s that had not sent hello: a newer one came in over %s", address, cap
        )
        reason = f"no hello yet and newer connections came in ({cap}); send hello at once"
        task = asyncio.ensure_future(_close_now(ws, 1013, reason))  # 1013: try again later
        self._closing.add(task)
        task.add_done_callback(self._closing.discard)


def _joined(parts: list[str | bytes]) -> str | bytes:
    """A fragmented message's frames, as one (a text message's are all str, a binary one's bytes)."""
    if isinstance(parts[0], str):
        return "".join(p for p in parts if isinstance(p, str))
    return b"".join(p for p in parts if isinstance(p, bytes))


async def _close_now(ws: ServerConnection, code: int, reason: str) -> None:
    """Close *ws*: the close frame, then the transport is cut if the peer has not answered within 0.5 s
    (a peer that reads nothing must not keep it open for websockets' 10 s close timeout)."""
    if ws.state is not WsState.OPEN:  # still in its opening handshake, or closing already
        if ws.transport is not None:
            ws.transport.abort()
        return
    try:
        async with asyncio.timeout(0.5):
            await ws.close(code=code, reason=reason)
    except TimeoutError:
        ws.transport.abort()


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
            rate_burst_s=cfg.rate_burst_s,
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
        self._began: float | None = None  # when the message being received began (monotonic), if one is
        # The controller's frames that back up: only the newest is handled (ahead.server.backlog).
        self._backlog: Backlog[tuple[Frame, int]] = Backlog(enabled=False)
        self._readahead: Readahead | None = None

    async def run(self) -> None:
        watcher = asyncio.create_task(self._watch_unfinished(), name="unfinished-messages")
        try:
            await self._loop()
        except ConnectionClosed:
            pass
        except StageFailed as exc:  # a bug, logged and counted by the pipeline: end this session
            await self._failed(exc)
        finally:
            watcher.cancel()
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
        while (data := await self._receive()) is not None:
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
                    data = await self._receive()
                    if data is None:
                        return False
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

    async def _receive(self) -> str | bytes | None:
        """The next whole message; None when it had too many frames (the connection is being closed).

        Waits for a message's first frame as long as it takes (an observer may say nothing for hours),
        then marks the message as begun (``_began``) until its last frame: ``_watch_unfinished`` closes
        the connection when one stays unfinished. websockets' ``recv()`` waits for a fragmented message's
        end without a bound and does not tell that one has begun; its ``recv_streaming()`` (public, in
        websockets.asyncio) yields each frame as it arrives. For a message in one frame, the usual case,
        the iterator then ends at once: no wait, no timer (an ``asyncio.timeout`` per message cost ~16 us).
        """
        stream = self.ws.recv_streaming()
        parts = [await anext(stream)]
        self._began = time.monotonic()
        async for part in stream:
            parts.append(part)
            if len(parts) > MAX_FRAGMENTS:
                await self._close_unfinished(1009, f"more than {MAX_FRAGMENTS} frames in one message")
                return None
        self._began = None
        return parts[0] if len(parts) == 1 else _joined(parts)

    async def _watch_unfinished(self) -> None:
        """Close the connection once a message has been unfinished for ``server.fragment_timeout_s``
        (checked four times per timeout: closed within 1.25 timeouts). Silence between messages is
        never timed. Cancelling ``recv_streaming()`` mid-message leaves the connection unusable, as its
        documentation says; it is closed here instead, and the reader gets ``ConnectionClosed``."""
        limit = self.service.settings.fragment_timeout_s
        while True:
            await asyncio.sleep(limit / 4)
            began = self._began
            if began is not None and time.monotonic() - began >= limit:
                reason = f"message unfinished {limit:g} s after its first frame (server.fragment_timeout_s)"
                await self._close_unfinished(1008, reason)
                return

    async def _close_unfinished(self, code: int, reason: str) -> None:
        self.service.count("unfinished_messages")
        log.info("closed a WebSocket from %s: %s", _address(self.ws), reason)
        await _close_now(self.ws, code, reason)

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
            elif self._backlog.held is not None and not await self._more():
                await self._hand_on(self._backlog.flush())  # a frame held for what turned out refused
            return True
        return await self._accepted(result, received_ns)

    async def _more(self) -> bool:
        """Another message has already arrived (websockets' queue or the kernel's)."""
        return self._readahead is not None and await self._readahead.more()

    async def _frame(self, frame: Frame, received_ns: int) -> None:
        """An accepted frame: handled now, or held while more is queued (shedding the one it supersedes).
        Every frame is recorded as received; a run's shed frames are named after its newest (``/shed``)."""
        more = self._backlog.enabled and await self._more()
        ready = self._backlog.frame((frame, received_ns), more)
        self._record("/frame", frame, publish_time_ns=int(frame.t * 1e9))
        await self._hand_on(ready)

    async def _hand_on(self, ready: Ready[tuple[Frame, int]] | None) -> None:
        if ready is None:
            return
        frame, received_ns = ready.frame
        if ready.first_shed is not None and ready.last_shed is not None:
            self.service.count("frames_shed", ready.shed)
            shed = ShedRecord(
                count=ready.shed,
                first_t=ready.first_shed[0].t,
                last_t=ready.last_shed[0].t,
                newer_t=frame.t,
                total=self._backlog.shed_total,
            )
            self._record("/shed", shed, publish_time_ns=int(frame.t * 1e9))
        await self.service.frame(FrameIn(frame, frame_to_sample(frame), received_ns, ready.shed))

    async def _strike(self) -> None:
        """Slow down a connection that keeps sending what is refused (not the controller's: its frames
        are never delayed)."""
        self._strikes += 1
        self.service.count("strikes")
        delay = min(STRIKE_DELAY_S * 2 ** min(self._strikes - 1, 16), MAX_STRIKE_DELAY_S)
        try:
            async with asyncio.timeout(delay):
                await self.ws.wait_closed()
        except TimeoutError:
            return
        # It went away meanwhile: the backlog it left (up to a socket's worth) is not read, at a second
        # a message, for nobody.
        raise self.ws.protocol.close_exc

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
            await self._frame(msg, received_ns)
        elif isinstance(msg, Event):
            await self._hand_on(self._backlog.flush())  # the newest frame before it goes first
            self._record("/event", msg, publish_time_ns=int(msg.t * 1e9))
            await self.service.event(EventIn(msg, received_ns))
        elif isinstance(msg, Select):
            await self._hand_on(self._backlog.flush())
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
            if sheds(service.settings, hello):
                self._backlog = Backlog(enabled=True)
                self._readahead = Readahead(self.ws)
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
        """Bounded like every send (``ahead.server.sending``): a client that does not read its errors
        never holds up the reading of its messages, nor the controller's frames."""
        self.service.count("errors_sent")
        if not await sending.send(self.ws, encode(error), self.service.settings.max_send_buffer_bytes):
            self.service.count("sends_dropped" if self.session is not None else "observer_sends_dropped")

    async def _fatal(self, error: Error, close_code: int = 1008) -> None:
        await self._send_error(error)
        await self.ws.close(code=close_code, reason=error.code)
