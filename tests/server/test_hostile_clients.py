"""Hostile clients, written from docs/protocol.md alone (issue 25): silent connections that would lock
the headset out, a message that never ends, an observer flooding refused messages, a controller that
stops reading. Real sockets on 127.0.0.1, the `websockets` client, the simulated arm."""

from __future__ import annotations

import asyncio
import contextlib
import itertools
import json
import socket
import time
from collections.abc import AsyncIterator
from typing import Any

import numpy as np
import pytest
from websockets.asyncio.client import ClientConnection, connect
from websockets.asyncio.server import ServerConnection
from websockets.exceptions import ConnectionClosed, InvalidHandshake
from websockets.protocol import State

from ahead.core.scene import Scene
from ahead.protocol.messages import Frame
from ahead.server import Service
from ahead.synth.scripted import scripted_trials
from tests.polling import until
from tests.server.test_hardening import closed_code
from tests.server.test_ingest import frame_json, next_of, open_raw

pytestmark = pytest.mark.asyncio

HELLO = {"type": "hello", "protocol": "1.0", "client": "hostile", "tracking_hz": 60}


def server_side(service: Service, client: ClientConnection) -> ServerConnection:
    """The service's end of an observer's connection."""
    return next(ws for ws in service.observers if ws.remote_address == client.local_address)


# ---------------------------------------------------------------------------------- pending connections


async def test_a_headset_gets_in_at_once_past_16_silent_connections_from_its_address(
    running_service: Any,
) -> None:
    async with running_service() as service:  # the defaults: 16 pending per address, hello within 10 s
        silent = [await connect(service.url) for _ in range(16)]
        start = time.monotonic()
        headset = await open_raw(service.url)
        welcome = await next_of(headset, "welcome", timeout=1.0)
        assert welcome["role"] == "controller"
        assert time.monotonic() - start < 1.0  # was HTTP 503 until the silent ones timed out, 10 s
        assert await closed_code(silent[0]) == 1013  # the oldest pending one made room
        assert service.counters["evicted_pending"] == 1
        assert all(ws.state is State.OPEN for ws in silent[1:])
        await headset.close()
        for ws in silent[1:]:
            await ws.close()


async def test_an_address_that_keeps_opening_connections_evicts_only_its_own(running_service: Any) -> None:
    """An attacker opening connections without end, from the headset's address and from another one:
    the headset still gets in, and pending connections never exceed the caps."""
    async with running_service(server__max_pending=8) as service:
        opened: list[ClientConnection] = []
        tries = [0]

        async def attack(address: str) -> None:
            while True:
                tries[0] += 1
                with contextlib.suppress(OSError, InvalidHandshake, TimeoutError):
                    opened.append(await connect(service.url, local_addr=(address, 0), open_timeout=2))
                await asyncio.sleep(0)

        attackers = [asyncio.create_task(attack(a)) for a in ("127.0.0.1", "127.0.0.2")]
        try:
            await until(lambda: tries[0] >= 50, "the attack in full swing")
            for _ in range(5):  # a headset that reconnects, while the attack goes on
                start = time.monotonic()
                headset = await open_raw(service.url)
                assert (await next_of(headset, "welcome", timeout=1.0))["role"] == "controller"
                assert time.monotonic() - start < 1.0
                await headset.close()
                await until(lambda: service.controller is None, "the session to end")
        finally:
            for task in attackers:
                task.cancel()
            await asyncio.gather(*attackers, return_exceptions=True)
        await until(
            lambda: sum(ws.state is State.OPEN for ws in opened) <= 8,
            "the evicted ones to be closed",
            timeout=3,
        )  # server.max_pending: every other one was evicted
        assert service.counters["evicted_pending"] >= len(opened) - 8
        for ws in opened:
            ws.transport.abort()


