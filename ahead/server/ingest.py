"""WebSocket ingest: the thin glue between a socket and ``ConnectionRules`` and the pipeline.

Every decision about a message is made by the I/O-free ``ConnectionRules``; this module only reads,
answers, forwards and records. A bad message is answered with an ``error`` and dropped; the
connection, the pipeline and the robot carry on.
"""

from __future__ import annotations

import asyncio
import logging
import time

from pydantic import BaseModel
from websockets.asyncio.server import Server, ServerConnection
from websockets.asyncio.server import serve as ws_serve
from websockets.exceptions import ConnectionClosed

from ahead.errors import SessionError
from ahead.pipeline.items import EventIn, FrameIn, SelectIn
from ahead.protocol.codec import encode, error_message
from ahead.protocol.convert import frame_to_sample
from ahead.protocol.messages import Error, Event, Frame, Hello, Select
from ahead.protocol.session import Accepted, ConnectionRules
from ahead.server.service import Service, Session
from ahead.server.tls import server_context

log = logging.getLogger(__name__)

# The transport refuses frames beyond this outright (close 1009); below it, oversize messages
# get a polite error from ConnectionRules and the connection stays open.
HARD_LIMIT_FACTOR = 4


async def serve(service: Service) -> Server:
    cfg = service.config.server
    ssl = server_context(cfg.tls_cert, cfg.tls_key) if cfg.tls_cert and cfg.tls_key else None

    async def handler(ws: ServerConnection) -> None:
        await _Connection(service, ws).run()

    return await ws_serve(
        handler,
        cfg.host,
        cfg.port,
        ssl=ssl,
        max_size=max(cfg.max_message_bytes * HARD_LIMIT_FACTOR, 1 << 20),
        compression=None,  # per-message deflate costs latency on every 2 KB frame
    )


class _Connection:
    def __init__(self, service: Service, ws: ServerConnection) -> None:
        self.service = service
        self.ws = ws
        cfg = service.config.server
        self.rules = ConnectionRules(
            auth_token=cfg.auth_token,
            max_message_bytes=cfg.max_message_bytes,
            max_rate_hz=cfg.max_rate_hz,
            object_ids=lambda: service.scene.object_ids,
            slot_ids=lambda: service.scene.slot_ids,
            now=time.monotonic(),
            collect=service.collect is not None,
        )
        self.session: Session | None = None
        self.observer = False

    async def run(self) -> None:
        try:
            await self._loop()
        except ConnectionClosed:
            pass
        finally:
            if self.session is not None:
                await self.service.close_session(self.session)
            self.service.observers.discard(self.ws)

    async def _loop(self) -> None:
        limit = self.service.config.server.hello_timeout_s
        try:
            async with asyncio.timeout(limit):
                first = await self.ws.recv()
        except TimeoutError:
            await self._fatal(
                Error(
                    code="hello_timeout",
                    message=f"no hello within {limit:g} s; send hello first",
                    field="type",
                    fatal=True,
                )
            )
            return
        if not await self._handle(first):
            return
        async for data in self.ws:
            if not await self._handle(data):
                return

    async def _handle(self, data: str | bytes) -> bool:
        """Handle one message; False when the connection must close."""
        received_ns = time.perf_counter_ns()
        result = self.rules.receive(data, time.monotonic())
        if not isinstance(result, Accepted):
            self._record("/error", result.error)
            if result.fatal:
                await self._fatal(result.error)
                return False
            await self._send_error(result.error)
            return True
        msg = result.message
        if isinstance(msg, Frame):
            self.service.counters["frames"] += 1
            self._record("/frame", msg, publish_time_ns=int(msg.t * 1e9))
            await self.service.pipeline.submit(FrameIn(msg, frame_to_sample(msg), received_ns))
        elif isinstance(msg, Event):
            self._record("/event", msg, publish_time_ns=int(msg.t * 1e9))
            await self.service.pipeline.submit(EventIn(msg, received_ns))
        elif isinstance(msg, Select):
            self._record("/select", msg, publish_time_ns=int(msg.t * 1e9))
            await self.service.pipeline.submit(SelectIn(msg, received_ns))
        elif isinstance(msg, Hello):
            return await self._hello(msg)
        return True

    async def _hello(self, hello: Hello) -> bool:
        service = self.service
        if hello.role == "controller" and service.controller is not None:
            other = service.controller.hello.client
            return not await self._refuse(
                "controller_busy",
                f'another client ({other!r}) controls this robot; connect with role "observer" '
                "or close that client first",
                "role",
            )
        if hello.role == "observer" and len(service.observers) >= service.config.server.max_observers:
            return not await self._refuse(
                "observers_full",
                f"{service.config.server.max_observers} observers are already connected",
                "role",
            )
        if hello.role == "controller":
            self.session = await service.open_session(hello, self.ws)
            session_id = self.session.id
        else:
            self.observer = True
            service.observers.add(self.ws)
            session_id = service.controller.id if service.controller else ""
        welcome = service.welcome(session_id, hello.role)
        await self.ws.send(encode(welcome))
        await self.ws.send(encode(service.scene_msg))
        self._record("/welcome", welcome)
        self._record("/scene", service.scene_msg)
        return True

    def _record(self, topic: str, message: BaseModel, publish_time_ns: int | None = None) -> None:
        if self.session is not None:
            self.session.record(topic, message, publish_time_ns)

    async def _refuse(self, code: str, message: str, field: str) -> bool:
        self.rules.close()
        await self._fatal(error_message(SessionError(code, message, field), fatal=True))
        return True

    async def _send_error(self, error: Error) -> None:
        self.service.counters["errors_sent"] += 1
        await self.ws.send(encode(error))

    async def _fatal(self, error: Error) -> None:
        await self._send_error(error)
        await self.ws.close(code=1008, reason=error.code)
