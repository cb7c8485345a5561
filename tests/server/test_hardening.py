"""Hardening of the connection: absurd input, slow or never-ending handshakes, pre-hello floods, binary
frames, byte counting and headset clock jumps. Real sockets on 127.0.0.1 and the `websockets` client."""

from __future__ import annotations

import asyncio
import contextlib
import json
import time
from collections.abc import AsyncIterator
from typing import Any

import pytest
from websockets.asyncio.client import connect
from websockets.exceptions import ConnectionClosed

from tests.server.test_ingest import frame_json, next_of, open_raw

pytestmark = pytest.mark.asyncio


async def closed_code(ws: Any, timeout: float = 3.0) -> int | None:
    """Read until the server closes the connection; the close code it sent."""
    with pytest.raises(ConnectionClosed) as closed:
        async with asyncio.timeout(timeout):
            while True:
                await ws.recv()
    return closed.value.rcvd.code if closed.value.rcvd else None


async def test_absurd_protocol_digits_are_an_error_naming_protocol(running_service: Any) -> None:
    async with running_service() as service:
        ws = await open_raw(service.url, protocol="1." + "9" * 4301)
        error = await next_of(ws, "error")
        assert error["field"] == "protocol" and error["code"] == "invalid_field", error
        assert "MAJOR.MINOR" in error["message"]
        # not fatal: the client may still send a good hello on the same connection
        await ws.send(json.dumps({"type": "hello", "protocol": "1.0", "client": "t", "tracking_hz": 60}))
        assert (await next_of(ws, "welcome"))["role"] == "controller"
        await ws.close()
        assert not service.pipeline.failures


async def test_garbage_before_hello_does_not_extend_the_hello_deadline(running_service: Any) -> None:
    async with running_service(server__hello_timeout_s=0.3) as service:
        ws = await connect(service.url)
        start = time.monotonic()
        await ws.send("x")
        assert (await next_of(ws, "error"))["code"] == "bad_json"
        error = await next_of(ws, "error")
        assert error["code"] == "hello_timeout" and error["fatal"] is True
        assert await closed_code(ws) == 1008
        assert time.monotonic() - start < 0.3 + 1.0


async def test_errors_meanwhile_still_count_toward_the_hello_deadline(running_service: Any) -> None:
    async with running_service(server__hello_timeout_s=0.4) as service:
        ws = await connect(service.url)
        start = time.monotonic()
        codes = []
        with pytest.raises(ConnectionClosed):
            async with asyncio.timeout(3.0):
                while True:  # keep talking nonsense; the deadline still closes the connection
                    await ws.send(json.dumps(frame_json(1.0)))
                    codes.append(json.loads(await ws.recv())["code"])
                    await asyncio.sleep(0.02)
        assert len(codes) >= 3 and set(codes) <= {"hello_required", "hello_timeout"}
        assert time.monotonic() - start < 0.4 + 1.0


async def test_a_garbage_flood_before_hello_is_read_slowly_and_the_controller_is_not(
    running_service: Any,
) -> None:
    """A connection that keeps sending what is refused waits longer after each refusal (0.05 s
    doubling to 1 s) before its next message is read; the controller's own mistakes are answered at
    once. bench/flood.py measures what this does for the controller's latency under a flood."""
    async with running_service(server__hello_timeout_s=3.0) as service:
        flood = await connect(service.url)
        for _ in range(300):
            await flood.send("x")
        answered = 0
        start = time.monotonic()
        with contextlib.suppress(TimeoutError):
            async with asyncio.timeout(1.4):
                while True:
                    await flood.recv()
                    answered += 1
        assert 2 <= answered <= 6, f"{answered} of 300 garbage messages answered in 1.4 s"  # was all 300
        assert service.counters["strikes"] >= answered - 1

        controller = await open_raw(service.url)
        await next_of(controller, "scene")
        t0 = time.monotonic()
        for _ in range(20):
            await controller.send("x")
        for _ in range(20):
            assert (await next_of(controller, "error"))["code"] == "bad_json"
        assert time.monotonic() - t0 < 1.0  # no strike delay for the controller
        await controller.close()
        assert time.monotonic() - start < 3.0
        assert await closed_code(flood) == 1008  # and the flood still ends at the hello deadline