async def test_over_the_total_cap_the_address_with_the_most_pending_loses_its_oldest(
    running_service: Any,
) -> None:
    async with running_service(server__max_pending=4) as service:
        crowd = [await connect(service.url, local_addr=("127.0.0.2", 0)) for _ in range(3)]
        lone = await connect(service.url, local_addr=("127.0.0.3", 0))
        headset = await open_raw(service.url)  # from 127.0.0.1, over the total of 4
        assert (await next_of(headset, "welcome", timeout=1.0))["role"] == "controller"
        assert await closed_code(crowd[0]) == 1013
        assert lone.state is State.OPEN and all(ws.state is State.OPEN for ws in crowd[1:])
        for ws in [headset, lone, *crowd[1:]]:
            await ws.close()


# ---------------------------------------------------------------------------------- unfinished messages


async def _never_ending(first: str, never: asyncio.Event) -> AsyncIterator[str]:
    yield first
    await never.wait()  # the message never ends
    yield "}"


@pytest.mark.parametrize("role", ["observer", "controller"])
async def test_a_message_left_unfinished_after_hello_closes_the_connection(
    running_service: Any, role: str
) -> None:
    timeout = 0.4
    async with running_service(server__fragment_timeout_s=timeout) as service:
        quiet = await open_raw(service.url, role="observer")  # says nothing at all: never timed
        await next_of(quiet, "scene")
        stuck = await open_raw(service.url, role=role)
        await next_of(stuck, "scene")
        never = asyncio.Event()
        sending = asyncio.create_task(stuck.send(_never_ending('{"type": "frame", ', never)))
        start = time.monotonic()
        try:
            assert await closed_code(stuck, timeout=3.0) == 1008
            took = time.monotonic() - start
            assert took < 1.25 * timeout + 0.5, f"closed {took:.2f} s after the message began"
        finally:
            sending.cancel()
            with pytest.raises((asyncio.CancelledError, ConnectionClosed)):
                await sending
        assert service.counters["unfinished_messages"] == 1
        if role == "controller":  # its session ended: another headset may take over
            await until(lambda: service.controller is None, "the stuck controller's session to end")
            headset = await open_raw(service.url)
            assert (await next_of(headset, "welcome"))["role"] == "controller"
            await headset.close()
        await asyncio.sleep(2 * timeout)
        pong = await quiet.ping()  # silence between messages is never timed out
        await asyncio.wait_for(pong, 1.0)
        assert quiet.state is State.OPEN
        await quiet.close()


async def test_a_message_in_fragments_that_ends_is_handled_as_one(running_service: Any) -> None:
    async with running_service(server__fragment_timeout_s=0.5) as service:
        ws = await open_raw(service.url)
        await next_of(ws, "scene")
        text = json.dumps(frame_json(1.0))

        async def fragments() -> AsyncIterator[str]:
            for k in range(0, len(text), 500):
                yield text[k : k + 500]
                await asyncio.sleep(0.05)  # several frames, ~0.2 s in all: under the timeout

        await ws.send(fragments())
        assert (await next_of(ws, "intent"))["t"] == 1.0
        assert service.counters.get("unfinished_messages", 0) == 0
        await ws.close()


# ---------------------------------------------------------------------------------- refused messages


