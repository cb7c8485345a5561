"""The frame staleness rule: no frame for ``controller.hold_after_s`` -> the arm holds, whether the
headset froze (its socket open, pings answered) or died (its transport gone without a close)."""

from __future__ import annotations

import asyncio
import contextlib
import time
from typing import Any

import pytest

from ahead.client import HeadsetClient
from ahead.core.scene import Scene
from ahead.protocol.messages import Frame
from ahead.synth.scripted import scripted_trials
from tests.polling import until

pytestmark = pytest.mark.asyncio

HOLD_AFTER_S = 0.1


def _reach(scene: Scene, seconds: float) -> list[tuple[float, Frame]]:
    """The first ``seconds`` of a scripted reach (settle, then the hand heads for the first object)."""
    messages = list(scripted_trials(scene, [(scene.object_ids[0], scene.slot_ids[0])]))
    frames = [m for m in messages if isinstance(m, Frame)]
    t0 = frames[0].t
    return [(f.t, f) for f in frames if f.t - t0 <= seconds]


async def _stream_then_stall(client: HeadsetClient, scene: Scene) -> float:
    """Stream the reach in real time until the controller moves the arm, then stop; the time
    (monotonic) of the last frame sent."""
    last = 0.0

    def sent() -> None:
        nonlocal last
        last = time.monotonic()

    frames = _reach(scene, 2.0)
    for k in range(0, len(frames), 6):  # stream in chunks; stop once the arm is asked to move
        await client.stream(frames[k : k + 6], on_sent=sent)
        if any(m["state"] in ("preview", "commit") for m in client.received.controller):
            break
    assert any(m["state"] in ("preview", "commit") for m in client.received.controller), "no preview"
    return last


def _holds(client: HeadsetClient) -> list[dict[str, Any]]:
    return [m for m in client.received.controller if m["state"] == "hold"]


async def test_a_frozen_headset_makes_the_arm_hold(running_service: Any, scene: Scene) -> None:
    async with running_service(robot={"type": "sim"}) as service, HeadsetClient(service.url) as client:
        last = await _stream_then_stall(client, scene)
        # the socket stays open: the client library still answers the server's keepalive pings
        await client.wait_until(lambda r: bool(_holds(client)), timeout=HOLD_AFTER_S + 2.0)
        held_after = time.monotonic() - last
        assert held_after <= HOLD_AFTER_S + 0.1, f"held {held_after:.3f} s after the last frame"
        assert "no frame" in _holds(client)[0]["reason"]
        await asyncio.sleep(0.3)
        assert len(_holds(client)) == 1  # once per stall
        assert service.controller is not None  # the session goes on
        # frames come back: the next ready one resumes the arm, as after a tracking hold
        sent = len([m for m in client.received.intents])
        rest = [(t, f) for t, f in _reach(scene, 3.0) if t > client.received.intents[-1]["t"]][:30]
        await client.stream(rest)
        await client.wait_until(lambda r: any(m["previous"] == "hold" for m in r.controller), timeout=2.0)
        assert len(client.received.intents) > sent and len(_holds(client)) == 1


class _Link:
    """A TCP link between the client and the service that can be cut like a network: after ``cut`` the
    client's side is aborted and nothing more reaches the service, whose socket stays open (no FIN, no
    close frame), as when a headset's Wi-Fi drops or its process is killed without the kernel noticing."""

    def __init__(self, port: int) -> None:
        self.port = port
        self.server: asyncio.Server | None = None
        self.cut = False
        self._writers: list[asyncio.StreamWriter] = []
        self._pumps: list[asyncio.Task[None]] = []

    async def start(self) -> int:
        self.server = await asyncio.start_server(self._serve, "127.0.0.1", 0)
        port: int = self.server.sockets[0].getsockname()[1]
        return port

    async def _serve(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        up_reader, up_writer = await asyncio.open_connection("127.0.0.1", self.port)
        self._writers += [writer, up_writer]
        self._pumps += [
            asyncio.create_task(self._pump(reader, up_writer)),
            asyncio.create_task(self._pump(up_reader, writer)),
        ]

    async def _pump(self, src: asyncio.StreamReader, dst: asyncio.StreamWriter) -> None:
        with contextlib.suppress(ConnectionError):
            while not self.cut and (data := await src.read(1 << 16)):
                if self.cut:
                    return
                dst.write(data)

    async def close(self) -> None:
        for task in self._pumps:
            task.cancel()
        await asyncio.gather(*self._pumps, return_exceptions=True)
        for w in self._writers:
            w.transport.abort()
        if self.server is not None:
            self.server.close()
            await self.server.wait_closed()
        await asyncio.sleep(0)  # let the aborted transports close


async def test_a_dead_headset_makes_the_arm_hold_before_the_keepalive(
    running_service: Any, scene: Scene
) -> None:
    async with running_service(robot={"type": "sim"}) as service:
        link = _Link(service.port)
        url = f"ws://127.0.0.1:{await link.start()}"
        client = HeadsetClient(url)
        await client.open()
        try:
            last = await _stream_then_stall(client, scene)
            link.cut = True  # the network is gone: nothing more reaches the service ...
            assert client.ws is not None
            client.ws.transport.abort()  # ... and the headset's side is torn down without a close frame
            control = service.pipeline.control
            assert control is not None
            await until(
                lambda: any(tr.state == "hold" for tr in control.controller.transitions),
                "the arm to hold",
                timeout=HOLD_AFTER_S + 2.0,
            )
            held_after = time.monotonic() - last
            assert held_after <= HOLD_AFTER_S + 0.1, f"held {held_after:.3f} s after the last frame"
            assert service.controller is not None  # not a disconnect the service saw: the watchdog
        finally:
            await link.close()
            await client.close()