async def test_unfinished_fragmented_message_is_closed_at_the_hello_deadline(running_service: Any) -> None:
    async with running_service(server__hello_timeout_s=0.3) as service:
        ws = await connect(service.url)
        await ws.send("x")  # a first message (answered) so the fragments are not the first recv
        assert (await next_of(ws, "error"))["code"] == "bad_json"
        never = asyncio.Event()

        async def fragments() -> AsyncIterator[str]:
            yield '{"type": "hello", '
            await never.wait()  # the message never ends
            yield "}"

        sending = asyncio.create_task(ws.send(fragments()))
        start = time.monotonic()
        try:
            error = await next_of(ws, "error")
            assert error["code"] == "hello_timeout"
            await closed_code(ws)
            assert time.monotonic() - start < 0.3 + 1.0
        finally:
            sending.cancel()
            with pytest.raises((asyncio.CancelledError, ConnectionClosed)):
                await sending


@pytest.mark.parametrize(
    "caps",
    [{"server__max_pending_per_address": 2}, {"server__max_pending": 2}],
    ids=["per_address", "total"],
)
async def test_pending_connections_over_a_cap_evict_the_oldest_and_the_headset_gets_in(
    running_service: Any, caps: dict[str, int]
) -> None:
    async with running_service(server__hello_timeout_s=5.0, **caps) as service:
        silent = [await connect(service.url) for _ in range(2)]
        headset = await open_raw(service.url)  # over the cap: admitted, the oldest silent one goes
        assert (await next_of(headset, "welcome"))["role"] == "controller"
        assert await closed_code(silent[0]) == 1013  # try again later
        assert service.counters["evicted_pending"] == 1
        # once its hello is accepted a connection no longer counts as pending: no more evictions
        for _ in range(3):
            observer = await open_raw(service.url, role="observer")
            assert (await next_of(observer, "welcome"))["role"] == "observer"
            await observer.close()
        assert service.counters["evicted_pending"] == 1
        await silent[1].send(
            json.dumps(
                {"type": "hello", "protocol": "1.0", "client": "t", "tracking_hz": 60, "role": "observer"}
            )
        )
        assert (await next_of(silent[1], "welcome"))["role"] == "observer"  # the other one was kept
        await headset.close()
        await silent[1].close()


async def test_binary_frame_is_refused_and_the_connection_survives(running_service: Any) -> None:
    async with running_service() as service:
        ws = await open_raw(service.url)
        await next_of(ws, "scene")
        await ws.send(json.dumps(frame_json(1.0)).encode())
        error = await next_of(ws, "error")
        assert (error["code"], error["field"], error["fatal"]) == ("binary_message", "$", False)
        assert "text frame" in error["message"]
        await ws.send(json.dumps(frame_json(1.5)))
        assert (await next_of(ws, "intent"))["t"] == 1.5
        await ws.close()


async def test_message_size_counts_utf8_bytes(running_service: Any) -> None:
    async with running_service() as service:
        ws = await open_raw(service.url)
        await next_of(ws, "scene")
        raw = json.dumps(frame_json(1.0, pad="€" * 40_000), ensure_ascii=False)  # ~41k chars, ~121 KB
        assert len(raw) < 65536 < len(raw.encode())
        await ws.send(raw)
        error = await next_of(ws, "error")
        assert (error["code"], error["field"]) == ("too_large", "$"), error
        assert "bytes" in error["message"]
        await ws.send(json.dumps(frame_json(1.5)))
        assert (await next_of(ws, "intent"))["t"] == 1.5
        await ws.close()


async def test_one_frame_from_a_jumped_clock_is_refused_and_later_frames_are_served(
    running_service: Any,
) -> None:
    async with running_service() as service:
        ws = await open_raw(service.url)
        await next_of(ws, "scene")
        for t in (1.00, 1.02):
            await ws.send(json.dumps(frame_json(t)))
            assert (await next_of(ws, "intent"))["t"] == t
        await ws.send(json.dumps(frame_json(9_999_999.0, seq=7)))
        error = await next_of(ws, "error")
        assert (error["code"], error["field"], error["seq"]) == ("timestamp_jump", "t", 7), error
        assert "monotonic" in error["message"]
        for t in (1.04, 1.06, 1.08):
            await ws.send(json.dumps(frame_json(t)))
            assert (await next_of(ws, "intent"))["t"] == t
        await ws.close()