async def test_an_observer_flooding_refused_messages_stops_answering_pings_and_a_once_wrong_one_does_not(
    running_service: Any,
) -> None:
    """The rule in docs/protocol.md ("Transport"): an observer that keeps sending refused messages is
    read at about one a second; once more than 16 are queued its socket is not read at all, its pongs
    included, so the keepalive closes it (1011 "keepalive ping timeout", 20-40 s). One that sent a few
    stays connected: its pongs are read at once. Pinging directly shows both without waiting 40 s."""
    async with running_service() as service:
        once = await open_raw(service.url, role="observer")
        flood = await open_raw(service.url, role="observer")
        for ws in (once, flood):
            await next_of(ws, "scene")
        for _ in range(3):
            await once.send(json.dumps(frame_json(1.0)))
        for _ in range(3):
            assert (await next_of(once, "error"))["code"] == "observer_read_only"
        for _ in range(200):
            await flood.send(json.dumps(frame_json(1.0)))

        async def drain(ws: ClientConnection) -> None:  # the flooding client reads all it gets
            with contextlib.suppress(ConnectionClosed):
                async for _ in ws:
                    pass

        readers = [asyncio.create_task(drain(ws)) for ws in (once, flood)]
        try:
            await until(lambda: service.counters.get("strikes", 0) >= 5, "the flood to be slowed")
            to_once, to_flood = server_side(service, once), server_side(service, flood)
            await asyncio.wait_for(await to_once.ping(), 1.0)  # the once-wrong observer answers
            flood_pong = await to_flood.ping()
            with pytest.raises(TimeoutError):  # its pong waits behind 190-odd queued messages
                await asyncio.wait_for(asyncio.shield(flood_pong), 2.0)
            assert once.state is State.OPEN and flood.state is State.OPEN
        finally:
            for task in readers:
                task.cancel()
            await asyncio.gather(*readers, return_exceptions=True)
            flood.transport.abort()
            # Its handler would notice only when its socket is read again (12 s of backlog): cut the
            # service's end too, so the service stops at once.
            server_side(service, flood).transport.abort()
            await once.close()


# ---------------------------------------------------------------------------------- a controller not reading

HOLD_AFTER_S = 0.1  # controller.hold_after_s, the default
MOVING_M_S = 0.15  # the arm is moving when its tool goes faster than this
WRITE_HIGH_WATER = 1 << 15  # websockets' default write limit: over it, an awaited send waits for the peer


async def _tight_client(service: Service, role: str = "controller") -> ClientConnection:
    """A client on a socket with tiny buffers: once it stops calling recv() it stops reading its socket
    after two messages (max_queue=1), and its kernel holds ~4 KB more."""
    sock = socket.socket()
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    sock.connect(("127.0.0.1", service.port))
    sock.setblocking(False)
    ws = await connect(service.url, sock=sock, max_queue=1, compression=None)
    await ws.send(json.dumps({**HELLO, "role": role}))
    await next_of(ws, "scene")
    return ws


