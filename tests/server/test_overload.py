"""Graceful overload (issue 25), over real sockets on 127.0.0.1: frames that do arrive but late hold the
arm while they are older than ``controller.hold_after_s``; the session says it is overloaded, and
says so again when it has recovered by itself."""

from __future__ import annotations

import asyncio
import time
from typing import Any

import pytest

from ahead.client import HeadsetClient
from ahead.core.scene import Scene
from ahead.protocol.messages import Frame
from ahead.synth.scripted import scripted_trials

pytestmark = pytest.mark.asyncio

HZ = 60.0


def _reach(scene: Scene) -> list[Frame]:
    messages = list(scripted_trials(scene, [(scene.object_ids[0], scene.slot_ids[0])], rate_hz=HZ))
    return [m for m in messages if isinstance(m, Frame)]


async def test_late_frames_hold_the_arm_and_the_session_says_it_is_overloaded_then_recovered(
    running_service: Any, scene: Scene
) -> None:
    """A headset streams in real time; then its frames arrive later and later (their headset times lag
    the arrivals more and more, as over a congested link), then fresh again."""
    frames = _reach(scene)
    overrides = {"robot": {"type": "sim"}, "server__overload_window_s": 0.3}
    async with (
        running_service(**overrides) as service,
        HeadsetClient(service.url, realtime=True) as client,
    ):
        start = time.monotonic()
        t0 = frames[0].t
        lag = 0.0  # how late the frames are sent, headset time behind the wall clock
        last_t = 0.0

        async def send(k: int) -> None:
            nonlocal last_t
            await asyncio.sleep(max(0.0, start + k / HZ - time.monotonic()))
            last_t = t0 + k / HZ - lag
            await client.send(frames[k].model_copy(update={"t": last_t}))

        def moving() -> bool:
            return any(m["state"] in ("preview", "commit") for m in client.received.controller)

        k = 0
        while not moving() and k < 150:  # real time until the controller moves the arm
            await send(k)
            k += 1
        assert moving(), "the arm never moved"
        late_from = k
        while not _late_holds(client) and lag < 0.25:  # each frame 1/120 s later than the one before
            lag += 1 / (2 * HZ)
            await send(k)
            k += 1
        assert _late_holds(client), client.received.controller[-3:]
        assert (k - late_from) / (2 * HZ) > 0.1  # not before the frames were older than hold_after_s
        overloaded = [m for m in client.received.load if m["overloaded"]]
        assert overloaded and "late" in overloaded[0]["message"]
        assert "robot holds" in overloaded[0]["message"]
        lag = 0.0  # the link has caught up: fresh frames again (a jump under window.max_gap_s)
        for _ in range(int(0.8 * HZ)):
            await send(k)
            k += 1
        await client.wait_until(lambda r: any(i["t"] == last_t for i in r.intents), timeout=5.0)
        held_at = _late_holds(client)[0]["t"]
        resumed = [m for m in client.received.controller if m["previous"] == "hold" and m["t"] > held_at]
        assert resumed, "the arm never resumed"
        assert service.controller is not None  # the same session throughout
        assert client.received.load[-1]["overloaded"] is False  # recovered, and said so
        assert "recovered" in client.received.load[-1]["message"]
        assert service.counters["overloads"] >= 1 and service.counters["late_frames"] >= 1


def _late_holds(client: HeadsetClient) -> list[dict[str, Any]]:
    return [m for m in client.received.controller if m["state"] == "hold" and "late" in m["reason"]]