async def test_a_controller_that_stops_reading_slows_neither_the_pipeline_nor_the_arm(
    running_service: Any, scene: Scene
) -> None:
    """The headset streams a reach in real time; once the arm moves it stops reading but goes on
    streaming, then freezes (its socket open). The service must go on handling every frame, hold the
    arm 0.1 s after the last one and stop it as for a reading headset (a braking distance: ~10 mm at
    0.4 m/s, bench/hold.py). Before the fix the service's send waited for the headset under the
    pipeline's lock: frames stopped, the watchdog's hold never reached the arm and it went on to its
    goal (0.3 m in one run). The service's kernel send buffer is shrunk to ~8 KB for this connection so
    that the stall shows within a second, as a slow Wi-Fi link's would, instead of after ~4 MB."""
    async with running_service(robot={"type": "sim", "state_hz": 60}, recording__enabled=False) as service:
        assert service.robot is not None
        headset = await _tight_client(service)
        assert service.controller is not None
        connection = service.controller.connection
        connection.transport.get_extra_info("socket").setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 4096)
        samples: list[tuple[float, np.ndarray, str, int]] = []  # time, tool position, arm state, frames

        async def sample() -> None:
            assert service.robot is not None
            while True:
                state = service.robot.state()
                assert state is not None
                handled = service.counters["frames"] + service.counters.get("frames_shed", 0)
                samples.append((time.monotonic(), np.array(state.tcp_position), state.status, handled))
                await asyncio.sleep(0.002)

        def speed() -> float:
            if len(samples) < 10:
                return 0.0
            (t0, p0, *_), (t1, p1, *_) = samples[-10], samples[-1]
            return float(np.linalg.norm(p1 - p0) / (t1 - t0))

        async def read() -> None:
            with contextlib.suppress(ConnectionClosed):
                async for _ in headset:
                    pass

        sampler, reader = asyncio.create_task(sample()), asyncio.create_task(read())
        trial = scripted_trials(scene, [(scene.object_ids[0], scene.slot_ids[0])])
        frames = [m for m in trial if isinstance(m, Frame)]
        sent, phase, start, stopped_reading, last_sent = 0, "reading", time.perf_counter(), 0.0, 0.0
        try:
            for frame in frames:
                await asyncio.sleep(max(0.0, start + frame.t - frames[0].t - time.perf_counter()))
                await headset.send(frame.model_dump_json())
                sent, last_sent = sent + 1, time.monotonic()
                if phase == "reading" and speed() > MOVING_M_S:
                    reader.cancel()  # the headset stops reading, and goes on streaming
                    phase, stopped_reading = "not reading", last_sent
                elif phase == "not reading" and (
                    connection.transport.get_write_buffer_size() > WRITE_HIGH_WATER
                    or last_sent - stopped_reading > 4.0
                ):
                    phase, stopped_reading = "backed up", last_sent
                elif phase == "backed up" and last_sent - stopped_reading > 0.3:
                    break  # it freezes, its socket open
            assert phase == "backed up", f"the reach ended before the test could run ({phase})"
            assert speed() > MOVING_M_S / 2, "the arm should still move when the headset freezes"
            await until(lambda: samples[-1][0] > last_sent + 1.5, "the arm to come to rest")
        finally:
            sampler.cancel()
            reader.cancel()
            await asyncio.gather(sampler, reader, return_exceptions=True)
            headset.transport.abort()
        handled = samples[-1][3]
        held = next(
            (t - last_sent for t, _, status, _ in samples if t > last_sent and status == "hold"), None
        )
        # the arm's travel once the hold was due: 0.1 s after the last frame the service handled (plus
        # the watchdog's 20 ms period and a sample), to its rest
        last_handled = next(t for t, *_, n in samples if n == handled)
        after = [p for t, p, *_ in samples if t >= last_handled + HOLD_AFTER_S + 0.03]
        travel = sum(float(np.linalg.norm(b - a)) for a, b in itertools.pairwise(after))
        report = (
            f"{handled} of {sent} frames handled; the arm held "
            f"{'never' if held is None else f'{held:.3f} s after the last frame'} and travelled "
            f"{1e3 * travel:.1f} mm after the hold was due"
        )
        print(report)
        assert travel <= 0.015, report
        assert held is not None and held <= HOLD_AFTER_S + 0.1, report
        assert handled >= sent - 2, report  # the service never waited on the headset


async def test_messages_to_clients_that_do_not_read_are_dropped_and_counted(running_service: Any) -> None:
    """server.max_send_buffer_bytes: past it a message is dropped, not queued, for the controller and
    for an observer alike; the service goes on handling every frame."""
    bound = 4096
    async with running_service(server__max_send_buffer_bytes=bound) as service:
        controller = await _tight_client(service)
        observer = await _tight_client(service, role="observer")
        assert service.controller is not None
        connections = [service.controller.connection, server_side(service, observer)]
        for ws in connections:  # as over a slow link: the stall shows after ~8 KB, not ~4 MB
            ws.transport.get_extra_info("socket").setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 4096)
        sent, most = 0, 0
        while service.counters["sends_dropped"] == 0 or service.counters["observer_sends_dropped"] == 0:
            assert sent < 2000, f"nothing dropped after {sent} frames: {service.counters}"
            await controller.send(json.dumps(frame_json(1.0 + sent / 100)))
            sent += 1
            await asyncio.sleep(0.01)
            most = max(most, *(ws.transport.get_write_buffer_size() for ws in connections))
        assert most <= bound + 4096, f"{most} bytes queued: over the bound plus one message"
        await until(
            lambda: service.counters["frames"] + service.counters.get("frames_shed", 0) == sent,
            "every frame handled",
            timeout=2.0,
        )
        controller.transport.abort()
        observer.transport.abort()
